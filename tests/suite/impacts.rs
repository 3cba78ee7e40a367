//! The impacts the physics reports for the sounds (`contacts::BallImpact`): each bounce once,
//! with the impulse of the closed form, by what the ball struck; nothing from a ball at rest.

use bevy::math::DVec3;
use bevy::prelude::*;
use swish::headless::HeadlessSim;
use swish::physics::contacts::{BallImpact, Struck, materials};
use swish::scene::builtin::{self, court};
use swish::scene::{BallDescription, SceneDescription};

/// Every impact of every tick, in order.
#[derive(Resource, Default)]
struct Heard(Vec<(u64, BallImpact)>);

fn listen(mut heard: ResMut<Heard>, mut impacts: MessageReader<BallImpact>, clock: Res<swish::physics::PhysicsClock>) {
    heard.0.extend(impacts.read().map(|impact| (clock.ticks, *impact)));
}

fn listening(scene: &SceneDescription) -> HeadlessSim {
    HeadlessSim::new_with(scene, |app| {
        app.init_resource::<Heard>().add_systems(Update, listen);
    })
}

/// Runs `seconds` in ticks of 16 steps (the game's 60 Hz at 1 ms) and returns what was heard.
fn run_ticks(sim: &mut HeadlessSim, seconds: f64) -> Vec<(u64, BallImpact)> {
    let dt = sim.world().resource::<swish::physics::PhysicsSettings>().dt;
    for _ in 0..(seconds / (16.0 * dt)).round() as u64 {
        sim.run_steps(16);
    }
    std::mem::take(&mut sim.world_mut().resource_mut::<Heard>().0)
}

fn dropped_on_the_floor(height: f64) -> SceneDescription {
    let mut scene = SceneDescription::empty("floor");
    scene.obstacles = vec![builtin::floor(materials::BALL_FLOOR, materials::GOAL_NET)];
    let center = DVec3::new(0.0, height + court::BALL_RADIUS, 0.0);
    scene.balls = vec![BallDescription::basketball("ball", center, DVec3::ZERO)];
    scene
}

/// Dropped from 1 m and from 2 m: the first floor impact's impulse is `m (1 + e) sqrt(2 g h)`
/// (1%), so the 2 m drop's is sqrt(2) times the 1 m one's; each bounce is heard in one tick;
/// the bounces weaken by e each; once the ball rests on the floor nothing more is heard.
///
/// Fails with resting contacts counted as impacts (a ball at rest would be heard every tick).
#[test]
fn each_bounce_is_heard_once_with_its_impulse_and_a_ball_at_rest_is_silent() {
    let e = materials::BALL_FLOOR.restitution;
    let mut first = Vec::new();
    for height in [1.0, 2.0] {
        let mut sim = listening(&dropped_on_the_floor(height));
        let heard = run_ticks(&mut sim, 8.0);
        assert!(heard.iter().all(|(_, i)| i.struck == Struck::Floor), "{heard:?}");
        let expected = court::BALL_MASS * (1.0 + e) * (2.0 * 9.81 * height).sqrt();
        let (_, impact) = heard.first().expect("the bounce is heard");
        assert!(
            (impact.impulse / expected - 1.0).abs() < 0.01,
            "from {height} m: {} N s, closed form {expected} N s",
            impact.impulse
        );
        first.push(impact.impulse);
        let ticks: Vec<u64> = heard.iter().map(|(tick, _)| *tick).collect();
        assert!(
            ticks.windows(2).all(|t| t[1] > t[0]),
            "one message a tick at most: {ticks:?}"
        );
        for pair in heard.windows(2).take(4) {
            let ratio = pair[1].1.impulse / pair[0].1.impulse;
            assert!(
                (ratio / e - 1.0).abs() < 0.03,
                "each bounce {ratio} of the one before, e = {e}"
            );
        }
        assert!(
            run_ticks(&mut sim, 1.0).is_empty(),
            "the ball at rest on the floor is heard"
        );
    }
    assert!((first[1] / first[0] / 2f64.sqrt() - 1.0).abs() < 0.01, "{first:?}");
}

/// A ball dropped through the middle of the rim strikes the net (many cords, in few ticks) and
/// then the floor, never the rim; one dropped onto the rim's rod strikes the rim first. Two
/// balls meeting head-on both hear the hit, with the same impulse.
///
/// Fails with the cord contacts not recorded, and with the parts confused (the board and the
/// pole swapped among them).
#[test]
fn each_impact_names_what_the_ball_struck() {
    let rim = court::rim_center();
    let mut scene = builtin::hoop();
    scene.balls = vec![BallDescription::basketball("ball", rim + DVec3::Y, DVec3::ZERO)];
    let heard = run_ticks(&mut listening(&scene), 2.0);
    let struck: Vec<Struck> = heard.iter().map(|(_, i)| i.struck).collect();
    assert_eq!(struck.first(), Some(&Struck::Net), "{struck:?}");
    // What `sound::Sound::full_impulse` is scaled to.
    for (tick, impact) in &heard {
        println!("tick {tick}: {:?} {:.3} N s", impact.struck, impact.impulse);
    }
    assert!(
        struck.contains(&Struck::Floor) && !struck.contains(&Struck::Rim),
        "{struck:?}"
    );

    let rod = rim + DVec3::new(court::RIM_INNER_RADIUS + court::ROD_RADIUS, 0.5, 0.0);
    scene.balls = vec![BallDescription::basketball("ball", rod, DVec3::ZERO)];
    let heard = run_ticks(&mut listening(&scene), 0.5);
    assert_eq!(heard.first().map(|(_, i)| i.struck), Some(Struck::Rim), "{heard:?}");

    // Thrown flat at the board's face, beside the rim; and at the pole, low under the board.
    let face = DVec3::new(0.6, court::BOARD_BOTTOM + 0.7, 0.6);
    scene.balls = vec![BallDescription::basketball("ball", face, DVec3::new(0.0, 0.0, -4.0))];
    let heard = run_ticks(&mut listening(&scene), 0.3);
    assert_eq!(
        heard.first().map(|(_, i)| i.struck),
        Some(Struck::Backboard),
        "{heard:?}"
    );
    let low = DVec3::new(0.0, 1.0, 0.0);
    scene.balls = vec![BallDescription::basketball("ball", low, DVec3::new(0.0, 0.0, -4.0))];
    let heard = run_ticks(&mut listening(&scene), 0.4);
    assert_eq!(heard.first().map(|(_, i)| i.struck), Some(Struck::Pole), "{heard:?}");

    let mut scene = SceneDescription::empty("two balls");
    scene.gravity = DVec3::ZERO;
    scene.balls = vec![
        BallDescription::basketball("a", DVec3::new(-0.5, 0.0, 0.0), DVec3::new(2.0, 0.0, 0.0)),
        BallDescription::basketball("b", DVec3::new(0.5, 0.0, 0.0), DVec3::new(-2.0, 0.0, 0.0)),
    ];
    let heard = run_ticks(&mut listening(&scene), 0.5);
    assert_eq!(heard.len(), 2, "{heard:?}");
    assert!(heard.iter().all(|(_, i)| i.struck == Struck::Ball));
    assert_ne!(heard[0].1.ball, heard[1].1.ball);
    let e = materials::BALL_BALL.restitution;
    let expected = court::BALL_MASS / 2.0 * (1.0 + e) * 4.0;
    assert!(
        heard.iter().all(|(_, i)| (i.impulse / expected - 1.0).abs() < 1e-9),
        "{heard:?}, closed form {expected} N s"
    );
}
