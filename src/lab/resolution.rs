//! The net resolution study: the same swish through the hoop's net meshed coarser and finer,
//! each net first settled at rest (as a game's net hangs long before the first shot), the bottom
//! ring's motion compared with the finest mesh's, and the finest again at half the dt (the step's
//! own share of a difference). The coarsest mesh within the tolerance is what a scene needs.

use bevy::math::DVec3;
use serde::Serialize;

use super::work_precision::initial_solver;
use crate::physics::{Integrator, PhysicsState, Stepper};
use crate::scene::builtin::{court, hoop_with_mesh};

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResolutionConfig {
    /// `(loops, rows)` of each mesh, coarse to fine; the last is the reference.
    pub meshes: Vec<(u32, u32)>,
    /// Simulated seconds after the ball is released.
    pub horizon: f64,
    /// Seconds each net hangs with [`SETTLE_DRAG_FACTOR`] times its drag before the ball is
    /// released, the ball parked on the floor away from it.
    pub settle: f64,
    /// The bottom ring is sampled this often, s.
    pub sample_every: f64,
    /// A mesh is good enough within this relative RMS difference from the finest.
    pub tolerance: f64,
}

impl ResolutionConfig {
    pub fn full() -> Self {
        Self {
            // One shape of mesh (3 loops to 2 rows, the regulation 12 x 8's), coarser and finer:
            // the same diamonds at every size, so only their size changes.
            meshes: vec![
                (6, 4),
                (9, 6),
                (12, 8),
                (18, 12),
                (24, 16),
                (30, 20),
                (36, 24),
                (48, 32),
            ],
            // The swish, the net whipping up and falling back, until the ball comes back up
            // from the floor (at about 0.95 s) and hits the net from below.
            horizon: 0.9,
            settle: 3.0,
            sample_every: 0.005,
            tolerance: 0.05,
        }
    }
}

/// The settling drag, as a multiple of the net's: about critical for its swing (the net's own
/// drag takes half a second to lose each e-fold of it), so that 3 s leave every knot under
/// 1 um/s on every mesh of the study.
pub const SETTLE_DRAG_FACTOR: f64 = 5.0;

