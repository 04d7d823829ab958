//! Displacements linear in the variational parameters.

use crate::geom::Vec3;

/// `δ ↦ Σ_p δ_p · column_p`, the columns sorted by parameter, each parameter once.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Linear(Vec<(u32, Vec3)>);

impl Linear {
    /// The sum of `columns` (a parameter may come several times).
    pub fn of(columns: impl IntoIterator<Item = (u32, Vec3)>) -> Linear {
        let mut c: Vec<(u32, Vec3)> = columns.into_iter().collect();
        c.sort_by_key(|x| x.0);
        let mut out: Vec<(u32, Vec3)> = Vec::with_capacity(c.len());
        for (p, v) in c {
            match out.last_mut() {
                Some(last) if last.0 == p => last.1 += v,
                _ => out.push((p, v)),
            }
        }
        out.retain(|x| x.1 != Vec3::ZERO);
        Linear(out)
    }

    pub fn columns(&self) -> &[(u32, Vec3)] {
        &self.0
    }

    /// The displacement at parameter values `delta`.
    pub fn at(&self, delta: &[f64]) -> Vec3 {
        self.0.iter().map(|&(p, c)| c * delta[p as usize]).sum()
    }

    pub fn plus(&self, other: &Linear) -> Linear {
        Linear::of(self.0.iter().chain(&other.0).copied())
    }

    pub fn scaled(&self, s: f64) -> Linear {
        Linear::of(self.0.iter().map(|&(p, c)| (p, c * s)))
    }

    /// The same map with every column turned by `turn` (a rotation).
    pub fn turned(&self, turn: impl Fn(Vec3) -> Vec3) -> Linear {
        Linear(self.0.iter().map(|&(p, c)| (p, turn(c))).collect())
    }
}
