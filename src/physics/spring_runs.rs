//! The springs of a regular net as runs: rows of springs whose ends step through consecutive
//! bodies (`a + i` to `b + i`), summed eight at a time with contiguous loads and stores over the
//! bodies' coordinates in separate arrays, where the scattered kernel gathers each end on its own.
//!
//! A net laid out on a grid is nearly all runs: each kind of spring along each row of knots is
//! one (the goal net's springs are 97% runs of eight or more, the game's hoop 98%). What is left
//! (the rows' last few springs, a seam's springs) goes through the scattered kernels in the
//! order it had.
//!
//! Why every kernel still gives the same forces bit for bit: the runs are summed by the same
//! source ([`add_runs`]) compiled once per kernel's target features, with each spring's
//! coefficient from [`tension_only_or_two_way_coefficient`] itself; the order of the sums is
//! fixed by the layout, not by the lanes. A half's forces are its runs' (each run in blocks of
//! [`RUN_BLOCK`]: every block's forces into its `a` ends, then into its `b` ends), summed from
//! zero and added to the forces already there (or, into a half's own buffer, written as
//! `0 + sum`: the same bits), then the springs left over one by one.

use std::sync::OnceLock;

use bevy::math::DVec3;

use super::forces::tension_only_or_two_way_coefficient;
use super::solver::{SpringRow, first_half_len};
use super::spring_kernel::{ForceBuffer, SpringKernel};

/// Springs per block of a run, and the fewest a run has.
pub const RUN_BLOCK: usize = 8;

/// `len` springs with ends `(a + i, b + i)`, their parameters in lane `i % RUN_BLOCK` of the
/// half's block `first + i / RUN_BLOCK`. The last block may be short: its lanes past the run add
/// nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SpringRun {
    pub a: u32,
    pub b: u32,
    pub first: u32,
    pub len: u32,
}

impl SpringRun {
    fn blocks(&self) -> usize {
        (self.len as usize).div_ceil(RUN_BLOCK)
    }
}

/// The parameters of a block of a run's springs, lane by lane, together: one block's loads
/// come from one place (separate arrays cost the block loop a pointer each, more than the
/// registers hold).
#[derive(Debug, Clone, Copy, Default)]
struct RunBlock {
    rest_length: [f64; RUN_BLOCK],
    stiffness: [f64; RUN_BLOCK],
    damping: [f64; RUN_BLOCK],
    /// 1 for a tension-only spring, 0 for a two-way one (as `f64`, so that the test is a lane
    /// compare in any vector unit, SSE2's too).
    tension_only: [f64; RUN_BLOCK],
    /// All ones for a spring of the run, zero for the lanes past its end (a mask on the bits of
    /// the forces, so that those lanes add +0.0 whatever the bodies past the run hold).
    in_run: [u64; RUN_BLOCK],
}

/// One half of a system's springs (all of them below `SPLIT_SPRINGS_AT`), as runs and the rest.
#[derive(Debug, Clone, Default)]
pub struct LaidOutSprings {
    pub runs: Vec<SpringRun>,
    /// The runs' parameters, block by block.
    blocks: Vec<RunBlock>,
    /// The springs in no run, in the order they had.
    pub leftovers: Vec<SpringRow>,
    /// The bodies the runs' blocks span, `span.0..span.1` (the last blocks' lanes past a run
    /// may reach up to `RUN_BLOCK - 1` bodies past the last body).
    span: (usize, usize),
    /// The bodies any of the springs touches: `touched.0..touched.1`.
    touched: (usize, usize),
}

