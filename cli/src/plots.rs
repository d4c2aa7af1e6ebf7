//! PNG line plots of the time series.

use plotters::prelude::*;
use std::path::Path;

/// One line (or set of markers) of a plot.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Draw as markers instead of a line (reference data).
    pub markers: bool,
}

impl Series {
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            markers: false,
        }
    }
    pub fn markers(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            markers: true,
        }
    }
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(0, 0, 0),
];

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * hi.abs().max(1.0) {
        let pad = 0.05 * hi.abs().max(1e-9);
        return (lo - pad, hi + pad);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// The share of the plotting area's height the legend of `count` series takes at the top (its rows of
/// about 20 px and its frame, in a plotting area of about 430 px).
fn legend_share(count: usize) -> f64 {
    ((20 * count + 24) as f64 / 430.0).min(0.5)
}

/// Draws `series` against a shared x axis into a 900 × 540 PNG, the legend (with more than one series)
/// in a band above the highest point.
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    plot(path, title, x_label, y_label, series, &[])
}

/// As `line_plot` for two lines, with the band between them shaded (the second interpolated at the
/// first's abscissae): how far apart two runs are, at a glance.
pub fn band_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    lines: &[Series; 2],
) -> Result<(), String> {
    let [a, b] = lines;
    let (bx, by): (Vec<f64>, Vec<f64>) = b.points.iter().copied().unzip();
    let band: Vec<(f64, f64, f64)> = a
        .points
        .iter()
        .filter_map(|&(x, y)| {
            let other = crate::reference_data::interpolate(&bx, &by, x)?;
            Some((x, y.min(other), y.max(other)))
        })
        .collect();
    plot(path, title, x_label, y_label, lines, &band)
}

/// The plot of `line_plot`, with `band` (x, low, high) shaded under the lines when not empty.
fn plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    band: &[(f64, f64, f64)],
) -> Result<(), String> {
    let labels = crate::fonts::labels_available();
    let root = BitMapBackend::new(path, (900, 540)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let all = || series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = range(all().map(|p| p.0));
    let (y0, mut y1) = range(all().map(|p| p.1));
    let legend = labels && series.len() > 1;
    if legend {
        // Headroom above the highest point for the legend, so that it covers no curve.
        let share = legend_share(series.len());
        y1 += (y1 - y0) * share / (1.0 - share);
    }
    let mut builder = ChartBuilder::on(&root);
    builder.margin(12);
    if labels {
        builder
            .caption(title, ("sans-serif", 22))
            .x_label_area_size(45)
            .y_label_area_size(70);
    } else {
        builder.x_label_area_size(10).y_label_area_size(10);
    }
    let mut chart = builder
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(RGBColor(235, 235, 235));
    if labels {
        mesh.x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 15));
    } else {
        mesh.disable_x_axis().disable_y_axis();
    }
    mesh.draw().map_err(|e| e.to_string())?;
    if band.len() > 1 {
        let outline: Vec<(f64, f64)> = band
            .iter()
            .map(|&(x, lo, _)| (x, lo))
            .chain(band.iter().rev().map(|&(x, _, hi)| (x, hi)))
            .collect();
        chart
            .draw_series(std::iter::once(Polygon::new(
                outline,
                RGBColor(120, 120, 120).mix(0.35).filled(),
            )))
            .map_err(|e| e.to_string())?;
    }
    for (k, s) in series.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let drawn = if s.markers {
            chart
                .draw_series(s.points.iter().map(|&p| Circle::new(p, 5, colour.filled())))
                .map_err(|e| e.to_string())?
        } else {
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    colour.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
        };
        if labels {
            drawn.label(s.label.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(3))
            });
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())
}
