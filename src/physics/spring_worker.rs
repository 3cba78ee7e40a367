//! The spring loop's second thread: one persistent worker that sums the second half of a large
//! system's springs while the calling thread sums the first, handed each job through an atomic
//! flag instead of a task spawned per force evaluation.
//!
//! The worker spins for a short while after each job (RK4 asks again within microseconds) and
//! then parks until the next. One caller at a time uses it; a second caller meanwhile (two
//! simulations on two threads) sums both halves itself. Either way the halves are the same and
//! are added in the same order, so the result never depends on who summed them.

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::thread::Thread;

use bevy::math::DVec3;

use super::spring_kernel::{ForceBuffer, SpringKernel};
use super::spring_runs::LaidOutSprings;

std::thread_local! {
    /// Halves the worker has summed for this thread's calls of `add_halves`.
    static JOBS_DONE: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// How many halves the worker thread has summed for the calling thread (other threads' jobs,
/// such as a test running beside it, are not counted).
pub fn jobs_done() -> u64 {
    JOBS_DONE.get()
}

const IDLE: u8 = 0;
const POSTED: u8 = 1;
const DONE: u8 = 2;
const FAILED: u8 = 3;

/// Spins (`spin_loop` hints, about 40 ns each) before the worker parks, and before a waiting
/// caller starts yielding: a few tens of microseconds, longer than RK4's stage update between two
/// force evaluations of a large net.
const SPINS: u32 = 2000;

/// One half's work, as raw parts: the caller waits for it to finish before any borrow ends.
#[derive(Clone, Copy)]
struct Job {
    /// [`run_job`] for the force buffer's type.
    run: unsafe fn(&Job),
    kernel: SpringKernel,
    springs: *const LaidOutSprings,
    position: (*const DVec3, usize),
    velocity: (*const DVec3, usize),
    force: (*mut u8, usize),
}

// SAFETY: the pointers are only used while the posting caller blocks on the job's end.
unsafe impl Send for Job {}

/// # Safety
/// `job` must come from [`add_halves`] for buffers of `T`, whose caller still waits for it.
unsafe fn run_job<T: ForceBuffer>(job: &Job) {
    // SAFETY: the caller keeps every slice alive, and touches none of the force buffer, until
    // this job's state is DONE or FAILED.
    let (springs, x, v, f) = unsafe {
        (
            &*job.springs,
            std::slice::from_raw_parts(job.position.0, job.position.1),
            std::slice::from_raw_parts(job.velocity.0, job.velocity.1),
            std::slice::from_raw_parts_mut(job.force.0.cast::<T>(), job.force.1),
        )
    };
    // Zeroed here (where the springs reach), by the thread that sums into it, so that its cache
    // lines start out in this core's cache rather than the caller's.
    springs.sum_into_zeroed(job.kernel, x, v, f);
}

/// Whether this process may run on more than one CPU (a process pinned to one core sums both
/// halves itself: a second thread there only takes turns with the first).
fn has_a_second_cpu() -> bool {
    static SECOND: OnceLock<bool> = OnceLock::new();
    *SECOND.get_or_init(|| std::thread::available_parallelism().is_ok_and(|n| n.get() > 1))
}

struct Shared {
    state: AtomicU8,
    job: Mutex<Option<Job>>,
}

struct Worker {
    shared: Arc<Shared>,
    thread: Thread,
    /// Held by the caller whose job is in flight.
    in_use: Mutex<()>,
}

fn worker() -> Option<&'static Worker> {
    static WORKER: OnceLock<Option<Worker>> = OnceLock::new();
    WORKER
        .get_or_init(|| {
            let shared = Arc::new(Shared {
                state: AtomicU8::new(IDLE),
                job: Mutex::new(None),
            });
            let theirs = shared.clone();
            let handle = std::thread::Builder::new()
                .name("swish springs".into())
                .spawn(move || work(&theirs))
                .ok()?;
            Some(Worker {
                shared,
                thread: handle.thread().clone(),
                in_use: Mutex::new(()),
            })
        })
        .as_ref()
}

fn work(shared: &Shared) {
    loop {
        let mut spins = 0;
        while shared.state.load(Ordering::Acquire) != POSTED {
            if spins < SPINS {
                std::hint::spin_loop();
                spins += 1;
            } else {
                std::thread::park();
            }
        }
        let job = shared.job.lock().ok().and_then(|mut job| job.take());
        let finished = job.is_some_and(|job| {
            // SAFETY: posted by `add_halves` for its buffer type, which waits for it.
            std::panic::catch_unwind(|| unsafe { (job.run)(&job) }).is_ok()
        });
        shared
            .state
            .store(if finished { DONE } else { FAILED }, Ordering::Release);
    }
}

/// Waits for the posted job on drop, so that no borrow it uses ends before it does (a panic in
/// the caller's own half unwinds through here too).
struct AwaitJob<'a>(&'a Shared);

impl AwaitJob<'_> {
    fn finished(&self) -> bool {
        let mut spins = 0;
        loop {
            match self.0.state.load(Ordering::Acquire) {
                DONE | FAILED => break,
                _ if spins < SPINS => {
                    std::hint::spin_loop();
                    spins += 1;
                }
                _ => std::thread::yield_now(),
            }
        }
        self.0.state.swap(IDLE, Ordering::AcqRel) == DONE
    }
}

impl Drop for AwaitJob<'_> {
    fn drop(&mut self) {
        if self.0.state.load(Ordering::Acquire) != IDLE {
            self.finished();
        }
    }
}

/// Sums `first` into `f` (after `before_first` has written it) and `second` into `half` (zeroed
/// first where `second` reaches, `LaidOutSprings::touched`, by whichever thread sums it; the
/// rest of `half` is left as it was), the second on the
/// worker thread when `two_threads`, the process has a second CPU and the worker is free, else
/// after the first on this one.
pub(crate) fn add_halves<T: ForceBuffer>(
    kernel: SpringKernel,
    (first, second): (&LaidOutSprings, &LaidOutSprings),
    x: &[DVec3],
    v: &[DVec3],
    (f, half): (&mut [T], &mut [T]),
    two_threads: bool,
    before_first: impl FnOnce(&mut [T]),
) {
    let worker = (two_threads && has_a_second_cpu()).then(worker).flatten();
    let free = worker.and_then(|w| {
        let in_use = w.in_use.try_lock().ok()?;
        let posted = w.shared.job.lock().ok()?;
        Some((w, in_use, posted))
    });
    let Some((worker, _in_use, mut posted)) = free else {
        before_first(f);
        first.add_into(kernel, x, v, f);
        second.sum_into_zeroed(kernel, x, v, half);
        return;
    };
    *posted = Some(Job {
        run: run_job::<T>,
        kernel,
        springs: second,
        position: (x.as_ptr(), x.len()),
        velocity: (v.as_ptr(), v.len()),
        force: (half.as_mut_ptr().cast::<u8>(), half.len()),
    });
    drop(posted);
    worker.shared.state.store(POSTED, Ordering::Release);
    worker.thread.unpark();
    let awaited = AwaitJob(&worker.shared);
    before_first(f);
    first.add_into(kernel, x, v, f);
    assert!(awaited.finished(), "the spring worker's half panicked");
    JOBS_DONE.set(JOBS_DONE.get() + 1);
}
