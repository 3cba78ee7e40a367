//! The game's rules in a minimal app (no window): the make rule, 2 or 3 points by spot, the ball
//! cap, and headless shots through the same physics and scoring.

use bevy::math::DVec3;
use bevy::prelude::*;
use swish::game::flight::Flight;
use swish::game::scoring::{RimCrossing, rim_crossing};
use swish::game::shooting::ShotNoise;
use swish::game::shots::Shooting;
use swish::game::spots::{SPOTS, Spot, THREE_POINT_DISTANCE};
use swish::game::{self, Basket, GamePlugin, Score, ShotCall, ShotCalled, shots};
use swish::headless::HeadlessSim;

use crate::common::aimed_throw;
use swish::physics::Ball;
use swish::physics::contacts::Touches;
use swish::scene::builtin::{self, court};

/// The hoop with no ball, and the game's rules.
fn game() -> HeadlessSim {
    let mut scene = builtin::hoop();
    scene.balls.clear();
    HeadlessSim::new_with(&scene, |app| {
        app.add_plugins(GamePlugin);
    })
}

fn throw_and_wait(sim: &mut HeadlessSim, release: DVec3, velocity: DVec3, seconds: f64) -> Entity {
    let ball = game::throw_ball(sim.world_mut(), release, velocity);
    // In fixed ticks of 16 steps, as the game runs at 64 Hz with dt = 1 ms: scoring looks once a tick.
    for _ in 0..(seconds * 1000.0 / 16.0) as u64 {
        sim.run_steps(16);
    }
    ball
}

fn score(sim: &HeadlessSim) -> Score {
    sim.world().resource::<Score>().clone()
}

#[test]
fn the_crossing_rule() {
    let basket = Basket::default();
    let c = basket.center;
    let above = c + DVec3::new(0.05, 0.1, 0.0);
    let below = c + DVec3::new(0.05, -0.1, 0.0);
    assert_eq!(rim_crossing(above, below, &basket), RimCrossing::DownwardInside);
    assert_eq!(rim_crossing(below, above, &basket), RimCrossing::UpwardInside);
    let outside = DVec3::new(0.3, 0.0, 0.0);
    assert_eq!(
        rim_crossing(above + outside, below + outside, &basket),
        RimCrossing::None
    );
    assert_eq!(rim_crossing(above, above + DVec3::Y, &basket), RimCrossing::None);
}

#[test]
fn a_ball_dropped_through_the_hoop_counts_once() {
    let mut sim = game();
    let ball = throw_and_wait(
        &mut sim,
        court::rim_center() + DVec3::new(0.0, 1.0, 0.0),
        DVec3::ZERO,
        4.0,
    );
    let s = score(&sim);
    assert_eq!((s.made, s.attempts, s.points), (1, 1, 2), "{s:?}");
    assert_eq!((s.swishes, s.streak), (1, 1));
    assert!(
        sim.world().get::<Touches>(ball).unwrap().has(Touches::FLOOR),
        "it went on down to the floor"
    );
}

#[test]
fn a_ball_off_the_front_rim_counts_nothing() {
    let mut sim = game();
    let release = Spot::named("free-throw").unwrap().release_point();
    let front_rim = court::rim_center() + DVec3::new(0.0, 0.0, court::RIM_INNER_RADIUS + court::ROD_RADIUS);
    let velocity = aimed_throw(&sim, release, front_rim, 45.0);
    let ball = throw_and_wait(&mut sim, release, velocity, 4.0);
    let touches = *sim.world().get::<Touches>(ball).unwrap();
    assert!(touches.has(Touches::RIM), "the short shot hit the rim: {touches:?}");
    let s = score(&sim);
    assert_eq!((s.made, s.attempts, s.points, s.streak), (0, 1, 0, 0), "{s:?}");
}

