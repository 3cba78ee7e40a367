//! A large system's second thread: one persistent worker that runs the second half of each job
//! (the second half of the springs in a force evaluation, the second half of the bodies in RK4's
//! stage update) while the calling thread runs the first, handed each job through an atomic flag
//! instead of a task spawned per job.
//!
//! The worker spins for a short while after each job (RK4 asks again within microseconds) and
//! then parks until the next. One caller at a time uses it; a second caller meanwhile (two
//! simulations on two threads) runs both halves itself. A caller whose half is done before the
//! worker has started its own takes that half back, and a caller the worker has kept waiting
//! (a machine whose second core is busy with other work) runs both halves itself while that is
//! faster, timed as it goes ([`Pace`]). Either way the halves are the same and their results
//! are put together in the same order, so the result never depends on who ran them.

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::{Arc, Mutex, OnceLock, PoisonError, TryLockError};
use std::thread::Thread;

use bevy::math::DVec3;

use super::spring_kernel::{ForceBuffer, SpringKernel};
use super::spring_runs::LaidOutSprings;

std::thread_local! {
    /// How this thread's joins have paid off lately.
    static PACE: std::cell::Cell<Pace> = const { std::cell::Cell::new(Pace::new()) };
    /// Halves of the springs the worker has summed for this thread's calls of `add_halves`.
    static SPRING_HALVES_DONE: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
    /// Halves of the bodies the worker has updated for this thread's calls of `in_body_halves`.
    static BODY_HALVES_DONE: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
    /// Joins this thread has asked for with two threads allowed.
    static TWO_THREAD_JOINS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// How many joins the calling thread has asked for with two threads allowed (a large system's
/// force evaluations and stage updates, whoever then ran their halves, on any machine): what
/// RK4's `JOINS_PER_STEP` counts a step, and on a machine with a second core the pace's windows.
pub fn two_thread_joins() -> u64 {
    TWO_THREAD_JOINS.get()
}

/// How many halves of the springs the worker thread has summed for the calling thread (other
/// threads' jobs, such as a test running beside it, are not counted).
pub fn spring_halves_done() -> u64 {
    SPRING_HALVES_DONE.get()
}

/// How many halves of the bodies (RK4's stage updates) the worker thread has updated for the
/// calling thread.
pub fn body_halves_done() -> u64 {
    BODY_HALVES_DONE.get()
}

fn count(done: &'static std::thread::LocalKey<std::cell::Cell<u64>>) {
    done.set(done.get() + 1);
}

/// Joins in one of a caller's timed windows ([`Pace`]): about 4 ms of the goal net's RK4, 32 of
/// its steps (8 joins each: 4 force evaluations, 4 stage updates), so that any window holds the
/// same mix of jobs as any other and their times compare.
const PACE_WINDOW: u32 = 256;

/// The most a window with the worker may lose, in windows alone, before it is judged lost at
/// once, whatever join it has reached: an eighth (about half a millisecond of the goal net). A
/// worker pre-empted mid-job keeps its caller waiting for a time slice of the other process,
/// more than a whole window with the worker saves, and a worker sharing its core with another
/// busy process loses a little on most joins; either way the loss stops there, while a window
/// the worker wins never loses that much.
const MOST_LOST_IN_A_WINDOW: f64 = 0.125;

/// Windows a new caller runs with the worker before its first measure alone, not judged for want
/// of one: the worker's first jobs bring the arrays it writes into its own core's cache (and,
/// first touched there, perhaps into the memory nearest it). Where the caller ran both halves
/// first, the worker stayed slower for the whole run: on the 2-core AMD EPYC, `swish bench`'s
/// goal net's two-thread step was only 0.97x to 1.06x as fast as one thread's in 8 runs of 12,
/// against 1.48x to 1.60x in 6 runs of 7 starting with the worker (the seventh 0.99x; the pace
/// before, which started with the worker too, had 1.03x and 1.09x in 2 runs of 13).
const FIRST_WINDOWS_WITH_WORKER: u32 = 2;

/// Windows a caller runs alone to measure what a window costs alone: the last is the measure;
/// the first after windows with the worker is often slower (the worker's half of the arrays
/// comes back to the caller's cache).
const WINDOWS_TO_MEASURE: u32 = 2;

/// Windows of joins a caller runs alone after the worker lost, before it tries the worker again:
/// long enough that the losing windows cost little beside them (about 60 ms of the goal net's
/// RK4), short enough that the worker is soon tried again.
const ALONE_WINDOWS: u32 = 16;

/// The longest stretch alone: each time the worker is left again before it has kept up for
/// [`WINDOWS_BETWEEN_ALONE`] windows, the next stretch is twice as long, up to this (about half
/// a second of the goal net's RK4 run flat out, as in `swish simulate`; in the game, at real
/// time, about 4 s), so that on a second core kept busy by another process the tries cost less
/// and less; a worker that keeps up that long brings the stretch back to [`ALONE_WINDOWS`].
const MOST_ALONE_WINDOWS: u32 = 128;

/// Windows with the worker between two measures alone that keep the measure fresh (the
/// machine's speed drifts; about half a second of the goal net's RK4 flat out, 4 s in the game
/// at real time): the windows alone cost about a sixty-fifth of what the worker saves (when it
/// halves a window, each window alone costs a window more; with a measure every 32 windows,
/// eight rounds of `swish simulate` on the goal net ran 4% slower at the median than with the
/// pace that had no measure).
const WINDOWS_BETWEEN_ALONE: u32 = 128;

/// A caller's choice between the worker and running both halves itself, timed as it goes. Every
/// join is timed whole, posting included, and summed in windows of [`PACE_WINDOW`] joins; a
/// window with the worker is weighed against the last window the caller ran alone (the same mix
/// of jobs), measured in [`WINDOWS_TO_MEASURE`] windows alone after a new caller's first
/// [`FIRST_WINDOWS_WITH_WORKER`] windows with the worker and again after every
/// [`WINDOWS_BETWEEN_ALONE`] with the worker, to keep it fresh. A window ends after its joins,
/// or as soon as they have cost [`MOST_LOST_IN_A_WINDOW`] of a window more than as many alone.
/// When the last two windows with the worker since the last window alone together took longer
/// than as many joins alone (the worker came late: its core busy with another process, or the
/// two threads slower together than one, sharing a core's units or the memory), the caller runs
/// both halves itself for [`ALONE_WINDOWS`] windows and then tries the worker again (for twice
/// as long each time it leaves the worker again before the worker has kept up to its next
/// measure, up to [`MOST_ALONE_WINDOWS`]). Two windows, not one: the first after windows alone
/// is often slow (the worker's core waking from idle), and a worker sharing its core with
/// another busy process wins and loses windows in turn, as the system gives that core to one
/// and the other (the pair then weighs what the worker saved against what it cost).
/// The caller's own half is no measure of what the join would cost alone: a second thread
/// sharing its core's units or the memory slows it too. Only the timing changes: the halves and
/// their order are the same whoever runs them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Pace {
    /// The springs of the system whose joins these windows timed (0: none yet): the joins of a
    /// system of another number of springs (another scene stepped on the same thread) start a
    /// new pace; a ball thrown in or cleared away leaves it.
    springs: usize,
    /// Joins in the window so far, and their time.
    joins: u32,
    spent_ns: u64,
    /// The last whole window run alone (0: none yet).
    alone_window_ns: u64,
    /// What the last window with the worker since the last window alone saved against as many
    /// joins alone (negative: what it lost).
    last_saved_ns: Option<i64>,
    /// Windows left to run alone (0: with the worker).
    alone_windows: u32,
    /// Windows the next stretch alone lasts.
    next_stretch: u32,
    /// Windows with the worker since the last window alone.
    windows_with_worker: u32,
}

