//! The spring layer's own tests: the layout's runs, every CPU level bit for bit like the
//! portable one, the scratch left clean, the halves and the threads.

use bevy::math::DVec3;

use super::layout::{LaidOutSprings, SCHEDULE_WINDOW, SHORTEST_RUN, SpringRun, schedule};
use super::loops::{RunColumns, add_gathered, add_springs};
use super::*;
use crate::physics::forces::tension_only_or_two_way_coefficient;
use crate::physics::state::SpringRow;

/// The steps between the ends of the sheet's row of seven springs and of its row of eight.
const SEVEN_STEP: u32 = 5;
const EIGHT_STEP: u32 = 6;

/// An `n` x `n` sheet's structural, shear and bending springs (ends sorted, as a net is laid
/// out), each kind with its own stiffness, at rest length 0.9 of their length at `x`; a seam of
/// springs that make no run, a row of seven springs of one step (one short of a run) and a row
/// of eight of another (a run).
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
    let spring = |a: u32, b: u32, stiffness: f64, damping: f64, tension_only: bool, rest: f64| SpringRow {
        a,
        b,
        rest_length: rest * x[a as usize].distance(x[b as usize]),
        stiffness,
        damping,
        tension_only,
    };
    let mut rows = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let kinds = [(0, 1), (1, 0), (1, 1), (0, 2), (2, 0), (1, -1)];
            for (kind, (di, dj)) in kinds.into_iter().enumerate() {
                let (i2, j2) = (i + di, j as i64 + dj);
                if i2 < n && (0..n as i64).contains(&j2) {
                    let k = kind as f64;
                    rows.push(spring(
                        at(i, j),
                        at(i2, j2 as u32),
                        1000.0 + 100.0 * k,
                        1.0 + k,
                        kind == 1,
                        0.9,
                    ));
                }
            }
        }
    }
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
        rows.push(spring(a, b, 500.0, 0.5, false, 1.0));
    }
    rows.sort_by_key(|s| (s.a, s.b));
    (rows, x, v)
}

fn bits(f: &[DVec3]) -> Vec<u64> {
    f.iter().flat_map(|f| f.to_array().map(f64::to_bits)).collect()
}

/// `laid_out`'s springs added onto `start` at `kernel`'s level with fresh columns.
fn added(kernel: SpringKernel, laid_out: &LaidOutSprings, (x, v): (&[DVec3], &[DVec3]), start: &[DVec3]) -> Vec<DVec3> {
    let mut f = start.to_vec();
    add_springs(kernel, laid_out, (x, v), &mut f, &mut RunColumns::default());
    f
}

/// Asserts that `laid_out`'s springs added onto `start` at every level this CPU has give
/// `expected`, bit for bit.
fn every_level_adds(laid_out: &LaidOutSprings, state: (&[DVec3], &[DVec3]), start: &[DVec3], expected: &[DVec3]) {
    for kernel in SpringKernel::available() {
        assert_eq!(bits(&added(kernel, laid_out, state, start)), bits(expected), "{kernel}");
    }
}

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

