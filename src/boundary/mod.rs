//! Initial particle layout: the fluid lattice, the basin walls and the body's particle rings.

mod basin_layout;
mod body_cut;
mod body_rings;

pub use basin_layout::{in_water, layer_count, layout_basin};
pub use body_cut::body_sites;
pub use body_rings::body_ring_offsets;
