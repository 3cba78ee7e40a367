//! A system's springs and their layout for the loops: runs (rows of springs whose ends step
//! through consecutive bodies, `a + i` to `b + i`) and the springs left over, in one piece or in
//! the two fixed halves of a large system.
//!
//! A net laid out on a grid is nearly all runs: each kind of spring along each row of knots is
//! one. The layout depends only on which springs there are, never on the CPU or the threads, so
//! the order of every sum it fixes is the same everywhere.

use std::sync::OnceLock;

use bevy::math::DVec3;

use crate::physics::forces::{is_slack, spring_damper_coefficient_from};

/// One spring between bodies `a` and `b` (indices into the body arrays).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringRow {
    pub a: u32,
    pub b: u32,
    pub rest_length: f64,
    pub stiffness: f64,
    pub damping: f64,
    /// Tension-only: it pulls when stretched and goes slack (no force at all) when shorter than
    /// its rest length; its tension (spring plus damper) never goes below zero.
    pub tension_only: bool,
}

impl SpringRow {
    /// A tension-only spring shorter than its rest length pushes nothing: it is slack.
    #[inline(always)]
    pub fn is_slack(&self, d: DVec3) -> bool {
        is_slack(self.tension_only, d.length_squared(), self.rest_length)
    }

    /// A tension-only spring that exerts no force at separation `d` and relative velocity `w`
    /// (`va - vb`): shorter than its rest length, or with a tension `ks (l - r) + kd (w . d) / l`
    /// below zero (its ends close faster than it can follow). What implicit Euler and the
    /// stability prediction leave out of their linearizations. One at its rest length or longer
    /// whose ends do not close is taut, whatever the round-off in its length: it pulls as soon as
    /// it is stretched.
    pub fn exerts_nothing(&self, d: DVec3, w: DVec3) -> bool {
        if !self.tension_only {
            return false;
        }
        let (length_sq, w_dot_d) = (d.length_squared(), w.dot(d));
        let damper_wins = w_dot_d < 0.0
            && spring_damper_coefficient_from(length_sq, w_dot_d, self.rest_length, self.stiffness, self.damping) > 0.0;
        is_slack(true, length_sq, self.rest_length) || damper_wins
    }
}

/// The fewest springs a run has: shorter rows go to the gather loop.
pub const SHORTEST_RUN: usize = 8;

/// A system with at least this many springs sums their forces in two fixed halves (the first
/// `springs / 2` and the rest, each from zero, added at the end), so that the halves can run on
/// two threads and give the same result, bit for bit, as on one.
pub const SPLIT_SPRINGS_AT: usize = 2048;

/// How many of `springs` springs make the first half: all of them below [`SPLIT_SPRINGS_AT`].
pub fn first_half_len(springs: usize) -> usize {
    if springs >= SPLIT_SPRINGS_AT {
        springs / 2
    } else {
        springs
    }
}

/// `len` springs with ends `(a + i, b + i)`, their parameters in lanes `first..first + len` of
/// the half's [`RunLanes`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SpringRun {
    pub a: u32,
    pub b: u32,
    pub first: u32,
    pub len: u32,
}

/// The longest gap between two rows of springs of one step that one run spans: the springs
/// missing between them are padding lanes, which cost what a spring does, where a run of its
/// own costs its set-up and its last, part-filled vector.
pub const LONGEST_GAP: usize = 8;

/// The parameters of the runs' springs, one lane per spring, run after run. Where a run spans
/// the gap between two rows, the lanes of the springs missing there are padding: tension-only
/// with an infinite rest length, so always slack, their coefficient +0.0 whatever their ends.
/// Their force `d * 0.0` is a zero, which changes no force column (a column starts at +0.0 and
/// so never holds -0.0), unless a position at their ends is already NaN or infinite.
#[derive(Debug, Clone, Default)]
pub(super) struct RunLanes {
    pub rest_length: Vec<f64>,
    pub stiffness: Vec<f64>,
    pub damping: Vec<f64>,
    /// 1 for a tension-only spring, 0 for a two-way one (an `f64`, so that the test is a lane
    /// compare in any vector unit, not a widened byte).
    pub tension_only: Vec<f64>,
}

impl RunLanes {
    fn push(&mut self, spring: &SpringRow) {
        self.rest_length.push(spring.rest_length);
        self.stiffness.push(spring.stiffness);
        self.damping.push(spring.damping);
        self.tension_only.push(if spring.tension_only { 1.0 } else { 0.0 });
    }

