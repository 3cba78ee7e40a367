//! A uniform grid over the balls, so that finding touching pairs costs about O(n) instead of
//! O(n^2): each ball is checked only against the balls in its own and the 26 neighbouring cells.
//! The cells are hashed into [`BUCKETS_PER_BALL`] buckets a ball, and the balls sorted by bucket
//! (a counting sort, so by index within one): a cell's balls are a bucket's slice, read without a
//! hash map's probing or allocation.

use bevy::math::DVec3;

/// Below this many balls, checking every pair is cheaper than building the grid.
const BRUTE_FORCE_BELOW: usize = 16;

/// Buckets a ball: most of a ball's 27 neighbouring cells are empty, and with this many buckets
/// most of those land in an empty bucket too, so they cost no comparison.
const BUCKETS_PER_BALL: usize = 8;

/// A cell of the grid: its integer coordinates in x, y and z.
type Cell = (i64, i64, i64);

/// The grid's buffers, kept between steps so that a step allocates nothing once warm.
#[derive(Debug, Clone, Default)]
pub struct BallGrid {
    /// Each ball's cell.
    cells: Vec<Cell>,
    /// Where each bucket's balls start in `by_bucket`, and one past the last bucket's end.
    bucket_start: Vec<u32>,
    /// The balls, bucket after bucket, by index within a bucket.
    by_bucket: Vec<u32>,
}

/// The bucket of `cell` among `buckets` (a power of two): the coordinates mixed so that the cells
/// of a lattice spread over the buckets.
fn bucket_of((x, y, z): Cell, buckets: usize) -> usize {
    let mut hash = (x as u64)
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add((y as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F))
        .wrapping_add((z as u64).wrapping_mul(0x1656_67B1_9E37_79F9));
    hash ^= hash >> 32;
    hash = hash.wrapping_mul(0xD6E8_FEB8_6659_FD93);
    hash ^= hash >> 32;
    hash as usize & (buckets - 1)
}

/// Appends to `pairs` every pair `(a, b)`, `a < b`, of balls whose spheres may overlap, in a
/// deterministic order: by `a`, then by the neighbouring cell (x, then y, then z, each from -1 to
/// +1), then by `b`.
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
    let cell_of = |p: &DVec3| -> Cell {
        let c = (*p / cell_size).floor();
        // Non-finite positions all land in one far cell rather than panicking.
        if c.is_finite() {
            (c.x as i64, c.y as i64, c.z as i64)
        } else {
            (i64::MAX, i64::MAX, i64::MAX)
        }
    };
    let buckets = (BUCKETS_PER_BALL * n).next_power_of_two();
    let BallGrid {
        cells,
        bucket_start,
        by_bucket,
    } = grid;
    cells.clear();
    cells.extend(positions.iter().map(cell_of));
    // A counting sort by bucket: count, sum, then place each ball in index order.
    bucket_start.clear();
    bucket_start.resize(buckets + 1, 0);
    for &cell in cells.iter() {
        bucket_start[bucket_of(cell, buckets) + 1] += 1;
    }
    for k in 0..buckets {
        bucket_start[k + 1] += bucket_start[k];
    }
    by_bucket.clear();
    by_bucket.resize(n, 0);
    for (i, &cell) in cells.iter().enumerate() {
        // Each bucket's start moves on as it fills, and ends at the next bucket's start...
        let slot = &mut bucket_start[bucket_of(cell, buckets)];
        by_bucket[*slot as usize] = i as u32;
        *slot += 1;
    }
    // ...so each bucket now starts where the one before it started: shift them back.
    bucket_start.copy_within(0..buckets, 1);
    bucket_start[0] = 0;
    // Wrapping, not saturating: a cell at the edge of i64 is not visited twice.
    let around = |c: i64| [c.wrapping_sub(1), c, c.wrapping_add(1)];
    for a in 0..n {
        let (cx, cy, cz) = cells[a];
        for x in around(cx) {
            for y in around(cy) {
                for z in around(cz) {
                    let k = bucket_of((x, y, z), buckets);
                    let bucket = &by_bucket[bucket_start[k] as usize..bucket_start[k + 1] as usize];
                    for &b in bucket {
                        let b_index = b as usize;
                        if b_index > a && cells[b_index] == (x, y, z) && overlap(a, b_index) {
                            pairs.push((a as u32, b));
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pairs in the documented order, found the slow way: for each ball, each of the 27
    /// cells about its own in order, every later ball in that cell that overlaps it.
    fn in_order(positions: &[DVec3], radius: f64) -> Vec<(u32, u32)> {
        let cell_of = |p: DVec3| (p / (2.0 * radius)).floor().as_i64vec3();
        let mut pairs = Vec::new();
        for a in 0..positions.len() {
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        let cell = cell_of(positions[a]) + bevy::math::I64Vec3::new(dx, dy, dz);
                        for b in a + 1..positions.len() {
                            if cell_of(positions[b]) == cell && positions[a].distance(positions[b]) < 2.0 * radius {
                                pairs.push((a as u32, b as u32));
                            }
                        }
                    }
                }
            }
        }
        pairs
    }

    #[test]
    fn the_pairs_come_in_the_documented_order_on_a_lattice_and_in_a_heap() {
        let radius = 0.12;
        // Balls on a lattice a little closer than touching (the cells of a lattice are where a
        // poor hash puts many cells in one bucket), and a heap of balls dropped on each other.
        let lattice: Vec<DVec3> = (0..20 * 20)
            .map(|i| DVec3::new(f64::from(i % 20) * 0.23, 0.12, f64::from(i / 20) * 0.23))
            .collect();
        let heap: Vec<DVec3> = (0..300)
            .map(|i| {
                let f = f64::from(i);
                DVec3::new(
                    (f * 0.37).sin() * 0.8,
                    (f * 0.91).cos().abs() * 1.5,
                    (f * 0.13).sin() * 0.8,
                )
            })
            .collect();
        let mut grid = BallGrid::default();
        for positions in [&lattice, &heap, &lattice] {
            let (mut found, radii) = (Vec::new(), vec![radius; positions.len()]);
            ball_pairs(positions, &radii, &mut grid, &mut found);
            let expected = in_order(positions, radius);
            assert!(expected.len() > positions.len(), "{} pairs", expected.len());
            assert_eq!(found, expected);
        }
    }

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