impl Pace {
    const fn new() -> Self {
        Self {
            springs: 0,
            joins: 0,
            spent_ns: 0,
            alone_window_ns: 0,
            last_saved_ns: None,
            alone_windows: 0,
            next_stretch: ALONE_WINDOWS,
            windows_with_worker: 0,
        }
    }

    /// Starts afresh, as a new caller's, when the next join is of a system of `springs` springs
    /// and the windows so far were of a system of another number: what those cost says nothing
    /// of what this one's joins cost, alone or with the worker (a smaller system's windows would
    /// all look won against a larger one's measure, up to its next measure, 128 windows on). The
    /// springs, not the bodies: a ball thrown in changes the bodies, hardly the cost.
    fn for_system_of(&mut self, springs: usize) {
        if self.springs != springs {
            *self = Self { springs, ..Self::new() };
        }
    }

    /// Whether the next join uses the worker.
    fn uses_worker(&self) -> bool {
        self.alone_windows == 0
    }

    /// Counts a join with the worker that took `spent_ns`; at a window's end (or an early one),
    /// leaves the worker when this window and the one before together lost, or else goes to
    /// measure alone when it is time; a new caller's first windows are only counted.
    fn record_with_worker(&mut self, spent_ns: u64) {
        self.joins += 1;
        self.spent_ns = self.spent_ns.saturating_add(spent_ns);
        if self.alone_window_ns == 0 {
            // A new caller's first windows: nothing to weigh them against yet.
            if self.joins == PACE_WINDOW {
                (self.joins, self.spent_ns) = (0, 0);
                self.windows_with_worker += 1;
                if self.windows_with_worker == FIRST_WINDOWS_WITH_WORKER {
                    (self.windows_with_worker, self.alone_windows) = (0, WINDOWS_TO_MEASURE);
                }
            }
            return;
        }
        // What as many joins took alone, in the last window alone.
        let alone_ns = self.alone_window_ns.saturating_mul(u64::from(self.joins)) / u64::from(PACE_WINDOW);
        let most_lost_ns = (self.alone_window_ns as f64 * MOST_LOST_IN_A_WINDOW) as u64;
        let clearly_lost = self.spent_ns > alone_ns.saturating_add(most_lost_ns);
        if self.joins < PACE_WINDOW && !clearly_lost {
            return;
        }
        let saved_ns = i64::try_from(alone_ns).unwrap_or(i64::MAX) - i64::try_from(self.spent_ns).unwrap_or(i64::MAX);
        (self.joins, self.spent_ns) = (0, 0);
        let leave = self.last_saved_ns.is_some_and(|last| last.saturating_add(saved_ns) < 0);
        self.last_saved_ns = Some(saved_ns);
        self.windows_with_worker += 1;
        if leave {
            self.alone_windows = self.next_stretch;
            self.next_stretch = (2 * self.next_stretch).min(MOST_ALONE_WINDOWS);
        } else if self.windows_with_worker >= WINDOWS_BETWEEN_ALONE {
            // Kept up: the next stretch alone, when one comes, is short again.
            self.next_stretch = ALONE_WINDOWS;
            self.alone_windows = WINDOWS_TO_MEASURE;
        }
        if !self.uses_worker() {
            (self.windows_with_worker, self.last_saved_ns) = (0, None);
        }
    }

    /// Counts a join run alone by choice that took `spent_ns`; each window alone becomes the
    /// measure, and after the last, the worker is tried again.
    fn record_alone(&mut self, spent_ns: u64) {
        self.joins += 1;
        self.spent_ns = self.spent_ns.saturating_add(spent_ns);
        if self.joins == PACE_WINDOW {
            self.alone_window_ns = self.spent_ns;
            (self.joins, self.spent_ns) = (0, 0);
            self.alone_windows = self.alone_windows.saturating_sub(1);
        }
    }
}

fn nanos_since(start: std::time::Instant) -> u64 {
    u64::try_from(start.elapsed().as_nanos()).unwrap_or(u64::MAX)
}

