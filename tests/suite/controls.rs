//! The window's controls in a minimal app: a window entity stands in for the real one and key
//! presses are fed to `ButtonInput` directly, one frame at a time (`crate::play_app`).

use bevy::prelude::*;
use swish::game::spots::SPOTS;
use swish::game::{Score, Shot};
use swish::physics::{ClockMode, PhysicsClock, Velocity};
use swish::play::controls::Shooter;
use swish::play::flow::GameState;

use crate::play_app::{balls, frame, game_in, press, release, state, tap};

fn game_with_controls() -> swish::headless::HeadlessSim {
    game_in(GameState::Playing)
}

#[test]
fn keys_pick_the_spot_and_space_charges_and_throws() {
    let mut sim = game_with_controls();
    // No air, so that a frame after the throw its horizontal velocity is still the throw's.
    sim.settings_mut().air = None;
    tap(&mut sim, KeyCode::Digit4);
    let shooter = sim.world().resource::<Shooter>().clone();
    assert_eq!(shooter.feet, SPOTS[3].floor_position(), "4 is the top of the key");

    press(&mut sim, KeyCode::Space);
    for _ in 0..30 {
        frame(&mut sim);
    }
    let charge = sim.world().resource::<Shooter>().charge.expect("holding Space charges");
    assert!(charge > 0.4 && charge < 0.6, "about half a second of charge: {charge}");
    release(&mut sim, KeyCode::Space);
    let thrown = balls(&mut sim);
    assert_eq!(thrown.len(), 1, "releasing Space throws one ball");
    let shot = *sim.world().get::<Shot>(thrown[0]).unwrap();
    assert_eq!(shot.points, 3, "from the top of the key");
    // The throw left at the shooter's aim with the power of the charge; a frame of flight has
    // passed since, under gravity alone.
    let expected = shooter.throw_at(Shooter::power_after(charge));
    let kept = sim.world().resource::<Shooter>().last_power;
    assert_eq!(
        kept,
        Some(Shooter::power_after(charge)),
        "the meter keeps the throw's power"
    );
    tap(&mut sim, KeyCode::Digit1);
    assert_eq!(
        sim.world().resource::<Shooter>().last_power,
        kept,
        "and keeps it at another spot"
    );
    let velocity = sim.world().get::<Velocity>(thrown[0]).unwrap().0;
    let horizontal = |v: bevy::math::DVec3| bevy::math::DVec3::new(v.x, 0.0, v.z);
    assert!(
        (horizontal(velocity) - horizontal(expected)).length() < 1e-9,
        "{velocity} vs {expected}"
    );
    assert_eq!(sim.world().resource::<Score>().attempts, 1);
}

/// Fails when a paused game still charges and throws (the throw not kept to `InPlay`), or when
/// Esc in play quits instead of opening the pause menu.
#[test]
fn p_pauses_r_clears_t_previews_and_esc_opens_the_menu_instead_of_quitting() {
    let mut sim = game_with_controls();
    press(&mut sim, KeyCode::Space);
    release(&mut sim, KeyCode::Space);
    assert_eq!(balls(&mut sim).len(), 1);

    tap(&mut sim, KeyCode::KeyP);
    assert_eq!(state(&sim), GameState::Paused);
    assert_eq!(sim.clock().mode, ClockMode::Paused);
    let steps = sim.clock().steps;
    frame(&mut sim);
    assert_eq!(sim.clock().steps, steps, "paused: no physics steps");
    press(&mut sim, KeyCode::Space);
    frame(&mut sim);
    release(&mut sim, KeyCode::Space);
    assert_eq!(
        balls(&mut sim).len(),
        1,
        "paused: nothing is thrown into the frozen scene"
    );
    assert_eq!(
        sim.world().resource::<Shooter>().charge,
        None,
        "paused: nothing charges"
    );
    let standing = sim.world().resource::<Shooter>().clone();
    tap(&mut sim, KeyCode::Digit4);
    tap(&mut sim, KeyCode::KeyT);
    press(&mut sim, KeyCode::KeyW);
    frame(&mut sim);
    release(&mut sim, KeyCode::KeyW);
    assert_eq!(
        *sim.world().resource::<Shooter>(),
        standing,
        "paused: no spot, no walking, no preview"
    );
    tap(&mut sim, KeyCode::KeyP);
    assert_eq!(state(&sim), GameState::Playing);
    assert_eq!(sim.clock().mode, ClockMode::FollowClock);

    tap(&mut sim, KeyCode::KeyR);
    frame(&mut sim);
    assert!(balls(&mut sim).is_empty(), "R clears the balls");

    tap(&mut sim, KeyCode::KeyT);
    assert!(sim.world().resource::<Shooter>().show_trajectory);

    tap(&mut sim, KeyCode::Escape);
    assert!(
        sim.world().resource::<Messages<AppExit>>().is_empty(),
        "Esc in play quits nothing"
    );
    assert_eq!(state(&sim), GameState::Paused, "Esc opens the pause menu");
    tap(&mut sim, KeyCode::KeyQ);
    assert!(
        !sim.world().resource::<Messages<AppExit>>().is_empty(),
        "Q in the pause menu quits"
    );
}

