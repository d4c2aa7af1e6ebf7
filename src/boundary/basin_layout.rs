use crate::particles::{ParticleKind, Particles, WallSide};
use crate::scene::{Basin, Scene};
use nalgebra::Vector2;

/// Number of boundary layers (boundary particle plus virtual particles) that complete a kernel of
/// support `search_radius` for fluid that comes as close as half a spacing to the wall, with one layer to spare.
pub fn layer_count(search_radius: f64, dx: f64) -> usize {
    (search_radius / dx).ceil() as usize
}

/// Lays out fluid on a square lattice (cell centres, spacing dx) and the three basin walls.
///
/// Wall particles sit at (k + ½)dx behind each wall line, k = 0 … layers−1, so that the wall line lies halfway
/// between the last fluid row and the first boundary row: the lattice continues through the wall and the
/// kernel sums see a full support. The floor rows run under the side walls to fill the corners.
/// `excluded` removes fluid lattice points (the body's interior).
pub fn layout_basin(
    scene: &Scene,
    layers: usize,
    excluded: &dyn Fn(Vector2<f64>) -> bool,
) -> Particles {
    let dx = scene.numerics.dx;
    let basin = &scene.basin;
    let mut particles = Particles::default();
    let nx = (basin.width / dx).round() as i64;
    let ny = (basin.height / dx).round() as i64;
    for j in 0..ny {
        for i in 0..nx {
            let p = Vector2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            if in_water(basin, p) && !excluded(p) {
                particles.push(ParticleKind::Fluid, p, 0, Vector2::zeros(), WallSide::None);
            }
        }
    }
    particles.fluid_count = particles.len();

    let layers_i = layers as i64;
    for k in 0..layers_i {
        let y = -(k as f64 + 0.5) * dx;
        for i in -layers_i..(nx + layers_i) {
            let x = (i as f64 + 0.5) * dx;
            particles.push(
                ParticleKind::Wall,
                Vector2::new(x, y),
                k as u8,
                Vector2::new(0.0, 1.0),
                WallSide::Floor,
            );
        }
    }
    for k in 0..layers_i {
        let offset = (k as f64 + 0.5) * dx;
        for j in 0..ny {
            let y = (j as f64 + 0.5) * dx;
            particles.push(
                ParticleKind::Wall,
                Vector2::new(-offset, y),
                k as u8,
                Vector2::new(1.0, 0.0),
                WallSide::Left,
            );
            particles.push(
                ParticleKind::Wall,
                Vector2::new(basin.width + offset, y),
                k as u8,
                Vector2::new(-1.0, 0.0),
                WallSide::Right,
            );
        }
    }
    particles.body_start = particles.len();
    particles
}

/// Whether the initial water fills the point: inside the basin's width, below the water depth or in one of
/// the water blocks.
pub fn in_water(basin: &Basin, p: Vector2<f64>) -> bool {
    p.x > 0.0
        && p.x < basin.width
        && p.y > 0.0
        && (p.y < basin.water_depth
            || basin
                .water_blocks
                .iter()
                .any(|b| p.x > b.x[0] && p.x < b.x[1] && p.y > b.y[0] && p.y < b.y[1]))
}