impl LaidOutSprings {
    /// `springs` as runs (every row of at least [`RUN_BLOCK`] springs of one step between their
    /// ends over consecutive bodies) and the rest. Which springs make runs,
    /// and their order, depend only on which springs there are, not on their order; the rest
    /// keep theirs.
    pub fn new(springs: &[SpringRow]) -> Self {
        let offset = |s: &SpringRow| s.b as i64 - s.a as i64;
        let mut by_row: Vec<usize> = (0..springs.len()).collect();
        by_row.sort_by_key(|&j| (offset(&springs[j]), springs[j].a, j));
        let mut in_run = vec![false; springs.len()];
        let mut laid_out = LaidOutSprings {
            span: (usize::MAX, 0),
            ..Default::default()
        };
        let mut start = 0;
        while start < by_row.len() {
            let first = &springs[by_row[start]];
            let mut end = start + 1;
            while end < by_row.len() && {
                let (previous, next) = (&springs[by_row[end - 1]], &springs[by_row[end]]);
                offset(next) == offset(first) && next.a == previous.a + 1
            } {
                end += 1;
            }
            if end - start >= RUN_BLOCK {
                let run = SpringRun {
                    a: first.a,
                    b: first.b,
                    first: laid_out.blocks.len() as u32,
                    len: (end - start) as u32,
                };
                laid_out.runs.push(run);
                // The last block's lanes past the run keep the default's zeros: no parameters,
                // and out of the run.
                laid_out
                    .blocks
                    .resize(run.first as usize + run.blocks(), RunBlock::default());
                for (i, &j) in by_row[start..end].iter().enumerate() {
                    let s = &springs[j];
                    in_run[j] = true;
                    let (block, l) = (&mut laid_out.blocks[run.first as usize + i / RUN_BLOCK], i % RUN_BLOCK);
                    block.rest_length[l] = s.rest_length;
                    block.stiffness[l] = s.stiffness;
                    block.damping[l] = s.damping;
                    block.tension_only[l] = if s.tension_only { 1.0 } else { 0.0 };
                    block.in_run[l] = u64::MAX;
                }
                let span = run.blocks() * RUN_BLOCK;
                let low = first.a.min(first.b) as usize;
                let high = first.a.max(first.b) as usize + span;
                laid_out.span = (laid_out.span.0.min(low), laid_out.span.1.max(high));
            }
            start = end;
        }
        laid_out.leftovers = springs
            .iter()
            .zip(&in_run)
            .filter(|(_, in_run)| !**in_run)
            .map(|(s, _)| *s)
            .collect();
        if laid_out.runs.is_empty() {
            laid_out.span = (0, 0);
        }
        let ends = springs.iter().flat_map(|s| [s.a as usize, s.b as usize]);
        laid_out.touched = ends.fold((usize::MAX, 0), |(low, high), i| (low.min(i), high.max(i + 1)));
        if springs.is_empty() {
            laid_out.touched = (0, 0);
        }
        laid_out
    }

    /// The bodies these springs touch, cut to `bodies`: every other body's force is left as it
    /// was.
    pub(crate) fn touched(&self, bodies: usize) -> std::ops::Range<usize> {
        self.touched.0.min(bodies)..self.touched.1.min(bodies)
    }

    /// How many springs this half has, in runs and left over.
    pub fn spring_count(&self) -> usize {
        self.in_runs() + self.leftovers.len()
    }

    /// How many springs are in runs.
    pub fn in_runs(&self) -> usize {
        self.runs.iter().map(|run| run.len as usize).sum()
    }

    /// Sets `f` to this half's spring forces alone where its springs reach ([`Self::touched`]),
    /// leaving the rest of `f` as it was: the second half's buffer. Where the runs' read-out
    /// reaches it writes their sums (as `0 + sum`, what adding them to a zero would give), so
    /// only the rest of the touched bodies is zeroed first.
    pub(crate) fn sum_into_zeroed<T: ForceBuffer>(&self, kernel: SpringKernel, x: &[DVec3], v: &[DVec3], f: &mut [T]) {
        let touched = self.touched(f.len());
        if self.runs.is_empty() {
            f[touched].fill(T::default());
            self.add_with(ReadOut::Add, kernel, x, v, f);
        } else {
            let written = self.written_by_runs(touched.end);
            f[touched.start..written.start].fill(T::default());
            f[written.end..touched.end].fill(T::default());
            self.add_with(ReadOut::Write(written.end), kernel, x, v, f);
        }
    }

    /// The bodies whose forces the runs' read-out writes when it writes them up to `end`.
    fn written_by_runs(&self, end: usize) -> std::ops::Range<usize> {
        let (low, high) = self.span;
        low.min(end)..high.min(end)
    }

    /// Adds every spring of this half into `f` with `kernel`: the runs, then the leftovers.
    pub(crate) fn add_into<T: ForceBuffer>(&self, kernel: SpringKernel, x: &[DVec3], v: &[DVec3], f: &mut [T]) {
        self.add_with(ReadOut::Add, kernel, x, v, f);
    }

    /// The runs with `read_out`, then the leftovers added.
    fn add_with<T: ForceBuffer>(&self, read_out: ReadOut, kernel: SpringKernel, x: &[DVec3], v: &[DVec3], f: &mut [T]) {
        if !self.runs.is_empty() {
            assert!(
                v.len() == x.len() && f.len() == x.len() && self.touched.1 <= x.len(),
                "one position, velocity and force per body, and every spring on bodies of the system"
            );
            RUN_SCRATCH.with_borrow_mut(|scratch| {
                // The same room for either half: a block reaches at most RUN_BLOCK - 1 bodies past
                // the last one.
                scratch.resize(x.len() + RUN_BLOCK);
                match kernel.usable() {
                    // SAFETY: `usable` checked that the CPU has the kernel's features.
                    #[cfg(target_arch = "x86_64")]
                    SpringKernel::Avx2 => unsafe { add_runs_avx2(self, read_out, x, v, f, scratch) },
                    #[cfg(target_arch = "x86_64")]
                    SpringKernel::Avx512 => unsafe { add_runs_avx512(self, read_out, x, v, f, scratch) },
                    _ => add_runs(self, read_out, x, v, f, scratch),
                }
            });
        }
        T::add_springs(kernel, &self.leftovers, x, v, f);
    }
}

