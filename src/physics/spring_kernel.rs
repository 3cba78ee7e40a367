//! The spring loop's kernels: the portable one (the reference) and the vector ones, chosen at run
//! time from what the CPU has. Every kernel gives the same forces, bit for bit.
//!
//! Why they agree: each kernel does the same IEEE operations on the same numbers in the same
//! order. Per spring that is `d = xa - xb`, `w = va - vb`, `|d|^2 = (dx dx + dy dy) + dz dz`,
//! `w . d` likewise, the coefficient of [`tension_only_or_two_way_coefficient`] (a square root,
//! a division, multiplies and adds, no fused multiply-add anywhere: Rust never contracts `a * b + c`
//! on its own, and the vector kernels call no FMA intrinsic), then `f[a] += d c` and `f[b] -= d c`
//! in spring order. Square root and division are correctly rounded in every lane, and the
//! selects (coincident ends, slack, a push clamped to nothing) pick the same values. Only where
//! the numbers sit differs: the vector kernels work on four springs at a time, a body's vector
//! as `(x, y, z, 0)` in one 256-bit register.

use bevy::math::DVec3;
use bevy::prelude::Reflect;

use super::forces::tension_only_or_two_way_coefficient;
use super::solver::SpringRow;

/// Which kernel sums the springs. The default is the fastest this CPU has ([`SpringKernel::fastest`]).
#[derive(Reflect, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SpringKernel {
    /// Portable Rust: the runs ([`super::spring_runs`]) and chunks of 32 scattered springs in
    /// whatever lanes the baseline target has (two with x86-64's SSE2). The reference every
    /// other kernel is tested against.
    Portable,
    /// The runs in AVX2's 256-bit registers; the scattered springs four at a time, each end's
    /// position and velocity as one masked load, the separations transposed into lanes for
    /// `|d|^2`, `w . d` and the coefficient, each force added as one vector.
    Avx2,
    /// The same source compiled for AVX-512 (F, VL): the runs eight springs to a 512-bit
    /// register, the scattered springs as AVX2's with 32 registers and single-instruction
    /// masked loads.
    Avx512,
}

impl SpringKernel {
    pub const ALL: [SpringKernel; 3] = [SpringKernel::Portable, SpringKernel::Avx2, SpringKernel::Avx512];