#[test]
fn a_ball_coming_up_through_the_rim_from_below_counts_nothing() {
    // A bare rim (a playground hoop with its net gone), so the ball can go up through it and
    // fall back down through it.
    let mut scene = builtin::hoop();
    scene.balls.clear();
    scene.particles.clear();
    scene.hoop_nets.clear();
    scene.springs.clear();
    let mut sim = HeadlessSim::new_with(&scene, |app| {
        app.add_plugins(GamePlugin);
    });
    let under = court::rim_center() - DVec3::new(0.0, 1.2, 0.0);
    let ball = throw_and_wait(&mut sim, under, DVec3::new(0.0, 7.0, 0.0), 4.0);
    let shot = *sim.world().get::<game::Shot>(ball).unwrap();
    assert!(shot.entered_from_below, "the ball went up through the rim");
    let s = score(&sim);
    assert_eq!(
        (s.made, s.points),
        (0, 0),
        "up through the rim and back down is no basket: {s:?}"
    );
}

#[test]
fn spots_stand_where_they_say_and_score_two_or_three() {
    let basket = court::rim_center();
    for spot in SPOTS {
        let floor = spot.floor_position();
        let distance = DVec3::new(floor.x - basket.x, 0.0, floor.z - basket.z).length();
        assert!((distance - spot.distance).abs() < 1e-12, "{}", spot.name);
        let expected = if spot.distance > THREE_POINT_DISTANCE { 3 } else { 2 };
        assert_eq!(spot.points(), expected, "{}", spot.name);
        assert!(floor.z > 0.0, "{} is on the court, in front of the board", spot.name);
    }
    let points: Vec<u32> = SPOTS.iter().map(|s| s.points()).collect();
    assert_eq!(
        points,
        vec![2, 2, 2, 3, 3],
        "free throw and wings are 2, top of the key and the corner 3"
    );
}

#[test]
fn throwing_past_the_cap_removes_the_oldest_ball() {
    let mut sim = game();
    let first = game::throw_ball(sim.world_mut(), DVec3::new(3.0, 1.0, 3.0), DVec3::ZERO);
    for i in 0..11 {
        game::throw_ball(
            sim.world_mut(),
            DVec3::new(-3.0 + 0.3 * i as f64, 1.0, 3.0),
            DVec3::ZERO,
        );
    }
    sim.run_steps(1);
    let world = sim.world_mut();
    let balls = world.query_filtered::<Entity, With<Ball>>().iter(world).count();
    assert_eq!(balls, 10, "at most 10 balls in play");
    assert!(world.get_entity(first).is_err(), "the oldest ball went first");
    assert_eq!(world.resource::<Score>().attempts, 12);
    assert_eq!(sim.solver().model.ball_radius.len(), 10, "and left the solver");
}

/// With no scatter, the headless shooter's throws go in from every spot, with and without
/// backspin: the aim is solved in the hoop's air (drag, and lift from the spin), so no spot's
/// throw comes up short or long.
///
/// Fails with the aim solved in a vacuum (short from every spot), or with the lift left out of
/// the aim (long with backspin).
#[test]
fn headless_shots_with_no_noise_all_go_in_from_every_spot_with_and_without_spin() {
    for spot in SPOTS {
        for spin in [0.0, 3.0] {
            let shooting = Shooting {
                spin,
                ..Shooting::with_noise(ShotNoise::NONE)
            };
            let report = shots::run_shots(&builtin::hoop(), spot, 2, 1, shooting);
            assert_eq!(
                (report.made, report.misses),
                (2, 0),
                "{} at {spin} rev/s: {report:?}",
                spot.name
            );
            assert_eq!(report.points, 2 * spot.points());
        }
    }
}

#[test]
fn headless_shots_repeat_with_the_same_seed_and_differ_with_another() {
    let run = |seed: u64| {
        shots::run_shots(
            &builtin::hoop(),
            SPOTS[3],
            12,
            seed,
            Shooting::with_noise(ShotNoise::even(1.0, 2.0)),
        )
    };
    let (a, b) = (run(7), run(7));
    assert_eq!(a, b);
    // Another seed throws other shots: the same count, other outcomes.
    let other = run(8);
    assert_ne!(
        (other.made, other.swishes, other.rim_hits, other.backboard_hits),
        (a.made, a.swishes, a.rim_hits, a.backboard_hits),
        "seeds 7 and 8 threw the same shots"
    );
    assert!(
        a.misses > 0 && a.made > 0,
        "noise of 1 degree and 2% makes some and misses some: {a:?}"
    );
    assert_eq!(a.points, 3 * a.made, "from the top of the key every make is a three");
    assert_eq!(a.made + a.misses, 12);
}

