//! The spring loops, written once as plain Rust: the runs over contiguous columns and a gather
//! loop for the springs left over. [`add_springs`] runs them compiled for the CPU level it is
//! given ([`SpringKernel`]); every level gives the same bits.
//!
//! Per spring the loops compute `d = x[a] - x[b]`, `w = v[a] - v[b]`, `|d|^2` and `w . d` as glam
//! sums them, the coefficient of [`tension_only_or_two_way_coefficient`] (a square root, a
//! division, multiplies and adds), and add `d c` to end a and subtract it from end b. Rust never
//! fuses `a * b + c` or reorders a floating-point sum on its own, and square root and division
//! are correctly rounded in every lane, so a level's vector code does the portable build's IEEE
//! operations in the same order: the same bits by construction.
//!
//! The order of the sums is fixed by the layout: a half's runs are summed into two force
//! columns from zero (the forces on the runs' `a` ends and on their `b` ends, run after run),
//! then `f += on_a - on_b` body by body, then the leftovers one by one in their order.
//!
//! Both loops take their springs in chunks, each in three passes: the separations and dot
//! products, then the coefficients (a loop of square roots and divisions and nothing else to
//! wait for, so that many are in flight at once), then the forces into the ends.

use bevy::math::DVec3;

use super::layout::{LaidOutSprings, RunLanes, SpringRow};
use super::level::SpringKernel;
use crate::physics::forces::tension_only_or_two_way_coefficient;

/// The bodies' coordinates and the runs' forces in columns: `x`, `y`, `z` of the positions,
/// of the velocities, of the forces on the runs' `a` ends and of those on their `b` ends, in
/// one allocation, reused from one evaluation to the next.
#[derive(Debug, Clone, Default)]
pub struct RunColumns {
    columns: Vec<f64>,
    stride: usize,
    /// Whether the force columns may hold anything but zeros (a sum cut short by a panic).
    forces_dirty: bool,
}

impl RunColumns {
    /// Room for `bodies` in each column. Consecutive columns start whole 4 KiB pages plus six
    /// cache lines apart, so that the twelve spread over the offsets within a page: a load from
    /// one column at the page offset of a store just made to another waits for that store (the
    /// CPU matches the low 12 bits of the addresses first).
    fn fit(&mut self, bodies: usize) {
        const PAGE: usize = 4096 / 8;
        const SPREAD: usize = 6 * 64 / 8;
        let stride = bodies.div_ceil(PAGE) * PAGE + SPREAD;
        if stride != self.stride {
            self.stride = stride;
            self.columns.clear();
            self.columns.resize(12 * stride, 0.0);
        }
    }

    fn split(&mut self) -> [&mut [f64]; 12] {
        let mut columns = self.columns.chunks_exact_mut(self.stride);
        std::array::from_fn(|_| columns.next().expect("twelve columns"))
    }

    /// Whether every force column is +0.0, as a new sum needs it.
    #[cfg(test)]
    pub(super) fn forces_are_zero(&self) -> bool {
        let forces = &self.columns[6 * self.stride..];
        !forces.is_empty() && forces.iter().all(|f| f.to_bits() == 0)
    }
}

/// Adds every spring of `springs` into `f` (one force per body of `x` and `v`), compiled for
/// `kernel`'s CPU level where this CPU has it, else portably (the same bits).
pub fn add_springs(
    kernel: SpringKernel,
    springs: &LaidOutSprings,
    (x, v): (&[DVec3], &[DVec3]),
    f: &mut [DVec3],
    columns: &mut RunColumns,
) {
    assert!(
        v.len() == x.len() && f.len() == x.len() && springs.touched(usize::MAX).end <= x.len(),
        "one position, velocity and force per body, and every spring on bodies of the system"
    );
    kernel.in_its_lanes(
        #[inline(always)]
        || add_springs_here(springs, x, v, f, columns),
    );
}

/// The runs, then the leftovers.
#[inline(always)]
fn add_springs_here(springs: &LaidOutSprings, x: &[DVec3], v: &[DVec3], f: &mut [DVec3], columns: &mut RunColumns) {
    if !springs.runs.is_empty() {
        add_runs(springs, x, v, f, columns);
    }
    add_gathered(&springs.leftovers, x, v, f);
}

/// Springs per chunk of a run (most runs are one chunk).
const RUN_CHUNK: usize = 64;

