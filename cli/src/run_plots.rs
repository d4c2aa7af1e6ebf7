//! The PNG plots `plunge run` draws from its time series.

use crate::plots::{line_plot, Series};
use crate::reference_data;
use crate::timeseries::TimeSeries;
use std::path::Path;

/// Draws the plots of the basin (wall loads, run-up, energy, the surge front if probed) and, for a
/// scene with a body, those of the body against the `reference` penetration.
pub fn draw_plots(
    series: &TimeSeries,
    out: &Path,
    reference: Option<&[(f64, f64)]>,
) -> Result<(), String> {
    draw_basin_plots(series, out)?;
    if series.column("penetration").is_some() {
        draw_body_plots(series, out, reference)?;
    }
    Ok(())
}

/// (t − shift, value) of a column of the series; empty if the series has no such column.
fn column_against_time(series: &TimeSeries, name: &str, shift: f64) -> Vec<(f64, f64)> {
    let t = series.column("t").unwrap_or_default();
    series
        .column(name)
        .map(|v| t.iter().zip(v).map(|(&a, b)| (a - shift, b)).collect())
        .unwrap_or_default()
}

/// wall_loads.png, runup.png, kinetic_energy.png and, with `probes.surge_front`, surge_front.png.
fn draw_basin_plots(series: &TimeSeries, out: &Path) -> Result<(), String> {
    let pairs = |name: &str| column_against_time(series, name, 0.0);
    // The wall loads from the first computed pressure on: the row at t = 0 is the state before any
    // step, whose pressure no solve has set yet (0 N/m, not a load of the water).
    let computed = |name: &str| {
        let mut points = pairs(name);
        if points.len() > 1 && points[0].0 == 0.0 {
            points.remove(0);
        }
        points
    };
    line_plot(
        &out.join("wall_loads.png"),
        "Pressure load on the walls",
        "t [s]",
        "force [N/m]",
        &[
            Series::line("left wall", computed("wall_left_force")),
            Series::line("right wall", computed("wall_right_force")),
        ],
    )?;
    line_plot(
        &out.join("runup.png"),
        "Water level at the walls",
        "t [s]",
        "level [m]",
        &[
            Series::line("left wall", pairs("runup_left")),
            Series::line("right wall", pairs("runup_right")),
        ],
    )?;
    line_plot(
        &out.join("kinetic_energy.png"),
        "Energy of the fluid",
        "t [s]",
        "E [J/m]",
        &[
            Series::line("kinetic energy", pairs("kinetic_energy")),
            Series::line(
                "mechanical energy - its start value",
                mechanical_energy_change(series),
            ),
        ],
    )?;
    if series.column("surge_front").is_some() {
        line_plot(
            &out.join("surge_front.png"),
            "Surge front",
            "t [s]",
            "x [m]",
            &[Series::line("front", pairs("surge_front"))],
        )?;
    }
    Ok(())
}

/// penetration.png (with the reference points), center_height.png and force.png, against the time
/// since first contact as in the literature (t itself if the body never touched the water).
fn draw_body_plots(
    series: &TimeSeries,
    out: &Path,
    reference: Option<&[(f64, f64)]>,
) -> Result<(), String> {
    let t = series.column("t").unwrap_or_default();
    let penetration = series.column("penetration").unwrap_or_default();
    let contact = reference_data::contact_time(&t, &penetration).unwrap_or(0.0);
    let label = if contact > 0.0 {
        format!("t − {contact:.4} s (contact) [s]")
    } else {
        "t [s]".to_string()
    };
    let pairs = |name: &str| column_against_time(series, name, contact);
    let mut lines = vec![Series::line("plunge", pairs("penetration"))];
    if let Some(points) = reference {
        lines.push(Series::markers("Greenhow & Lin (1983)", points.to_vec()));
    }
    line_plot(
        &out.join("penetration.png"),
        "Penetration",
        &label,
        "H [m]",
        &lines,
    )?;
    line_plot(
        &out.join("center_height.png"),
        "Height of the cylinder's centre",
        &label,
        "y [m]",
        &[Series::line("centre", pairs("body_y"))],
    )?;
    line_plot(
        &out.join("force.png"),
        "Hydrodynamic force on the cylinder",
        &label,
        "F [N/m]",
        &[
            Series::line("F_x", pairs("force_x")),
            Series::line("F_y", pairs("force_y")),
        ],
    )
}

/// (kinetic + potential energy of the fluid) minus its first value, per output row.
fn mechanical_energy_change(series: &TimeSeries) -> Vec<(f64, f64)> {
    let (Some(t), Some(k), Some(p)) = (
        series.column("t"),
        series.column("kinetic_energy"),
        series.column("potential_energy"),
    ) else {
        return Vec::new();
    };
    let start = k.first().copied().unwrap_or(0.0) + p.first().copied().unwrap_or(0.0);
    t.iter()
        .zip(k.iter().zip(&p))
        .map(|(&t, (&k, &p))| (t, k + p - start))
        .collect()
}
