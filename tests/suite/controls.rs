//! The window's controls in a minimal app: a window entity stands in for the real one and key
//! presses are fed to `ButtonInput` directly, one frame at a time (`crate::play_app`).

use bevy::prelude::*;
use swish::game::Basket;
use swish::game::ReleaseSpin;
use swish::game::scoring::ShotNumbers;
use swish::game::spots::SPOTS;
use swish::game::{Score, Shot};
use swish::headless::HeadlessSim;
use swish::physics::PhysicsSettings;
use swish::physics::{ClockMode, PhysicsClock, Velocity};
use swish::play::WaitForTraces;
use swish::play::assist::{AssistAim, AssistBand, AssistPlugin};
use swish::play::coach::{CoachLine, coaching_line};
use swish::play::controls::Shooter;
use swish::play::flow::GameState;
use swish::play::save::PlayerSettings;

use crate::play_app::{balls, frame, game_in, game_in_with, press, release, state, tap};

fn game_with_controls() -> HeadlessSim {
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

/// The mouse turns the shooter: right turns right (yaw down), up looks up, by
/// `RADIANS_PER_PIXEL` times the sensitivity a pixel; `invert_y` flips the vertical only; the
/// look up and down is clamped; with the pointer given to a UI the cursor is not grabbed and the
/// mouse aims nothing.
///
/// Fails with the sensitivity dropped, `invert_y` flipping the wrong axis or none, or the mouse
/// aiming while the pointer is the UI's.
#[test]
fn the_mouse_aims_by_its_sensitivity_and_invert_y_flips_the_vertical() {
    use swish::play::controls::RADIANS_PER_PIXEL;
    use swish::play::save::PlayerSettings;
    use swish::view::ControlsFocus;
    let mut sim = game_with_controls();
    let aim = |sim: &swish::headless::HeadlessSim| {
        let shooter = sim.world().resource::<Shooter>();
        (shooter.yaw, shooter.pitch)
    };
    let (yaw, pitch) = aim(&sim);
    crate::play_app::move_mouse(&mut sim, Vec2::new(100.0, -40.0));
    let (turned, looked) = aim(&sim);
    assert!(
        (turned - (yaw - 100.0 * RADIANS_PER_PIXEL)).abs() < 1e-12,
        "right turns right: {turned}"
    );
    assert!(
        (looked - (pitch + 40.0 * RADIANS_PER_PIXEL)).abs() < 1e-12,
        "up looks up: {looked}"
    );
    frame(&mut sim);
    assert_eq!(aim(&sim), (turned, looked), "no motion, no turn");

    {
        let mut settings = sim.world_mut().resource_mut::<PlayerSettings>();
        settings.mouse_sensitivity = 2.0;
        settings.invert_y = true;
    }
    crate::play_app::move_mouse(&mut sim, Vec2::new(100.0, -40.0));
    let (yaw2, pitch2) = aim(&sim);
    assert!(
        (yaw2 - (turned - 200.0 * RADIANS_PER_PIXEL)).abs() < 1e-12,
        "twice as far: {yaw2}"
    );
    assert!(
        (pitch2 - (looked - 80.0 * RADIANS_PER_PIXEL)).abs() < 1e-12,
        "inverted: up looks down, twice as far: {pitch2}"
    );
    crate::play_app::move_mouse(&mut sim, Vec2::new(0.0, -100_000.0));
    assert_eq!(aim(&sim).1, -1.2, "inverted, a long push up looks down to the limit");

    sim.world_mut().resource_mut::<ControlsFocus>().pointer_to_ui = true;
    sim.world_mut()
        .query::<&mut bevy::window::CursorOptions>()
        .single_mut(sim.world_mut())
        .unwrap()
        .grab_mode = bevy::window::CursorGrabMode::None;
    let before = aim(&sim);
    crate::play_app::move_mouse(&mut sim, Vec2::new(300.0, 300.0));
    assert_eq!(aim(&sim), before, "the pointer is the UI's: the mouse aims nothing");
}

/// W walks towards where the shooter looks, S back, D to the right, A to the left, at
/// `WALK_SPEED`; the court's half keeps the feet in (in front of the board, within the lines).
///
/// Fails with a direction swapped, the speed changed, or the clamp gone.
#[test]
fn wasd_walks_the_shooter_and_the_court_keeps_them_in() {
    use bevy::math::DVec3;
    use swish::play::controls::WALK_SPEED;
    let mut sim = game_with_controls();
    let feet = |sim: &swish::headless::HeadlessSim| sim.world().resource::<Shooter>().feet;
    let forward = {
        let shooter = sim.world().resource::<Shooter>();
        swish::game::shooting::aim_direction(shooter.yaw, 0.0)
    };
    let right = DVec3::new(-forward.z, 0.0, forward.x);
    assert!(
        forward.z < -0.99,
        "from the line the shooter looks at the board (-z): {forward}"
    );
    for (key, direction) in [
        (KeyCode::KeyW, forward),
        (KeyCode::KeyS, -forward),
        (KeyCode::KeyD, right),
        (KeyCode::KeyA, -right),
    ] {
        let start = feet(&sim);
        press(&mut sim, key);
        let mut walked_for = sim.world().resource::<Time>().delta_secs_f64();
        for _ in 0..20 {
            frame(&mut sim);
            walked_for += sim.world().resource::<Time>().delta_secs_f64();
        }
        release(&mut sim, key);
        let moved = feet(&sim) - start;
        let expected = direction * WALK_SPEED * walked_for;
        assert!(
            (moved - expected).length() < 1e-9,
            "{key:?}: moved {moved}, expected {expected}"
        );
    }
    // Into the corner behind the shooter and to the right, and on: the lines hold.
    sim.world_mut().resource_mut::<Shooter>().feet = DVec3::new(7.4, 0.0, 13.95);
    press(&mut sim, KeyCode::KeyS);
    press(&mut sim, KeyCode::KeyD);
    for _ in 0..20 {
        frame(&mut sim);
    }
    assert_eq!(feet(&sim), DVec3::new(7.5, 0.0, 14.0), "held at the court's corner");
    release(&mut sim, KeyCode::KeyS);
    release(&mut sim, KeyCode::KeyD);
    sim.world_mut().resource_mut::<Shooter>().feet = DVec3::new(-7.4, 0.0, 0.35);
    press(&mut sim, KeyCode::KeyW);
    press(&mut sim, KeyCode::KeyA);
    for _ in 0..20 {
        frame(&mut sim);
    }
    assert_eq!(feet(&sim), DVec3::new(-7.5, 0.0, 0.3), "held in front of the board");
}

/// While a throw charges, the preview is the flight of the throw at the charge's power (a ball
/// thrown at it passes each point), not the half power shown while not charging.
///
/// Fails with the preview stuck at half power.
#[test]
fn the_trajectory_preview_follows_the_charge() {
    let mut sim = game_with_controls();
    press(&mut sim, KeyCode::Space);
    for _ in 0..80 {
        frame(&mut sim);
    }
    let shooter = sim.world().resource::<Shooter>().clone();
    let charge = shooter.charge.expect("charging");
    let power = Shooter::power_after(charge);
    assert!((power - 0.5).abs() > 0.2, "a charge well away from half power: {power}");
    let settings = sim.world().resource::<swish::physics::PhysicsSettings>().clone();
    let spin = *sim.world().resource::<swish::game::ReleaseSpin>();
    let preview = swish::play::controls::trajectory_preview(&shooter, &settings, &spin);
    let idle = swish::play::controls::trajectory_preview(
        &Shooter {
            charge: None,
            ..shooter.clone()
        },
        &settings,
        &spin,
    );
    assert!((preview[30] - idle[30]).length() > 0.1, "the charge moves the preview");
    let ball = swish::game::throw_ball(sim.world_mut(), shooter.release_point(), shooter.throw_at(power));
    for (i, point) in preview.iter().enumerate().skip(1).take(30) {
        sim.run_steps(10);
        let at = sim.world().get::<swish::physics::Position>(ball).unwrap().0;
        assert!((at.as_vec3() - *point).length() < 1e-5, "point {i} off the thrown ball");
    }
}

/// The player's throw through Space, held `frames` frames; runs frames until its shot is
/// called. Its numbers.
fn throw_until_called(sim: &mut HeadlessSim, frames: usize) -> ShotNumbers {
    let before = balls(sim);
    press(sim, KeyCode::Space);
    for _ in 0..frames {
        frame(sim);
    }
    release(sim, KeyCode::Space);
    let ball = balls(sim).into_iter().find(|ball| !before.contains(ball));
    let ball = ball.expect("the throw left the hands");
    for _ in 0..1200 {
        let shot = *sim
            .world()
            .get::<Shot>(ball)
            .expect("the ball stays until its shot is called");
        if shot.resolved {
            return shot.numbers;
        }
        frame(sim);
    }
    panic!("the shot was never called");
}

/// The coach's line on a called shot: the bands of a new spot traced in the background (the
/// line, once it comes, is the one traced here and now for the same shot), a second shot from
/// the same spot coached on the frame it is called (no new tracing); it speaks of the spot it
/// was thrown from ("from here"), so it stays while the player stands there (the same spot's key
/// again) and is gone once a spot key puts them elsewhere.
///
/// Fails with the line left up after the player moved, cleared where they still stand, the
/// bands traced again for the same spot, or the line of another shot's bands.
#[test]
fn the_coachs_line_comes_from_the_shots_spot_and_goes_when_the_player_moves() {
    let mut sim = game_in_with(GameState::Playing, |app| {
        app.add_plugins(swish::play::coach::CoachPlugin);
    });
    let line = |sim: &HeadlessSim| sim.world().resource::<CoachLine>().0.clone();
    let expected = |sim: &HeadlessSim, numbers: &ShotNumbers| {
        let world = sim.world();
        coaching_line(world.resource::<PhysicsSettings>(), world.resource::<Basket>(), numbers)
    };
    let first = throw_until_called(&mut sim, 30);
    // The tracing takes thousands of flights; the frames go on meanwhile (a minute at most).
    let started = std::time::Instant::now();
    while line(&sim).is_empty() && started.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
        frame(&mut sim);
    }
    assert_eq!(line(&sim), expected(&sim, &first), "the called shot's line");
    assert!(line(&sim).starts_with("coach:"));

    // A make is replayed; the next throw waits for play.
    for _ in 0..2000 {
        if state(&sim) == GameState::Playing {
            break;
        }
        frame(&mut sim);
    }
    // Looking a little higher: another launch angle from the same spot, so another line.
    crate::play_app::move_mouse(&mut sim, Vec2::new(0.0, -20.0));
    let second = throw_until_called(&mut sim, 20);
    assert_ne!(second.launch_angle_degrees, first.launch_angle_degrees);
    assert_ne!(expected(&sim, &second), expected(&sim, &first));
    assert_eq!(line(&sim), expected(&sim, &second), "the same spot's bands, at once");

    tap(&mut sim, KeyCode::Digit1);
    frame(&mut sim);
    assert!(line(&sim).starts_with("coach:"), "still on the free-throw line");
    tap(&mut sim, KeyCode::Digit2);
    assert_eq!(
        line(&sim),
        "",
        "on the left wing the line's 'here' is not where they stand"
    );
}