/// The runs of `springs` into `f`: the bodies they span copied into columns, each run summed in
/// chunks into the force columns (zero at the start), which are then added to `f` and zeroed.
#[inline(always)]
fn add_runs(springs: &LaidOutSprings, x: &[DVec3], v: &[DVec3], f: &mut [DVec3], columns: &mut RunColumns) {
    let (low, high) = springs.span;
    columns.fit(x.len());
    // The read-out zeroes what it read; a sum cut short (a panic between the runs and the
    // read-out) leaves the columns marked, and the next one zeroes them first.
    if columns.forces_dirty {
        columns.columns[6 * columns.stride..].fill(0.0);
    }
    columns.forces_dirty = true;
    let [px, py, pz, vx, vy, vz, fa_x, fa_y, fa_z, fb_x, fb_y, fb_z] = columns.split();
    for (vectors, [x, y, z]) in [(x, [&mut *px, &mut *py, &mut *pz]), (v, [&mut *vx, &mut *vy, &mut *vz])] {
        for (((vector, x), y), z) in vectors[low..high]
            .iter()
            .zip(&mut x[low..])
            .zip(&mut y[low..])
            .zip(&mut z[low..])
        {
            (*x, *y, *z) = (vector.x, vector.y, vector.z);
        }
    }
    let (px, py, pz, vx, vy, vz) = (&*px, &*py, &*pz, &*vx, &*vy, &*vz);
    let mut chunk = RunChunk::default();
    for run in &springs.runs {
        let (a, b, first) = (run.a as usize, run.b as usize, run.first as usize);
        let mut done = 0;
        while done < run.len as usize {
            let m = (run.len as usize - done).min(RUN_CHUNK);
            let (a, b, lanes) = (a + done, b + done, first + done..first + done + m);
            fn at(column: &[f64], [a, b]: [usize; 2], m: usize) -> [&[f64]; 2] {
                [&column[a..a + m], &column[b..b + m]]
            }
            let ends = |column| at(column, [a, b], m);
            chunk.separate([ends(px), ends(py), ends(pz)], [ends(vx), ends(vy), ends(vz)]);
            chunk.coefficients(&springs.lanes, lanes);
            let (dx, dy, dz, c) = (&chunk.d[0][..m], &chunk.d[1][..m], &chunk.d[2][..m], &chunk.c[..m]);
            let (on_ax, on_ay, on_az) = (&mut fa_x[a..a + m], &mut fa_y[a..a + m], &mut fa_z[a..a + m]);
            let (on_bx, on_by, on_bz) = (&mut fb_x[b..b + m], &mut fb_y[b..b + m], &mut fb_z[b..b + m]);
            for l in 0..m {
                let (fx, fy, fz) = (dx[l] * c[l], dy[l] * c[l], dz[l] * c[l]);
                (on_ax[l], on_ay[l], on_az[l]) = (on_ax[l] + fx, on_ay[l] + fy, on_az[l] + fz);
                (on_bx[l], on_by[l], on_bz[l]) = (on_bx[l] + fx, on_by[l] + fy, on_bz[l] + fz);
            }
            done += m;
        }
    }
    // Read out and zeroed for the next sum.
    let on_a = fa_x[low..high].iter_mut().zip(&mut fa_y[low..]).zip(&mut fa_z[low..]);
    let on_b = fb_x[low..high].iter_mut().zip(&mut fb_y[low..]).zip(&mut fb_z[low..]);
    for (f, (((ax, ay), az), ((bx, by), bz))) in f[low..high].iter_mut().zip(on_a.zip(on_b)) {
        *f += DVec3::new(*ax, *ay, *az) - DVec3::new(*bx, *by, *bz);
        (*ax, *ay, *az, *bx, *by, *bz) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    }
    columns.forces_dirty = false;
}

/// A chunk of a run's springs between its passes: each spring's separation `d`, `|d|^2`,
/// `w . d` and coefficient.
struct RunChunk {
    d: [[f64; RUN_CHUNK]; 3],
    length_sq: [f64; RUN_CHUNK],
    w_dot_d: [f64; RUN_CHUNK],
    c: [f64; RUN_CHUNK],
}

impl Default for RunChunk {
    fn default() -> Self {
        Self {
            d: [[0.0; RUN_CHUNK]; 3],
            length_sq: [0.0; RUN_CHUNK],
            w_dot_d: [0.0; RUN_CHUNK],
            c: [0.0; RUN_CHUNK],
        }
    }
}

