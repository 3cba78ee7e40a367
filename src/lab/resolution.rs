//! The net resolution study: the same swish through the hoop's net meshed coarser and finer,
//! the bottom ring's motion compared with the finest mesh's, and the finest again at half the dt
//! (the step's own share of a difference). The coarsest mesh within the tolerance is what a
//! scene needs; today none coarser than the finest is, and the game's `HoopNet::default` (12 x 8)
//! is a choice for speed (see the README).

use bevy::math::DVec3;
use serde::Serialize;

use super::work_precision::initial_solver;
use crate::physics::Integrator;
use crate::scene::builtin::{court, hoop_with_mesh};

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResolutionConfig {
    /// `(loops, rows)` of each mesh, coarse to fine; the last is the reference.
    pub meshes: Vec<(u32, u32)>,
    /// Simulated seconds after the ball is released.
    pub horizon: f64,
    /// The bottom ring is sampled this often, s.
    pub sample_every: f64,
    /// A mesh is good enough within this relative RMS difference from the finest.
    pub tolerance: f64,
}

impl ResolutionConfig {
    pub fn full() -> Self {
        Self {
            // Up to 48 x 32: the finer meshes share one response (a second peak 0.38 s after
            // release) that the coarser miss; these show whether it has settled.
            meshes: vec![
                (6, 4),
                (8, 5),
                (10, 7),
                (12, 8),
                (16, 11),
                (20, 13),
                (24, 16),
                (32, 21),
                (40, 27),
                (48, 32),
            ],
            // The swish and the net's swing, until the ball comes back up from the floor (at
            // about 0.95 s) and hits the net from below.
            horizon: 0.9,
            sample_every: 0.005,
            tolerance: 0.05,
        }
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct MeshRun {
    pub loops: u32,
    pub rows: u32,
    pub knots: usize,
    pub cords: usize,
    /// `(t, downward displacement, sideways displacement)` of the bottom ring's centre, m.
    pub samples: Vec<(f64, f64, f64)>,
    /// RMS over time of the bottom ring's downward displacement's difference from the finest
    /// mesh's, as a fraction of the finest mesh's largest downward displacement.
    pub difference: f64,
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
/// drift towards the board, the way a swish arrives.
pub fn swish_start() -> (DVec3, DVec3) {
    (
        court::rim_center() + DVec3::new(0.0, 0.4, 0.04),
        DVec3::new(0.0, -4.0, -0.3),
    )
}

/// RMS over the reference's sample times of the downward displacement's difference, over
/// `scale`. A run's samples are matched to the reference's by time (within a quarter of `dt`), so
/// a run at a finer dt, sampled more often, compares at the same instants.
fn relative_rms_difference(samples: &[(f64, f64, f64)], reference: &[(f64, f64, f64)], scale: f64, dt: f64) -> f64 {
    let mut sum = 0.0;
    let mut rest = samples.iter().peekable();
    for (t, reference_down, _) in reference {
        while rest.next_if(|(ts, _, _)| *ts < t - dt / 4.0).is_some() {}
        let down = rest.peek().map_or(0.0, |(_, down, _)| *down);
        sum += (down - reference_down).powi(2);
    }
    (sum / reference.len().max(1) as f64).sqrt() / scale
}

pub fn study(config: &ResolutionConfig, mut progress: impl FnMut(&str)) -> ResolutionStudy {
    let scene_of = |&(loops, rows): &(u32, u32)| {
        let mut scene = hoop_with_mesh(loops, rows);
        let (position, velocity) = swish_start();
        scene.balls[0].position = position;
        scene.balls[0].velocity = velocity;
        scene
    };
    // One dt for every mesh, stable on the finest.
    let finest = scene_of(config.meshes.last().expect("at least one mesh"));
    let dt_max = super::predict(&finest).dt_max(Integrator::Rk4);
    let dt = 0.001 * 2f64.powi(((dt_max * 0.5) / 0.001).log2().floor() as i32).min(1.0);
    let run_mesh = |mesh: &(u32, u32), dt: f64, progress: &mut dyn FnMut(&str)| {
        let scene = scene_of(mesh);
        let mut solver = initial_solver(&scene);
        let loops = mesh.0 as usize;
        let bottom: Vec<usize> = (solver.model.particle_count - loops..solver.model.particle_count).collect();
        let centre = |x: &[DVec3]| bottom.iter().map(|&i| x[i]).sum::<DVec3>() / bottom.len() as f64;
        let rest = centre(&solver.position);
        let steps = (config.horizon / dt).round() as usize;
        let every = ((config.sample_every / dt).round() as usize).max(1);
        let mut samples = Vec::new();
        let timer = std::time::Instant::now();
        for step in 0..=steps {
            if step % every == 0 {
                let d = centre(&solver.position) - rest;
                samples.push((step as f64 * dt, -d.y, (d.x * d.x + d.z * d.z).sqrt()));
            }
            if step < steps {
                solver.step(Integrator::Rk4, dt);
            }
        }
        let run = MeshRun {
            loops: mesh.0,
            rows: mesh.1,
            knots: solver.model.particle_count,
            cords: solver.model.cords.len(),
            samples,
            difference: 0.0,
            cost_seconds: timer.elapsed().as_secs_f64() / config.horizon,
        };
        progress(&format!(
            "  mesh {:>2} x {:>2} at {:.4} ms: {:>4} knots, {:>5} cords, {:.3e} s per simulated s",
            run.loops,
            run.rows,
            dt * 1e3,
            run.knots,
            run.cords,
            run.cost_seconds
        ));
        run
    };
    let mut runs: Vec<MeshRun> = config
        .meshes
        .iter()
        .map(|mesh| run_mesh(mesh, dt, &mut progress))
        .collect();
    let finest_mesh = *config.meshes.last().expect("at least one mesh");
    let mut finest_at_half_dt = run_mesh(&finest_mesh, dt / 2.0, &mut progress);
    let reference = runs.last().expect("at least one mesh").samples.clone();
    let scale = reference
        .iter()
        .map(|(_, down, _)| down.abs())
        .fold(0.0, f64::max)
        .max(1e-9);
    for run in runs.iter_mut().chain(std::iter::once(&mut finest_at_half_dt)) {
        run.difference = relative_rms_difference(&run.samples, &reference, scale, dt);
    }
    // The coarsest mesh that, like every finer one, is within the tolerance.
    let mut chosen = *config.meshes.last().unwrap();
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
