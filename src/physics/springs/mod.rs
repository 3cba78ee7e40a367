//! The spring layer: every spring and damper's force at a state, into a force buffer. The
//! integrators ask [`Springs::add_forces`] for it and see no layout, CPU level or thread.
//!
//! | module | what lives there |
//! | --- | --- |
//! | `layout` | the springs as runs over consecutive bodies and the rest; a large system's two fixed halves |
//! | `level` | the CPU levels the loops are compiled for ([`SpringKernel`]), picked at run time |
//! | `loops` | the loops, written once and compiled per level |
//!
//! Every CPU level and thread count gives the same bits: the layout fixes the order of every sum,
//! the loops do the same IEEE operations at every level, and a large system's two halves are
//! summed apart and added in the same order whichever thread ran them.

pub mod layout;
pub mod level;
pub mod loops;
#[cfg(test)]
mod tests;

use bevy::math::DVec3;

pub use layout::{Halves, LaidOutSprings, SPLIT_SPRINGS_AT, SpringRow, Springs, first_half_len};
pub use level::SpringKernel;
use loops::RunColumns;

/// A system split in halves ([`SPLIT_SPRINGS_AT`]) with at least this many springs sums its two
/// halves on two threads, and updates RK4's stages in two halves of the bodies, when
/// `PhysicsSettings::force_threads` is 2 and the process may use more than one CPU. Below it the
/// hand-off costs about what the second thread saves (`swish bench`'s two-thread table).
pub const TWO_THREADS_FROM: usize = 6000;

/// What the spring layer reuses from one evaluation to the next, so that none allocates: each
/// half's columns and the second half's forces. Owned by whoever evaluates forces (the forces
/// stage, each integrator's scratch, the `Stepper`).
#[derive(Debug, Clone, Default)]
pub struct SpringScratch {
    columns: [RunColumns; 2],
    second_half: Vec<DVec3>,
    /// Evaluations whose two halves ran on two different threads.
    pub halves_on_two_threads: u64,
}

/// How a large system's work may be shared between threads ([`TWO_THREADS_FROM`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Threads {
    One,
    /// Its halves side by side on rayon's pool, where the process may use more than one CPU.
    Two,
}

impl Threads {
    /// Two for a system of `springs` springs asked to use `force_threads` 2, from
    /// [`TWO_THREADS_FROM`] springs, when the process may use more than one CPU.
    pub fn for_system(force_threads: u32, springs: usize) -> Threads {
        static CPUS: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
        let cpus = *CPUS.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        if force_threads == 2 && springs >= TWO_THREADS_FROM && cpus > 1 {
            Threads::Two
        } else {
            Threads::One
        }
    }

    /// Runs `work` where [`Threads::join`] can share it: with [`Threads::Two`] on a thread of a
    /// two-thread rayon pool (a step or a tick's steps at a time, so that the joins inside hand
    /// their halves to the pool's other thread instead of each crossing from this one), else here.
    pub fn scope<R: Send>(self, work: impl FnOnce() -> R + Send) -> R {
        match self {
            Threads::One => work(),
            Threads::Two => {
                static POOL: std::sync::OnceLock<Option<rayon::ThreadPool>> = std::sync::OnceLock::new();
                let pool = POOL.get_or_init(|| {
                    rayon::ThreadPoolBuilder::new()
                        .num_threads(2)
                        .thread_name(|i| format!("swish springs {i}"))
                        .build()
                        .ok()
                });
                match pool {
                    Some(pool) => pool.install(work),
                    None => work(),
                }
            }
        }
    }

    /// Runs `a` and `b`: side by side with [`Threads::Two`] (inside [`Threads::scope`], a half no
    /// other thread has taken by the time its caller is free runs on the caller), else one after
    /// the other here. Returns whether they ran on two different threads.
    pub fn join(self, a: impl FnOnce() + Send, b: impl FnOnce() + Send) -> bool {
        match self {
            Threads::One => {
                a();
                b();
                false
            }
            Threads::Two => {
                let (first, second) = rayon::join(
                    || {
                        a();
                        std::thread::current().id()
                    },
                    || {
                        b();
                        std::thread::current().id()
                    },
                );
                first != second
            }
        }
    }

    /// Runs `update` over every body of `parts` (slices of one element per body) in two halves
    /// cut at the middle body, side by side with [`Threads::Two`] (each body's update is its
    /// own, so the result is the same), else in one piece. Each call gets its bodies' range and
    /// the parts cut to it, so that body `i` is element `i - range.start` of each part.
    pub fn in_body_halves<const K: usize>(
        self,
        parts: [&mut [DVec3]; K],
        update: impl Fn(std::ops::Range<usize>, [&mut [DVec3]; K]) + Sync,
    ) {
        let bodies = parts.first().map_or(0, |part| part.len());
        assert!(
            parts.iter().all(|part| part.len() == bodies),
            "one element per body in every part"
        );
        if self == Threads::One {
            update(0..bodies, parts);
            return;
        }
        let split = bodies / 2;
        let mut first = parts.map(|part| part.split_at_mut(split));
        let second: [&mut [DVec3]; K] = std::array::from_fn(|k| std::mem::take(&mut first[k].1));
        let first = first.map(|(part, _)| part);
        let update = &update;
        self.join(|| update(0..split, first), || update(split..bodies, second));
    }
}

impl Springs {
    /// Sets `f` to `others(f)` (the forces but the springs') plus every spring and its damper,
    /// equal and opposite on the two ends, at state `(x, v)`, with the loops of `kernel` and the
    /// halves of a large system on `threads` (`others` beside the second half, on the thread
    /// that sums the first).
    pub fn add_forces(
        &self,
        kernel: SpringKernel,
        threads: Threads,
        state: (&[DVec3], &[DVec3]),
        (f, others): (&mut [DVec3], impl FnOnce(&mut [DVec3]) + Send),
        scratch: &mut SpringScratch,
    ) {
        let [first_columns, second_columns] = &mut scratch.columns;
        match self.laid_out() {
            Halves::Whole(whole) => {
                others(f);
                loops::add_springs(kernel, whole, state, f, first_columns);
            }
            Halves::Two(first, second) => {
                // The second half from zero where it reaches, into its own buffer, then added:
                // the same sums whichever thread runs it.
                let reached = second.touched(f.len());
                let half = &mut scratch.second_half;
                half.resize(f.len(), DVec3::ZERO);
                let two = threads.join(
                    || {
                        others(f);
                        loops::add_springs(kernel, first, state, f, first_columns);
                    },
                    || {
                        half[reached.clone()].fill(DVec3::ZERO);
                        loops::add_springs(kernel, second, state, half, second_columns);
                    },
                );
                scratch.halves_on_two_threads += u64::from(two);
                for (total, part) in f[reached.clone()].iter_mut().zip(&half[reached]) {
                    *total += *part;
                }
            }
        }
    }
}