impl RunChunk {
    /// `d = x[a] - x[b]`, `|d|^2` and `w . d` as glam sums them, for the springs whose ends'
    /// coordinates are `x` and velocities `v` (each `[a ends, b ends]`, one slice per axis).
    #[inline(always)]
    fn separate(&mut self, [x, y, z]: [[&[f64]; 2]; 3], [vx, vy, vz]: [[&[f64]; 2]; 3]) {
        let m = x[0].len();
        let [dx, dy, dz] = &mut self.d;
        let (length_sq, w_dot_d) = (&mut self.length_sq[..m], &mut self.w_dot_d[..m]);
        let (dx, dy, dz) = (&mut dx[..m], &mut dy[..m], &mut dz[..m]);
        let ([xa, xb], [ya, yb], [za, zb]) = (x.map(|c| &c[..m]), y.map(|c| &c[..m]), z.map(|c| &c[..m]));
        let ([ua, ub], [va, vb], [wa, wb]) = (vx.map(|c| &c[..m]), vy.map(|c| &c[..m]), vz.map(|c| &c[..m]));
        for l in 0..m {
            (dx[l], dy[l], dz[l]) = (xa[l] - xb[l], ya[l] - yb[l], za[l] - zb[l]);
            let (wx, wy, wz) = (ua[l] - ub[l], va[l] - vb[l], wa[l] - wb[l]);
            length_sq[l] = dx[l] * dx[l] + dy[l] * dy[l] + dz[l] * dz[l];
            w_dot_d[l] = wx * dx[l] + wy * dy[l] + wz * dz[l];
        }
    }

    /// Each spring's coefficient, its parameters in `lanes` of the runs' lanes.
    #[inline(always)]
    fn coefficients(&mut self, parameters: &RunLanes, lanes: std::ops::Range<usize>) {
        let m = lanes.len();
        let (length_sq, w_dot_d, c) = (&self.length_sq[..m], &self.w_dot_d[..m], &mut self.c[..m]);
        let rest_length = &parameters.rest_length[lanes.clone()];
        let (stiffness, damping) = (&parameters.stiffness[lanes.clone()], &parameters.damping[lanes.clone()]);
        let tension_only = &parameters.tension_only[lanes];
        for l in 0..m {
            c[l] = tension_only_or_two_way_coefficient(
                tension_only[l] != 0.0,
                length_sq[l],
                w_dot_d[l],
                rest_length[l],
                stiffness[l],
                damping[l],
            );
        }
    }
}

/// Springs per pass of [`add_gathered`].
const GATHER_CHUNK: usize = 32;

/// Springs in any order into `f`, in chunks of three passes each: gather each spring's
/// separation, `|d|^2`, `w . d` and parameters into small arrays; the coefficients, a loop over
/// those arrays alone that vectorizes (its square roots and divisions many in flight); then the
/// forces into both ends, in spring order.
#[inline(always)]
pub(super) fn add_gathered(springs: &[SpringRow], x: &[DVec3], v: &[DVec3], f: &mut [DVec3]) {
    let mut separation = [DVec3::ZERO; GATHER_CHUNK];
    let mut length_sq = [0.0f64; GATHER_CHUNK];
    let mut w_dot_d = [0.0f64; GATHER_CHUNK];
    let mut parameters = [(0.0f64, 0.0f64, 0.0f64, false); GATHER_CHUNK];
    let mut coefficient = [0.0f64; GATHER_CHUNK];
    for chunk in springs.chunks(GATHER_CHUNK) {
        for (k, spring) in chunk.iter().enumerate() {
            let (a, b) = (spring.a as usize, spring.b as usize);
            let d = x[a] - x[b];
            separation[k] = d;
            length_sq[k] = d.length_squared();
            w_dot_d[k] = (v[a] - v[b]).dot(d);
            parameters[k] = (
                spring.rest_length,
                spring.stiffness,
                spring.damping,
                spring.tension_only,
            );
        }
        for k in 0..chunk.len() {
            let (rest_length, stiffness, damping, tension_only) = parameters[k];
            coefficient[k] = tension_only_or_two_way_coefficient(
                tension_only,
                length_sq[k],
                w_dot_d[k],
                rest_length,
                stiffness,
                damping,
            );
        }
        for (k, spring) in chunk.iter().enumerate() {
            let fa = separation[k] * coefficient[k];
            f[spring.a as usize] += fa;
            f[spring.b as usize] -= fa;
        }
    }
}
