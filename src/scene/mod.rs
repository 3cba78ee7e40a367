//! Scenes: what a simulation starts from. A scene is built in (`goal-net`) or read from a RON
//! file (by name from `assets/scenes/`, or by path), validated, and spawned as ECS entities.
//!
//! - `file`: reading a RON scene file, with located errors.
//! - `schema`: the RON format as serde reads it.
//! - `check`: the checks of each section (the nets' beside their builders, in `nets`).
//! - `description`: a validated scene, as the rest of the crate reads it.
//! - `locate`: finds a field's line and column in a RON source; the checker that notes each problem there.
//! - `nets`: generated nets (the seed's goal net, a sheet, a basketball net).
//! - `builtin`: the built-in scenes with contacts: the regulation hoop, the goal net with balls.
//! - `generated`: scenes made from those for measurements and tests (balls through the hoop, a sheet).

pub mod builtin;
mod check;
pub mod description;
pub mod file;
pub mod generated;
pub mod locate;
pub mod nets;
mod schema;

use std::path::{Path, PathBuf};

use bevy::math::DVec3;
use bevy::prelude::*;

pub use check::MAX_GRID_CELLS;
pub use description::{
    BallDescription, HoopNetKnots, HoopNetLayout, ObstacleDescription, ParticleDescription, SceneDescription,
    SpringDescription,
};
pub use file::SceneError;
pub use locate::SceneProblem;

use crate::physics::{Ball, LinearDrag, Mass, Particle, PhysicsSettings, Position, Spring, Velocity};

/// The scene `swish` and `swish play` open: the hoop with the net the resolution study chooses
/// (`builtin::FINE_NET`; `swish chart --only resolution`). `hoop`, its regulation 12 x 8 mesh,
/// stays built in as the fast one (docs/lab.md's resolution study gives its cost and its error).
pub const GAME_SCENE: &str = "hoop-fine";

/// The scenes built into the binary, by name.
pub const BUILT_IN: [&str; 5] = ["goal-net", "goal-net-balls", "hoop", "hoop-fine", "hoop-smooth"];

/// The built-in scene `name`, if there is one.
pub fn built_in(name: &str) -> Option<SceneDescription> {
    match name {
        "goal-net" => {
            let mut scene = SceneDescription::empty("goal-net");
            nets::GoalNet::default().build(&mut scene);
            Some(scene)
        }
        "goal-net-balls" => Some(builtin::goal_net_balls()),
        "hoop" => Some(builtin::hoop()),
        "hoop-fine" => Some(builtin::hoop_fine()),
        "hoop-smooth" => Some(builtin::hoop_smooth()),
        _ => None,
    }
}

/// Where named scene files live: `assets/scenes/` under the working directory, else under the
/// crate's own folder (so `cargo run` and `cargo test` find them from anywhere).
pub fn scene_folders() -> Vec<PathBuf> {
    vec![
        PathBuf::from("assets/scenes"),
        Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes"),
    ]
}

/// Loads a scene by built-in name, by file name in `assets/scenes/` (with or without `.ron`),
/// or by path.
pub fn load(name_or_path: &str) -> Result<SceneDescription, SceneError> {
    if let Some(scene) = built_in(name_or_path) {
        return Ok(scene);
    }
    let as_path = Path::new(name_or_path);
    if as_path.is_file() {
        return file::load_file(as_path);
    }
    for folder in scene_folders() {
        for candidate in [folder.join(name_or_path), folder.join(format!("{name_or_path}.ron"))] {
            if candidate.is_file() {
                return file::load_file(&candidate);
            }
        }
    }
    Err(SceneError::not_found(&BUILT_IN, scene_file_names(), name_or_path))
}

/// Names of the scene files in the first scene folder that exists, for error messages and help.
pub fn scene_file_names() -> Vec<String> {
    for folder in scene_folders() {
        if let Ok(entries) = std::fs::read_dir(&folder) {
            let mut names: Vec<String> = entries
                .filter_map(|e| e.ok())
                .filter_map(|e| e.path().file_stem().map(|s| s.to_string_lossy().into_owned()))
                .collect();
            names.sort();
            return names;
        }
    }
    Vec::new()
}

/// The scene the app was started with, kept so that it can be put back as it was loaded.
#[derive(Resource, Debug, Clone)]
pub struct LoadedScene(pub SceneDescription);

/// Marks the entity that holds a spawned scene's bodies and springs as children.
#[derive(Component, Reflect, Debug, Default)]
#[reflect(Component)]
pub struct SceneRoot;