#[test]
fn a_soak_of_shots_keeps_every_invariant() {
    // The short version of `swish simulate --scene hoop --shots 10000 --seed 1`.
    let noise = ShotNoise::even(2.0, 4.0);
    let report = shots::run_shots(&builtin::hoop(), SPOTS[0], 100, 1, Shooting::with_noise(noise));
    let c = &report.checks;
    assert!(c.all_held, "{report:?}");
    assert_eq!(
        (
            c.non_finite_states,
            c.balls_below_floor,
            c.balls_inside_backboard,
            c.makes_miscounted
        ),
        (0, 0, 0, 0)
    );
    assert!(
        c.max_cord_stretch > 1.0 && c.max_cord_stretch <= shots::MAX_CORD_STRETCH,
        "{}",
        c.max_cord_stretch
    );
    assert!(
        report.rim_hits > 0 && report.backboard_hits > 0 && report.misses > 0,
        "the scatter tried the rim, the board and misses: {report:?}"
    );
}

/// The soak's invariants checked by the test itself after every step, not by the production
/// checker's counters: every value finite, no ball more than a centimetre into the floor or the
/// backboard, no knot below the floor, and each shot made exactly when the test saw its ball
/// come down through the ring from above and get a ball's radius below it while live (not on the
/// floor, and not yet called: a ball lodged on the rim is dead).
///
/// Fails with the floor's or the board's contact off, or with a make counted other than when
/// the ball went through the ring (at the plane, or after the floor).
#[test]
fn a_soak_of_shots_holds_every_invariant_at_every_step() {
    use swish::game::shooting::ShotRng;
    use swish::physics::contacts::SurfacePart;
    let mut scene = builtin::hoop();
    scene.balls.clear();
    let board = scene
        .obstacles
        .iter()
        .find(|o| o.obstacle.part == SurfacePart::Backboard)
        .expect("the hoop has a board")
        .obstacle
        .shape;
    let mut sim = HeadlessSim::new_with(&scene, |app| {
        app.add_plugins(GamePlugin);
    });
    sim.settings_mut().sleeping = true;
    let flight = Flight::basketball(sim.world().resource::<swish::physics::PhysicsSettings>());
    let basket = *sim.world().resource::<Basket>();
    let shooting = Shooting::with_noise(ShotNoise::even(2.0, 4.0));
    let release = SPOTS[0].floor_position() + DVec3::Y * shooting.release_height;
    let aimed = shooting.aim(&flight, release, basket.center).expect("an aim");
    let mut rng = ShotRng::new(1);
    let (radius, sink) = (court::BALL_RADIUS, 0.01);
    let (mut made, mut missed) = (0, 0);
    for shot_number in 0..40 {
        let ball = game::throw_ball(sim.world_mut(), release, shooting.noise.perturb(aimed, &mut rng));
        let (mut previous, mut entered_from_above, mut seen_through, mut live) = (release, false, false, true);
        for _ in 0..2500 {
            sim.run_steps(1);
            let solver = sim.solver();
            assert!(
                solver.position.iter().chain(&solver.velocity).all(|v| v.is_finite()),
                "shot {shot_number}: a non-finite state"
            );
            assert!(
                solver.position[..solver.model.particle_count]
                    .iter()
                    .all(|p| p.y > -sink),
                "shot {shot_number}: a knot through the floor"
            );
            let at = sim.world().get::<swish::physics::Position>(ball).unwrap().0;
            assert!(
                at.y >= radius - sink,
                "shot {shot_number}: the ball into the floor at {at}"
            );
            assert!(
                board.penetration(at, radius - sink).is_none(),
                "shot {shot_number}: the ball into the board at {at}"
            );
            let inside = DVec3::new(at.x - basket.center.x, 0.0, at.z - basket.center.z).length() < basket.inner_radius;
            let on_the_floor = sim.world().get::<Touches>(ball).unwrap().has(Touches::FLOOR);
            if previous.y > basket.center.y && at.y <= basket.center.y && inside {
                entered_from_above = true;
            }
            if previous.y <= basket.center.y && at.y > basket.center.y {
                entered_from_above = false;
            }
            // Live: not yet called (a ball that touched the floor or lodged on the rim is dead).
            if entered_from_above && inside && at.y <= basket.center.y - radius && !on_the_floor && live {
                seen_through = true;
            }
            live = !sim.world().get::<game::Shot>(ball).unwrap().resolved || seen_through;
            previous = at;
            if on_the_floor && sim.world().get::<game::Shot>(ball).unwrap().resolved {
                break;
            }
        }
        let shot = *sim.world().get::<game::Shot>(ball).unwrap();
        assert_eq!(
            shot.made,
            seen_through,
            "shot {shot_number}: made as the test saw it go through: {shot:?} {:?}",
            sim.world().get::<Touches>(ball)
        );
        made += u32::from(shot.made);
        missed += u32::from(!shot.made);
        sim.world_mut().despawn(ball);
    }
    assert_eq!(score(&sim).made, made, "each make counted once");
    assert!(
        made > 0 && missed > 0,
        "the scatter makes some and misses some: {made} made, {missed} missed"
    );
}