const IDLE: u8 = 0;
const POSTED: u8 = 1;
const DONE: u8 = 2;
const FAILED: u8 = 3;
/// The worker has taken the posted job and runs it.
const RUNNING: u8 = 4;

/// Spins (`spin_loop` hints, about 40 ns each) before the worker parks, and before a waiting
/// caller starts yielding: a few tens of microseconds, longer than the gap between two jobs of
/// a large net's RK4 step (the caller's extra work, such as gravity, and the halves' unevenness).
const SPINS: u32 = 2000;

/// One half's work: a closure on the posting caller's stack and the function that runs it. The
/// caller waits for it to finish, or takes it back unstarted, before the closure or any borrow
/// in it goes away.
#[derive(Clone, Copy)]
struct Job {
    /// [`run_job`] for the closure's type.
    run: unsafe fn(*mut ()),
    /// The `Option` holding the closure, taken when it runs.
    closure: *mut (),
}

// SAFETY: the closure is `Send`, and is only used while the posting caller blocks on the job's end.
unsafe impl Send for Job {}

/// # Safety
/// `closure` must point to the `Option<F>` that [`join`] posted, whose caller still waits for it.
unsafe fn run_job<F: FnOnce() + Send>(closure: *mut ()) {
    // SAFETY: the caller keeps the closure alive, and touches nothing it borrows, until this
    // job's state is DONE or FAILED.
    if let Some(job) = unsafe { &mut *closure.cast::<Option<F>>() }.take() {
        job();
    }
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
        // The caller takes a job back that the worker has not started when its own half is done.
        if shared
            .state
            .compare_exchange(POSTED, RUNNING, Ordering::AcqRel, Ordering::Acquire)
            .is_err()
        {
            continue;
        }
        let job = shared.job.lock().unwrap_or_else(PoisonError::into_inner).take();
        let finished = job.is_some_and(|job| {
            // SAFETY: posted by `join` for its closure's type, which waits for it.
            std::panic::catch_unwind(|| unsafe { (job.run)(job.closure) }).is_ok()
        });
        shared
            .state
            .store(if finished { DONE } else { FAILED }, Ordering::Release);
    }
}

/// Takes the posted job back unstarted, or waits for it, on drop, so that no borrow it uses ends
/// before it does (a panic in the caller's own half unwinds through here too).
struct AwaitJob<'a>(&'a Shared);

impl AwaitJob<'_> {
    /// Takes the job back if the worker has not started it (a worker the system has not run
    /// since the job was posted, such as one sharing its core with another busy process): then
    /// the caller runs it itself, instead of waiting for the worker's turn.
    fn taken_back(&self) -> bool {
        let taken = self
            .0
            .state
            .compare_exchange(POSTED, IDLE, Ordering::AcqRel, Ordering::Acquire)
            .is_ok();
        if taken {
            // Nothing may run the job's closure but this caller now.
            self.0.job.lock().unwrap_or_else(PoisonError::into_inner).take();
        }
        taken
    }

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
        if self.0.state.load(Ordering::Acquire) != IDLE && !self.taken_back() {
            self.finished();
        }
    }
}

/// Runs `here` on this thread and `there` on the worker at the same time, when `two_threads`,
/// the process has a second CPU and the worker is free; else `here` and then `there`, both on
/// this one; and on this one too while the worker has not paid off lately, or while the caller
/// measures what its joins cost alone ([`Pace`], of the system of `springs` springs the halves
/// are of: one of another number starts a new pace). When `here` is done before the worker has
/// started `there`, this thread takes `there` back and runs it too. Returns once both are done,
/// and whether `there` ran on the worker. A panic in `there` on the worker panics here; a panic
/// in `here` takes `there` back if the worker has not started it (then it never runs), else
/// waits for it to finish before it unwinds further (a panic of `there` meanwhile is then
/// dropped), so that nothing `there` borrows goes away under it. A panic leaves the worker
/// usable.
pub(crate) fn join(two_threads: bool, springs: usize, here: impl FnOnce(), there: impl FnOnce() + Send) -> bool {
    if two_threads {
        count(&TWO_THREAD_JOINS);
    }
    let worker = (two_threads && has_a_second_cpu()).then(worker).flatten();
    // A caller that could use the worker times its joins (of a system of `springs` springs), and
    // uses it while that pays off; a join that finds the worker busy with another caller's job
    // is not counted.
    if worker.is_some() {
        with_pace(|pace| pace.for_system_of(springs));
    }
    let alone_by_choice = worker.is_some() && !PACE.get().uses_worker();
    let worker = worker.filter(|_| !alone_by_choice);
    let free = worker.and_then(|w| {
        // The locks guard no data of their own, so a panic that poisoned them changes nothing.
        let in_use = match w.in_use.try_lock() {
            Ok(in_use) => in_use,
            Err(TryLockError::Poisoned(poisoned)) => poisoned.into_inner(),
            Err(TryLockError::WouldBlock) => return None,
        };
        let posted = w.shared.job.lock().unwrap_or_else(PoisonError::into_inner);
        Some((w, in_use, posted))
    });
    let Some((worker, _in_use, mut posted)) = free else {
        // Timed only when run alone by choice (not for a join that never had the worker: every
        // small net's step).
        let start = alone_by_choice.then(std::time::Instant::now);
        here();
        there();
        if let Some(start) = start {
            let spent_ns = nanos_since(start);
            with_pace(|pace| pace.record_alone(spent_ns));
        }
        return false;
    };
    // Timed whole, posting included.
    let start = std::time::Instant::now();
    let mut there = Some(there);
    let awaited = AwaitJob(&worker.shared);
    *posted = Some(Job {
        run: run_job_of(&there),
        closure: (&raw mut there).cast::<()>(),
    });
    drop(posted);
    worker.shared.state.store(POSTED, Ordering::Release);
    worker.thread.unpark();
    here();
    let on_the_worker = if awaited.taken_back() {
        if let Some(there) = there.take() {
            there();
        }
        false
    } else {
        assert!(awaited.finished(), "the spring worker's job panicked");
        true
    };
    let spent_ns = nanos_since(start);
    with_pace(|pace| pace.record_with_worker(spent_ns));
    on_the_worker
}

