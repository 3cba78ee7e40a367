//! The two references `swish bench` weighs the spring layer against: RK4 of a net as a textbook
//! writes it ([`NaiveRk4`]: plain arrays of vectors, one spring at a time, a new vector for each
//! stage; the same forces as the physics, no contacts: for a net that touches nothing, the same
//! motion within round-off), and the machine's floor for a spring ([`chain_alone`]: the spring
//! and damper of a chain over contiguous columns and nothing else, no rules, no layout, no
//! state to copy).

use bevy::math::DVec3;

use crate::physics::PhysicsState;
use crate::physics::forces::tension_only_or_two_way_coefficient;
use crate::physics::state::SpringRow;

/// A net's state and what its forces need, copied from a solver.
#[derive(Debug, Clone)]
pub struct NaiveRk4 {
    pub position: Vec<DVec3>,
    pub velocity: Vec<DVec3>,
    mass: Vec<f64>,
    inverse_mass: Vec<f64>,
    drag: Vec<f64>,
    springs: Vec<SpringRow>,
    gravity: DVec3,
}

impl NaiveRk4 {
    /// `solver`'s bodies and springs (its balls and contacts left out).
    pub fn of(solver: &PhysicsState) -> Self {
        let model = &solver.model;
        Self {
            position: solver.position.clone(),
            velocity: solver.velocity.clone(),
            mass: model.mass.clone(),
            inverse_mass: model.inverse_mass.clone(),
            drag: model.drag.clone(),
            springs: model.springs.to_vec(),
            gravity: model.gravity,
        }
    }

    /// The acceleration of every body at state `(x, v)`.
    fn acceleration(&self, x: &[DVec3], v: &[DVec3]) -> Vec<DVec3> {
        let mut f: Vec<DVec3> = (0..x.len())
            .map(|i| self.gravity * self.mass[i] - v[i] * self.drag[i])
            .collect();
        for s in &self.springs {
            let (a, b) = (s.a as usize, s.b as usize);
            let d = x[a] - x[b];
            let c = tension_only_or_two_way_coefficient(
                s.tension_only,
                d.length_squared(),
                (v[a] - v[b]).dot(d),
                s.rest_length,
                s.stiffness,
                s.damping,
            );
            f[a] += d * c;
            f[b] -= d * c;
        }
        f.iter().zip(&self.inverse_mass).map(|(f, im)| *f * *im).collect()
    }

    /// One RK4 step of `dt`.
    pub fn step(&mut self, dt: f64) {
        let (x, v) = (&self.position, &self.velocity);
        let along = |base: &[DVec3], k: &[DVec3], h: f64| -> Vec<DVec3> {
            base.iter().zip(k).map(|(b, k)| *b + *k * h).collect()
        };
        let (k1x, k1v) = (v.clone(), self.acceleration(x, v));
        let (x2, v2) = (along(x, &k1x, dt / 2.0), along(v, &k1v, dt / 2.0));
        let (k2x, k2v) = (v2.clone(), self.acceleration(&x2, &v2));
        let (x3, v3) = (along(x, &k2x, dt / 2.0), along(v, &k2v, dt / 2.0));
        let (k3x, k3v) = (v3.clone(), self.acceleration(&x3, &v3));
        let (x4, v4) = (along(x, &k3x, dt), along(v, &k3v, dt));
        let (k4x, k4v) = (v4.clone(), self.acceleration(&x4, &v4));
        let average = |k1: &[DVec3], k2: &[DVec3], k3: &[DVec3], k4: &[DVec3], i: usize| {
            (k1[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]) * (dt / 6.0)
        };
        for i in 0..self.position.len() {
            self.position[i] += average(&k1x, &k2x, &k3x, &k4x, i);
            self.velocity[i] += average(&k1v, &k2v, &k3v, &k4v, i);
        }
    }
}

/// A chain of `springs` springs (body `i` to body `i + 1`) in columns: what [`chain_alone`] sums.
#[derive(Debug, Clone)]
pub struct Chain {
    x: [Vec<f64>; 3],
    v: [Vec<f64>; 3],
    rest_length: Vec<f64>,
    force: [Vec<f64>; 3],
    total: [Vec<f64>; 3],
}

impl Chain {
    /// A chain of `springs` springs, stretched and moving, each with its own rest length.
    pub fn new(springs: usize) -> Self {
        let bodies = springs + 1;
        let along = |f: fn(f64) -> f64| -> Vec<f64> { (0..bodies).map(|i| f(i as f64)).collect() };
        Self {
            x: [
                along(|t| 0.1 * t),
                along(|t| (0.3 * t).sin() * 0.01),
                along(|t| (0.7 * t).cos() * 0.01),
            ],
            v: [along(|t| (0.2 * t).sin()), along(|t| (0.5 * t).cos()), along(|_| 0.1)],
            rest_length: (0..springs).map(|i| 0.09 + 0.001 * (i % 7) as f64).collect(),
            force: std::array::from_fn(|_| vec![0.0; springs]),
            total: std::array::from_fn(|_| vec![0.0; bodies]),
        }
    }

    pub fn springs(&self) -> usize {
        self.rest_length.len()
    }
}

/// The chain's springs and dampers (the seed's `ks` and `kd`) into its bodies' forces, compiled
/// for `level` where this CPU has it: each spring's force `d c` from its ends' columns (one
/// square root, a division), then each body's `(f - F[i - 1]) + F[i]`.
pub fn chain_alone(level: crate::physics::springs::SpringKernel, chain: &mut Chain) {
    level.in_its_lanes(
        #[inline(always)]
        || chain_here(chain),
    );
}

#[inline(always)]
fn chain_here(chain: &mut Chain) {
    let (ks, kd) = (2500.0, 50.0);
    let n = chain.springs();
    let Chain {
        x: [x, y, z],
        v: [vx, vy, vz],
        rest_length,
        force: [fx, fy, fz],
        total,
    } = chain;
    let (x, y, z, vx, vy, vz) = (
        &x[..n + 1],
        &y[..n + 1],
        &z[..n + 1],
        &vx[..n + 1],
        &vy[..n + 1],
        &vz[..n + 1],
    );
    let (rest_length, fx, fy, fz) = (&rest_length[..n], &mut fx[..n], &mut fy[..n], &mut fz[..n]);
    for i in 0..n {
        let (dx, dy, dz) = (x[i] - x[i + 1], y[i] - y[i + 1], z[i] - z[i + 1]);
        let (wx, wy, wz) = (vx[i] - vx[i + 1], vy[i] - vy[i + 1], vz[i] - vz[i + 1]);
        let length_sq = dx * dx + dy * dy + dz * dz;
        let inv_length = length_sq.sqrt().recip();
        let c = -(ks * (length_sq * inv_length - rest_length[i]) + kd * (wx * dx + wy * dy + wz * dz) * inv_length)
            * inv_length;
        (fx[i], fy[i], fz[i]) = (dx * c, dy * c, dz * c);
    }
    for (total, force) in total.iter_mut().zip([&*fx, &*fy, &*fz]) {
        let total = &mut total[..n + 1];
        total[0] = force[0];
        for i in 1..n {
            total[i] = (total[i] - force[i - 1]) + force[i];
        }
        total[n] -= force[n - 1];
    }
}
