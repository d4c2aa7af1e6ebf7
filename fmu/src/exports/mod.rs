//! Every `fmi2*` function of FMI 2.0 Co-Simulation and every `fmi3*` function of FMI 3.0 Co-Simulation
//! (in `fmi3/`), each a thin guarded call into [`crate::instance`].

pub mod co_simulation;
pub mod fmi3;
pub mod fmu_state;
mod guard;
pub mod life_cycle;
pub mod variable_access;
