//! The built-in scenes with contacts: the regulation hoop (and its smooth variant for the lab),
//! and the seed's goal net with balls.

use bevy::math::DVec3;

use super::description::{BallDescription, ObstacleDescription, SceneDescription};
use super::nets::{GoalNet, HoopNet};
use crate::physics::air::Air;
use crate::physics::contacts::{ContactSettings, CordContact, Material, Shape, StaticObstacle, SurfacePart, materials};

/// Regulation sizes (FIBA/NBA), m.
pub mod court {
    /// Height of the top of the rim above the floor.
    pub const RIM_HEIGHT: f64 = 3.048;
    pub const RIM_INNER_RADIUS: f64 = 0.4572 / 2.0;
    /// Radius of the rim's rod (16 mm diameter).
    pub const ROD_RADIUS: f64 = 0.008;
    /// Gap between the backboard's face and the rim's inner edge.
    pub const RIM_TO_BOARD: f64 = 0.152;
    pub const BOARD_WIDTH: f64 = 1.83;
    pub const BOARD_HEIGHT: f64 = 1.07;
    pub const BOARD_THICKNESS: f64 = 0.05;
    pub const BOARD_BOTTOM: f64 = 2.90;
    /// A size 7 ball.
    pub const BALL_RADIUS: f64 = 0.1213;
    pub const BALL_MASS: f64 = 0.62;

    /// Centre of the rim's rod circle: the backboard's face is the plane z = 0, the court is +z.
    pub fn rim_center() -> bevy::math::DVec3 {
        bevy::math::DVec3::new(0.0, RIM_HEIGHT - ROD_RADIUS, RIM_TO_BOARD + RIM_INNER_RADIUS)
    }
}

impl BallDescription {
    /// A regulation basketball (`court::BALL_RADIUS`, `BALL_MASS`) at `position`,
    /// moving at `velocity`.
    pub fn basketball(name: impl Into<String>, position: DVec3, velocity: DVec3) -> Self {
        Self {
            name: name.into(),
            position,
            velocity,
            angular_velocity: DVec3::ZERO,
            radius: court::BALL_RADIUS,
            mass: court::BALL_MASS,
            inertia: None,
        }
    }
}

fn obstacle(name: &str, shape: Shape, part: SurfacePart, ball: Material, net: Material) -> ObstacleDescription {
    ObstacleDescription {
        name: name.to_owned(),
        obstacle: StaticObstacle { shape, part, ball, net },
    }
}

/// The floor: the plane y = 0.
pub fn floor(ball: Material, net: Material) -> ObstacleDescription {
    obstacle(
        "floor",
        Shape::Plane {
            point: DVec3::ZERO,
            normal: DVec3::Y,
        },
        SurfacePart::Floor,
        ball,
        net,
    )
}

/// A regulation hoop: floor, backboard on a pole, the rim, and a knotted net hanging from it,
/// meshed as its real cords (12 loops, 8 rows; the game plays it finer: [`hoop_fine`]), in still
/// air at sea level (`Air::BASKETBALL`: drag and lift on the ball).
/// One ball waits above the rim's centre, so that `swish simulate --scene hoop` shows a swish.
pub fn hoop() -> SceneDescription {
    let net = HoopNet::default();
    hoop_with_mesh(net.loops, net.rows)
}

/// The hoop with a net of `loops` knots around and `rows` rows below the rim: the same net as
/// the regulation 12 loops, meshed finer or coarser. Its mass and drag lie along its cords
/// (`HoopNet::mass`); along a cord, `ks = EA / L` keeps the stiffness of a chain of cords whatever their
/// number; around the net, each of the `2 loops` cords of a row stands for `12 / loops` of a
/// regulation cord, so its EA and damping are scaled by that (unscaled, a 32-loop net would be
/// 2.7 times as stiff as the 12-loop one).
pub fn hoop_with_mesh(loops: u32, rows: u32) -> SceneDescription {
    hoop_scene("hoop", loops, rows, true)
}

/// The net the resolution study chooses (`swish chart --only resolution`): the coarsest mesh
/// whose motion after a swish is within 5% of the finest's.
pub const FINE_NET: (u32, u32) = (30, 20);
/// The fine hoop's step: under RK4's predicted bound on its net (its cords' dampers set it;
/// `swish stability --scene hoop-fine`).
pub const FINE_NET_DT: f64 = 0.000_25;

/// The hoop with the study's [`FINE_NET`] at [`FINE_NET_DT`]: the net's whip after a swish as
/// the finest meshes move it, at a cost per second many times the regulation 12 x 8's.
pub fn hoop_fine() -> SceneDescription {
    let (loops, rows) = FINE_NET;
    let mut scene = hoop_scene("hoop-fine", loops, rows, true);
    scene.dt = FINE_NET_DT;
    scene
}

