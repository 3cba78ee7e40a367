//! Predicts the largest stable dt of each explicit integrator for the current system.
//!
//! Linearized about the current state, the net obeys `M x'' = -K x - D x'`, with `K = -df/dx`
//! (Hooke plus the geometric term of stretched springs) and `D = -df/dv` (the dampers). In mass-
//! weighted coordinates each mode is a scalar oscillator `x'' = -omega^2 x - c x'`. A method is
//! stable for a mode at step `h` when its one-step amplification matrix on that oscillator has
//! spectral radius at most 1. The fastest modes bind, so power iteration finds two of them: the
//! stiffest (largest omega^2 of `M^-1/2 K M^-1/2`, with its damping `c` as a Rayleigh quotient of
//! `M^-1/2 D M^-1/2`) and the most damped (the other way round). Each method's bound is the
//! smaller of the two modes' bounds, found by bisection on the amplification matrix, which is
//! computed by running the method's own update on the scalar oscillator.
//!
//! What this leaves out: transverse modes held only by the springs' tension have no damping at
//! all, and explicit Euler grows them at any dt, slowly (over seconds, not steps). That is energy
//! drift, which the energy tests show, not the blow-up this bound predicts.

use bevy::math::DVec3;

use super::forces::hooke_jacobian;
use super::integrators::Integrator;
use super::state::MassSpringModel;

/// Power-iteration steps per eigenvalue. The Rayleigh quotient's relative error after k steps is
/// at most about 1/(2 e k) however clustered the top of the spectrum is: about 1e-4 here.
pub const POWER_ITERATIONS: usize = 2000;

/// One mode of the linearized system: `x'' = -omega_sq x - damping x'`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Mode {
    pub omega_sq: f64,
    pub damping: f64,
}

/// The predicted largest stable dt of every method, and the modes it came from.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StabilityPrediction {
    pub stiffest: Mode,
    pub most_damped: Mode,
    /// `(method, dt_max)` for every method; `f64::INFINITY` for implicit Euler, 0 where no dt is stable.
    pub dt_max: Vec<(Integrator, f64)>,
}

impl StabilityPrediction {
    pub fn dt_max(&self, integrator: Integrator) -> f64 {
        self.dt_max
            .iter()
            .find(|(i, _)| *i == integrator)
            .map_or(f64::INFINITY, |(_, dt)| *dt)
    }
}

/// Predicts every method's dt_max for `model` linearized at positions `x` and velocities `v`
/// (which say which tension-only springs are slack: see `SpringRow::exerts_nothing`). Bodies with a zero inverse
/// mass are held still; a sleeping solver's model has its sleepers so, and
/// `PhysicsState::stability_prediction` predicts on the awake model instead.
pub fn predict(model: &MassSpringModel, x: &[DVec3], v: &[DVec3]) -> StabilityPrediction {
    let operator = ModalOperator::new(model, x, v);
    let stiffest_vector = operator.dominant_eigenvector(Matrix::Stiffness);
    let damped_vector = operator.dominant_eigenvector(Matrix::Damping);
    let mode_of = |v: &[DVec3]| Mode {
        omega_sq: operator.rayleigh_quotient(Matrix::Stiffness, v),
        damping: operator.rayleigh_quotient(Matrix::Damping, v),
    };
    let stiffest = mode_of(&stiffest_vector);
    let most_damped = mode_of(&damped_vector);
    let dt_max = Integrator::ALL
        .into_iter()
        .map(|method| {
            (
                method,
                largest_stable_dt(method, stiffest).min(largest_stable_dt(method, most_damped)),
            )
        })
        .collect();
    StabilityPrediction {
        stiffest,
        most_damped,
        dt_max,
    }
}

impl super::state::PhysicsState {
    /// Every method's dt_max for this system at its current state, on the model as it is awake
    /// (whatever sleeps now: a sleeping island's bodies are held still only while it sleeps).
    pub fn stability_prediction(&self) -> StabilityPrediction {
        predict(&self.model, &self.position, &self.velocity)
    }
}

#[derive(Clone, Copy)]
enum Matrix {
    Stiffness,
    Damping,
}

/// Applies `M^-1/2 K M^-1/2` or `M^-1/2 D M^-1/2` over the free bodies, matrix-free.
struct ModalOperator<'a> {
    model: &'a MassSpringModel,
    /// Per spring: unit direction, `K` block as (axial, transverse), damping.
    springs: Vec<(DVec3, f64, f64, f64)>,
    inverse_sqrt_mass: Vec<f64>,
}