    /// The name used on the command line and in `swish bench`.
    pub fn name(self) -> &'static str {
        match self {
            SpringKernel::Portable => "portable",
            SpringKernel::Avx2 => "avx2",
            SpringKernel::Avx512 => "avx512",
        }
    }

    /// Whether this CPU can run the kernel.
    pub fn is_available(self) -> bool {
        match self {
            SpringKernel::Portable => true,
            #[cfg(target_arch = "x86_64")]
            SpringKernel::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            SpringKernel::Avx512 => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("avx512f")
                    && std::arch::is_x86_feature_detected!("avx512vl")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// Every kernel this CPU can run, the portable one first.
    pub fn available() -> Vec<SpringKernel> {
        SpringKernel::ALL.into_iter().filter(|k| k.is_available()).collect()
    }

    /// The kernel the physics uses unless told otherwise: the widest this CPU has (AVX-512,
    /// else AVX2, else the portable one). On a 2-core Intel Xeon with AVX-512 its runs step the
    /// goal net 12% to 13% faster than AVX2's (and the game's net about as fast): `swish bench`
    /// times every kernel side by side.
    pub fn fastest() -> SpringKernel {
        static FASTEST: std::sync::OnceLock<SpringKernel> = std::sync::OnceLock::new();
        *FASTEST.get_or_init(|| {
            [SpringKernel::Avx512, SpringKernel::Avx2]
                .into_iter()
                .find(|kernel| kernel.is_available())
                .unwrap_or(SpringKernel::Portable)
        })
    }

    /// This kernel where the CPU can run it, else the portable one (the same result).
    pub fn usable(self) -> SpringKernel {
        if self.is_available() {
            self
        } else {
            SpringKernel::Portable
        }
    }

    /// Runs `pass` compiled for AVX2 when this kernel is a vector one the CPU can run (AVX2's or
    /// AVX-512's: AVX-512 machines have AVX2), else as the baseline target compiles it: for the
    /// passes over the bodies beside the spring loop (RK4's stage updates, gravity and drag, the
    /// state check). The results are the same either way: Rust contracts no `a * b + c` into a
    /// fused multiply-add, so each lane does the baseline's IEEE operations. `pass` should be an
    /// `#[inline(always)]` closure whose own closures and helpers are inlined too: whatever is
    /// left a call of its own is compiled for the baseline (slower, never wrong).
    #[inline(always)]
    pub fn in_its_lanes<R>(self, pass: impl FnOnce() -> R) -> R {
        #[cfg(target_arch = "x86_64")]
        if self.usable() != SpringKernel::Portable {
            /// # Safety
            /// The CPU must have AVX2.
            #[target_feature(enable = "avx2")]
            unsafe fn avx2<R>(pass: impl FnOnce() -> R) -> R {
                pass()
            }
            // SAFETY: a vector kernel is usable only where the CPU has AVX2 (`is_available`).
            return unsafe { avx2(pass) };
        }
        pass()
    }

    /// Adds every spring and damper of `springs`, equal and opposite on the two ends, into `f`.
    /// A kernel this CPU lacks runs the portable one (the same result).
    pub fn add_spring_forces(self, springs: &[SpringRow], x: &[DVec3], v: &[DVec3], f: &mut [DVec3]) {
        if self.usable() == SpringKernel::Portable {
            add_spring_forces_portable(springs, x, v, f);
            return;
        }
        PADDED_FORCE.with_borrow_mut(|padded| {
            pad(f, padded);
            self.add_padded(springs, x, v, padded);
            for (f, padded) in f.iter_mut().zip(padded.iter()) {
                *f = padded.xyz();
            }
        });
    }

    /// As [`SpringKernel::add_spring_forces`], into padded forces: the vector kernels' own form.
    pub(crate) fn add_padded(self, springs: &[SpringRow], x: &[DVec3], v: &[DVec3], f: &mut [Padded]) {
        match self.usable() {
            // SAFETY: `usable` checked that the CPU has the kernel's features.
            #[cfg(target_arch = "x86_64")]
            SpringKernel::Avx2 => unsafe { vector::add_spring_forces_avx2(springs, x, v, f) },
            #[cfg(target_arch = "x86_64")]
            SpringKernel::Avx512 => unsafe { vector::add_spring_forces_avx512(springs, x, v, f) },
            _ => add_padded_one_at_a_time(springs, x, v, f),
        }
    }
}

/// `f` as padded vectors in `padded`.
pub(crate) fn pad(f: &[DVec3], padded: &mut Vec<Padded>) {
    padded.clear();
    padded.extend(f.iter().map(|f| <Padded as ForceBuffer>::from_xyz(*f)));
}

/// A force buffer a kernel adds springs into: plain vectors (the portable kernel's) or padded
/// ones (the vector kernels'). The other forces go in through `xyz` and `from_xyz`, the same
/// arithmetic in either.
pub(crate) trait ForceBuffer: Copy + Default + Send + 'static {
    fn add_springs(kernel: SpringKernel, springs: &[SpringRow], x: &[DVec3], v: &[DVec3], f: &mut [Self]);
    fn xyz(self) -> DVec3;
    fn from_xyz(f: DVec3) -> Self;
}

impl ForceBuffer for DVec3 {
    fn add_springs(kernel: SpringKernel, springs: &[SpringRow], x: &[DVec3], v: &[DVec3], f: &mut [Self]) {
        kernel.add_spring_forces(springs, x, v, f);
    }

    #[inline(always)]
    fn xyz(self) -> DVec3 {
        self
    }

    #[inline(always)]
    fn from_xyz(f: DVec3) -> Self {
        f
    }
}

impl ForceBuffer for Padded {
    fn add_springs(kernel: SpringKernel, springs: &[SpringRow], x: &[DVec3], v: &[DVec3], f: &mut [Self]) {
        kernel.add_padded(springs, x, v, f);
    }

