//! Pass 7: the rigid body's motion over the step, and its particles carried with it.

use super::pressure::BodyOutcome;
use crate::error::SimulationError;
use crate::particles::Particles;
use crate::rigid_body::RigidBody;
use crate::scene::BodyMotion;
use nalgebra::Vector2;

/// Advances the body from t to t + Δt.
///
/// A free body moves with its acceleration of the step held constant, x += v Δt + ½ a Δt² and v += a Δt
/// (the path an FMU master's kinematics follow too): exact in free fall, where the symplectic
/// x += v_new Δt gains ½ g Δt per unit time (1.6 mm over the reference's 0.32 s fall at Δt = 1 ms). It
/// turns alike with α = torque / I. A prescribed body follows its kinematics; a fixed one stays.
pub fn advance_body(
    body: &mut RigidBody,
    linear_acceleration: Vector2<f64>,
    torque: f64,
    time: f64,
    dt: f64,
) {
    match body.motion {
        BodyMotion::Free => {
            body.acceleration = linear_acceleration;
            body.center += body.velocity * dt + linear_acceleration * (0.5 * dt * dt);
            body.velocity += linear_acceleration * dt;
            body.angular_acceleration = torque / body.inertia;
            body.angle += body.angular_velocity * dt + 0.5 * body.angular_acceleration * dt * dt;
            body.angular_velocity += body.angular_acceleration * dt;
        }
        BodyMotion::Prescribed => {
            if let Some(k) = body.kinematics {
                body.center = k.position_at(time + dt);
                body.velocity = k.velocity_at(time + dt);
                body.acceleration = k.acceleration;
            }
        }
        BodyMotion::Fixed => {}
    }
}

/// Puts the body's particles where the body is: x = x_c + R(θ) r₀, u = v + ω × r, n = r/|r|.
pub fn place_body_particles(body: &RigidBody, particles: &mut Particles) {
    let start = particles.body_start;
    for k in 0..body.offsets.len() {
        let offset = body.rotated_offset(k);
        particles.position[start + k] = body.center + offset;
        particles.velocity[start + k] = body.point_velocity(offset);
        particles.normal[start + k] = if offset.norm() > 0.0 {
            offset / offset.norm()
        } else {
            Vector2::new(0.0, 1.0)
        };
    }
}

/// Refuses a cylinder centre that puts it through a wall or the floor.
pub fn check_inside(
    center: Vector2<f64>,
    radius: f64,
    width: f64,
    time: f64,
) -> Result<(), SimulationError> {
    let reason = if center.y - radius <= 0.0 {
        Some(format!(
            "its bottom (y = {:.4} m) reached the floor",
            center.y - radius
        ))
    } else if center.x - radius <= 0.0 {
        Some("it reached the left wall".to_string())
    } else if center.x + radius >= width {
        Some("it reached the right wall".to_string())
    } else {
        None
    };
    match reason {
        Some(reason) => Err(SimulationError::BodyLeftBasin {
            time,
            x: center.x,
            y: center.y,
            reason,
        }),
        None => Ok(()),
    }
}

/// The body pass: takes over the added mass of the pressure pass, advances the body, carries its
/// particles and checks it is still inside the basin (walls at 0 and `width`, floor at 0).
pub fn move_body(
    body: &mut RigidBody,
    particles: &mut Particles,
    outcome: &BodyOutcome,
    time: f64,
    dt: f64,
    width: f64,
) -> Result<(), SimulationError> {
    if let Some(m) = outcome.added_mass {
        body.added_mass = [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]];
    }
    advance_body(
        body,
        outcome.linear_acceleration,
        outcome.load.torque,
        time,
        dt,
    );
    place_body_particles(body, particles);
    check_inside(body.center, body.radius, width, time + dt)
}
