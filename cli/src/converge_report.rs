//! What `plunge converge` writes: convergence.json, convergence.md, each quantity against dx
//! (`quantity_<name>.png`) and the finest two runs' time series with the band between them
//! (`series_<column>.png`).

use crate::grid_convergence::{caution, Convergence, ErrorEstimate};
use crate::plots::{band_plot, line_plot, Series};
use crate::run_folder::{RunFolder, RunRecord};
use serde::Serialize;
use std::path::Path;

/// One scalar across the runs, fine to coarse, and what its three finest values say.
#[derive(Clone, Debug)]
pub struct Quantity {
    pub name: String,
    pub unit: &'static str,
    pub dx: Vec<f64>,
    pub values: Vec<Option<f64>>,
    /// `None` when fewer than three runs have the value.
    pub estimate: Option<ErrorEstimate>,
}

/// convergence.json's layout (`format` is raised when it changes).
#[derive(Serialize)]
struct Report<'a> {
    format: u32,
    scene: &'a str,
    sets: &'a [String],
    method: &'static str,
    runs: Vec<RunRecord>,
    quantities: Vec<QuantityEntry<'a>>,
}

#[derive(Serialize)]
struct QuantityEntry<'a> {
    name: &'a str,
    unit: &'a str,
    dx: &'a [f64],
    values: &'a [Option<f64>],
    convergence: Option<Convergence>,
    ratio: Option<f64>,
    order: Option<f64>,
    extrapolated: Option<f64>,
    gci_fine: Option<f64>,
    difference_fine: Option<f64>,
    /// What the estimate cannot say ([`caution`]), or null.
    caution: Option<&'static str>,
}

const FORMAT: u32 = 1;
const METHOD: &str = "Celik et al. 2008, J. Fluids Eng. 130, 078001: apparent order from the three \
                      finest spacings, Richardson extrapolation, fine-grid GCI with safety factor 1.25 \
                      (relative to the finest value)";

/// The time-series columns drawn for the finest two runs, when the runs have them.
const SERIES: [(&str, &str); 6] = [
    ("penetration", "penetration [m]"),
    ("force_y", "vertical force on the body [N/m]"),
    ("wall_left_force", "left-wall load [N/m]"),
    ("wall_right_force", "right-wall load [N/m]"),
    ("runup_left", "run-up, left wall [m]"),
    ("runup_right", "run-up, right wall [m]"),
];

/// Writes the report into `out`; returns the files written.
pub fn write_report(
    out: &Path,
    scene: &str,
    sets: &[String],
    runs: &[RunFolder],
    quantities: &[Quantity],
) -> Result<Vec<String>, String> {
    let mut written = Vec::new();
    let report = Report {
        format: FORMAT,
        scene,
        sets,
        method: METHOD,
        runs: runs.iter().filter_map(RunFolder::record).collect(),
        quantities: quantities.iter().map(entry).collect(),
    };
    let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    write(out, "convergence.json", &(json + "\n"), &mut written)?;
    write(
        out,
        "convergence.md",
        &markdown(scene, sets, &report.runs, quantities),
        &mut written,
    )?;
    for q in quantities {
        let name = format!("quantity_{}.png", q.name);
        quantity_plot(&out.join(&name), q)?;
        written.push(name);
    }
    if let [fine, second, ..] = runs {
        for (column, label) in SERIES {
            if let (Some(a), Some(b)) = (series(fine, column), series(second, column)) {
                let name = format!("series_{column}.png");
                let title = format!(
                    "{column}: the finest two runs (dx {} and {} mm)",
                    mm(fine.dx()),
                    mm(second.dx())
                );
                let lines = [
                    Series::line(format!("dx {} mm", mm(fine.dx())), a),
                    Series::line(format!("dx {} mm", mm(second.dx())), b),
                ];
                band_plot(&out.join(&name), &title, "t [s]", label, &lines)?;
                written.push(name);
            }
        }
    }
    Ok(written)
}

fn write(out: &Path, name: &str, text: &str, written: &mut Vec<String>) -> Result<(), String> {
    let path = out.join(name);
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    written.push(name.to_string());
    Ok(())
}

fn entry(q: &Quantity) -> QuantityEntry<'_> {
    let e = q.estimate.as_ref();
    QuantityEntry {
        name: &q.name,
        unit: q.unit,
        dx: &q.dx,
        values: &q.values,
        convergence: e.map(|e| e.convergence),
        ratio: e.and_then(|e| e.ratio),
        order: e.and_then(|e| e.order),
        extrapolated: e.and_then(|e| e.extrapolated),
        gci_fine: e.and_then(|e| e.gci_fine),
        difference_fine: e
            .map(|e| e.difference_fine)
            .or_else(|| finest_difference(q)),
        caution: caution_of(q),
    }
}

/// The estimate's caution, judged against the finest value.
fn caution_of(q: &Quantity) -> Option<&'static str> {
    let finest = q.values.iter().flatten().next()?;
    caution(q.estimate.as_ref()?, *finest)
}

/// φ₁ − φ₂ of the two finest runs that have the value.
fn finest_difference(q: &Quantity) -> Option<f64> {
    let mut present = q.values.iter().flatten();
    Some(present.next()? - present.next()?)
}

/// A relative value as a percentage, in scientific notation below 0.01 %.
fn percent(g: f64) -> String {
    if 100.0 * g >= 0.01 || g == 0.0 {
        format!("{:.2} %", 100.0 * g)
    } else {
        format!("{:.1e} %", 100.0 * g)
    }
}