/// `bodies` bodies (at least 9) along a curve, each with its own velocity, bodies 7 and 8 at
/// one place and body 5 moving at NaN.
fn awkward_bodies(bodies: usize) -> (Vec<DVec3>, Vec<DVec3>) {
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

/// The cases in a row, `springs` of them (no two in a run: all go through the gather loop).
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

/// Fails when a level's gather loop differs from the portable one in any bit of any case, for
/// every count against its chunks.
#[test]
fn every_level_gathers_the_awkward_springs_bit_for_bit_like_the_portable_one() {
    for springs in (0..14).chain([31, 32, 33, 70]) {
        let (rows, x, v) = awkward_system(springs);
        let laid_out = LaidOutSprings::new(&rows);
        assert!(laid_out.runs.is_empty(), "no runs: every spring gathered");
        let start: Vec<DVec3> = (0..x.len()).map(|i| DVec3::splat(0.5 - i as f64)).collect();
        let reference = added(SpringKernel::Portable, &laid_out, (&x, &v), &start);
        for kernel in SpringKernel::available() {
            let f = added(kernel, &laid_out, (&x, &v), &start);
            assert_eq!(bits(&f), bits(&reference), "{kernel}, {springs} springs");
        }
    }
}

/// The awkward cases are there, as the coefficient computes them.
#[test]
fn the_awkward_system_has_its_cases() {
    let (rows, x, v) = awkward_system(9);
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
    assert!(
        coefficient_of(2, false) > 0.0,
        "the closing cord would push without the clamp"
    );
    assert_eq!(coefficient(8).to_bits(), 0, "a slack cord parting fast: +0");
    assert!(coefficient_of(8, false) < 0.0, "without the slack rule it would pull");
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
    let mut padding = 0;
    for run in &laid_out.runs {
        assert!(run.len as usize >= SHORTEST_RUN, "{run:?}");
        for i in 0..run.len {
            let (lanes, lane) = (&laid_out.lanes, (run.first + i) as usize);
            if lanes.is_padding(lane) {
                padding += 1;
                continue;
            }
            let (a, b) = (run.a + i, run.b + i);
            let row = rows
                .iter()
                .find(|s| (s.a, s.b) == (a, b))
                .expect("a spring of the sheet");
            assert_eq!(
                (
                    lanes.rest_length[lane],
                    lanes.stiffness[lane],
                    lanes.damping[lane],
                    lanes.tension_only[lane] != 0.0
                ),
                (row.rest_length, row.stiffness, row.damping, row.tension_only),
                "spring {a}-{b}'s parameters"
            );
            every.push((a, b, row.stiffness.to_bits()));
        }
    }
    let step_one: Vec<&SpringRun> = laid_out.runs.iter().filter(|r| r.b == r.a + 1).collect();
    assert_eq!(step_one.len(), 1, "the rows of one step, a body apart, are one run");
    let padding_of = |run: &SpringRun| {
        (run.first..run.first + run.len)
            .filter(|&l| laid_out.lanes.is_padding(l as usize))
            .count()
    };
    assert_eq!(
        (step_one[0].len, padding_of(step_one[0])),
        (12 * 12 - 1, 12 - 1),
        "twelve rows of eleven and a padding lane between each two"
    );
    assert!(padding > padding_of(step_one[0]), "the other kinds' rows joined too");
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

/// Fails when a run's force goes to the wrong end or with the wrong sign, or when a level's runs
/// differ from the portable one's in any bit.
#[test]
fn runs_give_the_springs_forces_and_every_level_the_same_bits() {
    let (rows, x, v) = sheet(12);
    let start: Vec<DVec3> = (0..x.len()).map(|i| DVec3::new(0.5, -1.0, 0.25 * i as f64)).collect();
    let mut one_by_one = start.clone();
    add_gathered(&rows, &x, &v, &mut one_by_one);
    let laid_out = LaidOutSprings::new(&rows);
    let portable = added(SpringKernel::Portable, &laid_out, (&x, &v), &start);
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
    every_level_adds(&laid_out, (&x, &v), &start, &portable);
}

/// `laid_out`'s springs added onto `start` one at a time in the order the layout documents: each
/// run's springs into a sum of the forces on their `a` ends and one of those on their `b` ends,
/// both from +0.0, run after run (padding lanes left out); then `a - b` onto each body; then the
/// leftovers in their order.
fn in_the_layouts_order(laid_out: &LaidOutSprings, (x, v): (&[DVec3], &[DVec3]), start: &[DVec3]) -> Vec<DVec3> {
    let (mut on_a, mut on_b) = (vec![DVec3::ZERO; x.len()], vec![DVec3::ZERO; x.len()]);
    let lanes = &laid_out.lanes;
    for run in &laid_out.runs {
        for i in 0..run.len {
            let lane = (run.first + i) as usize;
            if lanes.is_padding(lane) {
                continue;
            }
            let (a, b) = ((run.a + i) as usize, (run.b + i) as usize);
            let d = x[a] - x[b];
            let c = tension_only_or_two_way_coefficient(
                lanes.tension_only[lane] != 0.0,
                d.length_squared(),
                (v[a] - v[b]).dot(d),
                lanes.rest_length[lane],
                lanes.stiffness[lane],
                lanes.damping[lane],
            );
            on_a[a] += d * c;
            on_b[b] += d * c;
        }
    }
    let mut f: Vec<DVec3> = start
        .iter()
        .zip(on_a.iter().zip(&on_b))
        .map(|(f, (a, b))| *f + (*a - *b))
        .collect();
    add_gathered(&laid_out.leftovers, x, v, &mut f);
    f
}

/// The sheet's runs, rows of one step joined across the missing springs between them by padding
/// lanes, with a body in such a gap moving at NaN: every level sums them bit for bit as one
/// spring at a time in the layout's order does, leaving the padding out.
///
/// Fails when a padding lane adds anything (a NaN from the body moving at NaN, which no spring
/// joins to the body before it) or when a level sums in another order.
#[test]
fn runs_sum_in_the_layouts_order_and_their_padding_adds_nothing() {
    let n = 12;
    let (rows, x, mut v) = sheet(n);
    // Bodies n - 1 and n (the end of the first row and the start of the second) share no spring:
    // the padding lane between the first two rows of one step joins them.
    assert!(
        !rows.iter().any(|s| (s.a, s.b) == (n - 1, n)),
        "no spring {}-{n}",
        n - 1
    );
    v[n as usize] = DVec3::new(f64::NAN, 0.0, 0.0);
    let laid_out = LaidOutSprings::new(&rows);
    let start: Vec<DVec3> = (0..x.len()).map(|i| DVec3::new(0.5, -1.0, 0.25 * i as f64)).collect();
    let reference = in_the_layouts_order(&laid_out, (&x, &v), &start);
    assert!(
        reference[n as usize].is_nan() && !reference[n as usize - 1].is_nan(),
        "the NaN reaches the springs of body {n} only"
    );
    every_level_adds(&laid_out, (&x, &v), &start, &reference);
}

/// A chain of 20 springs (one run, longer than a vector's lanes and not a multiple of them)
/// through every awkward case of a spring, and four bodies past its end, one moving at NaN.
///
/// Fails when a level differs from the portable one in any bit, or when the run reaches past
/// its end (the NaN would reach the bodies past the chain).
#[test]
fn a_runs_awkward_springs_agree_bit_for_bit_and_its_empty_lanes_add_nothing() {
    let (links, bodies) = (20, 25);
    let (x, mut v) = awkward_bodies(bodies);
    v[2] = v[3] - (x[2] - x[3]) * 50.0; // a taut cord closing fast
    v[22] = DVec3::new(f64::NAN, 0.0, 0.0);
    let rows: Vec<SpringRow> = (0..links)
        .map(|i| SpringRow {
            a: i as u32,
            b: i as u32 + 1,
            rest_length: x[i].distance(x[i + 1]) * [1.0, 1.5, 0.999, 0.5][i % 4],
            stiffness: 100.0 + 7.0 * i as f64,
            damping: [1.0, 1e5, 2.0][i % 3],
            tension_only: i % 3 != 1,
        })
        .collect();
    let laid_out = LaidOutSprings::new(&rows);
    assert_eq!(laid_out.runs.len(), 1, "one run");
    assert_eq!(laid_out.runs[0].len, 20);
    let start: Vec<DVec3> = (0..bodies).map(|i| DVec3::splat(0.5 - i as f64)).collect();
    let reference = added(SpringKernel::Portable, &laid_out, (&x, &v), &start);
    assert!(
        reference[4].is_nan() && !reference[12].is_nan(),
        "the NaN reaches its springs' ends only"
    );
    for i in links + 1..bodies {
        assert_eq!(bits(&reference[i..=i]), bits(&start[i..=i]), "body {i}, past the chain");
    }
    every_level_adds(&laid_out, (&x, &v), &start, &reference);
}

/// A sum cut short by a panic after some runs have added their forces into the columns (a run
/// whose parameters lie past the layout's), then whole sums with the same columns: each gives
/// the forces of a sum from scratch, and leaves every force column at +0.0.
///
/// Fails when a sum does not mark the columns before it adds into them, when a marked sum does
/// not zero them first, or when the read-out does not zero what it read.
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
    let expected = added(SpringKernel::Portable, &laid_out, (&x, &v), &start);
    for kernel in SpringKernel::available() {
        let mut columns = RunColumns::default();
        let mut f = start.clone();
        let sum = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            add_springs(kernel, &cut_short, (&x, &v), &mut f, &mut columns);
        }));
        assert!(sum.is_err(), "{kernel}: the run past the parameters panics");
        assert!(
            !columns.forces_are_zero(),
            "{kernel}: the runs before it left forces in the columns"
        );
        for round in 0..2 {
            let mut f = start.clone();
            add_springs(kernel, &laid_out, (&x, &v), &mut f, &mut columns);
            assert_eq!(bits(&f), bits(&expected), "{kernel}, sum {round} after one cut short");
            assert!(
                columns.forces_are_zero(),
                "{kernel}: sum {round} leaves the force columns at +0.0"
            );
        }
    }
}

