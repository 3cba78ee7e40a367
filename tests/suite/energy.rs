//! Energy: conserved (to 1%) by the symplectic methods without damping on the goal net; grown
//! by explicit Euler at exactly the rate its update predicts; and, with the dampers on, lost at
//! exactly the rate the dampers and the drag dissipate it. The smooth hoop's total counts its
//! penalty contact's stored energy.

use crate::common::{goal_net, spring_mass_damper};
use bevy::math::DVec3;
use swish::headless::HeadlessSim;
use swish::physics::{DEFAULT_DT, Integrator, PhysicsState};

const DURATION: f64 = 10.0;

/// Total energy sampled every `every` steps over `DURATION`, stopping if the run blows up,
/// and the largest kinetic energy seen (the scale of the energy that sloshes around).
fn energy_history(integrator: Integrator, dt: f64, damping: f64, every: u64) -> (Vec<f64>, f64) {
    let mut scene = goal_net(integrator, dt);
    scene.springs.iter_mut().for_each(|s| s.damping = damping);
    let mut sim = HeadlessSim::new(&scene);
    let mut totals = vec![sim.solver().energy().total];
    let mut max_kinetic: f64 = 0.0;
    let steps = (DURATION / dt).round() as u64;
    let mut done = 0;
    while done < steps && sim.is_stable() {
        sim.run_steps(every.min(steps - done));
        done += every;
        if sim.is_stable() {
            let energy = sim.solver().energy();
            totals.push(energy.total);
            max_kinetic = max_kinetic.max(energy.kinetic);
        }
    }
    (totals, max_kinetic)
}

#[test]
fn without_damping_symplectic_methods_keep_energy() {
    for integrator in [Integrator::Verlet, Integrator::SymplecticEuler] {
        let (totals, max_kinetic) = energy_history(integrator, DEFAULT_DT, 0.0, 100);
        assert_eq!(totals.len(), 101, "{integrator} must run the whole 10 s at dt = 1 ms");
        let start = totals[0];
        let drift = totals.iter().map(|e| (e - start).abs()).fold(0.0, f64::max);
        // Relative to the energy in motion, not to the large constant gravity offset.
        assert!(
            max_kinetic > 1.0,
            "the net must really move (max kinetic energy {max_kinetic} J)"
        );
        assert!(
            drift < 0.01 * max_kinetic,
            "{integrator}: energy drifted by {drift:.4} J, over 1% of the {max_kinetic:.3} J kinetic scale"
        );
    }
}

/// On one undamped oscillator (`x'' = -omega^2 x`, along its spring's axis, where Hooke's law
/// is linear), explicit Euler multiplies the energy `(v^2 + omega^2 x^2) / 2` by exactly
/// `1 + (omega dt)^2` a step: over 2000 steps at omega dt = 0.01, by 1.2214. The run stays far
/// from blowing up; the growth is the method's, to 1e-9.
///
/// Fails for any other update (symplectic Euler, the velocity first, keeps it bounded instead).
#[test]
fn explicit_euler_grows_an_oscillators_energy_by_one_plus_omega_dt_squared_a_step() {
    let (mass, stiffness, rest, displacement) = (1.0, 100.0, 1.0, 0.1);
    let omega_sq: f64 = stiffness / mass;
    let mut scene = spring_mass_damper(mass, stiffness, 0.0, rest, displacement);
    scene.integrator = Integrator::ExplicitEuler;
    scene.dt = 0.001;
    let mut sim = HeadlessSim::new(&scene);
    let oscillator_energy = |sim: &HeadlessSim| {
        let s = sim.solver();
        let (x, v) = (s.position[1].x - rest, s.velocity[1].x);
        0.5 * (v * v + omega_sq * x * x)
    };
    let start = oscillator_energy(&sim);
    let per_step = 1.0 + omega_sq * scene.dt * scene.dt;
    for step in 1..=2000 {
        sim.run_steps(1);
        let expected = start * per_step.powi(step);
        let got = oscillator_energy(&sim);
        assert!(
            (got / expected - 1.0).abs() < 1e-9,
            "step {step}: energy {got} J, explicit Euler's growth gives {expected} J"
        );
    }
    assert!(sim.is_stable());
}

