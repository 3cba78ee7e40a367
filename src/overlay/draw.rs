//! What the overlay draws into the 3D view with gizmos: knots, springs (each kind in its own
//! colour), contact points with their normals, and the selection.

use bevy::math::DVec3;
use bevy::prelude::*;

use super::picking::Selection;
use super::state::OverlayState;
use crate::physics::contacts::current_contacts;
use crate::physics::sync::SolverLayout;
use crate::physics::{PhysicsState, SpringKind};
use crate::render::interpolate::SolverTickPositions;

/// The colour each spring kind is drawn in.
pub fn spring_color(kind: SpringKind) -> Color {
    match kind {
        SpringKind::Structural => Color::srgb(0.35, 0.75, 1.0),
        SpringKind::Shear => Color::srgb(0.4, 0.95, 0.45),
        SpringKind::Bending => Color::srgb(1.0, 0.45, 0.35),
    }
}

pub const KNOT_COLOR: Color = Color::srgb(1.0, 0.95, 0.5);
pub const CONTACT_COLOR: Color = Color::srgb(1.0, 0.2, 0.9);
pub const SELECTION_COLOR: Color = Color::srgb(1.0, 0.9, 0.0);
/// How far from touching a contact is still drawn, m.
pub const CONTACT_DRAW_MARGIN: f64 = 0.005;

#[allow(clippy::too_many_arguments)] // a Bevy system: each parameter is one query or resource
pub(super) fn draw_model(
    state: Res<OverlayState>,
    solver: Res<PhysicsState>,
    layout: Res<SolverLayout>,
    springs: Query<&crate::physics::Spring>,
    ticks: Res<SolverTickPositions>,
    time: Res<Time<Fixed>>,
    selection: Res<Selection>,
    mut gizmos: Gizmos,
) {
    let alpha = time.overstep_fraction_f64();
    let interpolated = ticks.current.len() == solver.body_count() && ticks.previous.len() == solver.body_count();
    let at = |i: usize| -> Vec3 {
        let p = if interpolated {
            ticks.at(i, alpha)
        } else {
            solver.position[i]
        };
        if p.is_finite() { p.as_vec3() } else { Vec3::ZERO }
    };
    let toggles = state.draw;
    if toggles.knots {
        for i in 0..solver.model.particle_count {
            gizmos.sphere(at(i), 0.012, KNOT_COLOR).resolution(6);
        }
    }
    if toggles.structural || toggles.shear || toggles.bending {
        for (index, row) in solver.model.springs.iter().enumerate() {
            let kind = layout
                .springs
                .get(index)
                .and_then(|e| springs.get(*e).ok())
                .map_or(SpringKind::Structural, |s| s.kind);
            let shown = match kind {
                SpringKind::Structural => toggles.structural,
                SpringKind::Shear => toggles.shear,
                SpringKind::Bending => toggles.bending,
            };
            if shown {
                gizmos.line(at(row.a as usize), at(row.b as usize), spring_color(kind));
            }
        }
    }
    if toggles.contacts {
        for contact in current_contacts(&solver, CONTACT_DRAW_MARGIN) {
            let point = contact.point.as_vec3();
            gizmos.sphere(point, 0.015, CONTACT_COLOR).resolution(8);
            gizmos.arrow(point, point + contact.normal.as_vec3() * 0.2, CONTACT_COLOR);
        }
    }
    // The selection, found by entity (solver indices move when the layout is rebuilt).
    if let Some(selected) = selection.0 {
        if let Some(i) = layout.bodies.iter().position(|e| *e == selected) {
            let radius = solver
                .model
                .ball_of(i)
                .map_or(0.03, |b| solver.model.ball_radius[b] as f32 * 1.15);
            gizmos.sphere(at(i), radius, SELECTION_COLOR).resolution(16);
        } else if let Some(s) = layout.springs.iter().position(|e| *e == selected) {
            let row = solver.model.springs[s];
            let (a, b) = (at(row.a as usize), at(row.b as usize));
            let side = (b - a).any_orthonormal_vector() * 0.004;
            for offset in [Vec3::ZERO, side, -side] {
                gizmos.line(a + offset, b + offset, SELECTION_COLOR);
            }
            gizmos.sphere(a, 0.02, SELECTION_COLOR).resolution(8);
            gizmos.sphere(b, 0.02, SELECTION_COLOR).resolution(8);
        }
    }
}

/// The mean position of the net's knots (the orbit camera's first target), if there is a net.
pub fn net_centre(solver: &PhysicsState) -> Option<DVec3> {
    let n = solver.model.particle_count;
    (n > 0).then(|| solver.position[..n].iter().copied().sum::<DVec3>() / n as f64)
}