/// The stiffness of the smooth hoop's penalty contact, N/m^3: a point pressed with 1 N is about
/// 5 mm in (a ball held up by a dozen cords sinks that far into them).
pub const SMOOTH_CORD_STIFFNESS: f64 = 1e7;
/// Contact points along each of the smooth hoop's cords: 4 on its 4 to 12 cm cords are 1 to 3 cm
/// apart, and between two of them a ball's surface is within 1 mm of the cord's line.
pub const SMOOTH_CORD_SAMPLES: u32 = 4;

/// The hoop made an ordinary ODE, for the work-precision study: the regulation net with cords
/// that push as well as pull (a tension-only cord's damper switches on and off as it goes taut),
/// and the ball meeting them through the smooth penalty force (`CordContact::Penalty`) in place
/// of the game's impulses, and no air. Everything else is the hoop's. Until the ball reaches the floor (after
/// about 0.9 s) no impulse acts, and a run converges as its dt falls.
pub fn hoop_smooth() -> SceneDescription {
    let net = HoopNet::default();
    let mut scene = hoop_scene("hoop-smooth", net.loops, net.rows, false);
    scene.air = None;
    scene.contacts.cord_contact = CordContact::Penalty {
        stiffness: SMOOTH_CORD_STIFFNESS,
        samples: SMOOTH_CORD_SAMPLES,
    };
    scene
}

fn hoop_scene(name: &str, loops: u32, rows: u32, tension_only: bool) -> SceneDescription {
    use court::*;
    let mut scene = SceneDescription::empty(name);
    let rim = rim_center();
    let regulation = HoopNet::default();
    let width_share = regulation.loops as f64 / loops.max(1) as f64;
    HoopNet {
        rim_center: (rim.x, rim.y, rim.z),
        rim_radius: RIM_INNER_RADIUS + ROD_RADIUS,
        loops,
        rows,
        axial_stiffness: regulation.axial_stiffness * width_share,
        axial_damping: regulation.axial_damping * width_share,
        tension_only,
        ..regulation
    }
    .build(&mut scene);
    // However finely it is meshed, it is drawn as the regulation net's cords.
    if let Some(net) = scene.hoop_nets.last_mut() {
        net.drawn_cords = (regulation.loops, regulation.rows);
    }
    let board = materials::BALL_BACKBOARD;
    scene.obstacles = vec![
        floor(materials::BALL_FLOOR, materials::GOAL_NET),
        obstacle(
            "rim",
            Shape::Torus {
                center: rim,
                axis: DVec3::Y,
                major_radius: RIM_INNER_RADIUS + ROD_RADIUS,
                minor_radius: ROD_RADIUS,
            },
            SurfacePart::Rim,
            materials::BALL_RIM,
            materials::BALL_RIM,
        ),
        obstacle(
            "backboard",
            Shape::Box {
                center: DVec3::new(0.0, BOARD_BOTTOM + BOARD_HEIGHT / 2.0, -BOARD_THICKNESS / 2.0),
                half_extents: DVec3::new(BOARD_WIDTH / 2.0, BOARD_HEIGHT / 2.0, BOARD_THICKNESS / 2.0),
            },
            SurfacePart::Backboard,
            board,
            board,
        ),
        obstacle(
            "pole",
            Shape::Box {
                center: DVec3::new(0.0, 1.7, -1.05),
                half_extents: DVec3::new(0.1, 1.7, 0.1),
            },
            SurfacePart::Pole,
            board,
            board,
        ),
        obstacle(
            "pole arm",
            Shape::Box {
                center: DVec3::new(0.0, 3.2, -0.5),
                half_extents: DVec3::new(0.06, 0.06, 0.45),
            },
            SurfacePart::Pole,
            board,
            board,
        ),
    ];
    scene.balls = vec![BallDescription::basketball(
        "ball 0",
        rim + DVec3::new(0.0, 1.0, 0.0),
        DVec3::ZERO,
    )];
    scene.air = Some(Air::BASKETBALL);
    scene
}

/// The seed's goal net on a floor, with three balls thrown into its open front; every contact
/// uses the seed's restitution 0.5 and friction 0.3.
pub fn goal_net_balls() -> SceneDescription {
    let mut scene = SceneDescription::empty("goal-net-balls");
    GoalNet::default().build(&mut scene);
    scene.obstacles = vec![floor(materials::GOAL_NET, materials::GOAL_NET)];
    scene.contacts = ContactSettings {
        ball_ball: materials::GOAL_NET,
        ball_net: materials::GOAL_NET,
        ..Default::default()
    };
    scene.balls = [(1.2, 2.0), (1.6, 4.0), (1.0, 6.0)]
        .iter()
        .enumerate()
        .map(|(i, &(height, z))| BallDescription {
            name: format!("ball {i}"),
            position: DVec3::new(6.0, height, z),
            velocity: DVec3::new(-12.0, 2.5, 0.0),
            angular_velocity: DVec3::ZERO,
            radius: 0.11,
            mass: 0.43,
            inertia: None,
        })
        .collect();
    scene
}
