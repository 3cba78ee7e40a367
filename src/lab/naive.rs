//! The reference `swish bench` weighs the spring layer against: RK4 of a net as a textbook
//! writes it, on plain arrays of vectors, one spring at a time, a new vector for each stage.
//! The same forces as the physics (gravity, drag, each spring and damper with its tension-only
//! rule), no contacts: for a net that touches nothing, the same motion within round-off.

use bevy::math::DVec3;

use crate::physics::Solver;
use crate::physics::forces::tension_only_or_two_way_coefficient;
use crate::physics::solver::SpringRow;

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
    pub fn of(solver: &Solver) -> Self {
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
