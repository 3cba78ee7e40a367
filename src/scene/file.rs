//! The RON scene format, and its validation with errors that name the file, line, column and field.
//!
//! ```ron
//! Scene(
//!     gravity: (0.0, -9.8, 0.0),      // m/s^2; default the seed's
//!     dt: 0.001,                      // s; default 1 ms
//!     integrator: "rk4",              // explicit-euler | symplectic-euler | verlet | rk4 | implicit-euler
//!     nets: [GoalNet(counts: (10, 20, 35)), Sheet(origin: (0.0, 3.0, 0.0))],
//!     particles: [(position: (0.0, 2.0, 0.0), mass: 0.2, pinned: true, name: "top"), (position: (0.0, 1.0, 0.0), mass: 0.2)],
//!     springs: [(a: 0, b: 1, stiffness: 2500.0, damping: 50.0)],   // a, b index `particles`
//!     balls: [(position: (1.0, 3.0, 0.0), velocity: (0.0, 0.0, 0.0), radius: 0.12, mass: 0.6)],
//! )
//! ```

use std::fmt;
use std::path::Path;

use bevy::math::DVec3;
use serde::Deserialize;

use super::ObstacleDescription;
use super::locate::{FieldPath, locate};
use super::nets::{GoalNet, HoopNet, Sheet};
use super::{BallDescription, ParticleDescription, SceneDescription, SpringDescription};
use crate::physics::contacts::{CordContact, Material, Shape, StaticObstacle, SurfacePart, materials};
use crate::physics::{DEFAULT_DT, Integrator, SpringKind};

type Vector = (f64, f64, f64);

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "Scene")]
struct SceneFile {
    #[serde(default)]
    name: String,
    #[serde(default = "default_gravity")]
    gravity: Vector,
    #[serde(default = "seed_dt")]
    dt: f64,
    #[serde(default)]
    integrator: Option<String>,
    #[serde(default)]
    nets: Vec<NetFile>,
    #[serde(default)]
    particles: Vec<ParticleFile>,
    #[serde(default)]
    springs: Vec<SpringFile>,
    #[serde(default)]
    balls: Vec<BallFile>,
    #[serde(default)]
    planes: Vec<PlaneFile>,
    #[serde(default)]
    boxes: Vec<BoxFile>,
    #[serde(default)]
    tori: Vec<TorusFile>,
    #[serde(default)]
    contacts: Option<ContactsFile>,
}

/// A half-space: solid below the plane through `point` with outward `normal` (need not be unit).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlaneFile {
    #[serde(default)]
    name: String,
    point: Vector,
    normal: Vector,
    #[serde(default)]
    part: SurfacePart,
    /// Default by part: the real-data ball material of a floor, rim or backboard.
    #[serde(default)]
    ball: Option<Material>,
    /// Default: the seed's 0.5 and 0.3.
    #[serde(default)]
    net: Option<Material>,
}

/// An axis-aligned solid box.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxFile {
    #[serde(default)]
    name: String,
    center: Vector,
    half_extents: Vector,
    #[serde(default)]
    part: SurfacePart,
    #[serde(default)]
    ball: Option<Material>,
    #[serde(default)]
    net: Option<Material>,
}

/// A solid torus: the circle of `major_radius` about `axis` through `center`, swept by `minor_radius`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TorusFile {
    #[serde(default)]
    name: String,
    center: Vector,
    axis: Vector,
    major_radius: f64,
    minor_radius: f64,
    #[serde(default)]
    part: SurfacePart,
    #[serde(default)]
    ball: Option<Material>,
    #[serde(default)]
    net: Option<Material>,
}

/// The contact parameters not tied to a shape; each defaults as in `ContactSettings::default`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactsFile {
    #[serde(default)]
    ball_ball: Option<Material>,
    #[serde(default)]
    ball_net: Option<Material>,
    #[serde(default)]
    cord_radius: Option<f64>,
    #[serde(default)]
    resting_speed: Option<f64>,
    /// `Impulse` (the default) or `Penalty(stiffness: N/m^3, samples: points per cord)`.
    #[serde(default)]
    cord_contact: Option<CordContact>,
}

/// The most contact points a cord may have.
const MAX_CORD_SAMPLES: u32 = 64;

fn default_gravity() -> Vector {
    (0.0, -9.8, 0.0)
}

fn seed_dt() -> f64 {
    DEFAULT_DT
}