    #[inline(always)]
    fn xyz(self) -> DVec3 {
        Padded::xyz(self)
    }

    #[inline(always)]
    fn from_xyz(f: DVec3) -> Self {
        Padded([f.x, f.y, f.z, 0.0])
    }
}

/// One spring at a time into padded forces, with the portable kernel's arithmetic: the vector
/// kernels' last few springs (fewer than a chunk).
fn add_padded_one_at_a_time(springs: &[SpringRow], x: &[DVec3], v: &[DVec3], f: &mut [Padded]) {
    for spring in springs {
        let (a, b) = (spring.a as usize, spring.b as usize);
        let d = x[a] - x[b];
        let fa = d * tension_only_or_two_way_coefficient(
            spring.tension_only,
            d.length_squared(),
            (v[a] - v[b]).dot(d),
            spring.rest_length,
            spring.stiffness,
            spring.damping,
        );
        f[a].add(fa);
        f[b].sub(fa);
    }
}

/// The fastest kernel this CPU has.
impl Default for SpringKernel {
    fn default() -> Self {
        SpringKernel::fastest()
    }
}

impl std::fmt::Display for SpringKernel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Serialized by its name.
impl serde::Serialize for SpringKernel {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl std::str::FromStr for SpringKernel {
    type Err = String;

    /// A kernel by name; one this CPU cannot run is an error that says so.
    fn from_str(name: &str) -> Result<Self, Self::Err> {
        let names: Vec<_> = SpringKernel::ALL.iter().map(|k| k.name()).collect();
        let kernel = SpringKernel::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| format!("unknown spring kernel `{name}` (expected one of: {})", names.join(", ")))?;
        if !kernel.is_available() {
            let available: Vec<_> = SpringKernel::available().iter().map(|k| k.name()).collect();
            return Err(format!(
                "this CPU cannot run the `{name}` spring kernel (it can run: {})",
                available.join(", ")
            ));
        }
        Ok(kernel)
    }
}

/// Where it can, the spring schedule ([`schedule`]) puts at least this many other springs
/// between two springs on the same body.
pub const SCHEDULE_WINDOW: usize = 3;

/// An order of the springs with the ends `ends` (of `bodies` bodies) for the kernels' scatter:
/// `order[k]` is the spring that goes `k`-th. Each body's springs keep their order, so every
/// sum into a body's force (and anything else that runs spring by spring touching only its
/// two ends) adds the same numbers in the same sequence as before: the results are the same
/// bit for bit. Within that, the springs are interleaved so that two on one body are
/// [`SCHEDULE_WINDOW`] springs apart where possible: a net sorted by its ends (every spring of
/// knot `a` in a row) makes each force's add wait for the store of the one before.
///
/// Greedy list scheduling: a spring is ready once every earlier spring on either of its bodies
/// has gone; each slot takes the lowest-numbered ready spring whose bodies are clear of the
/// window (looking at 64 of them), else the lowest-numbered ready one.
pub fn schedule(ends: &[(u32, u32)], bodies: usize) -> Vec<usize> {
    let n = ends.len();
    // Each body's springs in order: `springs_of[start[i]..start[i + 1]]`.
    let mut start = vec![0usize; bodies + 1];
    for &(a, b) in ends {
        start[a as usize + 1] += 1;
        start[b as usize + 1] += 1;
    }
    for i in 0..bodies {
        start[i + 1] += start[i];
    }
    let mut springs_of = vec![0usize; 2 * n];
    let mut fill = start.clone();
    for (j, &(a, b)) in ends.iter().enumerate() {
        for body in [a as usize, b as usize] {
            springs_of[fill[body]] = j;
            fill[body] += 1;
        }
    }
    // The next spring of each body still to go, as a position in `springs_of`.
    let mut next = start[..bodies].to_vec();
    let is_next = |next: &[usize], j: usize, body: usize| next[body] < start[body + 1] && springs_of[next[body]] == j;
    let is_ready = |next: &[usize], j: usize| {
        let (a, b) = ends[j];
        is_next(next, j, a as usize) && is_next(next, j, b as usize)
    };
    let mut ready: std::collections::BTreeSet<usize> = (0..n).filter(|&j| is_ready(&next, j)).collect();
    let mut last_slot = vec![usize::MAX; bodies];
    let mut order = Vec::with_capacity(n);
    for slot in 0..n {
        let clear = |body: u32| {
            let last = last_slot[body as usize];
            last == usize::MAX || slot - last > SCHEDULE_WINDOW
        };
        // The lowest-numbered spring left is always ready: every earlier one has gone.
        let Some(&first) = ready.first() else { break };
        let pick = ready
            .iter()
            .take(64)
            .copied()
            .find(|&j| clear(ends[j].0) && clear(ends[j].1))
            .unwrap_or(first);
        ready.remove(&pick);
        order.push(pick);
        let (a, b) = ends[pick];
        for body in [a as usize, b as usize] {
            last_slot[body] = slot;
            next[body] += 1;
            if next[body] < start[body + 1] {
                let j = springs_of[next[body]];
                if is_ready(&next, j) {
                    ready.insert(j);
                }
            }
        }
    }
    order
}