/// A system's springs with their layout for the kernels ([`LaidOutSprings`], one per half),
/// made on the first force evaluation and dropped whenever the springs are touched: the rows
/// read as a `Vec<SpringRow>`, and any mutable access starts the layout afresh.
#[derive(Debug, Clone, Default)]
pub struct Springs {
    rows: Vec<SpringRow>,
    /// The first half (or the whole) and the second half, if any.
    layout: OnceLock<(LaidOutSprings, Option<LaidOutSprings>)>,
}

/// A system's springs laid out: in one piece, or in the two halves of a large system.
pub enum Halves<'a> {
    Whole(&'a LaidOutSprings),
    Two(&'a LaidOutSprings, &'a LaidOutSprings),
}

impl Springs {
    /// The springs laid out, whole or in their two halves (`first_half_len`).
    pub fn laid_out(&self) -> Halves<'_> {
        let (first, second) = self.layout.get_or_init(|| {
            let (first, second) = self.rows.split_at(first_half_len(self.rows.len()));
            (
                LaidOutSprings::new(first),
                (!second.is_empty()).then(|| LaidOutSprings::new(second)),
            )
        });
        match second {
            None => Halves::Whole(first),
            Some(second) => Halves::Two(first, second),
        }
    }
}

impl From<Vec<SpringRow>> for Springs {
    fn from(rows: Vec<SpringRow>) -> Self {
        Springs {
            rows,
            layout: OnceLock::new(),
        }
    }
}

impl FromIterator<SpringRow> for Springs {
    fn from_iter<I: IntoIterator<Item = SpringRow>>(rows: I) -> Self {
        Springs::from(rows.into_iter().collect::<Vec<_>>())
    }
}

impl std::ops::Deref for Springs {
    type Target = Vec<SpringRow>;

    fn deref(&self) -> &Vec<SpringRow> {
        &self.rows
    }
}

impl std::ops::DerefMut for Springs {
    /// The rows, to change: the layout is made again on the next evaluation.
    fn deref_mut(&mut self) -> &mut Vec<SpringRow> {
        self.layout = OnceLock::new();
        &mut self.rows
    }
}

impl<'a> IntoIterator for &'a Springs {
    type Item = &'a SpringRow;
    type IntoIter = std::slice::Iter<'a, SpringRow>;

    fn into_iter(self) -> Self::IntoIter {
        self.rows.iter()
    }
}

impl PartialEq for Springs {
    fn eq(&self, other: &Self) -> bool {
        self.rows == other.rows
    }
}

/// How the runs' read-out puts their sums into the body forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ReadOut {
    /// Added to the forces already there.
    Add,
    /// Written as `0 + sum` (the bits adding them to +0 gives) from the runs' first body up to
    /// this one, the end of [`LaidOutSprings::written_by_runs`]: past it the runs' last blocks
    /// add only +0, so nothing past it is written.
    Write(usize),
}

/// The bodies' coordinates and the runs' forces, one column per coordinate: `x`, `y`, `z` of the
/// positions, then of the velocities, of the forces on the runs' `a` ends and of those on their
/// `b` ends (with the sign of the `a` ends'), all in one allocation.
#[derive(Default)]
struct RunScratch {
    columns: Vec<f64>,
    stride: usize,
    /// Whether the force columns may hold anything but zeros (a sum was cut short).
    forces_dirty: bool,
}

impl RunScratch {
    /// Room for `bodies` in each column. Consecutive columns start whole 4 KiB pages plus six
    /// cache lines apart, so that the twelve spread over the offsets within a page: a load
    /// from one column at the page offset of a store just made to another waits for that store
    /// (the CPU matches the low 12 bits of the addresses first), which cost the goal net's
    /// step a quarter where two columns fell on the same offsets.
    fn resize(&mut self, bodies: usize) {
        const PAGE: usize = 4096 / 8;
        const SPREAD: usize = 6 * 64 / 8;
        let stride = bodies.div_ceil(PAGE) * PAGE + SPREAD;
        if stride != self.stride {
            self.stride = stride;
            self.columns.clear();
            self.columns.resize(12 * stride, 0.0);
        }
    }

    fn columns(&mut self) -> [&mut [f64]; 12] {
        let mut columns = self.columns.chunks_exact_mut(self.stride);
        std::array::from_fn(|_| columns.next().expect("twelve columns"))
    }
}

std::thread_local! {
    /// [`RunScratch`] of this thread, kept so that no evaluation allocates.
    static RUN_SCRATCH: std::cell::RefCell<RunScratch> = std::cell::RefCell::new(RunScratch::default());
}