/// Spawns `scene` into `world`: a root entity named after it, with every particle, spring and
/// ball as a named child; and sets `PhysicsSettings` to the scene's dt, integrator, gravity and air.
pub fn spawn(world: &mut World, scene: &SceneDescription) -> Entity {
    {
        let mut settings = world.get_resource_or_insert_with(PhysicsSettings::default);
        settings.dt = scene.dt;
        settings.integrator = scene.integrator;
        settings.xpbd_substeps = scene.xpbd_substeps;
        settings.gravity = scene.gravity;
        settings.air = scene.air;
    }
    world.insert_resource(scene.contacts);
    let root = world
        .spawn((
            Name::new(format!("scene {}", scene.name)),
            SceneRoot,
            Transform::IDENTITY,
            Visibility::default(),
        ))
        .id();
    let particles: Vec<Entity> = scene
        .particles
        .iter()
        .map(|p| {
            world
                .spawn((
                    Name::new(p.name.clone()),
                    Particle { pinned: p.pinned },
                    Position(p.position),
                    Velocity(if p.pinned { DVec3::ZERO } else { p.velocity }),
                    Mass(p.mass),
                    LinearDrag(p.drag),
                    Transform::from_translation(p.position.as_vec3()),
                    ChildOf(root),
                ))
                .id()
        })
        .collect();
    for s in &scene.springs {
        let end = |i: usize| scene.particles[i].name.trim_start_matches("knot ");
        let name = if s.tension_only {
            format!("cord {} - {}", end(s.a), end(s.b))
        } else {
            format!("{} spring {} - {}", s.kind.label(), end(s.a), end(s.b))
        };
        world.spawn((
            Name::new(name),
            Spring {
                a: particles[s.a],
                b: particles[s.b],
                rest_length: s.rest_length,
                stiffness: s.stiffness,
                damping: s.damping,
                kind: s.kind,
                tension_only: s.tension_only,
            },
            ChildOf(root),
        ));
    }
    for net in &scene.hoop_nets {
        let (loops, rows) = net.mesh;
        let end = net.first_knot + (loops * (rows + 1)) as usize;
        // A net whose knots were taken out of the description (a bare rim) is not drawn as one.
        let Some(knots) = particles.get(net.first_knot..end) else {
            continue;
        };
        world.spawn((
            Name::new("hoop net"),
            HoopNetKnots {
                knots: knots.to_vec(),
                mesh: net.mesh,
                drawn_cords: net.drawn_cords,
            },
            ChildOf(root),
        ));
    }
    for o in &scene.obstacles {
        world.spawn((Name::new(o.name.clone()), o.obstacle, ChildOf(root)));
    }
    for b in &scene.balls {
        world.spawn((
            Name::new(b.name.clone()),
            Ball {
                radius: b.radius,
                inertia: b.inertia,
            },
            Position(b.position),
            Velocity(b.velocity),
            crate::physics::AngularVelocity(b.angular_velocity),
            Mass(b.mass),
            Transform::from_translation(b.position.as_vec3()),
            ChildOf(root),
        ));
    }
    root
}

/// Applies one `--set KEY=VALUE` to every matching element of the scene:
/// `ks=` and `kd=` (every spring), `mass=` (every particle), `gravity=X,Y,Z`.
pub fn apply_setting(scene: &mut SceneDescription, assignment: &str) -> Result<(), String> {
    let (key, value) = assignment
        .split_once('=')
        .ok_or_else(|| format!("`{assignment}` is not KEY=VALUE (keys: ks, kd, mass, gravity)"))?;
    let number = |what: &str| -> Result<f64, String> {
        value
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{what}: `{value}` is not a finite number"))
    };
    match key.trim() {
        "ks" => {
            let ks = number("ks")?;
            if ks < 0.0 {
                return Err(format!("ks must be >= 0, got {ks}"));
            }
            scene.springs.iter_mut().for_each(|s| s.stiffness = ks);
        }
        "kd" => {
            let kd = number("kd")?;
            if kd < 0.0 {
                return Err(format!("kd must be >= 0, got {kd}"));
            }
            scene.springs.iter_mut().for_each(|s| s.damping = kd);
        }
        "mass" => {
            let mass = number("mass")?;
            if mass <= 0.0 {
                return Err(format!("mass must be > 0, got {mass}"));
            }
            scene.particles.iter_mut().for_each(|p| p.mass = mass);
        }
        "gravity" => {
            let parts: Vec<f64> = value
                .split(',')
                .map(|p| p.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| format!("gravity: `{value}` is not X,Y,Z"))?;
            match parts[..] {
                [x, y, z] if [x, y, z].iter().all(|v| v.is_finite()) => scene.gravity = DVec3::new(x, y, z),
                _ => {
                    return Err(format!("gravity: `{value}` is not three finite numbers X,Y,Z"));
                }
            }
        }
        other => {
            return Err(format!("unknown setting `{other}` (keys: ks, kd, mass, gravity)"));
        }
    }
    Ok(())
}