/// A system of `SPLIT_SPRINGS_AT` springs or more in its two halves, summed by `add_forces` with
/// the scratch of earlier sums of another state (its second half's buffer full of other forces)
/// on one thread and on two, at every level: the same bits as a fresh scratch's, and, within
/// round-off, the springs summed one by one.
///
/// Fails when the second half's buffer keeps anything where its springs reach, when the halves'
/// sum depends on the thread or the level, or when a half is left out.
#[test]
fn a_large_systems_halves_give_the_same_bits_on_any_thread_at_any_level_whatever_the_scratch_held() {
    let (rows, x, v) = sheet(20);
    assert!(rows.len() >= SPLIT_SPRINGS_AT, "{} springs: two halves", rows.len());
    let springs = Springs::from(rows.clone());
    assert!(matches!(springs.laid_out(), Halves::Two(..)));
    let start: Vec<DVec3> = (0..x.len()).map(|i| DVec3::new(0.5, -1.0, 0.25 * i as f64)).collect();
    let sum = |kernel, threads, scratch: &mut SpringScratch, v: &[DVec3]| {
        let mut f = vec![DVec3::NAN; x.len()];
        let others = |f: &mut [DVec3]| f.copy_from_slice(&start);
        springs.add_forces(kernel, threads, (&x, v), (&mut f, others), scratch);
        f
    };
    let fresh = sum(SpringKernel::Portable, Threads::One, &mut SpringScratch::default(), &v);
    let mut one_by_one = start.clone();
    add_gathered(&rows, &x, &v, &mut one_by_one);
    let scale = one_by_one.iter().map(|f| f.length()).fold(0.0, f64::max);
    let apart = fresh
        .iter()
        .zip(&one_by_one)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    assert!(
        scale > 1.0 && apart < 1e-12 * scale,
        "{apart} N apart (scale {scale} N)"
    );
    let other_v: Vec<DVec3> = v.iter().map(|v| *v * -3.0 + DVec3::X).collect();
    for kernel in SpringKernel::available() {
        for threads in [Threads::One, Threads::Two] {
            let mut scratch = SpringScratch::default();
            sum(kernel, threads, &mut scratch, &other_v);
            for round in 0..2 {
                let f = sum(kernel, threads, &mut scratch, &v);
                assert_eq!(bits(&f), bits(&fresh), "{kernel}, {threads:?}, round {round}");
            }
        }
    }
}