/// The runs of `springs` into `f`: the bodies they touch copied into columns, each run's blocks
/// summed into the force columns (zero at the start), which are then added to `f` (or written,
/// [`ReadOut::Write`]) and zeroed.
/// Compiled once per kernel (`add_runs_avx2`, `add_runs_avx512`): the same operations in the
/// same order on each.
#[inline(always)]
fn add_runs<T: ForceBuffer>(
    springs: &LaidOutSprings,
    read_out: ReadOut,
    x: &[DVec3],
    v: &[DVec3],
    f: &mut [T],
    scratch: &mut RunScratch,
) {
    let (low, high) = springs.span;
    let bodies = high.min(x.len());
    assert!(low <= bodies, "every run on bodies of the system");
    // The force columns are zero between sums: each sum's read-out zeroes what it read, and a
    // new allocation starts at zero. A sum cut short (a panic between its runs and its
    // read-out) leaves them marked, and the next zeroes them first.
    if scratch.forces_dirty {
        scratch.columns[6 * scratch.stride..].fill(0.0);
    }
    scratch.forces_dirty = true;
    let [px, py, pz, vx, vy, vz, fa_x, fa_y, fa_z, fb_x, fb_y, fb_z] = scratch.columns();
    columns_of(&x[low..bodies], &mut px[low..], &mut py[low..], &mut pz[low..]);
    columns_of(&v[low..bodies], &mut vx[low..], &mut vy[low..], &mut vz[low..]);
    let (px, py, pz, vx, vy, vz) = (&*px, &*py, &*pz, &*vx, &*vy, &*vz);
    const N: usize = RUN_BLOCK;
    // The run's stretch of a column, in blocks (one bounds check per run, not per block).
    fn blocks_of<T>(column: &[T], at: usize, blocks: usize) -> &[[T; N]] {
        let (whole, _) = column[at..at + N * blocks].as_chunks::<N>();
        assert_eq!(whole.len(), blocks);
        whole
    }
    fn blocks_of_mut(column: &mut [f64], at: usize, blocks: usize) -> &mut [[f64; N]] {
        let (whole, _) = column[at..at + N * blocks].as_chunks_mut::<N>();
        assert_eq!(whole.len(), blocks);
        whole
    }
    type BlocksXyz<'c> = (&'c [[f64; N]], &'c [[f64; N]], &'c [[f64; N]]);
    fn blocks_xyz<'c>((x, y, z): (&'c [f64], &'c [f64], &'c [f64]), at: usize, blocks: usize) -> BlocksXyz<'c> {
        (
            blocks_of(x, at, blocks),
            blocks_of(y, at, blocks),
            blocks_of(z, at, blocks),
        )
    }
    type BlocksXyzMut<'c> = [&'c mut [[f64; N]]; 3];
    fn blocks_xyz_mut<'c>([x, y, z]: [&'c mut [f64]; 3], at: usize, blocks: usize) -> BlocksXyzMut<'c> {
        [
            blocks_of_mut(x, at, blocks),
            blocks_of_mut(y, at, blocks),
            blocks_of_mut(z, at, blocks),
        ]
    }
    /// One block's forces into its ends, one column at a time: each loop is one vector add.
    #[inline(always)]
    fn add_block(ends: [&mut [f64; N]; 3], forces: [&[f64; N]; 3]) {
        for (ends, forces) in ends.into_iter().zip(forces) {
            for l in 0..N {
                ends[l] += forces[l];
            }
        }
    }
    for run in &springs.runs {
        let blocks = run.blocks();
        let (a, b, j) = (run.a as usize, run.b as usize, run.first as usize);
        let ((xa, ya, za), (xb, yb, zb)) = (blocks_xyz((px, py, pz), a, blocks), blocks_xyz((px, py, pz), b, blocks));
        let ((uxa, uya, uza), (uxb, uyb, uzb)) =
            (blocks_xyz((vx, vy, vz), a, blocks), blocks_xyz((vx, vy, vz), b, blocks));
        let parameters = &springs.blocks[j..j + blocks];
        let [on_a_x, on_a_y, on_a_z] = blocks_xyz_mut([&mut *fa_x, &mut *fa_y, &mut *fa_z], a, blocks);
        let [on_b_x, on_b_y, on_b_z] = blocks_xyz_mut([&mut *fb_x, &mut *fb_y, &mut *fb_z], b, blocks);
        for k in 0..blocks {
            let RunBlock {
                rest_length,
                stiffness,
                damping,
                tension_only,
                in_run,
            } = &parameters[k];
            let (mut block_fx, mut block_fy, mut block_fz) = ([0.0; N], [0.0; N], [0.0; N]);
            for l in 0..N {
                // `d = x[a] - x[b]`, `w = v[a] - v[b]`, `|d|^2` and `w . d` as glam sums them.
                let (dx, dy, dz) = (xa[k][l] - xb[k][l], ya[k][l] - yb[k][l], za[k][l] - zb[k][l]);
                let (wx, wy, wz) = (uxa[k][l] - uxb[k][l], uya[k][l] - uyb[k][l], uza[k][l] - uzb[k][l]);
                let length_sq = dx * dx + dy * dy + dz * dz;
                let w_dot_d = wx * dx + wy * dy + wz * dz;
                let c = tension_only_or_two_way_coefficient(
                    tension_only[l] != 0.0,
                    length_sq,
                    w_dot_d,
                    rest_length[l],
                    stiffness[l],
                    damping[l],
                );
                // Lanes past the run's end (in its last block) add +0.0: a mask, not a select, so
                // that the compiler has no branch to turn into masked loads.
                let in_run = |force: f64| f64::from_bits(force.to_bits() & in_run[l]);
                (block_fx[l], block_fy[l], block_fz[l]) = (in_run(dx * c), in_run(dy * c), in_run(dz * c));
            }
            let forces = [&block_fx, &block_fy, &block_fz];
            add_block([&mut on_a_x[k], &mut on_a_y[k], &mut on_a_z[k]], forces);
            add_block([&mut on_b_x[k], &mut on_b_y[k], &mut on_b_z[k]], forces);
        }
    }
    // Read out and zeroed for the next sum. Past the last body (`bodies..high`), and past the
    // last body a spring touches, the lanes past the runs' ends added only +0.0: those stay zero.
    let mut read_out_into = |end: usize, before: fn(T) -> DVec3| {
        let on_a = fa_x[low..end].iter_mut().zip(&mut fa_y[low..]).zip(&mut fa_z[low..]);
        let on_b = fb_x[low..end].iter_mut().zip(&mut fb_y[low..]).zip(&mut fb_z[low..]);
        for ((f, ((ax, ay), az)), ((bx, by), bz)) in f[low..end].iter_mut().zip(on_a).zip(on_b) {
            let runs = DVec3::new(*ax, *ay, *az) - DVec3::new(*bx, *by, *bz);
            *f = T::from_xyz(before(*f) + runs);
            (*ax, *ay, *az, *bx, *by, *bz) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        }
    };
    match read_out {
        ReadOut::Add => read_out_into(bodies, |f| f.xyz()),
        ReadOut::Write(end) => read_out_into(end, |_| DVec3::ZERO),
    }
    scratch.forces_dirty = false;
}