/// While a UI field has the keyboard (a number typed into the overlay), the keys are the field's:
/// "1e-3" and a space move the shooter to no spot and throw nothing, P pauses nothing, Esc quits
/// nothing; once the field lets go, the same keys are the player's again.
///
/// Fails when the controls read the keys whatever has the keyboard (typing "1" jumps to spot 1).
#[test]
fn keys_typed_into_a_ui_field_move_throw_and_quit_nothing() {
    use swish::view::ControlsFocus;
    let mut sim = game_with_controls();
    tap(&mut sim, KeyCode::Digit4);
    let at_the_top = sim.world().resource::<Shooter>().feet;
    sim.world_mut().resource_mut::<ControlsFocus>().keyboard_to_ui = true;
    for key in [
        KeyCode::Digit1,
        KeyCode::KeyE,
        KeyCode::Minus,
        KeyCode::Digit3,
        KeyCode::KeyW,
    ] {
        tap(&mut sim, key);
    }
    tap(&mut sim, KeyCode::Space);
    tap(&mut sim, KeyCode::KeyP);
    tap(&mut sim, KeyCode::Escape);
    assert_eq!(
        sim.world().resource::<Shooter>().feet,
        at_the_top,
        "the shooter stays at the top of the key"
    );
    assert!(balls(&mut sim).is_empty(), "a typed space throws nothing");
    assert_eq!(
        sim.world().resource::<PhysicsClock>().mode,
        ClockMode::FollowClock,
        "P pauses nothing"
    );
    assert_eq!(state(&sim), GameState::Playing, "P and Esc in a field open no menu");
    sim.world_mut().resource_mut::<ControlsFocus>().keyboard_to_ui = false;
    tap(&mut sim, KeyCode::Digit1);
    assert_eq!(
        sim.world().resource::<Shooter>().feet,
        SPOTS[0].floor_position(),
        "1 is the free throw again"
    );
}

/// The trajectory preview (T) is the throw's flight in the hoop's air with the release's
/// backspin: a ball thrown at the previewed aim and power passes each 10 ms point of it (to
/// 1e-5 m over its first 0.3 s), which lies over 1 cm off the vacuum's parabola by then.
///
/// Fails with the preview drawn as a parabola, or traced without the spin.
#[test]
fn the_trajectory_preview_is_the_throws_flight_in_the_air() {
    let mut sim = game_with_controls();
    let shooter = sim.world().resource::<Shooter>().clone();
    let settings = sim.world().resource::<swish::physics::PhysicsSettings>().clone();
    assert!(settings.air.is_some());
    let spin = *sim.world().resource::<swish::game::ReleaseSpin>();
    let preview = swish::play::controls::trajectory_preview(&shooter, &settings, &spin);
    let (release, velocity) = (shooter.release_point(), shooter.throw_at(0.5));
    assert_eq!(preview[0], release.as_vec3());
    let ball = swish::game::throw_ball(sim.world_mut(), release, velocity);
    for (i, point) in preview.iter().enumerate().skip(1).take(30) {
        sim.run_steps(10);
        let at = sim.world().get::<swish::physics::Position>(ball).unwrap().0;
        let error = (at.as_vec3() - *point).length();
        assert!(error < 1e-5, "point {i}: {error} m off the thrown ball");
        let t = i as f64 * 0.01;
        if i == 30 {
            let parabola = release + velocity * t + settings.gravity * (0.5 * t * t);
            assert!((at - parabola).length() > 0.01, "{at} vs the parabola {parabola}");
        }
    }
}

/// Z and X step the release's backspin by a revolution per second within its range, the
/// overlay's slider sets it (clamped; not a number leaves the default), and the next throw
/// leaves with it about the axis across the throw.
///
/// Fails with the keys unread, the range unenforced, or the throw not spun by the setting.
#[test]
fn z_and_x_set_the_release_backspin_and_the_throw_takes_it() {
    use swish::game::{DEFAULT_RELEASE_SPIN, RELEASE_SPIN_RANGE, ReleaseSpin};
    let mut sim = game_with_controls();
    let spin = |sim: &swish::headless::HeadlessSim| sim.world().resource::<ReleaseSpin>().rev_per_s;
    assert_eq!(spin(&sim), DEFAULT_RELEASE_SPIN);
    tap(&mut sim, swish::play::controls::KEY_MORE_SPIN);
    assert_eq!(spin(&sim), DEFAULT_RELEASE_SPIN + 1.0);
    for _ in 0..20 {
        tap(&mut sim, swish::play::controls::KEY_LESS_SPIN);
    }
    assert_eq!(spin(&sim), *RELEASE_SPIN_RANGE.start());
    assert_eq!(
        swish::overlay::tuning::set_release_spin(sim.world_mut(), 99.0),
        *RELEASE_SPIN_RANGE.end()
    );
    assert_eq!(
        swish::overlay::tuning::set_release_spin(sim.world_mut(), f64::NAN),
        DEFAULT_RELEASE_SPIN
    );
    swish::overlay::tuning::set_release_spin(sim.world_mut(), 2.0);
    press(&mut sim, KeyCode::Space);
    frame(&mut sim);
    release(&mut sim, KeyCode::Space);
    let ball = balls(&mut sim)[0];
    let w = sim.world().get::<swish::physics::AngularVelocity>(ball).unwrap().0;
    let v = sim.world().get::<Velocity>(ball).unwrap().0;
    assert!((w.length() - 2.0 * std::f64::consts::TAU).abs() < 1e-9, "{w}");
    assert!(
        w.y.abs() < 1e-12 && w.dot(v).abs() < 1e-9,
        "about the horizontal axis across the throw"
    );
    assert!(w.cross(v).y > 0.0, "backspin: its lift is upward");
}