fn mm(dx: Option<f64>) -> String {
    dx.map_or("?".into(), |d| format!("{}", (d * 1e6).round() / 1e3))
}

fn markdown(scene: &str, sets: &[String], runs: &[RunRecord], quantities: &[Quantity]) -> String {
    let mut md = format!("# Discretisation error: {scene}\n\n");
    if !sets.is_empty() {
        md += &format!("Settings: `{}`.\n\n", sets.join("`, `"));
    }
    md += "dx [mm] | particles | steps | wall time [s] | t reached [s] | stopped\n--- | ---: | ---: | ---: | ---: | ---\n";
    for r in runs {
        let opt =
            |v: Option<f64>, digits: usize| v.map_or("—".into(), |v| format!("{v:.digits$}"));
        md += &format!(
            "{} | {} | {} | {} | {} | {}\n",
            mm(Some(r.dx)),
            r.total_particles.map_or("—".into(), |n| n.to_string()),
            r.steps.map_or("—".into(), |n| n.to_string()),
            opt(r.wall_time_s, 1),
            opt(r.t_reached, 3),
            r.error.as_deref().unwrap_or("—")
        );
    }
    md += "\nQuantity values from the finest spacing to the coarsest. The estimate uses the three finest \
           (Celik et al. 2008): a monotone series gives its apparent order p, the extrapolated value and the \
           fine-grid convergence index (GCI, a 95 % band relative to the finest value); an oscillatory or \
           divergent one gives none of them, only the finest pair's difference. The caution column says \
           when a verdict is not to be taken at face value: an apparent order outside 0.5–4 (the spacings \
           are not in the asymptotic range of a method of order 1–2), or two finest values within 1e-5 \
           of each other (the solver's tolerance).\n\n";
    let header: Vec<String> = runs
        .iter()
        .map(|r| format!("dx {} mm", mm(Some(r.dx))))
        .collect();
    md += &format!(
        "quantity [unit] | {} | convergence | p | extrapolated | GCI fine | finest − second | caution\n",
        header.join(" | ")
    );
    md += &format!("---{} | ---\n", " | ---:".repeat(header.len() + 5));
    for q in quantities {
        let e = q.estimate.as_ref();
        let values: Vec<String> = q
            .values
            .iter()
            .map(|v| v.map_or("—".into(), |v| format!("{v:.6}")))
            .collect();
        let convergence = e.map_or("too few values", |e| match e.convergence {
            Convergence::Monotone => "monotone",
            Convergence::Oscillatory => "**oscillatory**",
            Convergence::Divergent => "**divergent**",
        });
        md += &format!(
            "{} [{}] | {} | {} | {} | {} | {} | {} | {}\n",
            q.name,
            q.unit,
            values.join(" | "),
            convergence,
            e.and_then(|e| e.order)
                .map_or("—".into(), |p| format!("{p:.2}")),
            e.and_then(|e| e.extrapolated)
                .map_or("—".into(), |v| format!("{v:.6}")),
            e.and_then(|e| e.gci_fine).map_or("—".into(), percent),
            e.map(|e| e.difference_fine)
                .or_else(|| finest_difference(q))
                .map_or("—".into(), |d| format!("{d:+.3e}")),
            caution_of(q).unwrap_or("—"),
        );
    }
    md
}

/// The quantity against dx; for a monotone series the fitted φ_ext + (φ₁ − φ_ext)(h/h₁)ᵖ through the
/// three finest values down to h = 0, where it meets the extrapolated value.
fn quantity_plot(path: &Path, q: &Quantity) -> Result<(), String> {
    let points: Vec<(f64, f64)> =
        q.dx.iter()
            .zip(&q.values)
            .filter_map(|(&h, v)| Some((h * 1e3, (*v)?)))
            .collect();
    let mut series = vec![Series::markers("plunge", points.clone())];
    let e = q.estimate.as_ref();
    if let (Some(p), Some(ext), Some(&(h1, f1))) = (
        e.and_then(|e| e.order),
        e.and_then(|e| e.extrapolated),
        points.first(),
    ) {
        let h3 = points.get(2).map_or(h1, |p| p.0);
        let fit = (0..=100)
            .map(|k| {
                let h = h3 * k as f64 / 100.0;
                (h, ext + (f1 - ext) * (h / h1).powf(p))
            })
            .collect();
        series.push(Series::line(format!("fit, order {p:.2}"), fit));
        series.push(Series::markers("extrapolated", vec![(0.0, ext)]));
    }
    let verdict = e.map_or("too few values", |e| match e.convergence {
        Convergence::Monotone => "monotone",
        Convergence::Oscillatory => "oscillatory: no estimate",
        Convergence::Divergent => "divergent: no estimate",
    });
    line_plot(
        path,
        &format!("{} ({verdict})", q.name),
        "dx [mm]",
        &format!("{} [{}]", q.name, q.unit),
        &series,
    )
}

fn series(run: &RunFolder, column: &str) -> Option<Vec<(f64, f64)>> {
    let t = run.column("t")?;
    let y = run.column(column)?;
    Some(
        t.iter()
            .zip(y)
            .filter(|(_, v)| v.is_finite())
            .map(|(&t, &v)| (t, v))
            .collect(),
    )
}
