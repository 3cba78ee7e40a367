//! The window's controls in a minimal app: a window entity stands in for the real one and key
//! presses are fed to `ButtonInput` directly, one frame at a time.

use bevy::input::mouse::AccumulatedMouseMotion;
use bevy::prelude::*;
use bevy::window::CursorOptions;
use swish::game::spots::SPOTS;
use swish::game::{GamePlugin, Score, Shot};
use swish::headless::HeadlessSim;
use swish::physics::{Ball, PhysicsClock, PhysicsPace, Velocity};
use swish::play::controls::{ControlsPlugin, Shooter};
use swish::scene::builtin;

fn game_with_controls() -> HeadlessSim {
    let mut scene = builtin::hoop();
    scene.balls.clear();
    let mut sim = HeadlessSim::new_with(&scene, |app| {
        app.add_plugins((GamePlugin, ControlsPlugin))
            .init_resource::<ButtonInput<KeyCode>>()
            .init_resource::<ButtonInput<MouseButton>>()
            .init_resource::<AccumulatedMouseMotion>()
            .add_message::<AppExit>();
        app.world_mut().spawn((Window::default(), CursorOptions::default()));
    });
    // The clock follows the frames, as in the game.
    sim.world_mut().resource_mut::<PhysicsClock>().pace = PhysicsPace::FollowClock;
    sim
}

/// One frame with `key` newly pressed (and still held after).
fn press(sim: &mut HeadlessSim, key: KeyCode) {
    sim.world_mut().resource_mut::<ButtonInput<KeyCode>>().press(key);
    frame(sim);
}

/// A key pressed for one frame and let go in the next.
fn tap(sim: &mut HeadlessSim, key: KeyCode) {
    press(sim, key);
    release(sim, key);
}

fn release(sim: &mut HeadlessSim, key: KeyCode) {
    sim.world_mut().resource_mut::<ButtonInput<KeyCode>>().release(key);
    frame(sim);
}

fn frame(sim: &mut HeadlessSim) {
    sim.app.update();
    // What the input plugin does at the start of each frame.
    sim.world_mut().resource_mut::<ButtonInput<KeyCode>>().clear();
}

fn balls(sim: &mut HeadlessSim) -> Vec<Entity> {
    let world = sim.world_mut();
    world.query_filtered::<Entity, With<Ball>>().iter(world).collect()
}

#[test]
fn keys_pick_the_spot_and_space_charges_and_throws() {
    let mut sim = game_with_controls();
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

/// Fails when a paused game still charges and throws (`charge_and_throw` without `not_paused`).
#[test]
fn p_pauses_r_clears_t_previews_and_esc_quits() {
    let mut sim = game_with_controls();
    press(&mut sim, KeyCode::Space);
    release(&mut sim, KeyCode::Space);
    assert_eq!(balls(&mut sim).len(), 1);

    tap(&mut sim, KeyCode::KeyP);
    assert_eq!(sim.clock().pace, PhysicsPace::Paused);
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
    tap(&mut sim, KeyCode::KeyP);
    assert_eq!(sim.clock().pace, PhysicsPace::FollowClock);

    tap(&mut sim, KeyCode::KeyR);
    frame(&mut sim);
    assert!(balls(&mut sim).is_empty(), "R clears the balls");

    tap(&mut sim, KeyCode::KeyT);
    assert!(sim.world().resource::<Shooter>().show_trajectory);

    press(&mut sim, KeyCode::Escape);
    let exits = sim.world().resource::<Messages<AppExit>>();
    assert!(!exits.is_empty(), "Esc with the mouse already free quits");
}

/// While a UI field has the keyboard (a number typed into the overlay), the keys are the field's:
/// "1e-3" and a space move the shooter to no spot and throw nothing, P pauses nothing, Esc quits
/// nothing; once the field lets go, the same keys are the player's again.
///
/// Fails when the controls read the keys whatever has the keyboard (typing "1" jumps to spot 1).
#[test]
fn keys_typed_into_a_ui_field_move_throw_and_quit_nothing() {
    use swish::play::controls::ControlsFocus;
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
        sim.world().resource::<PhysicsClock>().pace,
        PhysicsPace::FollowClock,
        "P pauses nothing"
    );
    assert!(
        sim.world().resource::<Messages<AppExit>>().is_empty(),
        "Esc in a field quits nothing"
    );
    sim.world_mut().resource_mut::<ControlsFocus>().keyboard_to_ui = false;
    tap(&mut sim, KeyCode::Digit1);
    assert_eq!(
        sim.world().resource::<Shooter>().feet,
        SPOTS[0].floor_position(),
        "1 is the free throw again"
    );
}