impl<'a> ModalOperator<'a> {
    fn new(model: &'a MassSpringModel, x: &[DVec3], v: &[DVec3]) -> Self {
        let springs = model
            .springs
            .iter()
            .map(|s| {
                let (a, b) = (s.a as usize, s.b as usize);
                let d = x[a] - x[b];
                if s.exerts_nothing(d, v[a] - v[b]) {
                    return (DVec3::ZERO, 0.0, 0.0, 0.0); // a slack spring adds no stiffness
                }
                let j = hooke_jacobian(d, s.rest_length, s.stiffness, false);
                (j.direction, j.axial, j.transverse, s.damping)
            })
            .collect();
        let inverse_sqrt_mass = (0..model.body_count())
            .map(|i| {
                if model.is_pinned(i) {
                    0.0
                } else {
                    model.mass[i].sqrt().recip()
                }
            })
            .collect();
        Self {
            model,
            springs,
            inverse_sqrt_mass,
        }
    }

    fn apply(&self, matrix: Matrix, y: &[DVec3], out: &mut [DVec3]) {
        let z: Vec<DVec3> = y.iter().zip(&self.inverse_sqrt_mass).map(|(v, s)| *v * *s).collect();
        out.fill(DVec3::ZERO);
        for (row, &(u, axial, transverse, damping)) in self.model.springs.iter().zip(&self.springs) {
            let (a, b) = (row.a as usize, row.b as usize);
            let d = z[a] - z[b];
            let along = u * u.dot(d);
            let w = match matrix {
                Matrix::Stiffness => along * axial + (d - along) * transverse,
                Matrix::Damping => along * damping,
            };
            out[a] += w;
            out[b] -= w;
        }
        if let Matrix::Damping = matrix {
            // Each body's own drag is on the diagonal of D.
            for ((v, zi), drag) in out.iter_mut().zip(&z).zip(&self.model.drag) {
                *v += *zi * *drag;
            }
        }
        for (v, s) in out.iter_mut().zip(&self.inverse_sqrt_mass) {
            *v *= *s;
        }
    }

    fn rayleigh_quotient(&self, matrix: Matrix, y: &[DVec3]) -> f64 {
        let mut out = vec![DVec3::ZERO; y.len()];
        self.apply(matrix, y, &mut out);
        let norm_sq: f64 = y.iter().map(|v| v.length_squared()).sum();
        if norm_sq == 0.0 {
            return 0.0;
        }
        y.iter().zip(&out).map(|(a, b)| a.dot(*b)).sum::<f64>() / norm_sq
    }

    /// Power iteration from a fixed pseudo-random start (so every run predicts the same).
    fn dominant_eigenvector(&self, matrix: Matrix) -> Vec<DVec3> {
        let n = self.inverse_sqrt_mass.len();
        let mut seed = 0x9E37_79B9_7F4A_7C15_u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut y: Vec<DVec3> = (0..n)
            .map(|i| {
                let v = DVec3::new(next(), next(), next());
                if self.inverse_sqrt_mass[i] == 0.0 {
                    DVec3::ZERO
                } else {
                    v
                }
            })
            .collect();
        let mut out = vec![DVec3::ZERO; n];
        for _ in 0..POWER_ITERATIONS {
            self.apply(matrix, &y, &mut out);
            let norm = out.iter().map(|v| v.length_squared()).sum::<f64>().sqrt();
            if !norm.is_finite() || norm <= 0.0 {
                break; // no springs on free bodies, or a non-finite state
            }
            for (a, b) in y.iter_mut().zip(&out) {
                *a = *b / norm;
            }
        }
        y
    }
}

/// The method's update on the scalar oscillator `x'' = -omega_sq x - c x'`, from `(x, v)`.
/// Each arm mirrors that integrator's array code in `integrators/`.
pub fn scalar_step(method: Integrator, h: f64, mode: Mode, x: f64, v: f64) -> (f64, f64) {
    let a = |x: f64, v: f64| -mode.omega_sq * x - mode.damping * v;
    match method {
        Integrator::ExplicitEuler => (x + h * v, v + h * a(x, v)),
        Integrator::SymplecticEuler => {
            let v1 = v + h * a(x, v);
            (x + h * v1, v1)
        }
        Integrator::Verlet => {
            let a0 = a(x, v);
            let v_half = v + 0.5 * h * a0;
            let x1 = x + h * v_half;
            let v_predicted = v_half + 0.5 * h * a0;
            (x1, v_half + 0.5 * h * a(x1, v_predicted))
        }
        Integrator::Rk4 => {
            let (k1x, k1v) = (v, a(x, v));
            let (x2, v2) = (x + 0.5 * h * k1x, v + 0.5 * h * k1v);
            let (k2x, k2v) = (v2, a(x2, v2));
            let (x3, v3) = (x + 0.5 * h * k2x, v + 0.5 * h * k2v);
            let (k3x, k3v) = (v3, a(x3, v3));
            let (x4, v4) = (x + h * k3x, v + h * k3v);
            let (k4x, k4v) = (v4, a(x4, v4));
            (
                x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
                v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
            )
        }
        Integrator::ImplicitEuler => {
            // (1 + h c + h^2 w^2) v1 = v - h w^2 x ; x1 = x + h v1
            let v1 = (v - h * mode.omega_sq * x) / (1.0 + h * mode.damping + h * h * mode.omega_sq);
            (x + h * v1, v1)
        }
        Integrator::Xpbd => {
            // Its default substeps, each a drift and one projection of the mode's constraint
            // `C = x` (compliance over inverse mass `1 / (w^2 s^2)`, damping `gamma = c / (w^2 s)`),
            // the velocity from the positions. A mode with no stiffness has no constraint.
            let substeps = super::integrators::xpbd::DEFAULT_SUBSTEPS;
            let s = h / substeps as f64;
            let (mut x, mut v) = (x, v);
            for _ in 0..substeps {
                let start = x;
                x += s * v;
                if mode.omega_sq > 0.0 {
                    let gamma = mode.damping / (mode.omega_sq * s);
                    x -= (x + gamma * (x - start)) / (1.0 + gamma + 1.0 / (mode.omega_sq * s * s));
                }
                v = (x - start) / s;
            }
            (x, v)
        }
    }
}

