//! The islands that sleep and wake as one (the net, each ball), which of them sleep (part of the
//! solver's state) and the wake-up that every stage may call (a contact, an edit). The rules that
//! put them to sleep are in `sleep.rs`.

use bevy::math::DVec3;

use super::contacts::shapes::segment_closest_fraction;
use super::model::MassSpringModel;

/// A group of bodies that sleeps and wakes as one: the net (every particle), or one ball.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Island {
    Net,
    /// Ball `b` (the solver's `b`-th ball, body `MassSpringModel::ball_body(b)`).
    Ball(usize),
}

impl Island {
    /// The island body `body` of `model` belongs to.
    pub fn of(model: &MassSpringModel, body: usize) -> Self {
        model.ball_of(body).map_or(Island::Net, Island::Ball)
    }

    /// Its place in the per-island arrays: the net first, then the balls in order.
    pub(super) fn index(self) -> usize {
        match self {
            Island::Net => 0,
            Island::Ball(b) => 1 + b,
        }
    }

    pub(super) fn from_index(index: usize) -> Self {
        if index == 0 {
            Island::Net
        } else {
            Island::Ball(index - 1)
        }
    }

    /// The bodies of this island in `model`'s arrays.
    pub(super) fn bodies(self, model: &MassSpringModel) -> std::ops::Range<usize> {
        match self {
            Island::Net => 0..model.particle_count,
            Island::Ball(b) => model.ball_body(b)..model.ball_body(b) + 1,
        }
    }
}

/// Which islands sleep, and the inverse masses the step moves the bodies with while some do.
/// The model is never changed: a sleeping body is held still by a zero here.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SleepState {
    /// Per island (in `Island::index` order): seconds it has been still.
    pub(super) still_for: Vec<f64>,
    pub(super) asleep: Vec<bool>,
    /// The bodies the arrays were fitted to (a new layout fits them afresh).
    pub(super) bodies: usize,
    /// While an island sleeps: every body's inverse mass as the step moves it, the model's or
    /// zero for a sleeping body. `None` while every island is awake.
    pub(super) held_inverse_mass: Option<Vec<f64>>,
    /// How many times an island woke up.
    pub wakes: u64,
}

impl SleepState {
    /// Every island the state knows, the net first.
    pub(super) fn islands(&self) -> impl Iterator<Item = Island> + use<> {
        (0..self.asleep.len()).map(Island::from_index)
    }

    pub fn is_asleep(&self, island: Island) -> bool {
        self.asleep.get(island.index()).copied().unwrap_or(false)
    }

    /// True when every island sleeps (which only happens with sleeping on): the step can skip.
    pub fn everything_asleep(&self) -> bool {
        !self.asleep.is_empty() && self.asleep.iter().all(|a| *a)
    }

    /// Whether the net sleeps: its springs are skipped.
    pub fn net_asleep(&self) -> bool {
        self.is_asleep(Island::Net)
    }

    /// Every body's inverse mass as the step moves it: `model`'s, or zero for a body whose
    /// island sleeps (it is held still exactly as a pinned one).
    pub fn inverse_mass<'a>(&'a self, model: &'a MassSpringModel) -> &'a [f64] {
        self.held_inverse_mass.as_deref().unwrap_or(&model.inverse_mass)
    }
}

/// A sleeping ball this close (m, surface to surface) to a waking island rests on it, and wakes
/// with it. A resting contact is pushed out to touching exactly, so any margin above round-off
/// would do; 5 mm also catches a ball that settled a hair apart.
pub const SUPPORT_MARGIN: f64 = 0.005;

/// Wakes `island` of `model` if it sleeps (for the contact pass, which holds the solver's parts
/// apart): its inverse masses come back, and so does every sleeping island that rests on it at
/// positions `x` (touching it within [`SUPPORT_MARGIN`]), and what rests on those.
pub fn wake_island(model: &MassSpringModel, sleep: &mut SleepState, x: &[DVec3], island: Island) {
    if !sleep.is_asleep(island) {
        return;
    }
    let mut waking = vec![island];
    while let Some(island) = waking.pop() {
        if !sleep.is_asleep(island) {
            continue;
        }
        if let Some(held) = &mut sleep.held_inverse_mass {
            for body in island.bodies(model) {
                held[body] = model.inverse_mass[body];
            }
        }
        sleep.asleep[island.index()] = false;
        sleep.still_for[island.index()] = 0.0;
        sleep.wakes += 1;
        waking.extend(
            sleep
                .islands()
                .filter(|&other| sleep.is_asleep(other) && islands_touch(model, x, island, other)),
        );
    }
}

/// Whether islands `first` and `second` touch at positions `x`, within [`SUPPORT_MARGIN`]: two
/// balls, or a ball and one of the net's knot-to-knot segments.
pub(super) fn islands_touch(model: &MassSpringModel, x: &[DVec3], first: Island, second: Island) -> bool {
    let ball = |b: usize| (model.ball_body(b), model.ball_radius[b]);
    match (first, second) {
        (Island::Net, Island::Net) => false,
        (Island::Net, Island::Ball(b)) | (Island::Ball(b), Island::Net) => {
            let (body, radius) = ball(b);
            let centre = x[body];
            let reach = radius + model.contacts.cord_radius + SUPPORT_MARGIN;
            model.cords.iter().any(|&cord| {
                let row = model.springs[cord as usize];
                let (a, b) = (x[row.a as usize], x[row.b as usize]);
                a.lerp(b, segment_closest_fraction(a, b, centre))
                    .distance_squared(centre)
                    < reach * reach
            })
        }
        (Island::Ball(one), Island::Ball(other)) => {
            let ((a, ra), (b, rb)) = (ball(one), ball(other));
            x[a].distance(x[b]) < ra + rb + SUPPORT_MARGIN
        }
    }
}