#[derive(Debug, Deserialize)]
enum NetFile {
    GoalNet(GoalNet),
    Sheet(Sheet),
    HoopNet(HoopNet),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParticleFile {
    position: Vector,
    #[serde(default)]
    velocity: Vector,
    mass: f64,
    #[serde(default)]
    pinned: bool,
    /// Linear drag, N s/m.
    #[serde(default)]
    drag: f64,
    #[serde(default)]
    name: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpringFile {
    a: usize,
    b: usize,
    stiffness: f64,
    #[serde(default)]
    damping: f64,
    /// Default: the distance between the ends as placed. `rest_length: 0.5` or `Some(0.5)`.
    #[serde(default)]
    rest_length: Option<f64>,
    #[serde(default)]
    kind: SpringKind,
    /// A cord that only pulls.
    #[serde(default)]
    tension_only: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BallFile {
    position: Vector,
    #[serde(default)]
    velocity: Vector,
    radius: f64,
    mass: f64,
    #[serde(default)]
    name: String,
}

/// One thing wrong in a scene, where it is and what it is.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneProblem {
    pub line: usize,
    pub column: usize,
    /// The field, as a path such as `springs[2].b` (empty for the file as a whole).
    pub field: String,
    pub message: String,
}

/// Why a scene could not be loaded: a missing file, or every problem found in it.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    pub file: String,
    pub problems: Vec<SceneProblem>,
    /// Set when there is no such scene or file at all.
    pub not_found: Option<String>,
}

impl SceneError {
    pub(super) fn not_found(name: &str) -> Self {
        let files = super::scene_file_names();
        let message = format!(
            "no built-in scene and no file named `{name}` (built in: {}; in assets/scenes: {})",
            super::BUILT_IN.join(", "),
            if files.is_empty() {
                "none".to_owned()
            } else {
                files.join(", ")
            }
        );
        Self {
            file: name.to_owned(),
            problems: Vec::new(),
            not_found: Some(message),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(message) = &self.not_found {
            return write!(f, "{message}");
        }
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            let field = if p.field.is_empty() {
                String::new()
            } else {
                format!(" {}:", p.field)
            };
            write!(f, "{}:{}:{}:{} {}", self.file, p.line, p.column, field, p.message)?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

/// Reads and validates the scene file at `path`.
pub fn load_file(path: &Path) -> Result<SceneDescription, SceneError> {
    let file = path.display().to_string();
    let source = std::fs::read_to_string(path).map_err(|e| SceneError {
        file: file.clone(),
        problems: vec![SceneProblem {
            line: 1,
            column: 1,
            field: String::new(),
            message: format!("cannot read the file: {e}"),
        }],
        not_found: None,
    })?;
    let default_name = path
        .file_stem()
        .map_or_else(|| file.clone(), |s| s.to_string_lossy().into_owned());
    parse(&source, &default_name).map_err(|problems| SceneError {
        file,
        problems,
        not_found: None,
    })
}

/// Parses and validates a RON scene; `default_name` names it when the file does not.
pub fn parse(source: &str, default_name: &str) -> Result<SceneDescription, Vec<SceneProblem>> {
    let scene_file = deserialize(source).map_err(|p| vec![p])?;
    let mut checker = Checker {
        source,
        problems: Vec::new(),
    };
    let scene = checker.build(scene_file, default_name);
    if checker.problems.is_empty() {
        Ok(scene)
    } else {
        Err(checker.problems)
    }
}

fn deserialize(source: &str) -> Result<SceneFile, SceneProblem> {
    let spanned = |e: ron::error::SpannedError, field: String| SceneProblem {
        line: e.span.start.line,
        column: e.span.start.col,
        field,
        message: e.code.to_string(),
    };
    // `rest_length: 0.5` as well as `Some(0.5)`, and `GoalNet(counts: ...)` for `GoalNet((counts: ...))`.
    let options = ron::Options::default().with_default_extension(
        ron::extensions::Extensions::IMPLICIT_SOME | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES,
    );
    let mut deserializer =
        ron::Deserializer::from_str_with_options(source, &options).map_err(|e| spanned(e, String::new()))?;
    match serde_path_to_error::deserialize::<_, SceneFile>(&mut deserializer) {
        Ok(scene) => match deserializer.end() {
            Ok(()) => Ok(scene),
            Err(code) => Err(spanned(deserializer.span_error(code), String::new())),
        },
        Err(e) => {
            let path = e.path().to_string();
            let field = if path == "." { String::new() } else { path };
            Err(spanned(deserializer.span_error(e.into_inner()), field))
        }
    }
}

/// The most grid points a generated net may span (a 100 x 100 x 100 box, or a 1000 x 1000 sheet).
pub const MAX_GRID_CELLS: u64 = 1_000_000;

/// `name`, or the fallback when the file left it out.
fn name_or(name: &str, fallback: impl FnOnce() -> String) -> String {
    if name.is_empty() { fallback() } else { name.to_owned() }
}

/// Runs every check on the parsed file, noting each problem at its place in the source.
struct Checker<'a> {
    source: &'a str,
    problems: Vec<SceneProblem>,
}

impl Checker<'_> {
    fn problem(&mut self, path: &FieldPath, message: impl Into<String>) {
        let (line, column) = locate(self.source, path);
        self.problems.push(SceneProblem {
            line,
            column,
            field: path.to_string(),
            message: message.into(),
        });
    }

    fn finite(&mut self, path: &FieldPath, value: f64) -> bool {
        if value.is_finite() {
            true
        } else {
            self.problem(path, format!("must be a finite number, got {value}"));
            false
        }
    }

    fn vector(&mut self, path: &FieldPath, (x, y, z): Vector) -> DVec3 {
        if ![x, y, z].iter().all(|v| v.is_finite()) {
            self.problem(path, format!("must be three finite numbers, got ({x}, {y}, {z})"));
        }
        DVec3::new(x, y, z)
    }

    fn positive(&mut self, path: &FieldPath, value: f64) {
        if self.finite(path, value) && value <= 0.0 {
            self.problem(path, format!("must be greater than zero, got {value}"));
        }
    }

    fn non_negative(&mut self, path: &FieldPath, value: f64) {
        if self.finite(path, value) && value < 0.0 {
            self.problem(path, format!("must not be negative, got {value}"));
        }
    }

    fn build(&mut self, file: SceneFile, default_name: &str) -> SceneDescription {
        let root = FieldPath::default();
        let mut scene = SceneDescription::empty(name_or(&file.name, || default_name.to_owned()));
        scene.gravity = self.vector(&root.field("gravity"), file.gravity);
        scene.dt = file.dt;
        self.positive(&root.field("dt"), file.dt);
        if let Some(name) = &file.integrator {
            match name.parse::<Integrator>() {
                Ok(integrator) => scene.integrator = integrator,
                Err(e) => self.problem(&root.field("integrator"), e.to_string()),
            }
        }

        for (i, net) in file.nets.iter().enumerate() {
            let path = root.field("nets").index(i);
            let before = self.problems.len();
            match net {
                NetFile::GoalNet(net) => {
                    self.vector(&path.field("origin"), net.origin);
                    self.vector(&path.field("size"), net.size);
                    self.net_common(
                        &path,
                        [net.size.0, net.size.1, net.size.2],
                        &[net.counts.0, net.counts.1, net.counts.2],
                        net.mass,
                        net.stiffness,
                        net.damping,
                    );
                    if self.problems.len() == before {
                        net.build(&mut scene);
                    }
                }
                NetFile::HoopNet(net) => {
                    self.vector(&path.field("rim_center"), net.rim_center);
                    for (field, value) in [
                        ("rim_radius", net.rim_radius),
                        ("length", net.length),
                        ("bottom_radius", net.bottom_radius),
                        ("mass", net.mass),
                    ] {
                        self.positive(&path.field(field), value);
                    }
                    self.non_negative(&path.field("axial_stiffness"), net.axial_stiffness);
                    self.non_negative(&path.field("axial_damping"), net.axial_damping);
                    self.non_negative(&path.field("drag"), net.drag);
                    let (loops, rows) = (HoopNet::LOOPS, HoopNet::ROWS);
                    if !loops.contains(&net.loops) {
                        self.problem(
                            &path.field("loops"),
                            format!(
                                "must be between {} and {}, got {}",
                                loops.start(),
                                loops.end(),
                                net.loops
                            ),
                        );
                    }
                    if !rows.contains(&net.rows) {
                        self.problem(
                            &path.field("rows"),
                            format!("must be between {} and {}, got {}", rows.start(), rows.end(), net.rows),
                        );
                    }
                    if self.problems.len() == before {
                        net.build(&mut scene);
                    }
                }
                NetFile::Sheet(net) => {
                    self.vector(&path.field("origin"), net.origin);
                    self.net_common(
                        &path,
                        [net.size.0, net.size.1],
                        &[net.counts.0, net.counts.1],
                        net.mass,
                        net.stiffness,
                        net.damping,
                    );
                    if self.problems.len() == before {
                        net.build(&mut scene);
                    }
                }
            }
        }

        let first_explicit = scene.particles.len();
        for (i, p) in file.particles.iter().enumerate() {
            let path = root.field("particles").index(i);
            let position = self.vector(&path.field("position"), p.position);
            let velocity = self.vector(&path.field("velocity"), p.velocity);
            self.positive(&path.field("mass"), p.mass);
            self.non_negative(&path.field("drag"), p.drag);
            scene.particles.push(ParticleDescription {
                name: name_or(&p.name, || format!("particle {i}")),
                position,
                velocity,
                mass: p.mass,
                pinned: p.pinned,
                drag: p.drag,
            });
        }

        let count = file.particles.len();
        for (i, s) in file.springs.iter().enumerate() {
            let path = root.field("springs").index(i);
            let mut ends_ok = true;
            for (end, index) in [("a", s.a), ("b", s.b)] {
                if index >= count {
                    ends_ok = false;
                    self.problem(
                        &path.field(end),
                        format!(
                            "particle index {index} is out of range: the scene has {count} particles (0 to {})",
                            count.saturating_sub(1) as i64 - i64::from(count == 0)
                        ),
                    );
                }
            }
            if ends_ok && s.a == s.b {
                ends_ok = false;
                self.problem(
                    &path.field("b"),
                    format!("a spring needs two different particles, both ends are {}", s.a),
                );
            }
            self.non_negative(&path.field("stiffness"), s.stiffness);
            self.non_negative(&path.field("damping"), s.damping);
            let (a, b) = (first_explicit + s.a, first_explicit + s.b);
            let rest_length = match s.rest_length {
                Some(rest) => {
                    self.positive(&path.field("rest_length"), rest);
                    rest
                }
                None if ends_ok => {
                    let rest = scene.particles[a].position.distance(scene.particles[b].position);
                    if rest.is_nan() || rest <= 0.0 {
                        self.problem(&path, format!("particles {} and {} are at the same place, so the rest length would be zero (give rest_length)", s.a, s.b));
                    }
                    rest
                }
                None => 0.0,
            };
            if ends_ok {
                scene.springs.push(SpringDescription {
                    a,
                    b,
                    rest_length,
                    stiffness: s.stiffness,
                    damping: s.damping,
                    kind: s.kind,
                    tension_only: s.tension_only,
                });
            }
        }

        for (i, ball) in file.balls.iter().enumerate() {
            let path = root.field("balls").index(i);
            let position = self.vector(&path.field("position"), ball.position);
            let velocity = self.vector(&path.field("velocity"), ball.velocity);
            self.positive(&path.field("radius"), ball.radius);
            self.positive(&path.field("mass"), ball.mass);
            scene.balls.push(BallDescription {
                name: name_or(&ball.name, || format!("ball {i}")),
                position,
                velocity,
                radius: ball.radius,
                mass: ball.mass,
            });
        }
        for (i, plane) in file.planes.iter().enumerate() {
            let path = root.field("planes").index(i);
            let point = self.vector(&path.field("point"), plane.point);
            let normal = self.direction(&path.field("normal"), plane.normal);
            let shape = Shape::Plane { point, normal };
            let name = name_or(&plane.name, || format!("plane {i}"));
            self.obstacle(&mut scene, &path, name, shape, plane.part, plane.ball, plane.net);
        }
        for (i, solid) in file.boxes.iter().enumerate() {
            let path = root.field("boxes").index(i);
            let center = self.vector(&path.field("center"), solid.center);
            let half_extents = self.vector(&path.field("half_extents"), solid.half_extents);
            if half_extents.min_element() <= 0.0 {
                self.problem(
                    &path.field("half_extents"),
                    format!("every half extent must be greater than zero, got {half_extents}"),
                );
            }
            let shape = Shape::Box { center, half_extents };
            let name = name_or(&solid.name, || format!("box {i}"));
            self.obstacle(&mut scene, &path, name, shape, solid.part, solid.ball, solid.net);
        }
        for (i, torus) in file.tori.iter().enumerate() {
            let path = root.field("tori").index(i);
            let center = self.vector(&path.field("center"), torus.center);
            let axis = self.direction(&path.field("axis"), torus.axis);
            self.positive(&path.field("major_radius"), torus.major_radius);
            self.positive(&path.field("minor_radius"), torus.minor_radius);
            let shape = Shape::Torus {
                center,
                axis,
                major_radius: torus.major_radius,
                minor_radius: torus.minor_radius,
            };
            let name = name_or(&torus.name, || format!("torus {i}"));
            self.obstacle(&mut scene, &path, name, shape, torus.part, torus.ball, torus.net);
        }
        if let Some(contacts) = &file.contacts {
            let path = root.field("contacts");
            if let Some(m) = contacts.ball_ball {
                scene.contacts.ball_ball = self.material(&path.field("ball_ball"), m);
            }
            if let Some(m) = contacts.ball_net {
                scene.contacts.ball_net = self.material(&path.field("ball_net"), m);
            }
            if let Some(radius) = contacts.cord_radius {
                self.non_negative(&path.field("cord_radius"), radius);
                scene.contacts.cord_radius = radius;
            }
            if let Some(speed) = contacts.resting_speed {
                self.non_negative(&path.field("resting_speed"), speed);
                scene.contacts.resting_speed = speed;
            }
            if let Some(contact) = contacts.cord_contact {
                if let CordContact::Penalty { stiffness, samples } = contact {
                    let path = path.field("cord_contact");
                    self.positive(&path.field("stiffness"), stiffness);
                    if !(1..=MAX_CORD_SAMPLES).contains(&samples) {
                        self.problem(
                            &path.field("samples"),
                            format!("must be from 1 to {MAX_CORD_SAMPLES} contact points per cord, got {samples}"),
                        );
                    }
                }
                scene.contacts.cord_contact = contact;
            }
        }
        scene
    }

    /// A direction: finite and not zero; returned as a unit vector.
    fn direction(&mut self, path: &FieldPath, value: Vector) -> DVec3 {
        let v = self.vector(path, value);
        if v.is_finite() && v.length() <= 1e-12 {
            self.problem(path, "must not be the zero vector");
            return DVec3::Y;
        }
        v.normalize_or(DVec3::Y)
    }

    /// A material: restitution in [0, 1], friction at least 0.
    fn material(&mut self, path: &FieldPath, material: Material) -> Material {
        let restitution = path.field("restitution");
        if self.finite(&restitution, material.restitution) && !(0.0..=1.0).contains(&material.restitution) {
            self.problem(
                &restitution,
                format!("must be between 0 and 1, got {}", material.restitution),
            );
        }
        self.non_negative(&path.field("friction"), material.friction);
        material
    }

    #[allow(clippy::too_many_arguments)]
    fn obstacle(
        &mut self,
        scene: &mut SceneDescription,
        path: &FieldPath,
        name: String,
        shape: Shape,
        part: SurfacePart,
        ball: Option<Material>,
        net: Option<Material>,
    ) {
        let default_ball = match part {
            SurfacePart::Floor | SurfacePart::Other => materials::BALL_FLOOR,
            SurfacePart::Rim => materials::BALL_RIM,
            SurfacePart::Backboard | SurfacePart::Pole => materials::BALL_BACKBOARD,
        };
        let ball = self.material(&path.field("ball"), ball.unwrap_or(default_ball));
        let net = self.material(&path.field("net"), net.unwrap_or(materials::GOAL_NET));
        scene.obstacles.push(ObstacleDescription {
            name,
            obstacle: StaticObstacle { shape, part, ball, net },
        });
    }

    fn net_common(
        &mut self,
        path: &FieldPath,
        size: impl IntoIterator<Item = f64>,
        counts: &[u32],
        mass: f64,
        stiffness: f64,
        damping: f64,
    ) {
        for extent in size {
            if self.finite(&path.field("size"), extent) && extent <= 0.0 {
                self.problem(
                    &path.field("size"),
                    format!("every extent must be greater than zero, got {extent}"),
                );
            }
        }
        if let Some(&count) = counts.iter().find(|&&c| !(3..=1000).contains(&c)) {
            self.problem(
                &path.field("counts"),
                format!("every count must be between 3 and 1000, got {count}"),
            );
        } else {
            let cells: u64 = counts.iter().map(|&c| c as u64).product();
            if cells > MAX_GRID_CELLS {
                self.problem(
                    &path.field("counts"),
                    format!("a grid of {cells} points is more than the {MAX_GRID_CELLS} allowed"),
                );
            }
        }
        self.positive(&path.field("mass"), mass);
        self.non_negative(&path.field("stiffness"), stiffness);
        self.non_negative(&path.field("damping"), damping);
    }
}