/// The assist's band for the aim as it stands, solved in the background until it is (a minute
/// at most); the band itself.
fn band_for_the_aim(sim: &mut HeadlessSim) -> Option<(f64, f64)> {
    let aim = |sim: &HeadlessSim| {
        let world = sim.world();
        AssistAim::of(
            world.resource::<Shooter>(),
            world.resource::<ReleaseSpin>(),
            world.resource::<PhysicsSettings>(),
        )
    };
    let started = std::time::Instant::now();
    loop {
        let solved = sim.world().resource::<AssistBand>().solved;
        if let Some((solved_for, powers)) = solved.filter(|(solved_for, _)| *solved_for == aim(sim)) {
            let basket = *sim.world().resource::<Basket>();
            assert_eq!(powers, solved_for.clean_powers(&basket), "the band of the aim it names");
            return powers;
        }
        assert!(started.elapsed().as_secs() < 60, "no band was solved for the aim");
        std::thread::sleep(std::time::Duration::from_millis(5));
        frame(sim);
    }
}

/// The aiming assist's band follows the mouse's aim through solves in the background: from the
/// free-throw line looking at the rim there is a band; turned 60 px away, the band solved for
/// that aim has none; turned back, the first band again. With the assist off, turning solves
/// nothing.
///
/// Fails with the band not solved again when the aim moves, solved for another aim than it
/// names, or solved with the assist off.
#[test]
fn the_assist_band_follows_the_aim_and_rests_with_the_assist_off() {
    let mut sim = game_in_with(GameState::Playing, |app| {
        app.add_plugins(AssistPlugin);
    });
    let looking_at_the_rim = band_for_the_aim(&mut sim);
    let (low, high) = looking_at_the_rim.expect("from the free-throw line at the rim, a band");
    assert!(0.0 < low && low < high && high < 1.0, "{low} {high}");
    crate::play_app::move_mouse(&mut sim, Vec2::new(60.0, 0.0));
    assert_eq!(band_for_the_aim(&mut sim), None, "turned away, nothing drops in clean");
    crate::play_app::move_mouse(&mut sim, Vec2::new(-60.0, 0.0));
    assert_eq!(band_for_the_aim(&mut sim), looking_at_the_rim, "turned back");

    // From here on a solve, if one started, is done in the frame that starts it.
    sim.world_mut().init_resource::<WaitForTraces>();
    sim.world_mut().resource_mut::<PlayerSettings>().aiming_assist = false;
    let before = sim.world().resource::<AssistBand>().clone();
    crate::play_app::move_mouse(&mut sim, Vec2::new(60.0, 0.0));
    for _ in 0..40 {
        std::thread::sleep(std::time::Duration::from_millis(5));
        frame(&mut sim);
    }
    assert_eq!(
        *sim.world().resource::<AssistBand>(),
        before,
        "the assist off solves nothing"
    );
}

/// In the screenshot mode (`WaitForTraces`) the coach's tracing is waited for: the line is up on
/// the frame the shot is called, whatever the machine's speed, so the picture is the same. A new
/// game (G: the challenge, from the same free-throw line) starts without it.
///
/// Fails with the wait ignored (the line a moment later, as in play), or the last game's line
/// kept into the new one.
#[test]
fn waited_for_the_coachs_line_is_up_on_the_frame_of_the_call() {
    let mut sim = game_in_with(GameState::Playing, |app| {
        app.add_plugins(swish::play::coach::CoachPlugin)
            .init_resource::<WaitForTraces>();
    });
    let numbers = throw_until_called(&mut sim, 30);
    let world = sim.world();
    let expected = coaching_line(
        world.resource::<PhysicsSettings>(),
        world.resource::<Basket>(),
        &numbers,
    );
    assert_eq!(world.resource::<CoachLine>().0, expected);
    tap(&mut sim, KeyCode::KeyG);
    assert_eq!(state(&sim), GameState::Challenge);
    assert_eq!(
        sim.world().resource::<CoachLine>().0,
        "",
        "the challenge starts uncoached"
    );
}