/// The `x`, `y` and `z` of `vectors` into three columns.
#[inline(always)]
fn columns_of(vectors: &[DVec3], x: &mut [f64], y: &mut [f64], z: &mut [f64]) {
    for (((vector, x), y), z) in vectors.iter().zip(x).zip(y).zip(z) {
        (*x, *y, *z) = (vector.x, vector.y, vector.z);
    }
}

/// [`add_runs`] compiled for a kernel's target features.
macro_rules! add_runs_for {
    ($name:ident, $features:literal) => {
        /// [`add_runs`] compiled for these target features.
        ///
        /// # Safety
        /// The CPU must have the features.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        unsafe fn $name<T: ForceBuffer>(
            springs: &LaidOutSprings,
            read_out: ReadOut,
            x: &[DVec3],
            v: &[DVec3],
            f: &mut [T],
            scratch: &mut RunScratch,
        ) {
            add_runs(springs, read_out, x, v, f, scratch);
        }
    };
}

add_runs_for!(add_runs_avx2, "avx,avx2");
add_runs_for!(add_runs_avx512, "avx,avx2,avx512f,avx512vl");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::spring_kernel::{Padded, add_spring_forces_portable};

    /// The steps between the ends of the sheet's row of seven springs and of its row of eight.
    const SEVEN_STEP: u32 = 5;
    const EIGHT_STEP: u32 = 6;

    /// An `n` x `n` sheet's structural, shear and bending springs (ends sorted, as a net is laid
    /// out), each kind with its own stiffness, at rest length 0.9 of their length at `x`.
    fn sheet(n: u32) -> (Vec<SpringRow>, Vec<DVec3>, Vec<DVec3>) {
        let at = |i: u32, j: u32| i * n + j;
        let x: Vec<DVec3> = (0..n * n)
            .map(|k| {
                let (i, j) = ((k / n) as f64, (k % n) as f64);
                DVec3::new(j * 0.1 + 0.01 * (1.7 * i).sin(), 0.02 * (i + j).cos(), i * 0.1)
            })
            .collect();
        let v: Vec<DVec3> = (0..n * n)
            .map(|k| DVec3::new((0.3 * k as f64).sin(), 0.1, (0.7 * k as f64).cos()))
            .collect();
        let mut rows = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let kinds = [(0, 1), (1, 0), (1, 1), (0, 2), (2, 0), (1, -1)];
                for (kind, (di, dj)) in kinds.into_iter().enumerate() {
                    let (i2, j2) = (i + di, j as i64 + dj);
                    if i2 < n && (0..n as i64).contains(&j2) {
                        let (a, b) = (at(i, j), at(i2, j2 as u32));
                        rows.push(SpringRow {
                            a,
                            b,
                            rest_length: 0.9 * x[a as usize].distance(x[b as usize]),
                            stiffness: 1000.0 + 100.0 * kind as f64,
                            damping: 1.0 + kind as f64,
                            tension_only: kind == 1,
                        });
                    }
                }
            }
        }
        // A seam: springs across the sheet that make no run; then a row of seven springs of a
        // step no other spring has (one short of a run) and a row of eight of another (a run).
        let seam = [
            (0, n * n - 1),
            (3, 5 * n + 7),
            (n + 2, 2 * n + 9),
            (4 * n, 2 * n + 1),
            (n * n - 2, 1),
        ];
        let seven = (0..7).map(|a| (a, a + SEVEN_STEP));
        let eight = (20..28).map(|a| (a, a + EIGHT_STEP));
        for (a, b) in seam.into_iter().chain(seven).chain(eight) {
            rows.push(SpringRow {
                a,
                b,
                rest_length: x[a as usize].distance(x[b as usize]),
                stiffness: 500.0,
                damping: 0.5,
                tension_only: false,
            });
        }
        rows.sort_by_key(|s| (s.a, s.b));
        (rows, x, v)
    }

    fn bits(f: &[DVec3]) -> Vec<u64> {
        f.iter().flat_map(|f| f.to_array().map(f64::to_bits)).collect()
    }

    /// Whether this thread's runs left every force column at +0.0 (the next sum starts there).
    fn forces_are_zero() -> bool {
        RUN_SCRATCH.with_borrow(|scratch| {
            let forces = &scratch.columns[6 * scratch.stride..];
            !forces.is_empty() && forces.iter().all(|f| f.to_bits() == 0)
        })
    }

    /// Every vector kernel this CPU has adds `laid_out`'s springs at `(x, v)` onto `start` as
    /// `expected` (the portable kernel's), bit for bit.
    fn assert_every_kernel_gives(
        laid_out: &LaidOutSprings,
        (x, v): (&[DVec3], &[DVec3]),
        start: &[DVec3],
        expected: &[DVec3],
    ) {
        for kernel in SpringKernel::available().into_iter().skip(1) {
            let mut f = start.to_vec();
            laid_out.add_into(kernel, x, v, &mut f);
            assert_eq!(bits(&f), bits(expected), "{kernel}");
        }
    }

    /// Fails when a spring is lost, repeated or put in a run it does not fit, when the leftovers
    /// lose their order, or when the runs depend on the order the springs come in.
    #[test]
    fn a_sheets_rows_are_runs_each_spring_once_the_rest_in_their_order() {
        let (rows, _, _) = sheet(12);
        let laid_out = LaidOutSprings::new(&rows);
        assert_eq!(
            laid_out.spring_count(),
            rows.len(),
            "every spring in a run or left over"
        );
        let mut every: Vec<(u32, u32, u64)> = laid_out
            .leftovers
            .iter()
            .map(|s| (s.a, s.b, s.stiffness.to_bits()))
            .collect();
        for run in &laid_out.runs {
            assert!(run.len as usize >= RUN_BLOCK, "{run:?}");
            for i in 0..run.len {
                let block = &laid_out.blocks[run.first as usize + i as usize / RUN_BLOCK];
                let l = i as usize % RUN_BLOCK;
                let (a, b) = (run.a + i, run.b + i);
                let row = rows
                    .iter()
                    .find(|s| (s.a, s.b) == (a, b))
                    .expect("a spring of the sheet");
                assert_eq!(
                    (
                        block.rest_length[l],
                        block.stiffness[l],
                        block.damping[l],
                        block.tension_only[l] != 0.0
                    ),
                    (row.rest_length, row.stiffness, row.damping, row.tension_only),
                    "spring {a}-{b}'s parameters"
                );
                every.push((a, b, row.stiffness.to_bits()));
            }
        }
        every.sort();
        let mut expected: Vec<(u32, u32, u64)> = rows.iter().map(|s| (s.a, s.b, s.stiffness.to_bits())).collect();
        expected.sort();
        assert_eq!(every, expected, "each spring once");
        let in_order: Vec<usize> = laid_out
            .leftovers
            .iter()
            .map(|s| rows.iter().position(|r| r == s).expect("a spring of the sheet"))
            .collect();
        assert!(
            in_order.len() >= 5 + 7,
            "the seam and the row of seven are left over: {in_order:?}"
        );
        let of_step = |step: u32| laid_out.leftovers.iter().filter(|s| s.b == s.a + step).count();
        assert_eq!(of_step(SEVEN_STEP), 7, "seven springs in a row make no run");
        assert_eq!(of_step(EIGHT_STEP), 0, "eight do");
        let eight: Vec<&SpringRun> = laid_out.runs.iter().filter(|r| r.b == r.a + EIGHT_STEP).collect();
        assert_eq!(eight.len(), 1, "one run of eight: {eight:?}");
        assert_eq!((eight[0].a, eight[0].len), (20, 8));
        assert!(in_order.is_sorted(), "the leftovers keep their order");
        let mut reversed = rows.clone();
        reversed.reverse();
        assert_eq!(
            LaidOutSprings::new(&reversed).runs,
            laid_out.runs,
            "the same runs in any order"
        );
    }

    /// Fails when a run's force goes to the wrong end or with the wrong sign, or when a kernel's
    /// runs differ from the portable one's in any bit.
    #[test]
    fn runs_give_the_springs_forces_and_every_kernel_the_same_bits() {
        let (rows, x, v) = sheet(12);
        let start: Vec<DVec3> = (0..x.len()).map(|i| DVec3::new(0.5, -1.0, 0.25 * i as f64)).collect();
        let mut one_by_one = start.clone();
        add_spring_forces_portable(&rows, &x, &v, &mut one_by_one);
        let laid_out = LaidOutSprings::new(&rows);
        let mut portable = start.clone();
        laid_out.add_into(SpringKernel::Portable, &x, &v, &mut portable);
        let scale = one_by_one.iter().map(|f| f.abs().max_element()).fold(0.0, f64::max);
        let apart = portable
            .iter()
            .zip(&one_by_one)
            .map(|(a, b)| (*a - *b).abs().max_element())
            .fold(0.0, f64::max);
        assert!(
            scale > 1.0 && apart < 1e-13 * scale,
            "{apart} N apart (scale {scale} N)"
        );
        assert_every_kernel_gives(&laid_out, (&x, &v), &start, &portable);
    }

    /// The middle rows of a sheet as a second half, with a spring in front of their runs and,
    /// in one of two layouts, one behind them: bodies before and after the ones its springs
    /// touch, leftovers reaching before and after the runs' read-out, and (in the other layout)
    /// runs whose last blocks reach past the last body a spring touches.
    ///
    /// Fails when `sum_into_zeroed` keeps anything its buffer held where the springs reach
    /// (in front of the runs, behind them, or under the runs' read-out, which writes there), or
    /// writes anything where they do not (a -0.0 there would turn +0.0 if anything added to
    /// it), or leaves anything in the runs' force columns; on every kernel, into plain and
    /// padded buffers, twice in a row.
    #[test]
    fn a_half_summed_into_zeroed_is_its_springs_alone_whatever_its_buffer_held() {
        let n = 12;
        let (rows, x, v) = sheet(n);
        let middle = rows
            .into_iter()
            .filter(|s| s.a.min(s.b) >= 2 * n && s.a.max(s.b) < 9 * n + 3);
        let spring = |a: u32, b: u32| SpringRow {
            a,
            b,
            rest_length: 0.5,
            stiffness: 300.0,
            damping: 0.5,
            tension_only: false,
        };
        let in_front = [spring(2 * n - 3, 2 * n + 40)];
        let behind = [spring(2 * n + 5, 10 * n + 6)];
        for with_behind in [false, true] {
            let springs: Vec<SpringRow> = middle
                .clone()
                .chain(in_front)
                .chain(behind.into_iter().filter(|_| with_behind))
                .collect();
            let laid_out = LaidOutSprings::new(&springs);
            let touched = laid_out.touched(x.len());
            let written = laid_out.written_by_runs(touched.end);
            assert!(
                0 < touched.start && touched.start < written.start && touched.end < x.len(),
                "bodies before and after, a spring in front of the runs: {touched:?}, {written:?}"
            );
            if with_behind {
                assert!(written.end < touched.end, "a spring behind the runs' read-out");
            } else {
                assert!(
                    laid_out.span.1 > touched.end,
                    "a run's last block past the touched bodies"
                );
            }
            let mut alone = vec![DVec3::ZERO; x.len()];
            laid_out.add_into(SpringKernel::Portable, &x, &v, &mut alone);
            let held: Vec<DVec3> = (0..x.len())
                .map(|i| match i % 3 {
                    0 => DVec3::splat(-0.0),
                    _ => DVec3::new(1e3, -2e3, 3e3 + i as f64),
                })
                .collect();
            for kernel in SpringKernel::available() {
                for sum in 0..2 {
                    let mut f = held.clone();
                    laid_out.sum_into_zeroed(kernel, &x, &v, &mut f);
                    assert!(forces_are_zero(), "{kernel}: the force columns left at +0.0");
                    let mut padded: Vec<Padded> = held.iter().map(|h| Padded::from_xyz(*h)).collect();
                    laid_out.sum_into_zeroed(kernel, &x, &v, &mut padded);
                    for i in 0..x.len() {
                        let expected = if touched.contains(&i) { alone[i] } else { held[i] };
                        for (buffer, got) in [("plain", f[i]), ("padded", padded[i].xyz())] {
                            assert_eq!(
                                bits(&[got]),
                                bits(&[expected]),
                                "{kernel}, {buffer}, behind {with_behind}, sum {sum}, body {i} (touched {touched:?})"
                            );
                        }
                    }
                }
            }
        }
    }

    /// A chain of 20 springs (one run: two whole blocks and one of four) through every awkward
    /// case of a spring (coincident ends, slack and closing cords, a NaN velocity), and four
    /// bodies past its end that only the last block's empty lanes reach, one moving at NaN.
    ///
    /// Fails when a kernel differs from the portable one in any bit, or when the empty lanes
    /// add anything (the NaN would reach the bodies past the chain).
    #[test]
    fn a_runs_awkward_springs_agree_bit_for_bit_and_its_empty_lanes_add_nothing() {
        let (links, bodies) = (20, 25);
        let (x, mut v) = crate::physics::spring_kernel::tests::awkward_bodies(bodies);
        v[2] = v[3] - (x[2] - x[3]) * 50.0; // a taut cord closing fast
        v[22] = DVec3::new(f64::NAN, 0.0, 0.0);
        let rows: Vec<SpringRow> = (0..links)
            .map(|i| {
                let length = x[i].distance(x[i + 1]);
                SpringRow {
                    a: i as u32,
                    b: i as u32 + 1,
                    rest_length: length * [1.0, 1.5, 0.999, 0.5][i % 4],
                    stiffness: 100.0 + 7.0 * i as f64,
                    damping: [1.0, 1e5, 2.0][i % 3],
                    tension_only: i % 3 != 1,
                }
            })
            .collect();
        let laid_out = LaidOutSprings::new(&rows);
        assert_eq!(laid_out.runs.len(), 1, "one run");
        assert_eq!(laid_out.runs[0].blocks(), 3, "two whole blocks and a short one");
        let start: Vec<DVec3> = (0..bodies).map(|i| DVec3::splat(0.5 - i as f64)).collect();
        let mut reference = start.clone();
        laid_out.add_into(SpringKernel::Portable, &x, &v, &mut reference);
        assert!(
            reference[4].is_nan() && !reference[12].is_nan(),
            "the NaN reaches its springs' ends only"
        );
        for i in links + 1..bodies {
            assert_eq!(bits(&reference[i..=i]), bits(&start[i..=i]), "body {i}, past the chain");
        }
        assert_every_kernel_gives(&laid_out, (&x, &v), &start, &reference);
    }

    /// A sum cut short by a panic after some runs have added their forces into the columns
    /// (a run whose parameters lie past the layout's), then whole sums: each gives the forces of
    /// a sum from scratch, and leaves every force column at +0.0.
    ///
    /// Fails when a sum does not mark the columns before it adds into them, when a marked sum
    /// does not zero them first, or when the read-out does not zero what it read.
    #[test]
    fn a_sum_cut_short_leaves_no_force_behind() {
        let (rows, x, v) = sheet(12);
        let laid_out = LaidOutSprings::new(&rows);
        let mut cut_short = laid_out.clone();
        cut_short.runs.push(SpringRun {
            first: u32::MAX,
            ..laid_out.runs[0]
        });
        let start: Vec<DVec3> = (0..x.len()).map(|i| DVec3::new(0.5, -1.0, 0.25 * i as f64)).collect();
        let mut expected = start.clone();
        laid_out.add_into(SpringKernel::Portable, &x, &v, &mut expected);
        assert!(forces_are_zero(), "a whole sum leaves the force columns at +0.0");
        for kernel in SpringKernel::available() {
            let mut f = start.clone();
            let sum = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                cut_short.add_into(kernel, &x, &v, &mut f);
            }));
            assert!(sum.is_err(), "{kernel}: the run past the parameters panics");
            assert!(
                !forces_are_zero(),
                "{kernel}: the runs before it left forces in the columns"
            );
            for round in 0..2 {
                let mut f = start.clone();
                laid_out.add_into(kernel, &x, &v, &mut f);
                assert_eq!(bits(&f), bits(&expected), "{kernel}, sum {round} after one cut short");
                assert!(
                    forces_are_zero(),
                    "{kernel}: sum {round} leaves the force columns at +0.0"
                );
            }
        }
    }

    /// Fails when a change to the rows keeps a layout made before it.
    #[test]
    fn touching_the_springs_lays_them_out_again() {
        let (rows, _, _) = sheet(12);
        let mut springs = Springs::from(rows);
        let whole = |springs: &Springs| match springs.laid_out() {
            Halves::Whole(whole) => whole.clone(),
            Halves::Two(..) => panic!("a small sheet is laid out whole"),
        };
        let before = whole(&springs).in_runs();
        let half = springs.len() / 2;
        springs.truncate(half);
        assert!(whole(&springs).in_runs() < before, "the layout of the shorter rows");
        springs.iter_mut().for_each(|s| s.stiffness = 7.0);
        assert!(whole(&springs).blocks[0].stiffness.iter().all(|&k| k == 7.0));
    }
}