#[derive(Debug, Clone, Serialize)]
pub struct MeshRun {
    pub loops: u32,
    pub rows: u32,
    pub knots: usize,
    pub cords: usize,
    /// The fastest knot when the ball is released, m/s (how still the settled net hangs).
    pub settled_speed: f64,
    /// `(t, rise, sideways displacement)` of the bottom ring's centre from where it hung, m.
    pub samples: Vec<(f64, f64, f64)>,
    /// RMS over time of the bottom ring's rise's difference from the finest mesh's, as a
    /// fraction of the finest mesh's largest rise (or fall).
    pub difference: f64,
    /// The ball's velocity when it has left the net (its top below every knot), m/s, and when, s.
    pub ball_exit: Option<(f64, DVec3)>,
    /// How far that velocity is from the finest mesh's, relative to the finest's speed.
    pub ball_exit_difference: f64,
    /// Wall seconds per simulated second.
    pub cost_seconds: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct ResolutionStudy {
    pub config: ResolutionConfig,
    /// The dt every mesh ran at (the finest mesh's RK4 bound, halved, to a power of two in ms).
    pub dt: f64,
    pub runs: Vec<MeshRun>,
    /// The coarsest mesh within the tolerance.
    pub chosen: (u32, u32),
    /// The finest mesh again at half the dt, compared with itself at the study's dt the same
    /// way (its `difference`): how much of every mesh's difference is the step's own. A mesh
    /// cannot be told apart from the finest by less than this.
    pub finest_at_half_dt: MeshRun,
}

/// Where the ball starts and how fast: 40 cm above the rim, dropping at 4 m/s with a little
/// drift towards the board, the way a swish arrives (5.3 m/s when it meets the net).
pub fn swish_start() -> (DVec3, DVec3) {
    (
        court::rim_center() + DVec3::new(0.0, 0.4, 0.04),
        DVec3::new(0.0, -4.0, -0.3),
    )
}

/// RMS over the reference's sample times of the rise's difference, over `scale`. A run's samples
/// are matched to the reference's by time (within a quarter of `dt`), so a run at a finer dt,
/// sampled more often, compares at the same instants. A run with no sample at one of those
/// instants is infinitely far off.
fn relative_rms_difference(samples: &[(f64, f64, f64)], reference: &[(f64, f64, f64)], scale: f64, dt: f64) -> f64 {
    let mut sum = 0.0;
    let mut rest = samples.iter().peekable();
    for (t, reference_rise, _) in reference {
        while rest.next_if(|(ts, _, _)| *ts < t - dt / 4.0).is_some() {}
        match rest.peek() {
            Some((ts, rise, _)) if (ts - t).abs() <= dt / 4.0 => sum += (rise - reference_rise).powi(2),
            _ => return f64::INFINITY,
        }
    }
    (sum / reference.len().max(1) as f64).sqrt() / scale
}

pub fn study(config: &ResolutionConfig, mut progress: impl FnMut(&str)) -> ResolutionStudy {
    let scene_of = |&(loops, rows): &(u32, u32)| {
        let mut scene = hoop_with_mesh(loops, rows);
        // Parked on the floor, away from the net, while it settles.
        scene.balls[0].position = DVec3::new(3.0, court::BALL_RADIUS, 3.0);
        scene
    };
    // One dt for every mesh, stable on the finest.
    let finest_mesh = *config.meshes.last().expect("at least one mesh");
    let dt_max = super::predict(&scene_of(&finest_mesh)).dt_max(Integrator::Rk4);
    let dt = 0.001 * 2f64.powi(((dt_max * 0.5) / 0.001).log2().floor() as i32).min(1.0);
    let settled = |mesh: &(u32, u32)| {
        let (mut solver, mut stepper) = (initial_solver(&scene_of(mesh)), Stepper::default());
        let drag = solver.model.drag.clone();
        solver.model.drag.iter_mut().for_each(|d| *d *= SETTLE_DRAG_FACTOR);
        for _ in 0..(config.settle / dt).round() as usize {
            stepper.step(&mut solver, Integrator::Rk4, dt);
        }
        solver.model.drag = drag;
        let ball = solver.model.ball_body(0);
        (solver.position[ball], solver.velocity[ball]) = swish_start();
        solver
    };
    let run_mesh = |mut solver: PhysicsState, mesh: &(u32, u32), dt: f64, progress: &mut dyn FnMut(&str)| {
        let loops = mesh.0 as usize;
        let knots = solver.model.particle_count;
        let bottom: Vec<usize> = (knots - loops..knots).collect();
        let centre = |x: &[DVec3]| bottom.iter().map(|&i| x[i]).sum::<DVec3>() / bottom.len() as f64;
        let rest = centre(&solver.position);
        let settled_speed = solver.velocity[..knots]
            .iter()
            .fold(0.0f64, |fastest, v| fastest.max(v.length()));
        let steps = (config.horizon / dt).round() as usize;
        let every = ((config.sample_every / dt).round() as usize).max(1);
        let mut samples = Vec::new();
        let mut ball_exit = None;
        let ball = solver.model.ball_body(0);
        let timer = std::time::Instant::now();
        let mut stepper = Stepper::default();
        for step in 0..=steps {
            if step % every == 0 {
                let d = centre(&solver.position) - rest;
                samples.push((step as f64 * dt, d.y, (d.x * d.x + d.z * d.z).sqrt()));
                if ball_exit.is_none()
                    && solver.position[ball].y + solver.model.ball_radius[0] < solver.lowest_particle_height()
                {
                    ball_exit = Some((step as f64 * dt, solver.velocity[ball]));
                }
            }
            if step < steps {
                stepper.step(&mut solver, Integrator::Rk4, dt);
            }
        }
        let run = MeshRun {
            loops: mesh.0,
            rows: mesh.1,
            knots,
            cords: solver.model.cords.len(),
            settled_speed,
            samples,
            difference: 0.0,
            ball_exit,
            ball_exit_difference: 0.0,
            cost_seconds: timer.elapsed().as_secs_f64() / config.horizon,
        };
        progress(&format!(
            "  mesh {:>2} x {:>2} at {:.4} ms: {:>4} knots, {:>5} cords, settled to {:.0e} m/s, {:.3e} s per simulated s",
            run.loops,
            run.rows,
            dt * 1e3,
            run.knots,
            run.cords,
            run.settled_speed,
            run.cost_seconds
        ));
        run
    };
    let mut finest_at_half_dt = None;
    let mut runs = Vec::new();
    for mesh in &config.meshes {
        let solver = settled(mesh);
        if *mesh == finest_mesh {
            finest_at_half_dt = Some(run_mesh(solver.clone(), mesh, dt / 2.0, &mut progress));
        }
        runs.push(run_mesh(solver, mesh, dt, &mut progress));
    }
    let mut finest_at_half_dt = finest_at_half_dt.expect("the finest mesh ran");
    let reference = runs.last().expect("at least one mesh").samples.clone();
    let scale = reference
        .iter()
        .map(|(_, rise, _)| rise.abs())
        .fold(0.0, f64::max)
        .max(1e-9);
    let reference_exit = runs.last().expect("at least one mesh").ball_exit;
    for run in runs.iter_mut().chain(std::iter::once(&mut finest_at_half_dt)) {
        run.difference = relative_rms_difference(&run.samples, &reference, scale, dt);
        run.ball_exit_difference = match (run.ball_exit, reference_exit) {
            (Some((_, v)), Some((_, reference))) => (v - reference).length() / reference.length(),
            _ => f64::INFINITY,
        };
    }
    // The coarsest mesh that, like every finer one, is within the tolerance.
    let mut chosen = finest_mesh;
    for run in runs.iter().rev() {
        if run.difference > config.tolerance {
            break;
        }
        chosen = (run.loops, run.rows);
    }
    ResolutionStudy {
        config: config.clone(),
        dt,
        runs,
        chosen,
        finest_at_half_dt,
    }
}

#[cfg(test)]
mod tests {
    use super::relative_rms_difference;

    #[test]
    fn a_difference_is_measured_at_the_references_instants_and_a_missing_one_is_infinite() {
        let reference = [(0.0, 0.0, 0.0), (0.01, 1.0, 0.0), (0.02, 2.0, 0.0)];
        // Sampled twice as often, 0.1 m high at every instant: 10% of the reference's scale of 1.
        let finer: Vec<_> = (0..5).map(|i| (i as f64 * 0.005, i as f64 * 0.5 + 0.1, 0.0)).collect();
        let difference = relative_rms_difference(&finer, &reference, 1.0, 0.001);
        assert!((difference - 0.1).abs() < 1e-12, "{difference}");
        assert_eq!(
            relative_rms_difference(&finer[..3], &reference, 1.0, 0.001),
            f64::INFINITY
        );
    }
}