/// The rate at which the dampers and the drag take energy out of the state: each damper
/// `kd ((va - vb) . u)^2` (a cord's only while it pulls), each body's drag `c |v|^2`, W.
fn dissipation_rate(solver: &PhysicsState) -> f64 {
    let (x, v) = (&solver.position, &solver.velocity);
    let dampers: f64 = solver
        .model
        .springs
        .iter()
        .filter(|s| !s.exerts_nothing(x[s.a as usize] - x[s.b as usize], v[s.a as usize] - v[s.b as usize]))
        .map(|s| {
            let u = (x[s.a as usize] - x[s.b as usize]).normalize_or_zero();
            s.damping * (v[s.a as usize] - v[s.b as usize]).dot(u).powi(2)
        })
        .sum();
    let drag: f64 = solver
        .model
        .drag
        .iter()
        .zip(v)
        .map(|(c, v): (&f64, &DVec3)| c * v.length_squared())
        .sum();
    dampers + drag
}

/// With the seed's dampers, the goal net sags from rest and settles: over 3 s, its total energy
/// falls by the work of the dampers integrated along the run (trapezoids, every step), to 1%,
/// for the second and fourth order methods at half their predicted dt_max. (The first order
/// ones are off by their own energy error: explicit Euler adds energy, so it loses less than the
/// dampers take; implicit Euler at 5 ms damps on its own, so it loses more. XPBD's damping is
/// implicit, its velocity the step's displacement over the substep: measured from its own
/// velocities, the dampers' work is up to 10% more than it loses.)
///
/// Fails when the dampers' force and their dissipation disagree (the damping doubled in the
/// solver's spring loop): the net loses far more than the dampers' work.
#[test]
fn with_damping_the_energy_lost_is_the_work_of_the_dampers() {
    const SECONDS: f64 = 3.0;
    let prediction = swish::lab::predict(&goal_net(Integrator::Rk4, DEFAULT_DT));
    for integrator in Integrator::ALL {
        let dt = if integrator.is_explicit() {
            0.5 * prediction.dt_max(integrator)
        } else {
            5e-3
        };
        let mut sim = HeadlessSim::new(&goal_net(integrator, dt));
        let start = sim.solver().energy().total;
        let (mut work, mut rate) = (0.0, dissipation_rate(sim.solver()));
        for _ in 0..(SECONDS / dt).round() as u64 {
            sim.run_steps(1);
            let next = dissipation_rate(sim.solver());
            work += 0.5 * (rate + next) * dt;
            rate = next;
        }
        assert!(sim.is_stable(), "{integrator} stays bounded at dt {dt}");
        let lost = start - sim.solver().energy().total;
        assert!(work > 10.0, "{integrator}: the dampers must really work ({work} J)");
        let balance = lost / work - 1.0;
        match integrator {
            Integrator::Verlet | Integrator::Rk4 => assert!(
                balance.abs() < 0.01,
                "{integrator}: lost {lost} J, the dampers took {work} J"
            ),
            Integrator::ExplicitEuler => assert!(balance < 0.0, "{integrator}: lost {lost} J of {work} J"),
            Integrator::ImplicitEuler => assert!(balance > 0.0, "{integrator}: lost {lost} J of {work} J"),
            Integrator::Xpbd => assert!(
                (-0.1..0.0).contains(&balance),
                "{integrator}: lost {lost} J, the dampers took {work} J"
            ),
            Integrator::SymplecticEuler => assert!(
                balance.abs() < 0.05,
                "{integrator}: lost {lost} J, the dampers took {work} J"
            ),
        }
    }
}

/// The smooth hoop with every damper and all drag off, its ball dropped through the net: with
/// RK4 at 0.1 ms the total energy, the penalty contact's stored energy included, stays within
/// 1e-4 J while the ball presses into the cords (when the contact holds about 1e-2 J).
///
/// Fails when the contact's energy is left out of the total (`Energy::contact` not added).
#[test]
fn the_smooth_hoops_total_energy_counts_its_contact() {
    let mut scene = swish::scene::builtin::hoop_smooth();
    scene.springs.iter_mut().for_each(|s| s.damping = 0.0);
    scene.particles.iter_mut().for_each(|p| p.drag = 0.0);
    scene.integrator = Integrator::Rk4;
    scene.dt = 1e-4;
    let mut sim = HeadlessSim::new(&scene);
    let start = sim.solver().energy().total;
    let (mut drift, mut most_stored): (f64, f64) = (0.0, 0.0);
    for _ in 0..5500 {
        sim.run_steps(1);
        let energy = sim.solver().energy();
        drift = drift.max((energy.total - start).abs());
        most_stored = most_stored.max(energy.contact);
    }
    assert!(
        most_stored > 1e-3,
        "the ball pressed into the cords ({most_stored} J stored)"
    );
    assert!(
        drift < 1e-4,
        "the total energy moved {drift} J (the contact held up to {most_stored} J)"
    );
}
