//! The total force on every body at a state (gravity, drag, the air on the balls, the penalty
//! cord contact, every spring and damper: the forces stage, and what every integrator evaluates
//! again), and a state's energy.

use bevy::math::DVec3;

use super::contacts::penalty::{add_cord_penalty_forces, for_each_cord_contact, penalty_potential_energy};
use super::contacts::settings::CordContact;
use super::forces::{gravity_force, spring_potential_energy};
use super::islands::SleepState;
use super::model::MassSpringModel;
use super::springs::SpringScratch;
use super::state::PhysicsState;

impl MassSpringModel {
    /// Total force on every body at state `(x, v)` with the balls spinning at `spin` (one per
    /// ball): gravity and drag, the air on the balls, then every spring and its damper, equal and
    /// opposite on the two ends. Pinned bodies get their force too (it is shown), but their zero
    /// inverse mass keeps them still.
    pub fn accumulate_forces(
        &self,
        x: &[DVec3],
        v: &[DVec3],
        spin: &[DVec3],
        f: &mut [DVec3],
        scratch: &mut SpringScratch,
    ) {
        let others = |f: &mut [DVec3]| self.accumulate_forces_but_springs(x, v, spin, f);
        self.springs
            .add_forces(self.spring_kernel, self.threads(), (x, v), (f, others), scratch);
    }

    /// Every force at state `(x, v)` (the balls spinning at `spin`) but the springs': gravity,
    /// drag, the air on the balls and the penalty cord contact (what XPBD applies as forces; its
    /// springs are constraints).
    pub fn accumulate_forces_but_springs(&self, x: &[DVec3], v: &[DVec3], spin: &[DVec3], f: &mut [DVec3]) {
        self.spring_kernel.in_its_lanes(
            #[inline(always)]
            || {
                for (((f, mass), v), drag) in f.iter_mut().zip(&self.mass).zip(v).zip(&self.drag) {
                    *f = gravity_force(*mass, self.gravity) - *v * *drag;
                }
            },
        );
        if let Some(air) = &self.air {
            assert!(spin.len() >= self.ball_radius.len(), "one spin per ball");
            for (b, radius) in self.ball_radius.iter().enumerate() {
                let i = self.ball_body(b);
                f[i] += air.force(*radius, v[i], spin[b]);
            }
        }
        add_cord_penalty_forces(self, x, f);
    }

    /// Energy of state `(x, v)`. Gravity's potential is `-m g . x` (zero at the origin).
    pub fn energy(&self, x: &[DVec3], v: &[DVec3]) -> Energy {
        let mut energy = Energy::default();
        for i in 0..self.body_count() {
            if !self.is_pinned(i) {
                energy.kinetic += 0.5 * self.mass[i] * v[i].length_squared();
            }
            energy.gravity -= self.mass[i] * self.gravity.dot(x[i]);
        }
        for spring in &self.springs {
            let (a, b) = (spring.a as usize, spring.b as usize);
            if !spring.is_slack(x[a] - x[b]) {
                energy.spring += spring_potential_energy(x[a], x[b], spring.rest_length, spring.stiffness);
            }
        }
        if let CordContact::Penalty { stiffness, samples } = self.contacts.cord_contact {
            for_each_cord_contact(self, x, samples, |touch| {
                energy.contact += penalty_potential_energy(touch.depth, stiffness);
            });
        }
        energy.total = energy.kinetic + energy.gravity + energy.spring + energy.contact;
        energy
    }
}

/// Kinetic, gravitational, spring and contact energy in joules, and their sum. The contact
/// energy is the penalty cord contact's (`CordContact::Penalty`); the impulse contacts store none.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Energy {
    pub kinetic: f64,
    pub gravity: f64,
    pub spring: f64,
    pub contact: f64,
    pub total: f64,
}

impl PhysicsState {
    /// Evaluates the forces at the current state into `force` (the first stage of every method).
    pub fn compute_forces(&mut self, scratch: &mut SpringScratch) {
        if self.sleep.everything_asleep() {
            return;
        }
        self.sleep.accumulate_forces(
            &self.model,
            (&self.position, &self.velocity, &self.angular_velocity),
            &mut self.force,
            scratch,
        );
        self.force_evaluations += 1;
        if !self.model.obstacles.is_empty() {
            self.step_start_position.clone_from(&self.position);
        }
    }

    pub fn energy(&self) -> Energy {
        self.model.energy(&self.position, &self.velocity)
    }
}

impl SleepState {
    /// `model`'s forces at state `(x, v, spin)` as this step exerts them: every force, the
    /// springs left out while the net sleeps (its knots are held still).
    pub fn accumulate_forces(
        &self,
        model: &MassSpringModel,
        (x, v, spin): (&[DVec3], &[DVec3], &[DVec3]),
        f: &mut [DVec3],
        scratch: &mut SpringScratch,
    ) {
        if self.net_asleep() {
            model.accumulate_forces_but_springs(x, v, spin, f);
        } else {
            model.accumulate_forces(x, v, spin, f, scratch);
        }
    }
}