/// Fails when a change to the rows keeps a layout made before it.
#[test]
fn changing_the_rows_lays_them_out_again() {
    let (rows, _, _) = sheet(12);
    let mut springs: Springs = rows.iter().copied().take(100).collect();
    let whole = |springs: &Springs| match springs.laid_out() {
        Halves::Whole(whole) => whole.clone(),
        Halves::Two(..) => panic!("a small sheet is laid out whole"),
    };
    assert_eq!(whole(&springs).spring_count(), 100);
    springs.rows_mut().push(rows[100]);
    assert_eq!(whole(&springs).spring_count(), 101, "the layout of the longer rows");
    springs.rows_mut().iter_mut().for_each(|s| s.stiffness = 7.0);
    let laid_out = whole(&springs);
    assert!(
        laid_out.lanes.stiffness.iter().all(|&k| k == 7.0),
        "the runs' new stiffness"
    );
    assert!(
        laid_out.leftovers.iter().all(|s| s.stiffness == 7.0),
        "the leftovers' new stiffness"
    );
}

/// With `Threads::Two` the two halves run side by side on two threads at least once in 200 joins
/// (where the process may use a second CPU: a test beside this one may keep the other busy for
/// a while), each exactly once, whether the joins are made from this thread or inside
/// `Threads::scope`; with `Threads::One` both on the caller, in order. The first half waits (up
/// to 2 ms) for the second to start, so that another thread can take it.
#[test]
fn two_threads_run_the_halves_side_by_side_and_one_runs_them_here_in_order() {
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    for threads in [Threads::One, Threads::Two] {
        for in_scope in [false, true] {
            let side_by_side = if in_scope {
                threads.scope(|| joins_side_by_side(threads))
            } else {
                joins_side_by_side(threads)
            };
            if threads == Threads::One {
                assert_eq!(side_by_side, 0, "one thread");
            } else if cpus > 1 {
                assert!(
                    side_by_side > 0,
                    "two threads (in their scope: {in_scope}): side by side"
                );
            }
        }
    }
}

