//! Points by the cells of a grid: which cells may hold a point within reach of
//! another, so that "within a tolerance" is found by hashing, not by scanning.

use super::Vec3;

/// The cell (of side `cell`) that holds `p`.
pub fn cell_key(p: Vec3, cell: f64) -> [i64; 3] {
    (p / cell).floor().as_i64vec3().to_array()
}

/// The grid cells (of side `cell`) about the one holding `p` that may hold a point
/// within `reach` of it (at most `cell / 2`): of the 27 about it, in a fixed order,
/// those each of whose coordinates is `p`'s own, or the one below or above that `p`
/// lies within `reach` of (with a margin for rounding), so mostly 8 or fewer; the order
/// of the 27 is kept, as the first point found within reach is the one taken.
pub fn cells_near(p: Vec3, cell: f64, reach: f64) -> impl Iterator<Item = [i64; 3]> {
    let scaled = p / cell;
    let key = scaled.floor();
    let within = (scaled - key).to_array();
    // The rounding of `scaled` and of the others' coordinates scaled alike.
    let side = reach / cell + 8.0 * f64::EPSILON * (scaled.abs().max_element() + 1.0);
    let key = key.as_i64vec3().to_array();
    let near = move |axis: usize, step: i64| match step {
        -1 => within[axis] < side,
        1 => within[axis] > 1.0 - side,
        _ => true,
    };
    (0..27)
        .map(|i| [i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1])
        .filter(move |step| (0..3).all(|axis| near(axis, step[axis])))
        .map(move |step| [key[0] + step[0], key[1] + step[1], key[2] + step[2]])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whatever lies within reach of a point is in one of the few cells listed about
    /// it, at every scale of cell, near cell corners too.
    #[test]
    fn the_cells_listed_about_a_point_hold_all_within_reach() {
        let mut rnd = crate::geom::uniform(0x9e37_79b9_7f4a_7c15);
        let mut listed = 0;
        for k in 0..20_000 {
            let tol = [1e-12, 1e-9, 1e-6, 1e-3][k % 4];
            let cell = tol * [2.0, 4.0][k / 4 % 2];
            let mut p = crate::geom::unit_vector(&mut rnd);
            if k % 3 == 0 {
                // Onto a corner of its cell.
                p = ((p / cell).round() * cell).normalize();
            }
            let q = p + crate::geom::unit_vector(&mut rnd) * tol * rnd();
            let cells: Vec<[i64; 3]> = cells_near(p, cell, tol).collect();
            assert!(cells.contains(&cell_key(q, cell)), "{p} {q} {cell}");
            listed += cells.len();
        }
        // Of 27: 8 where the reach is half a cell, fewer where less.
        assert!(listed < 20_000 * 7, "{listed} cells listed");
    }
}
