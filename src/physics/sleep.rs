//! Sleeping: bodies at rest stop costing work, and wake on contact.
//!
//! The bodies fall into islands that sleep and wake as one: the net (every particle, since its
//! springs tie them together) and each ball on its own. An island whose fastest free body has
//! stayed under [`SLEEP_SPEED`] for [`SLEEP_SECONDS`] falls asleep: its velocities are zeroed and
//! its inverse masses set to zero, so every integrator holds it still exactly as it holds a
//! pinned knot, and contacts treat it as static. A sleeping net also skips its springs. When
//! every island sleeps, the step does no work at all.
//!
//! An island wakes (its inverse masses back) when an awake ball touches it (checked in the
//! contact pass before the contact is resolved, so the impact is a two-way one), when the ECS
//! moves or pushes one of its bodies (an edit in the inspector), or when gravity changes. A
//! layout rebuild starts every island awake.

use super::solver::{MassSpringModel, Solver};

/// An island slower than this everywhere (m/s) counts as still.
pub const SLEEP_SPEED: f64 = 0.02;
/// An island still for this long (s) falls asleep.
pub const SLEEP_SECONDS: f64 = 0.5;

/// Which islands sleep, and what they had awake.
#[derive(Debug, Clone, Default)]
pub struct SleepState {
    /// Copied from `PhysicsSettings::sleeping` every tick.
    pub enabled: bool,
    /// Per island (0: the net; 1 + b: ball b): seconds it has been still.
    still_for: Vec<f64>,
    asleep: Vec<bool>,
    /// Per body: its inverse mass while awake (saved when its island falls asleep).
    awake_inverse_mass: Vec<f64>,
    /// How many times an island woke up.
    pub wakes: u64,
}

impl SleepState {
    fn islands(&self) -> usize {
        self.asleep.len()
    }

    pub fn is_asleep(&self, island: usize) -> bool {
        self.asleep.get(island).copied().unwrap_or(false)
    }

    /// True when sleeping is on and every island with a body in it sleeps: the step can skip.
    pub fn everything_asleep(&self) -> bool {
        self.enabled && !self.asleep.is_empty() && self.asleep.iter().all(|a| *a)
    }
}

/// The island body `body` belongs to.
pub fn island_of(solver: &Solver, body: usize) -> usize {
    let particles = solver.model.particle_count;
    if body < particles { 0 } else { 1 + body - particles }
}

fn island_bodies(model: &MassSpringModel, island: usize) -> std::ops::Range<usize> {
    let particles = model.particle_count;
    if island == 0 {
        0..particles
    } else {
        let body = particles + island - 1;
        body..body + 1
    }
}

/// Wakes `island` of `model` if it sleeps (for the contact pass, which holds the solver's parts
/// apart): its inverse masses come back.
pub fn wake_island(model: &mut MassSpringModel, sleep: &mut SleepState, island: usize) {
    if !sleep.is_asleep(island) {
        return;
    }
    for body in island_bodies(model, island) {
        model.inverse_mass[body] = sleep.awake_inverse_mass[body];
    }
    sleep.asleep[island] = false;
    sleep.still_for[island] = 0.0;
    sleep.wakes += 1;
    if island == 0 {
        model.skip_springs = false;
    }
}

/// Makes the sleep arrays match the solver's bodies (after a rebuild, everything awake).
fn fit(solver: &mut Solver) {
    let islands = 1 + solver.model.ball_radius.len();
    if solver.sleep.asleep.len() != islands || solver.sleep.awake_inverse_mass.len() != solver.body_count() {
        solver.sleep.still_for = vec![0.0; islands];
        // An island with no bodies (a scene without a net) is asleep from the start.
        solver.sleep.asleep = (0..islands)
            .map(|i| i == 0 && solver.model.particle_count == 0)
            .collect();
        solver.sleep.awake_inverse_mass = solver.model.inverse_mass.clone();
        solver.model.skip_springs = false;
    }
}

impl Solver {
    /// Wakes `island` if it sleeps: its inverse masses come back.
    pub fn wake(&mut self, island: usize) {
        wake_island(&mut self.model, &mut self.sleep, island);
    }

    /// Wakes every island (sleeping switched off, gravity changed).
    pub fn wake_all(&mut self) {
        for island in 0..self.sleep.islands() {
            self.wake(island);
        }
    }

    /// After a step: counts how long each awake island has been still, and puts to sleep those
    /// still for long enough.
    pub fn update_sleep(&mut self, dt: f64) {
        if !self.sleep.enabled {
            if self.sleep.asleep.iter().any(|a| *a) {
                self.wake_all();
            }
            return;
        }
        fit(self);
        let limit_sq = SLEEP_SPEED * SLEEP_SPEED;
        for island in 0..self.sleep.islands() {
            if self.sleep.asleep[island] {
                continue;
            }
            let bodies = island_bodies(&self.model, island);
            let still = bodies
                .clone()
                .all(|b| self.model.inverse_mass[b] == 0.0 || self.velocity[b].length_squared() < limit_sq);
            self.sleep.still_for[island] = if still { self.sleep.still_for[island] + dt } else { 0.0 };
            if self.sleep.still_for[island] >= SLEEP_SECONDS {
                for body in bodies {
                    self.sleep.awake_inverse_mass[body] = self.model.inverse_mass[body];
                    self.model.inverse_mass[body] = 0.0;
                    self.velocity[body] = Default::default();
                }
                self.sleep.asleep[island] = true;
                if island == 0 {
                    self.model.skip_springs = true;
                }
            }
        }
    }
}
