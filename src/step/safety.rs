//! Pass 9: the safety net. A fluid particle that crossed a wall line or entered the body is put back,
//! and counted (0 in a healthy run); a non-finite particle stops the step.

use crate::error::SimulationError;
use crate::rigid_body::RigidBody;
use nalgebra::Vector2;

/// Mirrors a fluid particle that crossed the floor (y < 0) or a wall line (x < 0, x > width) back
/// inside, with the normal velocity pointing inward. Returns how many were put back; the first
/// non-finite position or velocity is an error.
pub fn reflect_at_walls(
    positions: &mut [Vector2<f64>],
    velocities: &mut [Vector2<f64>],
    width: f64,
    time: f64,
) -> Result<u64, SimulationError> {
    let mut count = 0;
    for (i, (p, v)) in positions.iter_mut().zip(velocities.iter_mut()).enumerate() {
        if !(p.x.is_finite() && p.y.is_finite() && v.x.is_finite() && v.y.is_finite()) {
            return Err(SimulationError::NonFinite {
                time,
                what: format!("fluid particle {i}"),
            });
        }
        let mut reflected = false;
        if p.x < 0.0 {
            p.x = -p.x;
            v.x = v.x.abs();
            reflected = true;
        }
        if p.x > width {
            p.x = 2.0 * width - p.x;
            v.x = -v.x.abs();
            reflected = true;
        }
        if p.y < 0.0 {
            p.y = -p.y;
            v.y = v.y.abs();
            reflected = true;
        }
        if reflected {
            count += 1;
        }
    }
    Ok(count)
}

/// A fluid particle inside the body (a sheet thrown onto it) is put back at `clearance` from the
/// centre along its radius, with its inward velocity relative to the body's surface removed. Returns
/// how many were put back.
pub fn push_out_of_body(
    body: &RigidBody,
    positions: &mut [Vector2<f64>],
    velocities: &mut [Vector2<f64>],
    clearance: f64,
) -> u64 {
    let mut count = 0;
    for (x, v) in positions.iter_mut().zip(velocities.iter_mut()) {
        let offset = *x - body.center;
        let distance = offset.norm();
        if distance < body.radius && distance > 0.0 {
            let n = offset / distance;
            *x = body.center + n * clearance;
            let surface_velocity = body.point_velocity(n * body.radius);
            let inward = (*v - surface_velocity).dot(&n);
            if inward < 0.0 {
                *v -= n * inward;
            }
            count += 1;
        }
    }
    count
}

/// The whole safety net of a step: [`reflect_at_walls`], then [`push_out_of_body`] to a quarter dx
/// outside its surface. Returns how many particles were put back.
pub fn apply_safety_net(
    body: Option<&RigidBody>,
    positions: &mut [Vector2<f64>],
    velocities: &mut [Vector2<f64>],
    width: f64,
    dx: f64,
    time: f64,
) -> Result<u64, SimulationError> {
    let mut count = reflect_at_walls(positions, velocities, width, time)?;
    if let Some(b) = body {
        count += push_out_of_body(b, positions, velocities, b.radius + 0.25 * dx);
    }
    Ok(count)
}
