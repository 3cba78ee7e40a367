//! What the overlay's panels change, as plain functions on the `World`, so that the minimal-app
//! tests drive them exactly as the sliders do. Every value is clamped to a range where the
//! physics stays meaningful: no slider (or typed number) can hand the solver a NaN, a negative
//! mass or a zero dt. Each change lands in a component or resource, so it takes effect on the
//! next step; an edited spring or mass makes the sync lay the solver out anew, which bumps
//! `PhysicsState::revision`, which re-runs the dt_max prediction.

use std::ops::RangeInclusive;

use bevy::math::DVec3;
use bevy::prelude::*;

use crate::physics::contacts::{ContactSettings, Material, StaticObstacle, SurfacePart};
use crate::physics::{Ball, ClockMode, Integrator, Mass, Particle, PhysicsClock, PhysicsSettings, Spring, SpringKind};
use crate::scene::{self, LoadedScene, SceneRoot};

/// The physics step, s: the dt slider runs from 0.01 to 20 ms on a log scale.
pub const DT_RANGE: RangeInclusive<f64> = 1e-5..=0.02;
/// Spring stiffness ks, N/m (the seed's 2500 sits in the middle of the stability map's range).
pub const STIFFNESS_RANGE: RangeInclusive<f64> = 0.0..=1e7;
/// Damping kd, N s/m.
pub const DAMPING_RANGE: RangeInclusive<f64> = 0.0..=1e4;
/// The mass of one knot, kg.
pub const KNOT_MASS_RANGE: RangeInclusive<f64> = 1e-4..=100.0;
/// Each component of gravity, m/s^2 (five g either way).
pub const GRAVITY_RANGE: RangeInclusive<f64> = -50.0..=50.0;
pub const RESTITUTION_RANGE: RangeInclusive<f64> = 0.0..=1.0;
pub const FRICTION_RANGE: RangeInclusive<f64> = 0.0..=2.0;
/// Simulated seconds per real second (slow motion down to 1/100).
pub const TIME_SCALE_RANGE: RangeInclusive<f64> = 0.01..=2.0;

/// `value` inside `range`; a non-finite value becomes `fallback` (itself clamped).
pub fn clamped(value: f64, range: &RangeInclusive<f64>, fallback: f64) -> f64 {
    let value = if value.is_finite() { value } else { fallback };
    if value.is_finite() {
        value.clamp(*range.start(), *range.end())
    } else {
        *range.start()
    }
}

/// Sets the physics step (s), clamped to [`DT_RANGE`]. Returns the dt set.
pub fn set_dt(world: &mut World, dt: f64) -> f64 {
    let mut settings = world.resource_mut::<PhysicsSettings>();
    settings.dt = clamped(dt, &DT_RANGE, settings.dt);
    settings.dt
}

pub fn set_integrator(world: &mut World, integrator: Integrator) {
    world.resource_mut::<PhysicsSettings>().integrator = integrator;
}

/// XPBD's substeps per step the slider offers.
pub const SUBSTEPS_RANGE: std::ops::RangeInclusive<u32> = 1..=64;

/// Sets XPBD's substeps per step, clamped to [`SUBSTEPS_RANGE`].
pub fn set_xpbd_substeps(world: &mut World, substeps: u32) -> u32 {
    let mut settings = world.resource_mut::<PhysicsSettings>();
    settings.xpbd_substeps = substeps.clamp(*SUBSTEPS_RANGE.start(), *SUBSTEPS_RANGE.end());
    settings.xpbd_substeps
}

/// Sets every component of gravity, each clamped to [`GRAVITY_RANGE`].
pub fn set_gravity(world: &mut World, gravity: DVec3) -> DVec3 {
    let mut settings = world.resource_mut::<PhysicsSettings>();
    let old = settings.gravity;
    settings.gravity = DVec3::new(
        clamped(gravity.x, &GRAVITY_RANGE, old.x),
        clamped(gravity.y, &GRAVITY_RANGE, old.y),
        clamped(gravity.z, &GRAVITY_RANGE, old.z),
    );
    settings.gravity
}

/// Slow motion: simulated (virtual) seconds per real second, clamped to [`TIME_SCALE_RANGE`].
pub fn set_time_scale(world: &mut World, scale: f64) -> f64 {
    let mut time = world.resource_mut::<Time<Virtual>>();
    let scale = clamped(scale, &TIME_SCALE_RANGE, time.relative_speed_f64());
    time.set_relative_speed_f64(scale);
    scale
}

