//! # plunge FMU
//!
//! The plunge solver as an FMI 2.0 and an FMI 3.0 Co-Simulation FMU (one `libplunge.so` exporting both
//! sets of functions, model identifier `plunge`): the cylinder's kinematics come in, the fluid's force on
//! it goes out. The physics lives in the `plunge`
//! crate and knows nothing of FMI; this crate holds the variable table, the modelDescription.xml
//! generator, the call-sequence state machine, the instance, and the exported C functions.
//!
//! `unsafe` appears only in `exports` (and the logger's callback), each block with a `SAFETY` comment.
#![deny(unsafe_op_in_unsafe_fn)]

pub mod communication_clock;
pub mod directional_derivative;
pub mod documentation;
pub mod exports;
pub mod fmi2_types;
pub mod fmi3_state_machine;
pub mod fmi3_types;
pub mod fmu_error;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod model_description;
pub mod model_description_fmi3;
pub mod resource_location;
pub mod scene_builder;
pub mod state_machine;
pub mod value_store;
pub mod variables;

#[cfg(test)]
mod generated_files;
