//! The game's app without a window: the rules, the screens and modes, the controls and the replay in a
//! minimal app, a window entity standing in for the real one, and keys and clicks fed to
//! `ButtonInput` directly, one frame at a time.

use bevy::input::mouse::AccumulatedMouseMotion;
use bevy::prelude::*;
use bevy::window::CursorOptions;
use swish::game::GamePlugin;
use swish::headless::HeadlessSim;
use swish::physics::{Ball, ClockMode, PhysicsClock};
use swish::play::around_the_world::AroundTheWorldPlugin;
use swish::play::controls::ControlsPlugin;
use swish::play::flow::{FlowPlugin, GameState};
use swish::play::horse::HorsePlugin;
use swish::play::replay::ReplayPlugin;
use swish::play::save::SavePlugin;
use swish::scene::builtin;

/// The hoop with no ball and the game's plugins but the window's, from the screen `state`;
/// nothing is saved.
pub fn game_in(state: GameState) -> HeadlessSim {
    game_in_with(state, |_| {})
}

/// As [`game_in`], with more plugins added by `extend` before the first frame.
pub fn game_in_with(state: GameState, extend: impl FnOnce(&mut App)) -> HeadlessSim {
    let mut scene = builtin::hoop();
    scene.balls.clear();
    let mut sim = HeadlessSim::new_with(&scene, |app| {
        app.add_plugins((
            GamePlugin,
            SavePlugin { path: None },
            FlowPlugin,
            AroundTheWorldPlugin,
            HorsePlugin,
            ControlsPlugin,
            ReplayPlugin,
        ))
        .insert_state(state)
        .init_resource::<ButtonInput<KeyCode>>()
        .init_resource::<ButtonInput<MouseButton>>()
        .init_resource::<AccumulatedMouseMotion>()
        .add_message::<AppExit>();
        app.world_mut().spawn((Window::default(), CursorOptions::default()));
        extend(app);
    });
    // The clock follows the frames, as in the game.
    sim.world_mut().resource_mut::<PhysicsClock>().mode = ClockMode::FollowClock;
    frame(&mut sim); // the first state's transition
    sim
}

/// The screen the game is on.
pub fn state(sim: &HeadlessSim) -> GameState {
    *sim.world().resource::<State<GameState>>().get()
}

/// One frame with `key` newly pressed (and still held after).
pub fn press(sim: &mut HeadlessSim, key: KeyCode) {
    sim.world_mut().resource_mut::<ButtonInput<KeyCode>>().press(key);
    frame(sim);
}

/// A key pressed for one frame and let go in the next.
pub fn tap(sim: &mut HeadlessSim, key: KeyCode) {
    press(sim, key);
    release(sim, key);
}

pub fn release(sim: &mut HeadlessSim, key: KeyCode) {
    sim.world_mut().resource_mut::<ButtonInput<KeyCode>>().release(key);
    frame(sim);
}

pub fn frame(sim: &mut HeadlessSim) {
    sim.app.update();
    // What the input plugin does at the start of each frame: no motion until the next is written.
    sim.world_mut().resource_mut::<ButtonInput<KeyCode>>().clear();
    sim.world_mut().resource_mut::<ButtonInput<MouseButton>>().clear();
    *sim.world_mut().resource_mut::<AccumulatedMouseMotion>() = AccumulatedMouseMotion::default();
}

/// One frame in which the mouse moved by `delta` pixels (as the input plugin accumulates it).
pub fn move_mouse(sim: &mut HeadlessSim, delta: Vec2) {
    sim.world_mut().resource_mut::<AccumulatedMouseMotion>().delta = delta;
    frame(sim);
}

pub fn frames(sim: &mut HeadlessSim, count: usize) {
    for _ in 0..count {
        frame(sim);
    }
}

pub fn balls(sim: &mut HeadlessSim) -> Vec<Entity> {
    let world = sim.world_mut();
    world.query_filtered::<Entity, With<Ball>>().iter(world).collect()
}
