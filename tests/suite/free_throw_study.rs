//! The free-throw study's success region (`lab::success_region`): throws without scatter, each
//! into a net at rest, called by how they went in.

use swish::game::shots::{NET_AT_REST_SPEED, Outcome, with_the_net_at_rest};
use swish::headless::HeadlessSim;
use swish::lab::success_region::{RegionConfig, study};
use swish::scene::builtin;

/// The fastest any knot of `scene`'s net moves over a second, m/s, with no ball and nothing
/// put to sleep.
fn fastest_knot_over_a_second(scene: &swish::scene::SceneDescription) -> f64 {
    let mut sim = HeadlessSim::new(scene);
    let steps = (0.02 / sim.world().resource::<swish::physics::PhysicsSettings>().dt).round() as u64;
    let mut fastest: f64 = 0.0;
    for _ in 0..50 {
        sim.run_steps(steps);
        fastest = fastest.max(sim.solver().motion().fastest_knot_sq.sqrt());
    }
    fastest
}

/// The hoop's net is spawned in its rest shape and drops into its hanging one; the study's
/// throws meet it hung: for a second with no ball its knots never move faster than 1 mm/s.
///
/// Fails with the settled positions not written back (or the velocities kept).
#[test]
fn the_studys_throws_meet_a_net_at_rest() {
    let mut spawned = builtin::hoop();
    spawned.balls.clear();
    assert!(fastest_knot_over_a_second(&spawned) > 0.1, "as spawned the net drops");
    let hung = with_the_net_at_rest(&builtin::hoop());
    assert!(hung.balls.is_empty());
    let fastest = fastest_knot_over_a_second(&hung);
    assert!(fastest < NET_AT_REST_SPEED, "the hung net moved at {fastest} m/s");
}

/// At 52 degrees, with and without backspin, the throw at the speed solved for the rim's centre
/// swishes, 0.3 m/s slower falls short, and the band of speeds that go in holds the centre and
/// lies inside the scan; the study repeats exactly.
///
/// Fails with the spin left off the solved speed (the backspin's centre throw then misses), or
/// a band's ends taken from the misses.
#[test]
fn the_success_region_holds_the_solved_throw_and_not_the_short_one() {
    let config = RegionConfig {
        angles: vec![52.0],
        spins: vec![0.0, 3.0],
        misses_to_stop: 2,
        max_reach: 0.3,
        speed_step: 0.15,
        ..RegionConfig::full()
    };
    let region = study(&config, |_| {});
    assert_eq!(region.throws.len(), 2 * 5);
    for &spin in &config.spins {
        let band = region.band(52.0, spin).expect("a band at each spin");
        let centre = band.centre_speed.expect("52 degrees reaches the rim");
        let at = |speed: f64| {
            region
                .throws
                .iter()
                .find(|t| t.spin == spin && (t.speed - speed).abs() < 1e-9)
                .unwrap_or_else(|| panic!("no throw at {speed}"))
                .outcome
        };
        assert_eq!(at(centre), Outcome::Swish, "{spin} rev/s: {:?}", region.throws);
        assert_eq!(at(centre - 0.3), Outcome::Miss, "{spin} rev/s: {:?}", region.throws);
        let (slowest, fastest) = (band.slowest_made.unwrap(), band.fastest_made.unwrap());
        assert!(slowest <= centre && centre <= fastest, "{band:?}");
        assert!(slowest > centre - 0.3, "{band:?}");
        let made = region
            .throws
            .iter()
            .filter(|t| t.spin == spin && t.outcome.made())
            .count();
        assert_eq!(band.made as usize, made, "{band:?}");
    }
    assert_eq!(study(&config, |_| {}).throws, region.throws);
}