/// How many joins a new caller runs before its pace is steady ([`Pace`]: its first windows with
/// the worker and its first measure alone): a timed run of the worker's steady pace waits them
/// out.
pub fn joins_before_a_steady_pace() -> u64 {
    u64::from((FIRST_WINDOWS_WITH_WORKER + WINDOWS_TO_MEASURE) * PACE_WINDOW)
}

/// Forgets this thread's [`Pace`], so that its next join starts as a new caller's: for a timed
/// run (`swish bench`) that should not inherit a stretch alone, or a measure alone, from the
/// loop before it.
pub fn start_a_new_pace() {
    PACE.set(Pace::new());
}

fn with_pace(change: impl FnOnce(&mut Pace)) {
    let mut pace = PACE.get();
    change(&mut pace);
    PACE.set(pace);
}

/// [`run_job`] for the closure in `_closure`.
fn run_job_of<F: FnOnce() + Send>(_closure: &Option<F>) -> unsafe fn(*mut ()) {
    run_job::<F>
}

/// Sums `first` into `f` (after `before_first` has written it) and `second` into `half` (zeroed
/// first where `second` reaches, `LaidOutSprings::touched`, by whichever thread sums it; the
/// rest of `half` is left as it was): the second on the worker thread when [`join`] can, else
/// after the first on this one. The worker zeroes its half's buffer itself, so that its cache
/// lines start out in that core's cache rather than the caller's.
pub(crate) fn add_halves<T: ForceBuffer>(
    kernel: SpringKernel,
    (first, second): (&LaidOutSprings, &LaidOutSprings),
    x: &[DVec3],
    v: &[DVec3],
    (f, half): (&mut [T], &mut [T]),
    two_threads: bool,
    before_first: impl FnOnce(&mut [T]),
) {
    let on_the_worker = join(
        two_threads,
        first.spring_count() + second.spring_count(),
        || {
            before_first(f);
            first.add_into(kernel, x, v, f);
        },
        || second.sum_into_zeroed(kernel, x, v, half),
    );
    if on_the_worker {
        count(&SPRING_HALVES_DONE);
    }
}

