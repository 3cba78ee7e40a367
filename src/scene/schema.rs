//! The RON scene format as serde reads it: every section and field, with its default. Nothing
//! here is checked; `check.rs` does that, field by field.

use serde::Deserialize;

use super::nets::{GoalNet, HoopNet, Sheet};
use crate::physics::air::Air;
use crate::physics::contacts::{CordContact, Material, SurfacePart};
use crate::physics::{DEFAULT_DT, DEFAULT_GRAVITY, SpringKind};

pub(super) use super::locate::Vector;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "Scene")]
pub(super) struct SceneFile {
    #[serde(default)]
    pub(super) name: String,
    #[serde(default = "default_gravity")]
    pub(super) gravity: Vector,
    #[serde(default = "default_dt")]
    pub(super) dt: f64,
    #[serde(default)]
    pub(super) integrator: Option<String>,
    /// XPBD's substeps per step.
    #[serde(default)]
    pub(super) substeps: Option<u32>,
    #[serde(default)]
    pub(super) nets: Vec<NetFile>,
    #[serde(default)]
    pub(super) particles: Vec<ParticleFile>,
    #[serde(default)]
    pub(super) springs: Vec<SpringFile>,
    #[serde(default)]
    pub(super) balls: Vec<BallFile>,
    #[serde(default)]
    pub(super) planes: Vec<PlaneFile>,
    #[serde(default)]
    pub(super) boxes: Vec<BoxFile>,
    #[serde(default)]
    pub(super) tori: Vec<TorusFile>,
    #[serde(default)]
    pub(super) contacts: Option<ContactsFile>,
    /// Drag and lift on the balls: `air: (density: 1.204, drag_coefficient: 0.47, lift: true)`.
    #[serde(default)]
    pub(super) air: Option<Air>,
}

/// Declares a static shape's section: its own geometry fields, then the surface fields every
/// shape has (`name`, `part`, `ball`, `net`), written once here for the three kinds.
macro_rules! shape_file {
    ($(#[$meta:meta])* $file:ident { $($(#[$field_meta:meta])* $field:ident: $ty:ty,)* }) => {
        $(#[$meta])*
        #[derive(Debug, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub(super) struct $file {
            $($(#[$field_meta])* pub(super) $field: $ty,)*
            #[serde(default)]
            pub(super) name: String,
            /// Which part of the court it is (what the game's scoring reads).
            #[serde(default)]
            pub(super) part: SurfacePart,
            /// Default by part: the real-data ball material of a floor, rim or backboard.
            #[serde(default)]
            pub(super) ball: Option<Material>,
            /// Default: the goal net's 0.5 and 0.3.
            #[serde(default)]
            pub(super) net: Option<Material>,
        }

        impl $file {
            pub(super) fn surface(&self) -> Surface<'_> {
                Surface {
                    name: &self.name,
                    part: self.part,
                    ball: self.ball,
                    net: self.net,
                }
            }
        }
    };
}

/// The surface fields of a static shape's section, whichever its kind.
pub(super) struct Surface<'a> {
    pub(super) name: &'a str,
    pub(super) part: SurfacePart,
    pub(super) ball: Option<Material>,
    pub(super) net: Option<Material>,
}

shape_file! {
    /// A half-space: solid below the plane through `point` with outward `normal` (need not be unit).
    PlaneFile {
        point: Vector,
        normal: Vector,
    }
}

shape_file! {
    /// An axis-aligned solid box.
    BoxFile {
        center: Vector,
        half_extents: Vector,
    }
}

shape_file! {
    /// A solid torus: the circle of `major_radius` about `axis` through `center`, swept by
    /// `minor_radius`.
    TorusFile {
        center: Vector,
        axis: Vector,
        major_radius: f64,
        minor_radius: f64,
    }
}

/// The contact parameters not tied to a shape; each defaults as in `ContactSettings::default`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ContactsFile {
    #[serde(default)]
    pub(super) ball_ball: Option<Material>,
    #[serde(default)]
    pub(super) ball_net: Option<Material>,
    #[serde(default)]
    pub(super) cord_radius: Option<f64>,
    #[serde(default)]
    pub(super) resting_speed: Option<f64>,
    /// A rolling ball's resistance, as a share of its normal force (default 0.02).
    #[serde(default)]
    pub(super) rolling_resistance: Option<f64>,
    /// `Impulse` (the default) or `Penalty(stiffness: N/m^3, samples: points per cord)`.
    #[serde(default)]
    pub(super) cord_contact: Option<CordContact>,
}

fn default_gravity() -> Vector {
    DEFAULT_GRAVITY.into()
}

fn default_dt() -> f64 {
    DEFAULT_DT
}

#[derive(Debug, Deserialize)]
pub(super) enum NetFile {
    GoalNet(GoalNet),
    Sheet(Sheet),
    HoopNet(HoopNet),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ParticleFile {
    pub(super) position: Vector,
    #[serde(default)]
    pub(super) velocity: Vector,
    pub(super) mass: f64,
    #[serde(default)]
    pub(super) pinned: bool,
    /// Linear drag, N s/m.
    #[serde(default)]
    pub(super) drag: f64,
    #[serde(default)]
    pub(super) name: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SpringFile {
    pub(super) a: usize,
    pub(super) b: usize,
    pub(super) stiffness: f64,
    #[serde(default)]
    pub(super) damping: f64,
    /// Default: the distance between the ends as placed. `rest_length: 0.5` or `Some(0.5)`.
    #[serde(default)]
    pub(super) rest_length: Option<f64>,
    #[serde(default)]
    pub(super) kind: SpringKind,
    /// A cord that only pulls.
    #[serde(default)]
    pub(super) tension_only: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BallFile {
    pub(super) position: Vector,
    #[serde(default)]
    pub(super) velocity: Vector,
    /// Spin, rad/s.
    #[serde(default)]
    pub(super) angular_velocity: Vector,
    pub(super) radius: f64,
    pub(super) mass: f64,
    /// Moment of inertia, kg m^2 (default: a thin shell's, 2/3 m r^2).
    #[serde(default)]
    pub(super) inertia: Option<f64>,
    #[serde(default)]
    pub(super) name: String,
}