/// The hoop with the resolution study's net (30 x 20 at 0.25 ms) plays the same game: free
/// throws with no noise all go in, and scattered shots keep every invariant.
#[test]
fn the_fine_hoop_plays_the_same_game() {
    let scene = swish::scene::built_in("hoop-fine").expect("built in");
    assert_eq!(scene.particles.len(), 21 * 30);
    let report = shots::run_shots(&scene, SPOTS[0], 4, 1, Shooting::with_noise(ShotNoise::NONE));
    assert_eq!((report.made, report.misses), (4, 0), "{report:?}");
    let noise = ShotNoise::even(2.0, 4.0);
    let report = shots::run_shots(&scene, SPOTS[0], 12, 1, Shooting::with_noise(noise));
    let c = &report.checks;
    assert!(c.all_held, "{report:?}");
    assert!(
        c.max_cord_stretch > 1.0 && c.max_cord_stretch <= shots::MAX_CORD_STRETCH,
        "{}",
        c.max_cord_stretch
    );
    assert!(report.made > 0 && report.rim_hits > 0, "{report:?}");
}

/// The calls of the shots, as the scoring sends them.
#[derive(Resource, Default)]
struct Calls(Vec<ShotCalled>);

fn collect_calls(mut called: MessageReader<ShotCalled>, mut calls: ResMut<Calls>) {
    calls.0.extend(called.read().copied());
}

/// The hoop with no ball and the game's rules, keeping every shot's call in `Calls`.
fn game_calling_shots() -> HeadlessSim {
    let mut scene = builtin::hoop();
    scene.balls.clear();
    HeadlessSim::new_with(&scene, |app| {
        app.add_plugins(GamePlugin)
            .init_resource::<Calls>()
            .add_systems(FixedUpdate, collect_calls.after(swish::game::scoring::score_shots));
    })
}

/// Every shot is called once, from its contacts and its path: clean in is a swish, a throw that
/// falls short and touches nothing an airball short, one wide of the rim left or right, one past
/// it off the board long (aimed 0.9 m past the rim's centre and thrown 4% harder: aimed there at
/// the arc's speed, the backspin drops it off the board into the basket, a bank).
///
/// Fails when the direction is taken from the wrong axis (left for short), when the airball
/// ignores the contacts, or when a shot is called twice or never.
#[test]
fn every_shot_is_called_once_from_its_contacts_and_its_path() {
    let mut sim = game_calling_shots();
    let release = SPOTS[0].release_point();
    let rim = court::rim_center();
    let cases = [
        (DVec3::ZERO, 1.0, ShotCall::Swish, false),
        (DVec3::ZERO, 0.8, ShotCall::Short, true),
        (DVec3::new(-0.7, 0.0, 0.0), 1.0, ShotCall::Left, true),
        (DVec3::new(0.7, 0.0, 0.0), 1.0, ShotCall::Right, true),
        (DVec3::new(0.0, 0.0, -0.9), 1.04, ShotCall::Long, false),
    ];
    for (i, (offset, scale, call, airball)) in cases.into_iter().enumerate() {
        let velocity = aimed_throw(&sim, release, rim + offset, 45.0) * scale;
        let ball = throw_and_wait(&mut sim, release, velocity, 4.0);
        let calls = &sim.world().resource::<Calls>().0;
        assert_eq!(calls.len(), i + 1, "shot {i} is called once: {calls:?}");
        let called = calls[i];
        assert_eq!(called.ball, ball);
        assert_eq!(
            (called.call, called.airball),
            (call, airball),
            "shot {i} at {offset} x {scale}"
        );
        assert_eq!(called.points, if call.made() { 2 } else { 0 });
        sim.world_mut().despawn(ball);
    }
}