/// Sets the backspin every throw leaves the hand with (rev/s), clamped to
/// `game::RELEASE_SPIN_RANGE` (the game's Z and X keys step it). Returns the spin set.
pub fn set_release_spin(world: &mut World, rev_per_s: f64) -> f64 {
    let mut spin = world.get_resource_or_insert_with(crate::game::ReleaseSpin::default);
    spin.rev_per_s = crate::game::clamped_release_spin(rev_per_s);
    spin.rev_per_s
}

/// Puts air on the balls (a basketball's drag and lift at sea level: `Air::BASKETBALL`) or
/// takes it away.
pub fn set_air(world: &mut World, on: bool) {
    world.resource_mut::<PhysicsSettings>().air = on.then_some(crate::physics::air::Air::BASKETBALL);
}

/// Pauses or resumes the physics (the game's P key does the same).
pub fn set_paused(world: &mut World, paused: bool) {
    world.resource_mut::<PhysicsClock>().mode = if paused {
        ClockMode::Paused
    } else {
        ClockMode::FollowClock
    };
}

/// Runs exactly one physics step at the next fixed tick, then holds still.
pub fn single_step(world: &mut World) {
    world.resource_mut::<PhysicsClock>().mode = ClockMode::Manual { pending_steps: 1 };
}

pub fn is_paused(world: &World) -> bool {
    !matches!(world.resource::<PhysicsClock>().mode, ClockMode::FollowClock)
}

/// The springs of one kind, summarised for the model panel.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpringKindSummary {
    pub count: usize,
    /// The median stiffness and damping: a net whose cords differ in length differs in ks too
    /// (ks = EA / L), so the panel shows the median and scales them all.
    pub stiffness: f64,
    pub damping: f64,
}

pub fn spring_kind_summary(world: &mut World, kind: SpringKind) -> SpringKindSummary {
    let mut springs = world.query::<&Spring>();
    let (mut ks, mut kd): (Vec<f64>, Vec<f64>) = springs
        .iter(world)
        .filter(|s| s.kind == kind)
        .map(|s| (s.stiffness, s.damping))
        .unzip();
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(0.0)
    };
    SpringKindSummary {
        count: ks.len(),
        stiffness: median(&mut ks),
        damping: median(&mut kd),
    }
}

/// Sets the median ks and kd of the springs of `kind`: every spring is scaled by the same
/// factor, so their ratios (ks = EA / L along a net of unequal cords) stay. From a median of
/// zero every spring gets the new value. Both are clamped to their ranges.
pub fn set_spring_kind(world: &mut World, kind: SpringKind, stiffness: f64, damping: f64) {
    let old = spring_kind_summary(world, kind);
    let stiffness = clamped(stiffness, &STIFFNESS_RANGE, old.stiffness);
    let damping = clamped(damping, &DAMPING_RANGE, old.damping);
    let rescale = |value: f64, old_median: f64, new_median: f64, range: &RangeInclusive<f64>| {
        let scaled = if old_median > 0.0 {
            value * (new_median / old_median)
        } else {
            new_median
        };
        clamped(scaled, range, new_median)
    };
    let mut springs = world.query::<&mut Spring>();
    for mut spring in springs.iter_mut(world) {
        if spring.kind != kind {
            continue;
        }
        let ks = rescale(spring.stiffness, old.stiffness, stiffness, &STIFFNESS_RANGE);
        let kd = rescale(spring.damping, old.damping, damping, &DAMPING_RANGE);
        // Only a real change marks the spring changed (and so rebuilds the solver).
        if ks != spring.stiffness || kd != spring.damping {
            spring.stiffness = ks;
            spring.damping = kd;
        }
    }
}

/// The median mass of the knots (a hoop net's knots carry their cords' shares, so they differ).
pub fn knot_mass(world: &mut World) -> Option<f64> {
    let mut knots = world.query_filtered::<&Mass, With<Particle>>();
    let mut masses: Vec<f64> = knots.iter(world).map(|m| m.0).collect();
    masses.sort_by(f64::total_cmp);
    masses.get(masses.len() / 2).copied()
}

