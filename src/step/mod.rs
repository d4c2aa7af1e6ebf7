//! The projection step, pass by pass (Cummins & Rudman 1999; Shao & Lo 2003; Lind et al. 2012).
//!
//! A step of length Δt from the state at tⁿ runs these passes, each a function of what it reads:
//!
//! | pass | file | reads | produces |
//! |---|---|---|---|
//! | 1. neighbours | [`neighbours`] | positions | fluid–all and boundary–fluid lists |
//! | 2. free surface | [`free_surface`] | lists | summation density, ∇·r, surface flags, surface pressure |
//! | 3. prediction | [`prediction`] | velocities, flags | u* = u + Δt (g + ν∇²u + repulsion), body-particle parts |
//! | 4. divergence | [`divergence`] | u* | ∇·u* |
//! | 5. pressure | [`pressure`] | ∇·u*, flags, body | p (assembly, boundary rows, solve, body load and Newton's law) |
//! | 6. correction | [`correction`] | p, u* | ∇p, uⁿ⁺¹ = u* − Δt ∇p/ρ₀, xⁿ⁺¹ = xⁿ + Δt uⁿ⁺¹ |
//! | 7. body | [`body`] | body load, a | the body's new state and its particles |
//! | 8. shifting | [`shifting`] | xⁿ⁺¹, uⁿ⁺¹ | δr (Lind et al. 2012) |
//! | 9. safety | [`safety`] | xⁿ⁺¹ | particles put back inside the walls and outside the body |
//!
//! `Simulation::step_in_pool` in `simulation/step_sequence.rs` strings them together. A pass a scene does not need (no body,
//! ν = 0 and no numerical viscosity, no repulsion, no shifting) is not run; [`PassTimings`] records what
//! each pass cost.

pub mod body;
pub mod context;
pub mod correction;
pub mod divergence;
pub mod energy_budget;
pub mod free_surface;
pub mod neighbours;
pub mod pass_timings;
pub mod prediction;
pub mod pressure;
pub mod safety;
pub mod shifting;

pub use context::StepContext;
pub use pass_timings::{Pass, PassTimings};
