//! `animation.gif`: the particles coloured by pressure, the body and the time, one frame every
//! `run.frame_interval` of simulated time, shown at 10 frames per second.
//!
//! Each frame is drawn with plotters into an RGB buffer (the same drawing as the PNG pictures, in a
//! frame fixed for the whole run), then written with one global palette: the pressure colour map in
//! `PRESSURE_LEVELS` steps (the fluid is drawn in those colours exactly), wall grey, body brown and a
//! grey ramp for the anti-aliased text.

use crate::particle_picture::{self, View, BODY_COLOUR, WALL_COLOUR};
use plotters::prelude::*;
use plunge::Simulation;
use std::collections::HashMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// Frame width in pixels.
const WIDTH_PX: u32 = 640;
/// Height of the caption band above the basin, pixels.
const CAPTION_PX: u32 = 28;
/// Display time of a frame, hundredths of a second (10 frames per second).
pub const FRAME_DELAY_CS: u16 = 10;
/// Colours of the pressure scale in the palette.
const PRESSURE_LEVELS: usize = 200;
/// Grey levels in the palette (text, wall grey's neighbours), from black to white.
const GREY_LEVELS: usize = 52;

/// An animation being written: the GIF encoder, the frame the run is drawn in and the frame times
/// not drawn yet.
pub struct Animation {
    encoder: gif::Encoder<BufWriter<File>>,
    view: View,
    size: (u32, u32),
    frame_times: Vec<f64>,
    next: usize,
    pressure_scale: f64,
    palette: Vec<[u8; 3]>,
    /// Palette index of each RGB colour met so far.
    nearest: HashMap<[u8; 3], u8>,
    labels: bool,
}

impl Animation {
    /// Creates `path` for the frames at `frame_times` (sorted) of `sim`'s run, pressure colour scale
    /// 0 … `pressure_scale` Pa.
    pub fn create(
        path: &Path,
        sim: &Simulation,
        frame_times: Vec<f64>,
        pressure_scale: f64,
    ) -> Result<Self, String> {
        let view = View::whole_basin(sim);
        let labels = crate::fonts::labels_available();
        let size = (
            WIDTH_PX,
            view.height_px(WIDTH_PX) + if labels { CAPTION_PX } else { 0 },
        );
        let palette = palette();
        let flat: Vec<u8> = palette.iter().flatten().copied().collect();
        let file =
            File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        let mut encoder =
            gif::Encoder::new(BufWriter::new(file), size.0 as u16, size.1 as u16, &flat)
                .map_err(|e| format!("{}: {e}", path.display()))?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let nearest = palette
            .iter()
            .enumerate()
            .map(|(i, c)| (*c, i as u8))
            .collect();
        Ok(Self {
            encoder,
            view,
            size,
            frame_times,
            next: 0,
            pressure_scale,
            palette,
            nearest,
            labels,
        })
    }

    /// Writes a frame of the present state for every frame time at or before `t` not written yet.
    pub fn frames_up_to(&mut self, sim: &Simulation, t: f64) -> Result<(), String> {
        let due = self.frame_times[self.next..]
            .iter()
            .take_while(|&&tf| tf <= t + 1e-12)
            .count();
        if due == 0 {
            return Ok(());
        }
        let indices = self.draw(sim)?;
        for _ in 0..due {
            let mut frame = gif::Frame {
                width: self.size.0 as u16,
                height: self.size.1 as u16,
                buffer: std::borrow::Cow::Borrowed(&indices),
                delay: FRAME_DELAY_CS,
                ..gif::Frame::default()
            };
            frame.dispose = gif::DisposalMethod::Keep;
            self.encoder
                .write_frame(&frame)
                .map_err(|e| format!("animation.gif: {e}"))?;
            self.next += 1;
        }
        Ok(())
    }

    /// The present state drawn and mapped to palette indices, one per pixel.
    fn draw(&mut self, sim: &Simulation) -> Result<Vec<u8>, String> {
        let (w, h) = self.size;
        let mut rgb = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| e.to_string())?;
            let top = if self.labels { CAPTION_PX } else { 0 };
            if self.labels {
                let text = particle_picture::caption(sim, self.pressure_scale);
                root.draw(&Text::new(text, (8, 5), ("sans-serif", 17)))
                    .map_err(|e| e.to_string())?;
            }
            let area = root.margin(top, 0, 0, 0);
            particle_picture::draw_particles(
                &area,
                sim,
                self.view,
                self.pressure_scale,
                pressure_level_colour,
            )?;
            root.present().map_err(|e| e.to_string())?;
        }
        Ok(rgb
            .chunks_exact(3)
            .map(|c| self.index_of([c[0], c[1], c[2]]))
            .collect())
    }

    /// The palette index of a colour: its own, or the nearest's (text anti-aliasing).
    fn index_of(&mut self, colour: [u8; 3]) -> u8 {
        if let Some(&i) = self.nearest.get(&colour) {
            return i;
        }
        let distance = |c: &[u8; 3]| -> i32 {
            (0..3)
                .map(|k| (c[k] as i32 - colour[k] as i32).pow(2))
                .sum()
        };
        let (i, _) = self
            .palette
            .iter()
            .enumerate()
            .min_by_key(|(_, c)| distance(c))
            .expect("a non-empty palette");
        self.nearest.insert(colour, i as u8);
        i as u8
    }

    /// Ends the file (the GIF trailer); returns the number of frames.
    pub fn finish(self) -> Result<usize, String> {
        let frames = self.next;
        self.encoder
            .into_inner()
            .map_err(|e| format!("animation.gif: {e}"))?;
        Ok(frames)
    }
}

/// The fluid colour of a pressure ratio s, rounded to one of the palette's pressure levels.
fn pressure_level_colour(s: f64) -> RGBColor {
    let level = (s.clamp(0.0, 1.0) * (PRESSURE_LEVELS - 1) as f64).round();
    particle_picture::pressure_colour(level / (PRESSURE_LEVELS - 1) as f64)
}

/// The global palette: the pressure levels, white, wall grey, body brown, a grey ramp; 256 colours.
fn palette() -> Vec<[u8; 3]> {
    let mut colours: Vec<[u8; 3]> = (0..PRESSURE_LEVELS)
        .map(|k| {
            let c = particle_picture::pressure_colour(k as f64 / (PRESSURE_LEVELS - 1) as f64);
            [c.0, c.1, c.2]
        })
        .collect();
    colours.push([255, 255, 255]);
    colours.push([WALL_COLOUR.0, WALL_COLOUR.1, WALL_COLOUR.2]);
    colours.push([BODY_COLOUR.0, BODY_COLOUR.1, BODY_COLOUR.2]);
    colours.push([0, 0, 0]);
    for k in 1..GREY_LEVELS {
        let v = (k * 255 / GREY_LEVELS) as u8;
        colours.push([v, v, v]);
    }
    colours.truncate(256);
    colours
}