/// Spectral radius of the method's amplification matrix at step `h` for `mode`.
pub fn amplification_radius(method: Integrator, h: f64, mode: Mode) -> f64 {
    let (a, c) = scalar_step(method, h, mode, 1.0, 0.0);
    let (b, d) = scalar_step(method, h, mode, 0.0, 1.0);
    let half_trace = 0.5 * (a + d);
    let determinant = a * d - b * c;
    let discriminant = half_trace * half_trace - determinant;
    if discriminant >= 0.0 {
        let root = discriminant.sqrt();
        (half_trace + root).abs().max((half_trace - root).abs())
    } else {
        determinant.sqrt() // a complex pair, both of modulus sqrt(det)
    }
}

/// The largest `h` at which `method` is stable for `mode` (0 if none is, infinity if all are).
pub fn largest_stable_dt(method: Integrator, mode: Mode) -> f64 {
    const SLACK: f64 = 1e-14; // round-off on a modulus that is exactly 1 for undamped symplectic steps
    let stable = |h: f64| amplification_radius(method, h, mode) <= 1.0 + SLACK;
    let time_scale = 1.0 / mode.omega_sq.sqrt().max(mode.damping).max(1e-12);
    let mut low = 1e-6 * time_scale;
    if !stable(low) {
        return 0.0;
    }
    let mut high = 2.0 * low;
    while stable(high) {
        low = high;
        high *= 2.0;
        if high > 1e6 * time_scale {
            return f64::INFINITY;
        }
    }
    for _ in 0..60 {
        let mid = 0.5 * (low + high);
        if stable(mid) { low = mid } else { high = mid }
    }
    low
}

#[cfg(test)]
mod tests {
    use super::*;

    const UNDAMPED: Mode = Mode {
        omega_sq: 100.0,
        damping: 0.0,
    };

    #[test]
    fn undamped_bounds_match_the_textbook() {
        // omega = 10: symplectic Euler and Verlet 2/omega, RK4 2*sqrt(2)/omega, explicit Euler never.
        let close = |a: f64, b: f64| (a - b).abs() < 1e-9 * b;
        assert!(close(largest_stable_dt(Integrator::SymplecticEuler, UNDAMPED), 0.2));
        assert!(close(largest_stable_dt(Integrator::Verlet, UNDAMPED), 0.2));
        assert!(close(
            largest_stable_dt(Integrator::Rk4, UNDAMPED),
            2.0 * 2f64.sqrt() / 10.0
        ));
        assert_eq!(largest_stable_dt(Integrator::ExplicitEuler, UNDAMPED), 0.0);
        assert_eq!(largest_stable_dt(Integrator::ImplicitEuler, UNDAMPED), f64::INFINITY);
    }

    #[test]
    fn overdamped_euler_bound_is_two_over_the_fast_rate() {
        // c = 2000, omega^2 = 1e5: real roots; the fast one sets h <= 2/|lambda|.
        let mode = Mode {
            omega_sq: 1e5,
            damping: 2000.0,
        };
        let fast = (2000.0 + (2000f64.powi(2) - 4e5).sqrt()) / 2.0;
        let h = largest_stable_dt(Integrator::ExplicitEuler, mode);
        assert!((h - 2.0 / fast).abs() < 1e-9 * h, "{h} vs {}", 2.0 / fast);
    }

    #[test]
    fn underdamped_euler_bound_is_c_over_omega_squared() {
        let mode = Mode {
            omega_sq: 100.0,
            damping: 1.0,
        };
        let h = largest_stable_dt(Integrator::ExplicitEuler, mode);
        assert!((h - 0.01).abs() < 1e-9, "{h}");
    }
}
