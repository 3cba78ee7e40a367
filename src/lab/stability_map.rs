//! The stability map: the measured critical dt of every explicit method against the spring
//! stiffness, beside the predicted dt_max, at the seed's damping and at none; and the methods with
//! no bound (implicit Euler, XPBD) run at the largest dt the overlay allows, to show where they
//! stay bounded and how far they are there from RK4 below its bound.

use serde::Serialize;

use crate::physics::Integrator;
use crate::scene::nets::{Sheet, SheetPins};
use crate::scene::{SceneDescription, SpringDescription};

/// How the map is measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapConfig {
    /// Stiffnesses, N/m.
    pub stiffnesses: Vec<f64>,
    /// Dampings, N s/m.
    pub dampings: Vec<f64>,
    /// A run counts as stable if it stays bounded this long, s, and for at least
    /// `min_steps` steps (a growth of a few per cent a step needs a few hundred steps to show).
    pub horizon: f64,
    pub min_steps: u32,
    /// Relative precision of the bisection.
    pub precision: f64,
    /// Knots along each side of the test sheet.
    pub knots_per_side: u32,
    /// The dt the methods with no bound (implicit Euler, XPBD) are run at, s.
    pub implicit_dt: f64,
}

impl MapConfig {
    /// ks from 1e2 to 1e6 at five per decade, kd 50 and 0, an 8 x 8 sheet for 2 s.
    pub fn full() -> Self {
        Self {
            stiffnesses: (0..=20).map(|i| 10f64.powf(2.0 + i as f64 * 0.2)).collect(),
            dampings: vec![50.0, 0.0],
            horizon: 2.0,
            min_steps: 2000,
            precision: 0.01,
            knots_per_side: 8,
            implicit_dt: 0.02,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MapPoint {
    pub integrator: Integrator,
    pub stiffness: f64,
    pub damping: f64,
    /// Predicted largest stable dt, s (0 where none is).
    pub predicted: f64,
    /// Measured largest dt that stays bounded for the horizon, s; `None` where the search found
    /// no edge within a factor of 1000 of the prediction.
    pub measured: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct StabilityMap {
    pub config: MapConfig,
    pub system: String,
    pub points: Vec<MapPoint>,
    /// Implicit Euler and XPBD at `config.implicit_dt` at every point of the map.
    pub large_steps: Vec<LargeStep>,
}

/// A method with no stability bound at a large step: whether it stays bounded, and how wrong it
/// is there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LargeStep {
    pub integrator: Integrator,
    pub stiffness: f64,
    pub damping: f64,
    pub bounded: bool,
    /// RMS position error of the free knots at the end of the horizon, m, against RK4 at half
    /// its predicted dt_max; `None` when it blew up.
    pub error: Option<f64>,
}

/// The methods with no stability bound, run at the map's large step.
pub const UNBOUNDED: [Integrator; 2] = [Integrator::ImplicitEuler, Integrator::Xpbd];

/// The test system: a square sheet of the seed's three spring kinds, 1 m across, hung by its
/// whole first edge, with the seed's knot mass of 0.2 kg, under gravity.
pub fn test_sheet(knots_per_side: u32, stiffness: f64, damping: f64) -> SceneDescription {
    let mut scene = SceneDescription::empty("stability-sheet");
    Sheet {
        origin: (0.0, 2.0, 0.0),
        size: (1.0, 1.0),
        counts: (knots_per_side, knots_per_side),
        mass: 0.2,
        stiffness,
        damping,
        pinned: SheetPins::Edge,
    }
    .build(&mut scene);
    let set = |s: &mut SpringDescription| {
        s.stiffness = stiffness;
        s.damping = damping;
    };
    scene.springs.iter_mut().for_each(set);
    scene
}

pub fn measure(config: &MapConfig, mut progress: impl FnMut(&str)) -> StabilityMap {
    let mut points = Vec::new();
    let mut large_steps = Vec::new();
    for &damping in &config.dampings {
        for &stiffness in &config.stiffnesses {
            let scene = test_sheet(config.knots_per_side, stiffness, damping);
            let prediction = super::predict(&scene);
            // The explicit methods side by side on the two cores.
            let measured: Vec<MapPoint> = std::thread::scope(|s| {
                let handles: Vec<_> = Integrator::EXPLICIT
                    .iter()
                    .map(|&integrator| {
                        let (scene, predicted) = (&scene, prediction.dt_max(integrator));
                        let symplectic = prediction.dt_max(Integrator::SymplecticEuler);
                        s.spawn(move || {
                            // With no damping explicit Euler has no stable dt; start the search
                            // where symplectic Euler's bound is.
                            let guess = if predicted > 0.0 { predicted } else { symplectic };
                            // A method with no stable dt at all (explicit Euler without damping)
                            // only shows how long its slow growth takes: the largest dt that
                            // survives `min_steps` steps.
                            let bounded = |dt: f64| {
                                let steps = config.min_steps as f64 * dt;
                                let horizon = if predicted > 0.0 {
                                    config.horizon.max(steps)
                                } else {
                                    steps
                                };
                                super::stays_bounded(scene, integrator, dt, horizon)
                            };
                            let measured = super::critical_dt(bounded, guess, config.precision);
                            MapPoint {
                                integrator,
                                stiffness,
                                damping,
                                predicted,
                                measured,
                            }
                        })
                    })
                    .collect();
                handles
                    .into_iter()
                    .map(|h| h.join().expect("a map run panicked"))
                    .collect()
            });
            let reference_dt = 0.5 * prediction.dt_max(Integrator::Rk4);
            let reference = super::run_to_the_end(&scene, Integrator::Rk4, reference_dt, config.horizon);
            let here: Vec<LargeStep> = UNBOUNDED
                .iter()
                .map(|&integrator| {
                    let end = super::run_to_the_end(&scene, integrator, config.implicit_dt, config.horizon);
                    let error = end.as_ref().zip(reference.as_ref()).map(|(end, reference)| {
                        super::work_precision::rms_difference(end, &end.position, &reference.position)
                    });
                    LargeStep {
                        integrator,
                        stiffness,
                        damping,
                        bounded: end.is_some(),
                        error,
                    }
                })
                .collect();
            progress(&format!(
                "ks {stiffness:>9.0} kd {damping:>4}: {}; at {} ms {}",
                measured
                    .iter()
                    .map(|p| format!(
                        "{} {} (predicted {:.3e})",
                        p.integrator.name(),
                        p.measured.map_or("-".into(), |m| format!("{m:.3e}")),
                        p.predicted
                    ))
                    .collect::<Vec<_>>()
                    .join(", "),
                config.implicit_dt * 1e3,
                here.iter()
                    .map(|r| format!(
                        "{} {}",
                        r.integrator.name(),
                        r.error.map_or("BLEW UP".into(), |e| format!("bounded, {e:.2e} m off"))
                    ))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            points.extend(measured);
            large_steps.extend(here);
        }
    }
    StabilityMap {
        config: config.clone(),
        system: format!(
            "{n} x {n} sheet, 0.2 kg knots; runs of {h} s, >= {s} steps",
            n = config.knots_per_side,
            h = config.horizon,
            s = config.min_steps
        ),
        points,
        large_steps,
    }
}