#[test]
fn a_make_off_the_board_is_a_bank_and_off_the_rim_is_off_the_rim() {
    let basket = Basket::default();
    let mut shot = swish::game::Shot::new(3, SPOTS[4].release_point());
    shot.made = true;
    let call = |touches: u8| swish::game::scoring::call_shot(&shot, Touches(touches), &basket);
    assert_eq!(call(0), (ShotCall::Swish, false));
    assert_eq!(call(Touches::RIM | Touches::NET), (ShotCall::OffTheRimAndIn, false));
    assert_eq!(call(Touches::BACKBOARD | Touches::RIM), (ShotCall::Bank, false));
    let three = ShotCalled {
        thrower: game::Thrower::Player,
        ball: Entity::PLACEHOLDER,
        call: ShotCall::Swish,
        airball: false,
        points: 3,
        numbers: swish::game::ShotNumbers::default(),
    };
    assert_eq!(swish::play::hud::call_out(&three), "SWISH!  3 POINTS");
    let airball = ShotCalled {
        call: ShotCall::Left,
        airball: true,
        points: 0,
        ..three
    };
    assert_eq!(swish::play::hud::call_out(&airball), "AIRBALL, LEFT");
    let cpu = |call| ShotCalled {
        thrower: game::Thrower::Cpu,
        call,
        ..three
    };
    assert_eq!(
        swish::play::hud::call_out(&cpu(ShotCall::Bank)),
        "CPU: BANK!",
        "the CPU scores no points"
    );
    assert_eq!(swish::play::hud::call_out(&cpu(ShotCall::Short)), "CPU: SHORT");
}

/// The aiming assist's band, from every spot with the shooter looking at the rim: the powers in
/// its middle and near its edges, thrown through the physics (rim, board and net), are swishes;
/// a little below and a little above it the ball touches the rim or misses.
///
/// Fails when the band's trace leaves out the ball's radius or the rim's rod (a band too wide),
/// or traces another arc than the throw's.
#[test]
fn the_assist_band_holds_the_powers_that_swish_through_the_physics() {
    use swish::game::shooting::clean_powers;
    use swish::play::controls::Shooter;
    let mut sim = game_calling_shots();
    let rim = court::rim_center();
    let flight = Flight::basketball(sim.world().resource::<swish::physics::PhysicsSettings>());
    assert!(flight.air.is_some(), "the hoop has air");
    let spin = sim.world().resource::<game::ReleaseSpin>().rad_per_s();
    assert!(spin > 0.0, "and the throws have backspin");
    for spot in SPOTS {
        let shooter = Shooter::at(spot.floor_position(), rim);
        let (low, high) = clean_powers(
            &flight,
            shooter.release_point(),
            |power| shooter.throw_at(power),
            spin,
            rim,
            court::RIM_INNER_RADIUS + court::ROD_RADIUS,
            court::ROD_RADIUS,
        )
        .unwrap_or_else(|| panic!("some power drops in from the {}", spot.name));
        assert!(
            high > low && high - low < 0.05,
            "{}: a narrow band {low}..{high}",
            spot.name
        );
        // `cargo test game_rules::the_assist -- --nocapture` prints each band (docs/game.md).
        eprintln!(
            "{}: powers {low:.4} to {high:.4}, {:.1}% of the meter, {:.0} ms of charge",
            spot.name,
            100.0 * (high - low),
            1000.0 * (high - low) * swish::play::controls::FULL_CHARGE_SECONDS
        );
        let inside = 0.15 * (high - low);
        for (power, clean) in [
            ((low + high) / 2.0, true),
            (low + inside, true),
            (high - inside, true),
            (low - 0.01, false),
            (high + 0.01, false),
        ] {
            let ball = throw_and_wait(&mut sim, shooter.release_point(), shooter.throw_at(power), 4.0);
            let called = *sim.world().resource::<Calls>().0.last().unwrap();
            assert_eq!(called.ball, ball);
            assert_eq!(
                called.call == ShotCall::Swish,
                clean,
                "{} at power {power:.4} (band {low:.4}..{high:.4}): {:?}",
                spot.name,
                called
            );
            sim.world_mut().despawn(ball);
        }
    }
}

