//! A uniform grid over the balls, so that finding touching pairs costs about O(n) instead of
//! O(n^2): each ball is checked only against the balls in its own and the 26 neighbouring cells.

use bevy::math::DVec3;
use bevy::platform::collections::HashMap;

/// Below this many balls, checking every pair is cheaper than building the grid.
const BRUTE_FORCE_BELOW: usize = 16;

/// Cells of the grid, kept between steps so that a step allocates nothing once warm.
#[derive(Debug, Clone, Default)]
pub struct BallGrid {
    cells: HashMap<(i64, i64, i64), Vec<u32>>,
}

/// Appends to `pairs` every pair `(a, b)`, `a < b`, of balls whose spheres may overlap, in a
/// deterministic order.
pub fn ball_pairs(positions: &[DVec3], radii: &[f64], grid: &mut BallGrid, pairs: &mut Vec<(u32, u32)>) {
    let n = positions.len();
    let overlap = |a: usize, b: usize| {
        let reach = radii[a] + radii[b];
        positions[a].distance_squared(positions[b]) < reach * reach
    };
    if n < BRUTE_FORCE_BELOW {
        for a in 0..n {
            for b in a + 1..n {
                if overlap(a, b) {
                    pairs.push((a as u32, b as u32));
                }
            }
        }
        return;
    }
    let cell_size = 2.0 * radii.iter().copied().fold(0.0, f64::max).max(1e-6);
    let cell_of = |p: DVec3| {
        let c = (p / cell_size).floor();
        // Non-finite positions all land in one far cell rather than panicking.
        if c.is_finite() {
            (c.x as i64, c.y as i64, c.z as i64)
        } else {
            (i64::MAX, i64::MAX, i64::MAX)
        }
    };
    grid.cells.values_mut().for_each(Vec::clear);
    for (i, p) in positions.iter().enumerate() {
        grid.cells.entry(cell_of(*p)).or_default().push(i as u32);
    }
    for a in 0..n {
        let (cx, cy, cz) = cell_of(positions[a]);
        for dx in -1..=1_i64 {
            for dy in -1..=1_i64 {
                for dz in -1..=1_i64 {
                    let key = (cx.saturating_add(dx), cy.saturating_add(dy), cz.saturating_add(dz));
                    if let Some(cell) = grid.cells.get(&key) {
                        for &b in cell {
                            if b as usize > a && overlap(a, b as usize) {
                                pairs.push((a as u32, b));
                            }
                        }
                    }
                }
            }
        }
    }
    // Drop cells left empty, so a grid that once covered a wide area does not grow forever.
    grid.cells.retain(|_, cell| !cell.is_empty());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_finds_the_same_pairs_as_brute_force() {
        let positions: Vec<DVec3> = (0..200)
            .map(|i| {
                let f = i as f64;
                DVec3::new((f * 0.37).sin() * 2.0, (f * 0.91).cos() * 2.0, (f * 0.13).sin() * 2.0)
            })
            .collect();
        let radii = vec![0.12; positions.len()];
        let mut grid = BallGrid::default();
        let mut found = Vec::new();
        ball_pairs(&positions, &radii, &mut grid, &mut found);
        found.sort();
        let mut expected = Vec::new();
        for a in 0..positions.len() {
            for b in a + 1..positions.len() {
                if positions[a].distance(positions[b]) < 0.24 {
                    expected.push((a as u32, b as u32));
                }
            }
        }
        assert!(!expected.is_empty());
        assert_eq!(found, expected);
    }
}