    /// `lanes` padding lanes.
    fn pad(&mut self, lanes: usize) {
        let len = self.rest_length.len() + lanes;
        self.rest_length.resize(len, f64::INFINITY);
        self.stiffness.resize(len, 0.0);
        self.damping.resize(len, 0.0);
        self.tension_only.resize(len, 1.0);
    }

    /// Whether a lane is padding, not a spring.
    #[cfg(test)]
    pub fn is_padding(&self, lane: usize) -> bool {
        self.rest_length[lane] == f64::INFINITY
    }
}

/// One half of a system's springs (all of them below [`SPLIT_SPRINGS_AT`]), as runs and the rest.
#[derive(Debug, Clone, Default)]
pub struct LaidOutSprings {
    pub runs: Vec<SpringRun>,
    pub(super) lanes: RunLanes,
    /// The springs in no run, in the order they had.
    pub leftovers: Vec<SpringRow>,
    /// How many of the runs' lanes are padding.
    padding: usize,
    /// The bodies the runs' ends span, `span.0..span.1`.
    pub(super) span: (usize, usize),
    /// The bodies any of the springs touches: `touched.0..touched.1`.
    touched: (usize, usize),
}

impl LaidOutSprings {
    /// `springs` as runs (every row of at least [`SHORTEST_RUN`] springs of one step between their
    /// ends over consecutive bodies, rows of one step at most [`LONGEST_GAP`] bodies apart joined
    /// into one run by padding lanes) and the rest. Which springs make runs, and their order,
    /// depend only on which springs there are, not on their order; the rest keep theirs.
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
            if end - start >= SHORTEST_RUN {
                // A row goes on the run before it where that has the same step and ends at most
                // `LONGEST_GAP` bodies before it, the springs missing between them padded.
                let joins = laid_out.runs.last().and_then(|run| {
                    let gap = first.a.checked_sub(run.a + run.len)? as usize;
                    (run.b as i64 - run.a as i64 == offset(first) && gap <= LONGEST_GAP).then_some(gap)
                });
                let lanes = &mut laid_out.lanes;
                match joins {
                    Some(gap) => {
                        lanes.pad(gap);
                        laid_out.padding += gap;
                        laid_out.runs.last_mut().expect("the run joined").len += gap as u32;
                    }
                    None => laid_out.runs.push(SpringRun {
                        a: first.a,
                        b: first.b,
                        first: lanes.rest_length.len() as u32,
                        len: 0,
                    }),
                }
                laid_out.runs.last_mut().expect("a run").len += (end - start) as u32;
                for &j in &by_row[start..end] {
                    in_run[j] = true;
                    lanes.push(&springs[j]);
                }
                let low = first.a.min(first.b) as usize;
                let high = first.a.max(first.b) as usize + (end - start);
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

    /// The bodies these springs touch, cut to `bodies`: every other body's force is left as it was.
    pub fn touched(&self, bodies: usize) -> std::ops::Range<usize> {
        self.touched.0.min(bodies)..self.touched.1.min(bodies)
    }

    /// How many springs this half has, in runs and left over.
    pub fn spring_count(&self) -> usize {
        self.in_runs() + self.leftovers.len()
    }

    /// How many springs are in runs.
    pub fn in_runs(&self) -> usize {
        self.runs.iter().map(|run| run.len as usize).sum::<usize>() - self.padding
    }
}

/// A system's springs laid out: in one piece, or in the two halves of a large system.
pub enum Halves<'a> {
    Whole(&'a LaidOutSprings),
    Two(&'a LaidOutSprings, &'a LaidOutSprings),
}

/// A system's springs, read as a slice of [`SpringRow`], with their layout for the loops made on
/// the first force evaluation. The rows change only through [`Springs::rows_mut`], which starts
/// the layout afresh.
#[derive(Debug, Clone, Default)]
pub struct Springs {
    rows: Vec<SpringRow>,
    /// The first half (or the whole) and the second half, if any.
    layout: OnceLock<(LaidOutSprings, Option<LaidOutSprings>)>,
}

impl Springs {
    /// The rows, to change: the layout is made afresh on the next evaluation.
    pub fn rows_mut(&mut self) -> &mut Vec<SpringRow> {
        self.layout = OnceLock::new();
        &mut self.rows
    }

    /// The springs laid out, whole or in their two halves ([`first_half_len`]).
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
    type Target = [SpringRow];

    fn deref(&self) -> &[SpringRow] {
        &self.rows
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
