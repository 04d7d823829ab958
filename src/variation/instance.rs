//! Single instances of a toleranced product: each parameter at one value of its
//! zone, every piece and part moved as the variation says. An instance is an
//! ordinary assembly, which every planner and the replay take as it is.

use super::Variation;
use crate::error::{Error, Result};
use crate::geom::{ConvexPiece, TriMesh};
use crate::model::Assembly;

/// `assembly` (toleranced) as the instance at parameter values `values` (model units):
/// an assembly without tolerances.
pub fn instance(assembly: &Assembly, variation: &Variation, values: &[f64]) -> Result<Assembly> {
    let mut out = assembly.clone();
    out.variation = None;
    for (i, part) in out.parts.iter_mut().enumerate() {
        let shift = variation.position(i).at(values);
        let mut mesh = TriMesh::default();
        for (k, piece) in part.pieces.iter_mut().enumerate() {
            let moved: Vec<_> = piece
                .vertices()
                .iter()
                .enumerate()
                .map(|(v, x)| *x + variation.vertex(i, k, v).at(values) + shift)
                .collect();
            *piece = ConvexPiece::hull(&moved).ok_or_else(|| {
                Error::part(
                    &part.name,
                    format!("piece {} has no volume in this instance", k + 1),
                )
            })?;
            mesh.append(&piece.as_mesh());
        }
        part.mesh = mesh;
    }
    Ok(out)
}

/// Parameter values from the user's units (a list in the order of
/// [`Variation::parameters`]), each checked against its zone.
pub fn values_from_user(
    assembly: &Assembly,
    variation: &Variation,
    user: &[f64],
) -> std::result::Result<Vec<f64>, String> {
    let t = &assembly.tolerance;
    if user.len() != variation.parameters.len() {
        return Err(format!(
            "expected {} parameter values (one per toleranced face), got {}",
            variation.parameters.len(),
            user.len()
        ));
    }
    user.iter()
        .zip(&variation.parameters)
        .enumerate()
        .map(|(k, (&x, p))| {
            let m = t.to_model(x);
            let slack = t.length();
            if x.is_finite() && m >= p.zone.lo - slack && m <= p.zone.hi + slack {
                Ok(m.clamp(p.zone.lo, p.zone.hi))
            } else {
                Err(format!(
                    "parameter {} is {x}, outside its zone [{}, {}]",
                    k + 1,
                    t.to_user(p.zone.lo),
                    t.to_user(p.zone.hi)
                ))
            }
        })
        .collect()
}

/// Reproducible uniform draws in [0, 1) (SplitMix64).
pub struct Draws(u64);

impl Draws {
    pub fn new(seed: u64) -> Draws {
        Draws(seed)
    }

    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Parameter values drawn uniformly from their zones.
    pub fn values(&mut self, variation: &Variation) -> Vec<f64> {
        variation
            .parameters
            .iter()
            .map(|p| p.zone.lo + (p.zone.hi - p.zone.lo) * self.uniform())
            .collect()
    }
}

/// A success rate's Wilson score interval at 95 %: `successes` of `trials`.
pub fn wilson_interval(successes: usize, trials: usize) -> [f64; 2] {
    if trials == 0 {
        return [0.0, 1.0];
    }
    let (n, z) = (trials as f64, 1.959_963_984_540_054);
    let p = successes as f64 / n;
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    [(centre - half).max(0.0), (centre + half).min(1.0)]
}