/// Sets the knots' median mass to `mass` kg, clamped to [`KNOT_MASS_RANGE`]: every knot is
/// scaled by the same factor, so the net keeps how its mass is spread.
pub fn set_knot_mass(world: &mut World, mass: f64) -> f64 {
    let old = knot_mass(world).unwrap_or(*KNOT_MASS_RANGE.start());
    let mass = clamped(mass, &KNOT_MASS_RANGE, old);
    let mut knots = world.query_filtered::<&mut Mass, With<Particle>>();
    for mut m in knots.iter_mut(world) {
        let scaled = if m.0 == old {
            mass
        } else {
            clamped(m.0 * (mass / old), &KNOT_MASS_RANGE, mass)
        };
        if m.0 != scaled {
            m.0 = scaled;
        }
    }
    mass
}

/// A pair of things that touch, with its own restitution and friction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ContactPair {
    BallBall,
    BallNet,
    /// A ball against one part of the court.
    Ball(SurfacePart),
    /// The net's knots against one part of the court.
    Net(SurfacePart),
}

impl ContactPair {
    pub fn label(self) -> String {
        let part = |p: SurfacePart| format!("{p:?}").to_lowercase();
        match self {
            ContactPair::BallBall => "ball - ball".into(),
            ContactPair::BallNet => "ball - net".into(),
            ContactPair::Ball(p) => format!("ball - {}", part(p)),
            ContactPair::Net(p) => format!("net - {}", part(p)),
        }
    }
}

/// Every contact pair the current scene has, with its material (from the first obstacle of
/// each part).
pub fn contact_pairs(world: &mut World) -> Vec<(ContactPair, Material)> {
    let settings = *world.resource::<ContactSettings>();
    let mut pairs = vec![
        (ContactPair::BallBall, settings.ball_ball),
        (ContactPair::BallNet, settings.ball_net),
    ];
    let mut obstacles = world.query::<&StaticObstacle>();
    let mut by_part: Vec<StaticObstacle> = Vec::new();
    for obstacle in obstacles.iter(world) {
        if !by_part.iter().any(|o| o.part == obstacle.part) {
            by_part.push(*obstacle);
        }
    }
    by_part.sort_by_key(|o| o.part as u8);
    for o in &by_part {
        pairs.push((ContactPair::Ball(o.part), o.ball));
    }
    for o in &by_part {
        pairs.push((ContactPair::Net(o.part), o.net));
    }
    pairs
}

/// Sets the restitution and friction of one pair (on every obstacle of that part), clamped.
pub fn set_material(world: &mut World, pair: ContactPair, material: Material) -> Material {
    let material = Material::new(
        clamped(material.restitution, &RESTITUTION_RANGE, 0.5),
        clamped(material.friction, &FRICTION_RANGE, 0.3),
    );
    match pair {
        ContactPair::BallBall => world.resource_mut::<ContactSettings>().ball_ball = material,
        ContactPair::BallNet => world.resource_mut::<ContactSettings>().ball_net = material,
        ContactPair::Ball(part) | ContactPair::Net(part) => {
            let mut obstacles = world.query::<&mut StaticObstacle>();
            for mut o in obstacles.iter_mut(world) {
                if o.part != part {
                    continue;
                }
                let slot = if matches!(pair, ContactPair::Ball(_)) {
                    &mut o.ball
                } else {
                    &mut o.net
                };
                if *slot != material {
                    *slot = material;
                }
            }
        }
    }
    material
}

/// Puts the scene back as it was loaded: the net at rest where it started, the scene's own
/// settings, and no balls in play. The score is the player's and stays. The physics clock
/// starts over, so a blown-up run (with `BlowUpPolicy::Stop`) can be tried again.
pub fn reset_scene(world: &mut World) {
    let Some(scene) = world.get_resource::<LoadedScene>().map(|s| s.0.clone()) else {
        return;
    };
    let mut roots = world.query_filtered::<Entity, With<SceneRoot>>();
    let roots: Vec<Entity> = roots.iter(world).collect();
    for root in roots {
        world.entity_mut(root).despawn();
    }
    let mut balls = world.query_filtered::<Entity, With<Ball>>();
    let balls: Vec<Entity> = balls.iter(world).collect();
    for ball in balls {
        if let Ok(entity) = world.get_entity_mut(ball) {
            entity.despawn();
        }
    }
    let policy = world.resource::<PhysicsSettings>().on_blow_up;
    scene::spawn(world, &scene);
    world.resource_mut::<PhysicsSettings>().on_blow_up = policy;
    let mode = world.resource::<PhysicsClock>().mode;
    *world.resource_mut::<PhysicsClock>() = PhysicsClock { mode, ..default() };
}
