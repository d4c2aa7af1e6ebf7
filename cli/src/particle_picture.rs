//! A PNG picture of the particles, fluid coloured by pressure, like a photograph of the experiment; the
//! drawing is shared with the frames of `animation.gif`.

use plotters::coord::Shift;
use plotters::prelude::*;
use plunge::particles::ParticleKind;
use plunge::Simulation;
use std::path::Path;

/// Wall particles.
pub const WALL_COLOUR: RGBColor = RGBColor(150, 150, 150);
/// Body particles.
pub const BODY_COLOUR: RGBColor = RGBColor(90, 60, 30);

/// Blue (low) through cyan, yellow to red (high), for s in [0, 1].
pub fn pressure_colour(s: f64) -> RGBColor {
    let s = s.clamp(0.0, 1.0);
    let stops = [
        (0.0, (30.0, 60.0, 200.0)),
        (0.35, (40.0, 190.0, 230.0)),
        (0.65, (250.0, 220.0, 50.0)),
        (1.0, (210.0, 30.0, 30.0)),
    ];
    let k = stops.iter().position(|&(x, _)| x >= s).unwrap_or(3).max(1);
    let (x0, c0) = stops[k - 1];
    let (x1, c1) = stops[k];
    let f = (s - x0) / (x1 - x0);
    let mix = |a: f64, b: f64| (a + (b - a) * f) as u8;
    RGBColor(mix(c0.0, c1.0), mix(c0.1, c1.1), mix(c0.2, c1.2))
}

/// The part of the basin a picture shows, m.
#[derive(Clone, Copy, Debug)]
pub struct View {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
}

impl View {
    /// The basin up to just above the highest water particle or the body, whichever is higher (capped
    /// at the basin's height), at the present time.
    pub fn around_present(sim: &Simulation) -> Self {
        let scene = sim.scene();
        let p = sim.particles();
        let margin = 4.0 * scene.numerics.dx;
        let top = p.position[..p.fluid_count]
            .iter()
            .map(|x| x.y)
            .fold(scene.basin.water_depth, f64::max)
            .max(sim.body().map_or(0.0, |b| b.center.y + b.radius))
            .min(scene.basin.height)
            + margin;
        Self {
            x0: -margin,
            x1: scene.basin.width + margin,
            y0: -margin,
            y1: top,
        }
    }

    /// The whole basin up to its height, or to the body's top if that is higher: the same frame for
    /// every time of a run.
    pub fn whole_basin(sim: &Simulation) -> Self {
        let scene = sim.scene();
        let margin = 4.0 * scene.numerics.dx;
        let top = scene
            .basin
            .height
            .max(sim.body().map_or(0.0, |b| b.center.y + b.radius));
        Self {
            x0: -margin,
            x1: scene.basin.width + margin,
            y0: -margin,
            y1: top + margin,
        }
    }

    /// The picture's height in pixels for a width in pixels.
    pub fn height_px(&self, width_px: u32) -> u32 {
        ((self.y1 - self.y0) / (self.x1 - self.x0) * width_px as f64)
            .round()
            .max(50.0) as u32
    }
}

/// Draws every particle inside `view` on `area` (as wide in pixels as `view`), a square of side dx
/// each: fluid by `fluid_colour(p / p_max)`, walls grey, the body brown.
pub fn draw_particles<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sim: &Simulation,
    view: View,
    p_max: f64,
    fluid_colour: impl Fn(f64) -> RGBColor,
) -> Result<(), String> {
    let p = sim.particles();
    let (width_px, _) = area.dim_in_pixel();
    let scale = width_px as f64 / (view.x1 - view.x0);
    let to_px = |x: f64, y: f64| {
        (
            ((x - view.x0) * scale) as i32,
            ((view.y1 - y) * scale) as i32,
        )
    };
    let radius = ((0.5 * sim.scene().numerics.dx * scale).ceil() as i32).max(1);
    for i in 0..p.len() {
        let x = p.position[i];
        if x.y > view.y1 || x.y < view.y0 {
            continue;
        }
        let colour = match p.kind[i] {
            ParticleKind::Fluid => fluid_colour(p.pressure[i] / p_max),
            ParticleKind::Wall => WALL_COLOUR,
            ParticleKind::Body => BODY_COLOUR,
        };
        let (cx, cy) = to_px(x.x, x.y);
        area.draw(&Rectangle::new(
            [(cx - radius, cy - radius), (cx + radius, cy + radius)],
            colour.filled(),
        ))
        .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The caption of a picture: the time and the pressure scale.
pub fn caption(sim: &Simulation, p_max: f64) -> String {
    format!(
        "t = {:.3} s   pressure 0 (blue) … {:.0} Pa (red)",
        sim.time(),
        p_max
    )
}

/// Renders the basin at the current time; pressure scale 0 … `p_max` (Pa).
pub fn render(sim: &Simulation, path: &Path, p_max: f64) -> Result<(), String> {
    let view = View::around_present(sim);
    let width_px = 1200u32;
    let height_px = view.height_px(width_px);
    let labels = crate::fonts::labels_available();
    let extra = if labels { 36 } else { 0 };
    let root = BitMapBackend::new(path, (width_px, height_px + extra)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    if labels {
        root.draw(&Text::new(caption(sim, p_max), (10, 8), ("sans-serif", 20)))
            .map_err(|e| e.to_string())?;
    }
    let area = root.margin(extra, 0, 0, 0);
    draw_particles(&area, sim, view, p_max, pressure_colour)?;
    root.present().map_err(|e| e.to_string())
}
