//! What the density-invariant source γ (ρ₀ − ρᵢ)/Δt² (Shao & Lo 2003) measures as a particle's density,
//! and where it leaves the source out: next to the body, and next to the free surface.

use serde::{Deserialize, Serialize};

/// What the density-invariant source takes as the density of a fluid particle with the body in reach.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DensityNearBody {
    /// ρ₀: the source is off there, since the body's rings do not complete the kernel sum as the walls'
    /// layers do. The water next to a moving body is then free to spread (docs/validation.md, "The
    /// volume next to a moving body"). The default up to 2026-12-17.
    Rest,
    /// ρ₀ Σⱼ Wᵢⱼ / ((Σ_lattice W − ∫_disc W / dx²) m(δ)) over the fluid and wall particles only: the
    /// body's part of the support is the kernel's exact integral over its disc (the renormalisation of
    /// semi-analytical walls, Ferrand et al. 2013, Int. J. Numer. Meth. Fluids 71:446), m(δ) the
    /// one-sided lattice sums' quadrature factor at δ from the surface. The default.
    #[default]
    DiscIntegral,
}

/// Where next to the free surface the density-invariant source is left out (the density taken as ρ₀):
/// the support is cut there, so the kernel sum reads a deficit that is not a compression.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DensityBand {
    /// Every particle with a free-surface particle (∇·r below `free_surface_threshold`) in its support,
    /// or itself one. The default.
    #[default]
    Surface,
    /// Every particle with a particle near the surface (∇·r below `free_surface_threshold` + 0.3)
    /// in its support, or itself one. Below a flat lattice surface the same band (its second row
    /// reads ∇·r 1.802, just over the bound 1.8); a row deeper where the surface is ragged, and the
    /// whole of a splash sheet two or three particles thick whose particles lie just over the
    /// surface threshold. With `surface` the source pulls such a sheet's particles together harder
    /// the smaller Δt, until one is thrown: the Greenhow & Lin entry at dx 2.5 mm and Courant 0.1,
    /// and at dx 5 mm and Courant 0.025, runs through with `near_surface` and collapses with
    /// `surface` (docs/notes/small_courant_numbers.md). It costs the drops a little of their
    /// volume's hold: the settled wall load of the density-750 drop at dx 10 mm +1.02 % against
    /// +0.80 % above hydrostatics.
    NearSurface,
}
