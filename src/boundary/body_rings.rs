use nalgebra::Vector2;
use std::f64::consts::PI;

/// Positions, relative to the centre, of a circular body's particles, with their layer index.
///
/// Rings at radii r − (k + ½)dx, k = 0 … layers−1 (while the radius stays positive), each with
/// round(2π rₖ/dx) particles, so the surface r lies halfway between the outer ring and the first fluid
/// and the body does not act as a cylinder of radius r + dx/2. A centre particle fills a small core.
pub fn body_ring_offsets(radius: f64, dx: f64, layers: usize) -> Vec<(Vector2<f64>, u8)> {
    let mut offsets = Vec::new();
    for k in 0..layers {
        let ring_radius = radius - (k as f64 + 0.5) * dx;
        if ring_radius < 0.25 * dx {
            if ring_radius > -0.5 * dx {
                offsets.push((Vector2::zeros(), k as u8));
            }
            break;
        }
        let count = ((2.0 * PI * ring_radius / dx).round() as usize).max(1);
        // Stagger alternate rings by half a spacing, as a lattice would be. Counting the angles from the
        // top makes every ring mirror-symmetric about the vertical axis whatever the parity of its count
        // (from θ = 0, rings of 31, 25, 19 particles at dx = 10 mm were not, and a cylinder dropped on the
        // basin's centre line drifted sideways: left and right wall loads 6–25 % apart by 1.5 s).
        let phase = if k % 2 == 0 { 0.0 } else { 0.5 };
        for m in 0..count {
            let angle = 0.5 * PI + 2.0 * PI * (m as f64 + phase) / count as f64;
            offsets.push((
                Vector2::new(ring_radius * angle.cos(), ring_radius * angle.sin()),
                k as u8,
            ));
        }
    }
    offsets
}