/// Runs `update` over every body of `parts` (slices of one element per body) in two halves cut at
/// body `split`, the second on the worker when [`join`] can: for a step's per-body work, which
/// gives the same result whichever thread does a body, in a system of `springs` springs (its
/// [`Pace`]'s). Each call gets its bodies' range in body numbers and the parts cut to that
/// range, so that body `i` is element `i - range.start` of each part.
pub(crate) fn in_body_halves<const K: usize>(
    two_threads: bool,
    springs: usize,
    split: usize,
    parts: [&mut [DVec3]; K],
    update: impl Fn(std::ops::Range<usize>, [&mut [DVec3]; K]) + Sync,
) {
    let bodies = parts.first().map_or(0, |part| part.len());
    assert!(
        split <= bodies && parts.iter().all(|part| part.len() == bodies),
        "one element per body in every part"
    );
    let mut first = parts.map(|part| part.split_at_mut(split));
    let second: [&mut [DVec3]; K] = std::array::from_fn(|k| std::mem::take(&mut first[k].1));
    let first = first.map(|(part, _)| part);
    let update = &update;
    if join(
        two_threads,
        springs,
        || update(0..split, first),
        || update(split..bodies, second),
    ) {
        count(&BODY_HALVES_DONE);
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Mutex;
    use std::thread::ThreadId;

    use bevy::math::DVec3;

    use super::*;

    /// Spins until `done` or `limit_ms` have passed: a caller's half that gives the worker time
    /// to start the other, so that the worker, not a take-back, runs it where it can.
    fn spin_until(limit_ms: u64, done: impl Fn() -> bool) {
        let since = std::time::Instant::now();
        while !done() && since.elapsed() < std::time::Duration::from_millis(limit_ms) {
            std::hint::spin_loop();
        }
    }

    /// The system's springs the tests of `join` itself give.
    const JOIN_TEST_SPRINGS: usize = 1;

    /// Sets this thread's pace (of a system of `springs` springs) to use the worker from its next
    /// join on and never lose with it (until its first measure alone, `WINDOWS_BETWEEN_ALONE`
    /// windows on: more joins than these tests run): for tests of the joins themselves, whose
    /// halves' timing is theirs.
    fn use_the_worker_from_now(springs: usize) {
        PACE.set(Pace {
            springs,
            alone_window_ns: u64::MAX,
            ..Pace::new()
        });
    }

    /// Records a window of joins with the worker of `spent_ns` each, to its verdict (at its end,
    /// or earlier when it is lost early), and returns whether the next join uses the worker.
    fn window_with_worker(pace: &mut Pace, spent_ns: u64) -> bool {
        assert!(pace.uses_worker() && pace.joins == 0, "a window with the worker starts");
        pace.record_with_worker(spent_ns);
        while pace.joins != 0 {
            pace.record_with_worker(spent_ns);
        }
        pace.uses_worker()
    }

    /// A new caller past its first windows with the worker (at any cost: they are not judged)
    /// and its first measure alone, each join alone taking `alone_ns`.
    fn measured_at(alone_ns: u64) -> Pace {
        let mut pace = Pace::new();
        for window in 1..=FIRST_WINDOWS_WITH_WORKER {
            let stays = window_with_worker(&mut pace, 1000 * alone_ns);
            assert_eq!(
                stays,
                window < FIRST_WINDOWS_WITH_WORKER,
                "not judged, then a measure alone"
            );
        }
        assert_eq!(windows_alone(&mut pace, alone_ns), WINDOWS_TO_MEASURE);
        pace
    }

    /// Runs a caller's stretch alone to its end, each join taking `spent_ns`, and returns how
    /// many windows it lasted.
    fn windows_alone(pace: &mut Pace, spent_ns: u64) -> u32 {
        let mut joins = 0;
        while !pace.uses_worker() {
            pace.record_alone(spent_ns);
            joins += 1;
        }
        assert_eq!(joins % PACE_WINDOW, 0, "whole windows");
        joins / PACE_WINDOW
    }

    /// A pace is of one system: the joins of a system of another number of springs start afresh,
    /// as a new caller's (with the worker, unjudged, then a measure of its own), whatever the
    /// windows before found; the joins of the same system keep it.
    #[test]
    fn the_joins_of_a_system_of_another_size_start_a_new_pace() {
        let mut pace = Pace {
            springs: 100,
            ..measured_at(20)
        };
        assert!(window_with_worker(&mut pace, 30));
        assert!(!window_with_worker(&mut pace, 30), "two lost windows: alone");
        let alone = pace;
        pace.for_system_of(100);
        assert_eq!(pace, alone, "the same system keeps its pace");
        pace.for_system_of(200);
        assert_eq!(
            pace,
            Pace {
                springs: 200,
                ..Pace::new()
            },
            "another system starts afresh"
        );
        assert!(pace.uses_worker());
        // In `join` itself: a thread whose pace runs alone on a system of 100 springs hands the
        // very first join of a system of 200 to the worker (at least once in 200 tries: a test
        // beside this one may hold the worker for a while), and its pace is then the new one's.
        if !has_a_second_cpu() {
            return; // one CPU: no worker, and no join is timed
        }
        PACE.set(alone);
        assert!(!join(true, 100, || {}, || {}), "alone on the old system");
        assert_eq!(PACE.get().springs, 100);
        let on_the_worker = (0..200).any(|_| {
            PACE.set(alone);
            let started = std::sync::atomic::AtomicBool::new(false);
            join(
                true,
                200,
                || spin_until(10, || started.load(Ordering::SeqCst)),
                || started.store(true, Ordering::SeqCst),
            )
        });
        assert!(on_the_worker, "the new system's first join went to the worker");
        let after = PACE.get();
        assert!(
            after.springs == 200 && after.uses_worker() && after.alone_window_ns == 0,
            "a new pace for the new system: {after:?}"
        );
    }

    /// A join that finds the worker busy with another caller's job runs both halves itself and
    /// is not counted in the caller's window (its time says nothing of what the worker saves or
    /// costs); a join run alone by choice is.
    #[test]
    fn a_join_that_finds_the_worker_busy_is_not_counted_and_one_alone_by_choice_is() {
        let Some(worker) = worker().filter(|_| has_a_second_cpu()) else {
            return; // one CPU: no worker, and no join is timed
        };
        let with_worker = Pace {
            springs: JOIN_TEST_SPRINGS,
            ..measured_at(20)
        };
        assert!(with_worker.uses_worker() && with_worker.joins == 0);
        PACE.set(with_worker);
        let ran = {
            // Held here, as another caller's job in flight holds it.
            let _another_caller = worker.in_use.lock().unwrap_or_else(PoisonError::into_inner);
            let here = std::thread::current().id();
            let ran_here = std::sync::atomic::AtomicU32::new(0);
            let half = || {
                if std::thread::current().id() == here {
                    ran_here.fetch_add(1, Ordering::SeqCst);
                }
            };
            let ran = join(true, JOIN_TEST_SPRINGS, half, half);
            assert_eq!(ran_here.load(Ordering::SeqCst), 2, "both halves ran here");
            ran
        };
        assert!(!ran, "not on the worker");
        assert_eq!(PACE.get(), with_worker, "not counted");
        let alone = Pace {
            alone_windows: 1,
            ..with_worker
        };
        PACE.set(alone);
        assert!(!join(true, JOIN_TEST_SPRINGS, || {}, || {}));
        assert_eq!(PACE.get().joins, 1, "a join alone by choice is counted");
    }

    /// A large system's force evaluations and RK4's stage updates are joins of the same system
    /// (they give `join` the same number of springs), so that its windows, which hold both, are
    /// weighed at all: stepped long enough, the caller's pace reaches its first measure alone.
    /// And a ball thrown in (one more body, the same springs) keeps that pace.
    #[test]
    fn a_systems_force_evaluations_and_stage_updates_share_one_pace_which_a_new_ball_keeps() {
        use crate::physics::{Integrator, Stepper};
        if !has_a_second_cpu() {
            return; // one CPU: no worker, and no join is timed
        }
        let sim = crate::headless::HeadlessSim::new(&crate::lab::bench::sheet(36));
        let mut solver = sim.solver().clone();
        assert!(solver.model.sums_on_two_threads(), "a sheet big enough for the worker");
        start_a_new_pace();
        let mut stepper = Stepper::default();
        // The first measure comes after 3 windows of 256 joins, 96 RK4 steps; the limit leaves
        // room for joins not counted while a test beside this one holds the worker.
        for _ in 0..2000 {
            if PACE.get().alone_window_ns > 0 {
                break;
            }
            stepper.step(&mut solver, Integrator::Rk4, 0.001);
        }
        let pace = PACE.get();
        assert_eq!(pace.springs, solver.model.springs.len(), "the system's springs");
        assert!(pace.alone_window_ns > 0, "a measure alone was taken: {pace:?}");
        solver.add_ball(DVec3::new(0.0, 5.0, 0.0), DVec3::ZERO, 0.6, 0.12);
        stepper.step(&mut solver, Integrator::Rk4, 0.001);
        let with_ball = PACE.get();
        assert!(
            with_ball.springs == pace.springs && with_ball.alone_window_ns > 0,
            "the same pace with a ball: {with_ball:?}"
        );
    }

    /// A new caller first runs `FIRST_WINDOWS_WITH_WORKER` windows with the worker, unjudged, and
    /// then `WINDOWS_TO_MEASURE` alone, the measure its windows with the worker are weighed
    /// against; it stays with the worker while its windows take less than that; one slow window
    /// does not make it leave, two slow in a row do; it then runs `ALONE_WINDOWS` windows alone
    /// and tries the worker again; leaving it again soon, it stays away twice as long each time
    /// (up to `MOST_ALONE_WINDOWS`), until the worker keeps up to its next window alone.
    #[test]
    fn a_caller_keeps_the_worker_while_it_beats_running_alone_and_leaves_it_for_a_while_when_not() {
        assert!(Pace::new().uses_worker(), "a new caller starts with the worker");
        let mut pace = measured_at(20);
        assert!(window_with_worker(&mut pace, 12), "faster than alone: stays");
        assert!(window_with_worker(&mut pace, 21), "one slow window: stays");
        assert!(window_with_worker(&mut pace, 12));
        assert!(
            window_with_worker(&mut pace, 21),
            "slow windows must come one after the other"
        );
        assert!(!window_with_worker(&mut pace, 21), "two in a row: alone");
        for _ in 1..ALONE_WINDOWS * PACE_WINDOW {
            pace.record_alone(20);
            assert!(!pace.uses_worker(), "alone for its windows");
        }
        pace.record_alone(20);
        assert!(pace.uses_worker(), "then tries the worker again");
        assert!(
            window_with_worker(&mut pace, 21),
            "and weighs the first window after it alone (not with the one before the stretch)"
        );
        // Leaving again soon: each stretch alone twice the one before, up to the most.
        let mut stretch = ALONE_WINDOWS;
        for _ in 0..6 {
            assert!(!window_with_worker(&mut pace, 21), "slow again: alone");
            stretch = (2 * stretch).min(MOST_ALONE_WINDOWS);
            assert_eq!(windows_alone(&mut pace, 20), stretch, "twice as long, up to the most");
            assert!(window_with_worker(&mut pace, 21), "one slow window: stays");
        }
        assert_eq!(stretch, MOST_ALONE_WINDOWS, "the stretches reached the longest");
        // A worker that keeps up to its next window alone brings the stretch back.
        for window in 2..WINDOWS_BETWEEN_ALONE {
            assert!(window_with_worker(&mut pace, 12), "faster than alone: stays ({window})");
        }
        assert!(!window_with_worker(&mut pace, 12), "kept up to its window alone");
        assert_eq!(windows_alone(&mut pace, 20), WINDOWS_TO_MEASURE);
        assert!(window_with_worker(&mut pace, 21), "one slow window: stays");
        assert!(!window_with_worker(&mut pace, 21), "two in a row: alone");
        assert_eq!(
            windows_alone(&mut pace, 20),
            ALONE_WINDOWS,
            "after keeping up, the first stretch again"
        );
    }

    /// A worker that wins and loses windows in turn (its core shared with another busy process,
    /// which the system runs in turn with it) is weighed a pair of windows at a time: left when
    /// the pair lost, kept when it saved.
    #[test]
    fn windows_won_and_lost_in_turn_are_weighed_as_pairs() {
        // A window at 15 a join saves 5 x 256 = 1280; one join stalled 3000 ends its window at
        // once, 3000 lost; one stalled 1000 loses 1000.
        let stalled_window = |pace: &mut Pace, stall_ns: u64| {
            pace.record_with_worker(20 + stall_ns);
            assert_eq!(pace.joins, 0, "a stall past the most lost ends the window at once");
            pace.uses_worker()
        };
        let mut losing = measured_at(20);
        assert!(window_with_worker(&mut losing, 15));
        assert!(!stalled_window(&mut losing, 3000), "1280 saved, 3000 lost: alone");
        let mut saving = measured_at(20);
        for _ in 0..(WINDOWS_BETWEEN_ALONE - 1) / 2 {
            assert!(window_with_worker(&mut saving, 15));
            assert!(stalled_window(&mut saving, 1000), "1280 saved, 1000 lost: stays");
        }
    }

    /// A window the worker wins between two leaves does not bring the stretch alone back to its
    /// shortest (only keeping up to a measure does); the windows after a measure alone are
    /// weighed afresh, not paired with the window before it; and a leave at the window that
    /// would have brought a measure wins over it.
    #[test]
    fn only_keeping_up_shortens_the_stretches_and_a_measure_starts_the_pairs_afresh() {
        let mut pace = measured_at(20);
        assert!(window_with_worker(&mut pace, 21));
        assert!(!window_with_worker(&mut pace, 21), "two slow windows: alone");
        assert_eq!(windows_alone(&mut pace, 20), ALONE_WINDOWS);
        assert!(window_with_worker(&mut pace, 12), "a window won");
        assert!(window_with_worker(&mut pace, 21));
        assert!(!window_with_worker(&mut pace, 21), "two slow windows: alone");
        assert_eq!(
            windows_alone(&mut pace, 20),
            2 * ALONE_WINDOWS,
            "left again before keeping up: twice as long, the won window notwithstanding"
        );
        let mut measured_again = measured_at(20);
        for window in 1..WINDOWS_BETWEEN_ALONE {
            assert!(
                window_with_worker(&mut measured_again, 12),
                "faster than alone ({window})"
            );
        }
        assert!(
            !window_with_worker(&mut measured_again, 21),
            "a slow last window, then a measure"
        );
        assert_eq!(windows_alone(&mut measured_again, 20), WINDOWS_TO_MEASURE);
        assert!(
            window_with_worker(&mut measured_again, 21),
            "the first slow window after the measure is not paired with the one before it"
        );
        assert!(!window_with_worker(&mut measured_again, 21), "the second is");
        // Leaving wins over keeping up: two slow windows ending at the 128th leave the worker
        // for a stretch, doubled (it never reached its measure), not for a measure.
        let mut leaving_at_the_last = measured_at(20);
        assert!(window_with_worker(&mut leaving_at_the_last, 21));
        assert!(!window_with_worker(&mut leaving_at_the_last, 21));
        assert_eq!(windows_alone(&mut leaving_at_the_last, 20), ALONE_WINDOWS);
        for window in 1..WINDOWS_BETWEEN_ALONE - 1 {
            assert!(
                window_with_worker(&mut leaving_at_the_last, 12),
                "faster than alone ({window})"
            );
        }
        assert!(window_with_worker(&mut leaving_at_the_last, 21));
        assert!(
            !window_with_worker(&mut leaving_at_the_last, 21),
            "the 128th: two slow in a row"
        );
        assert_eq!(
            windows_alone(&mut leaving_at_the_last, 20),
            2 * ALONE_WINDOWS,
            "a doubled stretch, not a measure"
        );
    }

    /// The measure alone is the last window run alone: the machine slowing down (each join
    /// alone now 40 instead of 20) moves it, so that the worker's 30 is a win again after a
    /// stretch alone; and after `WINDOWS_BETWEEN_ALONE` windows with the worker a measure alone
    /// takes it afresh, which a worker that has become slower than that then loses to.
    #[test]
    fn windows_are_weighed_against_the_last_window_alone_taken_afresh_now_and_then() {
        let mut pace = measured_at(20);
        assert!(window_with_worker(&mut pace, 30), "one slower window: stays");
        assert!(!window_with_worker(&mut pace, 30), "slower than 20 alone: leaves");
        assert_eq!(windows_alone(&mut pace, 40), ALONE_WINDOWS);
        for window in 1..WINDOWS_BETWEEN_ALONE {
            assert!(
                window_with_worker(&mut pace, 30),
                "faster than 40 alone: stays ({window})"
            );
        }
        assert!(!window_with_worker(&mut pace, 30), "after its windows, one alone");
        assert_eq!(windows_alone(&mut pace, 25), WINDOWS_TO_MEASURE, "a measure");
        assert!(window_with_worker(&mut pace, 30), "one slower window: stays");
        assert!(!window_with_worker(&mut pace, 30), "slower than 25 alone: leaves");
    }

    /// A window with the worker ends as soon as its joins so far have cost more than as many
    /// alone by `MOST_LOST_IN_A_WINDOW` of a window: at once for one join stalled that long,
    /// after as many joins as it takes for a loss on every join; a window that loses less is
    /// judged at its end; a window is judged on its sum, not join by join; and the measure is the
    /// last window of a measure alone, not the first (often slower, the worker's half of the
    /// arrays coming back to the caller's cache).
    #[test]
    fn a_window_ends_as_soon_as_it_has_lost_an_eighth_of_a_window_alone() {
        let lost = |pace: &Pace| pace.last_saved_ns.is_some_and(|saved| saved < 0);
        let most_lost = (10.0 * f64::from(PACE_WINDOW) * MOST_LOST_IN_A_WINDOW) as u64;
        let mut stalled = measured_at(10);
        stalled.record_with_worker(10 + most_lost);
        assert_eq!(
            (stalled.joins, stalled.last_saved_ns),
            (1, None),
            "up to the most: goes on"
        );
        stalled.record_with_worker(11);
        assert!(stalled.joins == 0 && lost(&stalled), "past it: the window ends, lost");
        stalled.record_with_worker(11 + most_lost);
        assert!(!stalled.uses_worker(), "two such windows in a row: alone");
        let mut slower = measured_at(10);
        let joins_to_lose = most_lost / 20 + 1;
        for _ in 1..joins_to_lose {
            slower.record_with_worker(30);
        }
        assert_eq!(slower.last_saved_ns, None, "20 lost a join: not yet");
        slower.record_with_worker(30);
        assert!(slower.joins == 0 && lost(&slower), "lost at its {joins_to_lose}th join");
        let mut slightly = measured_at(10);
        for _ in 0..PACE_WINDOW - 1 {
            slightly.record_with_worker(11);
        }
        assert_eq!(
            (slightly.joins, slightly.last_saved_ns),
            (PACE_WINDOW - 1, None),
            "1 lost a join: judged at the window's end"
        );
        slightly.record_with_worker(11);
        assert_eq!(
            (slightly.joins, slightly.last_saved_ns),
            (0, Some(-i64::from(PACE_WINDOW))),
            "and lost there"
        );
        let mut mixed = measured_at(10);
        for _ in 0..PACE_WINDOW / 2 {
            mixed.record_with_worker(15);
            mixed.record_with_worker(5);
        }
        assert_eq!(
            mixed.last_saved_ns,
            Some(0),
            "a window is judged on its sum: 10 a join against 10 alone"
        );
        // The first window of a measure slow, the last at 10: the worker's 11 loses against the
        // last.
        let mut warming = Pace::new();
        for _ in 0..FIRST_WINDOWS_WITH_WORKER {
            window_with_worker(&mut warming, 10);
        }
        for window in 1..=WINDOWS_TO_MEASURE {
            for _ in 0..PACE_WINDOW {
                warming.record_alone(if window == 1 { 30 } else { 10 });
            }
        }
        assert!(window_with_worker(&mut warming, 11), "one slower window: stays");
        assert!(
            !window_with_worker(&mut warming, 11),
            "slower than the last window alone: leaves"
        );
    }

    /// A posted job the worker has not started is the caller's to take back (and then nothing
    /// else may run it); one the worker runs, or has finished, is not.
    #[test]
    fn only_a_job_not_yet_started_is_taken_back() {
        fn noop(_: *mut ()) {}
        let job = Job {
            run: noop,
            closure: std::ptr::null_mut(),
        };
        for (state, taken) in [(POSTED, true), (RUNNING, false), (DONE, false), (FAILED, false)] {
            let shared = Shared {
                state: AtomicU8::new(state),
                job: Mutex::new(Some(job)),
            };
            // Never dropped: with no worker behind `shared`, waiting for the job would not end.
            let awaited = std::mem::ManuallyDrop::new(AwaitJob(&shared));
            assert_eq!(awaited.taken_back(), taken, "state {state}");
            assert_eq!(
                shared.job.lock().unwrap().is_none(),
                taken,
                "the job left for the worker"
            );
            assert_eq!(shared.state.load(Ordering::SeqCst), if taken { IDLE } else { state });
        }
    }

    /// A panic in `here` unwinds out of `join` only once `there` has finished (it borrows from
    /// the caller) or has been taken back unstarted; a panic in `there` on the worker panics the
    /// caller; and after either the worker takes jobs again.
    #[test]
    fn a_panic_on_either_side_waits_for_the_other_and_leaves_the_worker_usable() {
        use std::sync::atomic::{AtomicBool, AtomicU32};
        use_the_worker_from_now(JOIN_TEST_SPRINGS);
        let (started, finished) = (AtomicU32::new(0), AtomicU32::new(0));
        // Until the worker has taken the other side a few times (a test beside this one may hold
        // it for a while, and then this thread runs `here` alone and panics first).
        for _ in 0..500 {
            if started.load(Ordering::SeqCst) >= 3 || !has_a_second_cpu() {
                break;
            }
            let before = started.load(Ordering::SeqCst);
            let ran = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                join(
                    true,
                    JOIN_TEST_SPRINGS,
                    || {
                        // So that the panic meets a running job rather than taking it back.
                        spin_until(10, || started.load(Ordering::SeqCst) != before);
                        panic!("a panic on the calling thread")
                    },
                    || {
                        started.fetch_add(1, Ordering::SeqCst);
                        std::thread::sleep(std::time::Duration::from_millis(5));
                        finished.fetch_add(1, Ordering::SeqCst);
                    },
                )
            }));
            assert!(ran.is_err(), "the caller's panic reaches the caller");
            assert_eq!(
                started.load(Ordering::SeqCst),
                finished.load(Ordering::SeqCst),
                "the worker's job finished before the caller's panic left join"
            );
        }
        if has_a_second_cpu() {
            assert!(started.load(Ordering::SeqCst) >= 3, "the worker ran the other side");
        }
        let until_started = |started: &AtomicBool| spin_until(10, || started.load(Ordering::SeqCst));
        let worker_started = AtomicBool::new(false);
        let worker_panicked = std::panic::catch_unwind(|| {
            join(
                true,
                JOIN_TEST_SPRINGS,
                || until_started(&worker_started),
                || {
                    worker_started.store(true, Ordering::SeqCst);
                    panic!("a panic on the worker")
                },
            )
        });
        assert!(worker_panicked.is_err(), "the worker's panic panics the caller");
        let ran_there = AtomicBool::new(false);
        let on_the_worker = (0..200).any(|_| {
            ran_there.store(false, Ordering::SeqCst);
            join(
                true,
                JOIN_TEST_SPRINGS,
                || until_started(&ran_there),
                || ran_there.store(true, Ordering::SeqCst),
            )
        });
        assert!(ran_there.load(Ordering::SeqCst));
        assert_eq!(
            on_the_worker,
            has_a_second_cpu(),
            "the worker takes jobs after the panics"
        );
    }

    /// Each call updates every body once, in the two halves cut at `split`; with `two_threads`
    /// (and a second CPU) the second half runs on the worker, at least once in 200 calls (a
    /// test beside this one may hold the worker for a while, and then this thread runs both).
    /// The first half waits (up to 2 ms) for the second to start, so that the worker, not a
    /// take-back, runs it where it can.
    #[test]
    fn body_halves_update_every_body_once_the_second_half_on_the_worker() {
        use std::sync::atomic::AtomicBool;
        let (n, split) = (1000, 300);
        use_the_worker_from_now(n);
        let (mut counts, mut indices) = (vec![DVec3::ZERO; n], vec![DVec3::ZERO; n]);
        let here = std::thread::current().id();
        for two_threads in [false, true] {
            let mut on_the_worker = 0;
            for call in 1..=200 {
                let halves: Mutex<Vec<(std::ops::Range<usize>, ThreadId)>> = Mutex::new(Vec::new());
                let second_started = AtomicBool::new(false);
                in_body_halves(
                    two_threads,
                    n,
                    split,
                    [&mut counts, &mut indices],
                    |bodies, [counts, indices]| {
                        if bodies.start == 0 && two_threads {
                            spin_until(2, || second_started.load(Ordering::SeqCst));
                        } else {
                            second_started.store(true, Ordering::SeqCst);
                        }
                        halves
                            .lock()
                            .unwrap()
                            .push((bodies.clone(), std::thread::current().id()));
                        for (j, i) in bodies.enumerate() {
                            counts[j].x += 1.0;
                            indices[j] = DVec3::splat(i as f64);
                        }
                    },
                );
                let mut halves = halves.into_inner().unwrap();
                halves.sort_by_key(|(bodies, _)| bodies.start);
                let ranges: Vec<_> = halves.iter().map(|(bodies, _)| bodies.clone()).collect();
                assert_eq!(ranges, [0..split, split..n], "the two halves, cut at the split");
                assert_eq!(halves[0].1, here, "the first half on the calling thread");
                on_the_worker += usize::from(halves[1].1 != here);
                let calls = f64::from(call + if two_threads { 200 } else { 0 });
                assert!(
                    counts.iter().all(|c| c.x == calls) && indices.iter().enumerate().all(|(i, at)| at.x == i as f64),
                    "every body updated once a call, as itself"
                );
            }
            if !two_threads {
                assert_eq!(on_the_worker, 0, "one thread runs both halves itself");
            } else if has_a_second_cpu() {
                assert!(on_the_worker > 0, "the second half ran on the worker");
            }
        }
    }
}