/// A ball set down in the gap between the back of the rim and the backboard (15 cm, narrower
/// than the ball) stays there, held by the rim's rod and the board; the shot is called a miss,
/// "stuck on the rim", once the ball has been still for `LODGED_SECONDS`, and the streak ends.
///
/// Fails without the lodged rule (the shot is never called: the ball never reaches the floor).
#[test]
fn a_ball_lodged_between_the_rim_and_the_board_is_a_miss() {
    let mut sim = game_calling_shots();
    sim.world_mut().resource_mut::<Score>().streak = 3;
    let rim = court::rim_center();
    let wedge = DVec3::new(0.0, rim.y + 0.15, court::BALL_RADIUS + 0.001);
    let ball = throw_and_wait(&mut sim, wedge, DVec3::ZERO, 3.0);
    let at = sim.world().get::<swish::physics::Position>(ball).unwrap().0;
    assert!(at.y > rim.y, "the ball stays lodged above the rim: {at}");
    let calls = &sim.world().resource::<Calls>().0;
    assert_eq!(calls.len(), 1, "{calls:?}");
    assert_eq!(
        (calls[0].ball, calls[0].call, calls[0].points),
        (ball, ShotCall::Lodged, 0)
    );
    assert_eq!(score(&sim).streak, 0);
}

/// The free-throw study's shooter (`lab::free_throw`): with no scatter, every launch angle's
/// solved speed and every aim point inside the rim makes the shot, with and without backspin;
/// aimed 20 cm past the centre it strikes the back of the rim, where the centre's throw swishes;
/// with its scatter, the points are the same shots seed by seed, so the study repeats exactly.
///
/// Fails with the launch angle's speed solved in a vacuum, or the aim offset ignored.
#[test]
fn the_free_throw_studys_shots_without_scatter_all_go_in() {
    use swish::lab::free_throw::{FreeThrowConfig, study};
    let exact = FreeThrowConfig {
        angles: vec![52.0, 45.0, 60.0], // the first of equals is the best: 52
        spins: vec![0.0, 3.0],
        aim_offsets: vec![-0.05, 0.0, 0.05],
        shots: 1,
        noise: ShotNoise::NONE,
        ..FreeThrowConfig::full()
    };
    let result = study(&exact, |_| {});
    for point in result.by_angle.iter().chain(&result.by_offset) {
        assert_eq!(point.made, 1, "{point:?}");
    }
    let far = FreeThrowConfig {
        aim_offsets: vec![0.2],
        ..exact.clone()
    };
    let beyond = study(&far, |_| {});
    assert_eq!(
        beyond.by_offset[0].swishes, 0,
        "aimed at the back of the rim: {:?}",
        beyond.by_offset
    );
    let centre = result.by_offset.iter().find(|p| p.aim_offset == 0.0).unwrap();
    assert_eq!(centre.swishes, 1, "{centre:?}");
    let scattered = FreeThrowConfig {
        shots: 6,
        ..FreeThrowConfig::quick()
    };
    assert_eq!(study(&scattered, |_| {}).by_angle, study(&scattered, |_| {}).by_angle);
}

