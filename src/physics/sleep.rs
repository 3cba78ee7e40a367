//! Sleeping: bodies at rest stop costing work, and wake on contact.
//!
//! The bodies fall into islands that sleep and wake as one: the net (every particle, since its
//! springs tie them together) and each ball on its own. An island whose fastest free body has
//! stayed under [`SLEEP_SPEED`] for [`SLEEP_SECONDS`] falls asleep: its velocities are zeroed and
//! the inverse masses the step moves its bodies with are zero (`SleepState::inverse_mass`; the
//! model keeps its own), so every integrator holds it still exactly as it holds a pinned knot,
//! and contacts treat it as static. A sleeping net also skips its springs. When every island
//! sleeps, the step does no work at all.
//!
//! An island wakes (its inverse masses back) when an awake ball touches it (checked in the
//! contact pass before the contact is resolved, so the impact is a two-way one), when the ECS
//! moves or pushes one of its bodies (an edit in the inspector), or when gravity changes; and
//! whatever sleeps resting on a waking island (touching it, within [`SUPPORT_MARGIN`]) wakes
//! with it; and a ball falls asleep only together with the net or the balls it touches, never on
//! one still moving. So a ball asleep on the net or on another ball falls when its support moves
//! away. A layout rebuild starts every island awake. A step rolled back by the blow-up recovery
//! restores the sleep state with the positions (see [`StepSnapshot`]).

use super::islands::islands_touch;
pub use super::islands::{Island, SUPPORT_MARGIN, SleepState, wake_island};
use super::state::PhysicsState;

/// An island slower than this everywhere (m/s) counts as still.
pub const SLEEP_SPEED: f64 = 0.02;
/// An island still for this long (s) falls asleep.
pub const SLEEP_SECONDS: f64 = 0.5;
/// Makes the sleep arrays match the solver's bodies (after a rebuild, everything awake).
fn fit_to_layout(solver: &mut PhysicsState) {
    let islands = 1 + solver.model.ball_radius.len();
    if solver.sleep.asleep.len() != islands || solver.sleep.bodies != solver.body_count() {
        solver.sleep.still_for = vec![0.0; islands];
        // An island with no bodies (a scene without a net) is asleep from the start.
        solver.sleep.asleep = (0..islands)
            .map(|i| i == 0 && solver.model.particle_count == 0)
            .collect();
        solver.sleep.bodies = solver.body_count();
        solver.sleep.held_inverse_mass = None;
    }
}

impl PhysicsState {
    /// Wakes `island` if it sleeps: its inverse masses come back (and what rests on it wakes).
    pub fn wake(&mut self, island: Island) {
        wake_island(&self.model, &mut self.sleep, &self.position, island);
    }

    /// Wakes every island (sleeping switched off, gravity changed).
    pub fn wake_all(&mut self) {
        for island in self.sleep.islands() {
            self.wake(island);
        }
    }

    /// After a step of `dt`: counts how long each awake island has been still, and puts to sleep
    /// those still for long enough; with sleeping off (`enabled` false), wakes whatever sleeps.
    pub fn update_sleep(&mut self, dt: f64, enabled: bool) {
        if !enabled {
            if self.sleep.asleep.iter().any(|a| *a) {
                self.wake_all();
            }
            return;
        }
        fit_to_layout(self);
        let limit_sq = SLEEP_SPEED * SLEEP_SPEED;
        for island in self.sleep.islands() {
            let i = island.index();
            if self.sleep.asleep[i] {
                continue;
            }
            // A ball's surface moves at its spin times its radius too: one spinning in place is
            // not still.
            let surface_speed_sq = |b: usize| {
                self.model.ball_of(b).map_or(0.0, |ball| {
                    (self.angular_velocity[ball] * self.model.ball_radius[ball]).length_squared()
                })
            };
            let still = island.bodies(&self.model).all(|b| {
                self.model.inverse_mass[b] == 0.0
                    || self.velocity[b].length_squared().max(surface_speed_sq(b)) < limit_sq
            });
            self.sleep.still_for[i] = if still { self.sleep.still_for[i] + dt } else { 0.0 };
        }
        let ready = |sleep: &SleepState, island: Island| {
            sleep.asleep[island.index()] || sleep.still_for[island.index()] >= SLEEP_SECONDS
        };
        for island in self.sleep.islands() {
            if self.sleep.is_asleep(island) || !ready(&self.sleep, island) {
                continue;
            }
            // A ball falls asleep only with what it rests on: on a net or a ball still moving, it
            // stays awake, or that support could move away from under it and leave it hovering.
            let supported_by_something_awake = island != Island::Net
                && self.sleep.islands().any(|other| {
                    other != island
                        && !ready(&self.sleep, other)
                        && islands_touch(&self.model, &self.position, island, other)
                });
            if !supported_by_something_awake {
                let held = self
                    .sleep
                    .held_inverse_mass
                    .get_or_insert_with(|| self.model.inverse_mass.clone());
                for body in island.bodies(&self.model) {
                    held[body] = 0.0;
                    self.velocity[body] = Default::default();
                    if let Some(ball) = self.model.ball_of(body) {
                        self.angular_velocity[ball] = Default::default();
                    }
                }
                self.sleep.asleep[island.index()] = true;
            }
        }
    }
}