/// How many of 200 joins on `threads` ran their halves on two threads, each checked to run once
/// (and with one thread, on this one, in order).
fn joins_side_by_side(threads: Threads) -> usize {
    use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
    let here = std::thread::current().id();
    {
        let mut side_by_side = 0;
        for _ in 0..200 {
            let (started, order) = (AtomicBool::new(false), AtomicU32::new(0));
            let (ran_here, a_first) = (AtomicU32::new(0), AtomicBool::new(false));
            let on_this_thread = || u32::from(std::thread::current().id() == here);
            let two = threads.join(
                || {
                    let since = std::time::Instant::now();
                    while threads == Threads::Two
                        && !started.load(Ordering::SeqCst)
                        && since.elapsed() < std::time::Duration::from_millis(2)
                    {
                        std::hint::spin_loop();
                    }
                    a_first.store(order.fetch_add(1, Ordering::SeqCst) == 0, Ordering::SeqCst);
                    ran_here.fetch_add(on_this_thread(), Ordering::SeqCst);
                },
                || {
                    started.store(true, Ordering::SeqCst);
                    order.fetch_add(1, Ordering::SeqCst);
                    ran_here.fetch_add(on_this_thread(), Ordering::SeqCst);
                },
            );
            assert_eq!(order.load(Ordering::SeqCst), 2, "each half once");
            if threads == Threads::One {
                assert!(
                    !two && ran_here.load(Ordering::SeqCst) == 2 && a_first.load(Ordering::SeqCst),
                    "one thread: both here, in order"
                );
            }
            side_by_side += usize::from(two);
        }
        side_by_side
    }
}

/// Each call updates every body once, in two halves cut at the middle with two threads, in one
/// piece with one.
#[test]
fn body_halves_update_every_body_once() {
    let n = 1001;
    let (mut counts, mut indices) = (vec![DVec3::ZERO; n], vec![DVec3::ZERO; n]);
    for (round, threads) in [Threads::One, Threads::Two, Threads::Two].into_iter().enumerate() {
        let ranges = std::sync::Mutex::new(Vec::new());
        threads.in_body_halves([&mut counts, &mut indices], |bodies, [counts, indices]| {
            ranges.lock().unwrap().push(bodies.clone());
            for (j, i) in bodies.enumerate() {
                counts[j].x += 1.0;
                indices[j] = DVec3::splat(i as f64);
            }
        });
        let mut ranges = ranges.into_inner().unwrap();
        ranges.sort_by_key(|r| r.start);
        let cuts = if threads == Threads::One {
            vec![0, n]
        } else {
            vec![0, n / 2, n]
        };
        let expected: Vec<_> = cuts.windows(2).map(|cut| cut[0]..cut[1]).collect();
        assert_eq!(ranges, expected);
        let calls = (round + 1) as f64;
        assert!(
            counts.iter().all(|c| c.x == calls) && indices.iter().enumerate().all(|(i, at)| at.x == i as f64),
            "every body updated once a call, as itself"
        );
    }
}

/// A 12 x 12 sheet's structural, shear and bending springs sorted by their ends.
fn sheet_springs(n: u32) -> Vec<(u32, u32)> {
    let mut ends: Vec<(u32, u32)> = sheet(n).0.iter().map(|s| (s.a, s.b)).collect();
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

/// Fails when the schedule changes the order of a body's springs (the sums would change in their
/// last bits), drops or repeats one, or leaves them crowded.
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
fn level_names_parse_and_a_missing_one_says_what_the_cpu_has() {
    assert_eq!("portable".parse::<SpringKernel>(), Ok(SpringKernel::Portable));
    let unknown = "avx".parse::<SpringKernel>().unwrap_err();
    assert!(unknown.contains("`avx`") && unknown.contains("avx2"), "{unknown}");
    for kernel in SpringKernel::ALL {
        let parsed = kernel.name().parse::<SpringKernel>();
        assert_eq!(parsed.is_ok(), kernel.is_available(), "{kernel}: {parsed:?}");
    }
    let widest = *SpringKernel::available().last().expect("the portable one at least");
    assert_eq!(SpringKernel::fastest(), widest, "the widest level by default");
}