/// The study's numbers: a point's `percent` is made over shots in percent, and the best angle is
/// the one that makes the most, wherever it is listed.
///
/// Fails with the percentage's `100 *` dropped, or the best angle taken as the worst (or the
/// first listed).
#[test]
fn the_free_throw_studys_percentages_and_best_angle_are_its_makes() {
    use swish::lab::free_throw::{FreeThrowConfig, study};
    let config = FreeThrowConfig {
        // Launched at 20 degrees the ball comes in too flat to drop through the ring.
        angles: vec![20.0, 52.0],
        spins: vec![3.0],
        aim_offsets: vec![],
        shots: 2,
        noise: ShotNoise::NONE,
        ..FreeThrowConfig::full()
    };
    let result = study(&config, |_| {});
    let at = |angle: f64| result.by_angle.iter().find(|p| p.angle_degrees == angle).unwrap();
    assert_eq!((at(20.0).made, at(52.0).made), (0, 2), "{:?}", result.by_angle);
    assert_eq!((at(20.0).percent, at(52.0).percent), (0.0, 100.0));
    assert_eq!(result.best_angle, 52.0, "the angle that makes them");
}

/// The tracer's apex and its entry angle where the centre first comes down through the rim's
/// plane (the velocity interpolated across the step), for a throw from `release`.
fn traced_apex_and_entry(sim: &HeadlessSim, release: DVec3, velocity: DVec3) -> (f64, f64) {
    let flight = Flight::basketball(sim.world().resource::<swish::physics::PhysicsSettings>());
    let spin = swish::physics::air::backspin(velocity, game::ReleaseSpin::of(sim.world()).rad_per_s());
    let rim_height = court::rim_center().y;
    let (mut apex, mut entry, mut previous) = (release.y, None, (release, velocity));
    flight.trace(release, velocity, spin, |p| {
        apex = apex.max(p.position.y);
        if entry.is_none() && previous.0.y > rim_height && p.position.y <= rim_height {
            let t = (previous.0.y - rim_height) / (previous.0.y - p.position.y);
            let v = previous.1.lerp(p.velocity, t);
            entry = Some((-v.y).atan2(DVec3::new(v.x, 0.0, v.z).length()).to_degrees());
        }
        previous = (p.position, p.velocity);
        entry.is_none()
    });
    (apex, entry.expect("the throw comes down through the rim's plane"))
}

/// Each called shot carries its numbers as its flight has them: the release speed and launch
/// angle exactly as thrown and the backspin as set; the apex within 1 cm and the entry angle
/// within 0.1 degree of the tracer's; no miss distance for a make, and for a throw aimed 0.7 m
/// to the left of the rim's centre, 0.6 to 0.8 m left and within 10 cm along the line.
///
/// Fails with the entry angle read from the velocity after the crossing (not interpolated), the
/// apex not tracked, or the sides of a miss swapped.
#[test]
fn each_shot_carries_its_numbers_as_its_flight_has_them() {
    let mut sim = game_calling_shots();
    let release = SPOTS[0].release_point();
    let rim = court::rim_center();
    for (i, offset) in [DVec3::ZERO, DVec3::new(-0.7, 0.0, 0.0)].into_iter().enumerate() {
        let velocity = aimed_throw(&sim, release, rim + offset, 45.0);
        let ball = throw_and_wait(&mut sim, release, velocity, 4.0);
        let called = sim.world().resource::<Calls>().0[i];
        let numbers = called.numbers;
        let horizontal = DVec3::new(velocity.x, 0.0, velocity.z).length();
        assert_eq!(numbers.release_speed, velocity.length());
        assert_eq!(numbers.launch_angle_degrees, velocity.y.atan2(horizontal).to_degrees());
        assert_eq!(numbers.backspin, game::DEFAULT_RELEASE_SPIN);
        let (apex, entry) = traced_apex_and_entry(&sim, release, velocity);
        assert!((numbers.apex_height - apex).abs() < 0.01, "apex {numbers:?} vs {apex}");
        let measured = numbers.entry_angle_degrees.expect("it came down through the plane");
        assert!(
            (measured - entry).abs() < 0.1,
            "entry {measured} vs the tracer's {entry}"
        );
        match (i, numbers.missed_by) {
            (0, missed) => assert_eq!((called.call, missed), (ShotCall::Swish, None)),
            (_, Some((along, across))) => {
                assert!((-0.8..-0.6).contains(&across) && along.abs() < 0.1, "{numbers:?}");
                let label = swish::play::hud::numbers_label(&numbers);
                assert!(label.contains("cm left"), "{label}");
            }
            (_, None) => panic!("the wide throw's miss has no distance: {numbers:?}"),
        }
        sim.world_mut().despawn(ball);
    }
}
