//! The body in the Neumann rows: the acceleration g − a_w each boundary particle's row carries.
//!
//! A boundary row imposes ∂p/∂n = ρ₀ (g − a_w)·n (Adami, Hu & Adams 2012, eq. 27). For a wall a_w = 0; a
//! body particle at offset r from the centre accelerates as a + α × r − ω² r (the rigid body's point
//! acceleration), with a the body's linear acceleration in the solve.

use crate::rigid_body::RigidBody;
use crate::scene::BodyMotion;
use nalgebra::Vector2;

/// The body as the boundary rows see it during one step: its state at the start of the step and each
/// body particle's offset from the centre.
pub struct BodyFrame<'a> {
    pub body: &'a RigidBody,
    /// xᵥ − x_c of each body particle at the start of the step, in particle order.
    pub offsets: Vec<Vector2<f64>>,
    /// Index of the first body particle.
    pub body_start: usize,
    pub gravity: Vector2<f64>,
}

impl<'a> BodyFrame<'a> {
    pub fn new(
        body: &'a RigidBody,
        positions: &[Vector2<f64>],
        body_start: usize,
        gravity: Vector2<f64>,
    ) -> Self {
        Self {
            body,
            offsets: positions[body_start..]
                .iter()
                .map(|x| x - body.center)
                .collect(),
            body_start,
            gravity,
        }
    }

    /// The body's linear acceleration in the first solve: the prescribed one, zero when fixed, and for a
    /// free body the last step's, which Newton's law then changes by a little (so the warm start is close).
    pub fn known_acceleration(&self) -> Vector2<f64> {
        match self.body.motion {
            BodyMotion::Prescribed => self
                .body
                .kinematics
                .map_or(Vector2::zeros(), |k| k.acceleration),
            BodyMotion::Free => self.body.acceleration,
            BodyMotion::Fixed => Vector2::zeros(),
        }
    }

    /// g − a_w of boundary particle `w` when the body's linear acceleration is `linear`.
    pub fn g_minus_a(&self, w: usize, linear: Vector2<f64>) -> Vector2<f64> {
        if w >= self.body_start {
            self.gravity
                - self
                    .body
                    .point_acceleration(self.offsets[w - self.body_start], linear)
        } else {
            self.gravity
        }
    }
}