/// A body's vector as `(x, y, z, 0)`, aligned for one 256-bit load or store: the force
/// array the vector kernels add into.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(32))]
pub struct Padded(pub [f64; 4]);

impl Padded {
    #[inline(always)]
    pub fn xyz(self) -> DVec3 {
        DVec3::new(self.0[0], self.0[1], self.0[2])
    }

    #[inline(always)]
    fn add(&mut self, f: DVec3) {
        self.0[0] += f.x;
        self.0[1] += f.y;
        self.0[2] += f.z;
    }

    #[inline(always)]
    fn sub(&mut self, f: DVec3) {
        self.0[0] -= f.x;
        self.0[1] -= f.y;
        self.0[2] -= f.z;
    }
}

std::thread_local! {
    /// The padded force buffer of [`SpringKernel::add_spring_forces`] on this thread, kept so that
    /// no evaluation allocates.
    static PADDED_FORCE: std::cell::RefCell<Vec<Padded>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Springs per pass of [`add_spring_forces_portable`].
const SPRING_CHUNK: usize = 32;

/// The portable kernel. In chunks, three passes each:
/// 1. gather: each spring's separation `d`, `|d|^2`, `w . d` and its parameters into small local
///    arrays;
/// 2. the scalar of each spring ([`tension_only_or_two_way_coefficient`]), a loop over those
///    arrays alone that the compiler turns into vector code of the baseline target (two lanes
///    with SSE2), square roots and divisions many in flight;
/// 3. scatter: `d` times the scalar into both ends, in spring order.
#[inline]
pub(crate) fn add_spring_forces_portable(springs: &[SpringRow], x: &[DVec3], v: &[DVec3], f: &mut [DVec3]) {
    let mut separation = [DVec3::ZERO; SPRING_CHUNK];
    let mut length_sq = [0.0f64; SPRING_CHUNK];
    let mut w_dot_d = [0.0f64; SPRING_CHUNK];
    let mut rest_length = [0.0f64; SPRING_CHUNK];
    let mut stiffness = [0.0f64; SPRING_CHUNK];
    let mut damping = [0.0f64; SPRING_CHUNK];
    let mut tension_only = [false; SPRING_CHUNK];
    let mut coefficient = [0.0f64; SPRING_CHUNK];
    for chunk in springs.chunks(SPRING_CHUNK) {
        let n = chunk.len();
        for (k, spring) in chunk.iter().enumerate() {
            let (a, b) = (spring.a as usize, spring.b as usize);
            let d = x[a] - x[b];
            separation[k] = d;
            length_sq[k] = d.length_squared();
            w_dot_d[k] = (v[a] - v[b]).dot(d);
            rest_length[k] = spring.rest_length;
            stiffness[k] = spring.stiffness;
            damping[k] = spring.damping;
            tension_only[k] = spring.tension_only;
        }
        for k in 0..n {
            coefficient[k] = tension_only_or_two_way_coefficient(
                tension_only[k],
                length_sq[k],
                w_dot_d[k],
                rest_length[k],
                stiffness[k],
                damping[k],
            );
        }
        for (k, spring) in chunk.iter().enumerate() {
            let (a, b) = (spring.a as usize, spring.b as usize);
            let fa = separation[k] * coefficient[k];
            f[a] += fa;
            f[b] -= fa;
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod vector {
    use std::arch::x86_64::*;

    use bevy::math::DVec3;

    use super::{Padded, SpringRow};

    /// The AVX2 kernel's body, compiled once per target-feature set (see [`super::SpringKernel`]).
    macro_rules! vector_kernel {
        ($name:ident, $features:literal) => {
            /// Adds every spring of `springs` into the padded forces `f` (one per body of `x`).
            ///
            /// # Safety
            /// The CPU must have the features this function is compiled for.
            #[target_feature(enable = $features)]
            pub(super) unsafe fn $name(springs: &[SpringRow], x: &[DVec3], v: &[DVec3], f: &mut [Padded]) {
                assert!(
                    v.len() == x.len() && f.len() == x.len(),
                    "one velocity and one force per body"
                );
                // SAFETY: every load and store below goes through a reference of a bounds-checked
                // index (`x[a]`, `&mut f[a]`): a `DVec3` is three contiguous f64 (repr(C)), read
                // with the fourth lane masked off (a masked lane is never touched, so the last
                // body is safe to load), and a `Padded` is four, 32-byte aligned.
                unsafe {
                    let xyz = _mm256_setr_epi64x(-1, -1, -1, 0);
                    let zero = _mm256_setzero_pd();
                    let one = _mm256_set1_pd(1.0);
                    let sign = _mm256_set1_pd(-0.0);
                    let tiny = _mm256_set1_pd(f64::MIN_POSITIVE);
                    macro_rules! load3 {
                        ($vector:expr) => {
                            _mm256_maskload_pd(($vector as *const DVec3).cast::<f64>(), xyz)
                        };
                    }
                    // Four (x, y, z, 0) rows into their x, y and z columns.
                    macro_rules! columns {
                        ($rows:expr) => {{
                            let r: &[__m256d] = &$rows[..];
                            let t0 = _mm256_unpacklo_pd(r[0], r[1]); // x0 x1 z0 z1
                            let t1 = _mm256_unpackhi_pd(r[0], r[1]); // y0 y1 0 0
                            let t2 = _mm256_unpacklo_pd(r[2], r[3]); // x2 x3 z2 z3
                            let t3 = _mm256_unpackhi_pd(r[2], r[3]); // y2 y3 0 0
                            (
                                _mm256_permute2f128_pd::<0x20>(t0, t2),
                                _mm256_permute2f128_pd::<0x20>(t1, t3),
                                _mm256_permute2f128_pd::<0x31>(t0, t2),
                            )
                        }};
                    }
                    // Blocks of up to GROUPS groups of four springs, in three passes (as the
                    // portable kernel's chunks): gather and transpose, the coefficients (square
                    // roots and divisions of every group in flight together), the scatter.
                    const GROUPS: usize = 8;
                    let mut separation = [zero; 4 * GROUPS];
                    let mut length_sq = [zero; GROUPS];
                    let mut w_dot_d = [zero; GROUPS];
                    let mut rest = [zero; GROUPS];
                    let mut stiffness = [zero; GROUPS];
                    let mut damping = [zero; GROUPS];
                    let mut tension_only = [zero; GROUPS];
                    let mut coefficient = [0.0f64; 4 * GROUPS];
                    let whole_groups = springs.len() / 4 * 4;
                    for block in springs[..whole_groups].chunks(4 * GROUPS) {
                        let groups = block.len() / 4;
                        for (g, group) in block.chunks_exact(4).enumerate() {
                            let mut w = [zero; 4];
                            for k in 0..4 {
                                let (a, b) = (group[k].a as usize, group[k].b as usize);
                                separation[4 * g + k] = _mm256_sub_pd(load3!(&x[a]), load3!(&x[b]));
                                w[k] = _mm256_sub_pd(load3!(&v[a]), load3!(&v[b]));
                            }
                            let (dx, dy, dz) = columns!(&separation[4 * g..4 * g + 4]);
                            let (wx, wy, wz) = columns!(w);
                            length_sq[g] = _mm256_add_pd(
                                _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                _mm256_mul_pd(dz, dz),
                            );
                            w_dot_d[g] = _mm256_add_pd(
                                _mm256_add_pd(_mm256_mul_pd(wx, dx), _mm256_mul_pd(wy, dy)),
                                _mm256_mul_pd(wz, dz),
                            );
                            rest[g] = _mm256_setr_pd(
                                group[0].rest_length,
                                group[1].rest_length,
                                group[2].rest_length,
                                group[3].rest_length,
                            );
                            stiffness[g] = _mm256_setr_pd(
                                group[0].stiffness,
                                group[1].stiffness,
                                group[2].stiffness,
                                group[3].stiffness,
                            );
                            damping[g] = _mm256_setr_pd(
                                group[0].damping,
                                group[1].damping,
                                group[2].damping,
                                group[3].damping,
                            );
                            tension_only[g] = _mm256_castsi256_pd(_mm256_setr_epi64x(
                                -(group[0].tension_only as i64),
                                -(group[1].tension_only as i64),
                                -(group[2].tension_only as i64),
                                -(group[3].tension_only as i64),
                            ));
                        }
                        for g in 0..groups {
                            // -(ks (l - r) + (kd (w . d)) / l) / l, as `spring_damper_coefficient_from`.
                            let inv_length = _mm256_div_pd(one, _mm256_sqrt_pd(length_sq[g]));
                            let length = _mm256_mul_pd(length_sq[g], inv_length);
                            let tension = _mm256_add_pd(
                                _mm256_mul_pd(stiffness[g], _mm256_sub_pd(length, rest[g])),
                                _mm256_mul_pd(_mm256_mul_pd(damping[g], w_dot_d[g]), inv_length),
                            );
                            let two_way = _mm256_mul_pd(_mm256_xor_pd(tension, sign), inv_length);
                            let coincident = _mm256_cmp_pd::<_CMP_LE_OQ>(length_sq[g], tiny);
                            let two_way = _mm256_andnot_pd(coincident, two_way);
                            // A tension-only spring: nothing when slack, and a push clamped to nothing.
                            let slack = _mm256_cmp_pd::<_CMP_LT_OQ>(length_sq[g], _mm256_mul_pd(rest[g], rest[g]));
                            let pulls = _mm256_cmp_pd::<_CMP_LT_OQ>(two_way, zero);
                            let pull_only = _mm256_and_pd(two_way, _mm256_andnot_pd(slack, pulls));
                            let c = _mm256_blendv_pd(two_way, pull_only, tension_only[g]);
                            _mm256_storeu_pd(coefficient[4 * g..].as_mut_ptr(), c);
                        }
                        for (k, spring) in block.iter().enumerate() {
                            let fa = _mm256_mul_pd(separation[k], _mm256_set1_pd(coefficient[k]));
                            let end_a = f[spring.a as usize].0.as_mut_ptr();
                            _mm256_store_pd(end_a, _mm256_add_pd(_mm256_load_pd(end_a), fa));
                            let end_b = f[spring.b as usize].0.as_mut_ptr();
                            _mm256_store_pd(end_b, _mm256_sub_pd(_mm256_load_pd(end_b), fa));
                        }
                    }
                    super::add_padded_one_at_a_time(&springs[whole_groups..], x, v, f);
                }
            }
        };
    }

    vector_kernel!(add_spring_forces_avx2, "avx,avx2");
    vector_kernel!(add_spring_forces_avx512, "avx,avx2,avx512f,avx512vl");
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// One awkward case of a spring: its ends, rest length over its length, tension-only, damping.
    const CASES: [(usize, usize, f64, bool, f64); 9] = [
        (7, 8, 1.0, true, 1.0),   // coincident ends
        (0, 1, 1.5, true, 1.0),   // a slack cord
        (1, 2, 0.999, true, 1e5), // a taut cord closing faster than it follows: its push clamped
        (2, 3, 0.5, false, 2.0),  // a two-way spring stretched
        (3, 4, 1.5, false, 3.0),  // a two-way spring compressed: it pushes
        (4, 0, 0.9, true, 4.0),   // a taut cord pulling
        (5, 6, 1.0, false, 5.0),  // a non-finite velocity
        (6, 1, 1.0, false, 6.0),  // a two-way spring at its rest length
        (2, 4, 1.5, true, 1e5),   // a slack cord whose ends part fast: its damper alone would pull
    ];

    /// `bodies` bodies (at least 9) spread along a curve, each with its own velocity, bodies 7
    /// and 8 at one place and body 5 moving at NaN.
    pub(crate) fn awkward_bodies(bodies: usize) -> (Vec<DVec3>, Vec<DVec3>) {
        let mut x: Vec<DVec3> = (0..bodies)
            .map(|i| {
                let t = i as f64;
                DVec3::new((1.3 * t).sin(), 0.2 * t, (0.7 * t).cos())
            })
            .collect();
        x[8] = x[7];
        let mut v: Vec<DVec3> = (0..bodies)
            .map(|i| DVec3::new((2.1 * i as f64).cos(), -0.4, 0.1 * i as f64))
            .collect();
        v[5] = DVec3::new(f64::NAN, 0.0, 0.0);
        (x, v)
    }

    /// The cases in a row, `springs` of them (every length from 0 to 13 covers the vector
    /// kernels' four-spring chunks and every remainder).
    fn awkward_system(springs: usize) -> (Vec<SpringRow>, Vec<DVec3>, Vec<DVec3>) {
        let (x, mut v) = awkward_bodies(9);
        v[1] = v[2] - (x[1] - x[2]) * 5.0; // ends 1 and 2 close
        v[4] = v[2] + (x[4] - x[2]) * 5.0; // ends 2 and 4 part
        let rows = (0..springs)
            .map(|k| {
                let (a, b, rest_over_length, tension_only, damping) = CASES[k % CASES.len()];
                SpringRow {
                    a: a as u32,
                    b: b as u32,
                    rest_length: rest_over_length * x[a].distance(x[b]),
                    stiffness: 100.0 + 7.0 * k as f64,
                    damping,
                    tension_only,
                }
            })
            .collect();
        (rows, x, v)
    }

    fn bits(f: &[DVec3]) -> Vec<u64> {
        f.iter().flat_map(|f| f.to_array().map(f64::to_bits)).collect()
    }

    /// Fails when a vector kernel differs from the portable one in any bit of any case.
    #[test]
    fn every_kernel_sums_the_awkward_springs_bit_for_bit_like_the_portable_one() {
        let kernels = SpringKernel::available();
        for springs in 0..14 {
            let (rows, x, v) = awkward_system(springs);
            let start: Vec<DVec3> = (0..x.len()).map(|i| DVec3::splat(0.5 - i as f64)).collect();
            let mut reference = start.clone();
            add_spring_forces_portable(&rows, &x, &v, &mut reference);
            for &kernel in &kernels {
                let mut f = start.clone();
                kernel.add_spring_forces(&rows, &x, &v, &mut f);
                assert_eq!(bits(&f), bits(&reference), "{kernel}, {springs} springs");
            }
        }
    }

    /// The awkward cases are there, as the reference computes them.
    #[test]
    fn the_awkward_system_has_its_cases() {
        let (rows, x, v) = awkward_system(9);
        // Spring `k`'s coefficient with the tension-only rules (`tension_only`) or without them.
        let coefficient_of = |k: usize, tension_only: bool| {
            let row = &rows[k];
            let (a, b) = (row.a as usize, row.b as usize);
            let d = x[a] - x[b];
            tension_only_or_two_way_coefficient(
                tension_only,
                d.length_squared(),
                (v[a] - v[b]).dot(d),
                row.rest_length,
                row.stiffness,
                row.damping,
            )
        };
        let coefficient = |k: usize| coefficient_of(k, rows[k].tension_only);
        assert_eq!(coefficient(0).to_bits(), 0, "coincident ends: +0");
        assert_eq!(coefficient(1).to_bits(), 0, "a slack cord: +0");
        assert_eq!(coefficient(2).to_bits(), 0, "a cord closing faster than it follows: +0");
        assert!(coefficient(3) < 0.0, "a stretched spring pulls");
        assert!(coefficient(4) > 0.0, "a compressed two-way spring pushes");
        assert!(coefficient(5) < 0.0, "a taut cord pulls");
        assert!(coefficient(6).is_nan(), "a non-finite velocity gives NaN");
        // The closing cord's tension without the clamp is a push.
        let unclamped = coefficient_of(2, false);
        assert!(unclamped > 0.0, "the closing cord would push: {unclamped}");
        assert_eq!(coefficient(8).to_bits(), 0, "a slack cord parting fast: +0");
        let damper_alone = coefficient_of(8, false);
        assert!(
            damper_alone < 0.0,
            "without the slack rule it would pull: {damper_alone}"
        );
    }

    /// A 12 x 12 sheet's structural, shear and bending springs sorted by their ends, as the ECS
    /// sync lays a net out: every spring of knot `a` in a row.
    fn sheet_springs(n: u32) -> Vec<(u32, u32)> {
        let mut ends = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let at = |i: u32, j: u32| i * n + j;
                for (di, dj) in [(0, 1), (1, 0), (1, 1), (0, 2), (2, 0)] {
                    if i + di < n && j + dj < n {
                        ends.push((at(i, j), at(i + di, j + dj)));
                    }
                }
                if i + 1 < n && j >= 1 {
                    ends.push((at(i, j), at(i + 1, j - 1)));
                }
            }
        }
        ends.sort();
        ends
    }

    /// Springs within [`SCHEDULE_WINDOW`] of one before them on the same body.
    fn crowded(ends: &[(u32, u32)], order: &[usize]) -> usize {
        (0..order.len())
            .filter(|&k| {
                let (a, b) = ends[order[k]];
                order[k.saturating_sub(SCHEDULE_WINDOW)..k].iter().any(|&j| {
                    let (p, q) = ends[j];
                    p == a || p == b || q == a || q == b
                })
            })
            .count()
    }

    /// Fails when the schedule changes the order of a body's springs (the sums would change in
    /// their last bits), drops or repeats one, or leaves them crowded.
    #[test]
    fn the_schedule_keeps_each_bodys_springs_in_order_and_spreads_them_out() {
        let n = 12;
        let ends = sheet_springs(n);
        let order = schedule(&ends, (n * n) as usize);
        let mut every = order.clone();
        every.sort();
        assert_eq!(every, (0..ends.len()).collect::<Vec<_>>(), "each spring once");
        let mut slot = vec![0; ends.len()];
        for (k, &j) in order.iter().enumerate() {
            slot[j] = k;
        }
        for body in 0..n * n {
            let slots: Vec<usize> = (0..ends.len())
                .filter(|&j| ends[j].0 == body || ends[j].1 == body)
                .map(|j| slot[j])
                .collect();
            assert!(slots.is_sorted(), "body {body}'s springs keep their order: {slots:?}");
        }
        let as_laid_out = crowded(&ends, &(0..ends.len()).collect::<Vec<_>>());
        let scheduled = crowded(&ends, &order);
        assert!(
            scheduled * 5 < as_laid_out,
            "crowded springs: {scheduled} scheduled, {as_laid_out} as laid out (of {})",
            ends.len()
        );
    }

    #[test]
    fn kernel_names_parse_and_a_missing_one_says_what_the_cpu_has() {
        assert_eq!("portable".parse::<SpringKernel>(), Ok(SpringKernel::Portable));
        let unknown = "avx".parse::<SpringKernel>().unwrap_err();
        assert!(unknown.contains("`avx`") && unknown.contains("avx2"), "{unknown}");
        for kernel in SpringKernel::ALL {
            let parsed = kernel.name().parse::<SpringKernel>();
            assert_eq!(parsed.is_ok(), kernel.is_available(), "{kernel}: {parsed:?}");
        }
        assert!(SpringKernel::fastest().is_available());
        let widest = *SpringKernel::available().last().expect("the portable one at least");
        assert_eq!(SpringKernel::fastest(), widest, "the widest kernel by default");
    }
}
