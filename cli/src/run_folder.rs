//! A run's output folder read back (timeseries.csv and summary.json), and the scalars `plunge converge`
//! compares across spacings.

use crate::reference_data::{contact_time, interpolate};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// One finished run as its folder holds it.
#[derive(Clone, Debug)]
pub struct RunFolder {
    pub folder: PathBuf,
    /// The columns of timeseries.csv by name, in file order.
    pub columns: Vec<(String, Vec<f64>)>,
    /// summary.json as written.
    pub summary: serde_json::Value,
}

/// What `convergence.json` says of each run.
#[derive(Clone, Debug, Serialize)]
pub struct RunRecord {
    pub dx: f64,
    pub folder: String,
    pub wall_time_s: Option<f64>,
    pub steps: Option<u64>,
    pub total_particles: Option<u64>,
    pub t_reached: Option<f64>,
    /// Why the run stopped early, if it did.
    pub error: Option<String>,
}

/// One scalar of a run, with its unit; `None` where the run does not have it (not reached, no body).
#[derive(Clone, Debug)]
pub struct Scalar {
    pub name: String,
    pub unit: &'static str,
    pub value: Option<f64>,
}

impl RunFolder {
    /// Reads `folder/timeseries.csv` and `folder/summary.json`; the message names the file.
    pub fn read(folder: &Path) -> Result<Self, String> {
        let summary_path = folder.join("summary.json");
        let text = std::fs::read_to_string(&summary_path)
            .map_err(|e| format!("cannot read {}: {e}", summary_path.display()))?;
        let summary: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", summary_path.display()))?;
        let series_path = folder.join("timeseries.csv");
        let mut reader = csv::Reader::from_path(&series_path)
            .map_err(|e| format!("cannot read {}: {e}", series_path.display()))?;
        let names: Vec<String> = reader
            .headers()
            .map_err(|e| format!("{}: {e}", series_path.display()))?
            .iter()
            .map(str::to_string)
            .collect();
        let mut values = vec![Vec::new(); names.len()];
        for (line, record) in reader.records().enumerate() {
            let record = record.map_err(|e| format!("{}: {e}", series_path.display()))?;
            for (k, field) in record.iter().enumerate().take(names.len()) {
                let v = field.parse::<f64>().map_err(|_| {
                    format!(
                        "{}: row {}: `{field}` is not a number",
                        series_path.display(),
                        line + 2
                    )
                })?;
                values[k].push(v);
            }
        }
        if names.first().map(String::as_str) != Some("t") {
            return Err(format!(
                "{}: the first column is not `t`",
                series_path.display()
            ));
        }
        Ok(Self {
            folder: folder.to_path_buf(),
            columns: names.into_iter().zip(values).collect(),
            summary,
        })
    }

    /// The values of a column of timeseries.csv.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// The spacing the run was made with (summary.json `dx`).
    pub fn dx(&self) -> Option<f64> {
        self.summary.get("dx")?.as_f64()
    }

    pub fn record(&self) -> Option<RunRecord> {
        let number = |key: &str| self.summary.get(key).and_then(serde_json::Value::as_f64);
        Some(RunRecord {
            dx: self.dx()?,
            folder: self.folder.display().to_string(),
            wall_time_s: number("wall_time_s"),
            steps: self
                .summary
                .get("steps")
                .and_then(serde_json::Value::as_u64),
            total_particles: self
                .summary
                .get("total_particles")
                .and_then(serde_json::Value::as_u64),
            t_reached: number("t_reached"),
            error: self
                .summary
                .get("error")
                .and_then(serde_json::Value::as_str)
                .map(str::to_string),
        })
    }

    /// Whether the run reached its t_end (an early stop leaves the end-of-run scalars undefined).
    fn complete(&self) -> bool {
        self.summary.get("error").is_none()
    }

    /// The scalars this run reports, for `times` after the body's first contact:
    /// - `penetration_at_<t>s` (m): the penetration at t after contact;
    /// - `penetration_rms` (m): summary.json's RMS against the scene's reference curve;
    /// - `force_y_peak`, `force_y_final` (N/m): the largest and the last vertical force on the body;
    /// - `wall_left_force_peak`, `wall_right_force_peak` (N/m), `runup_left_peak`, `runup_right_peak` (m):
    ///   the largest after t = 0 (the t = 0 row holds no computed load);
    /// - `wall_left_force_settled`, `wall_right_force_settled` (N/m): the mean over the run's last quarter.
    ///
    /// A scalar whose column the run lacks is left out; one it does not reach is `None`.
    pub fn scalars(&self, times: &[f64]) -> Vec<Scalar> {
        let mut out = Vec::new();
        let t = self.column("t").unwrap_or_default();
        if let Some(h) = self.column("penetration") {
            let contact = contact_time(t, h);
            for &at in times {
                out.push(Scalar {
                    name: format!("penetration_at_{at}s"),
                    unit: "m",
                    value: contact.and_then(|c| interpolate(t, h, c + at)),
                });
            }
        }
        if let Some(rms) = self.summary.pointer("/metrics/penetration_rms_m") {
            out.push(Scalar {
                name: "penetration_rms".into(),
                unit: "m",
                value: rms.as_f64(),
            });
        }
        let complete = self.complete();
        if let Some(f) = self.column("force_y") {
            out.push(scalar("force_y_peak", "N/m", peak(t, f)));
            out.push(scalar(
                "force_y_final",
                "N/m",
                f.last().copied().filter(|_| complete),
            ));
        }
        for (column, unit) in [
            ("wall_left_force", "N/m"),
            ("wall_right_force", "N/m"),
            ("runup_left", "m"),
            ("runup_right", "m"),
        ] {
            if let Some(y) = self.column(column) {
                out.push(scalar(&format!("{column}_peak"), unit, peak(t, y)));
            }
        }
        for column in ["wall_left_force", "wall_right_force"] {
            if let Some(y) = self.column(column) {
                let settled = last_quarter_mean(t, y).filter(|_| complete);
                out.push(scalar(&format!("{column}_settled"), "N/m", settled));
            }
        }
        out
    }
}

fn scalar(name: &str, unit: &'static str, value: Option<f64>) -> Scalar {
    Scalar {
        name: name.to_string(),
        unit,
        value,
    }
}

/// The largest value after t = 0.
fn peak(t: &[f64], y: &[f64]) -> Option<f64> {
    t.iter()
        .zip(y)
        .filter(|(&t, v)| t > 0.0 && v.is_finite())
        .map(|(_, &v)| v)
        .reduce(f64::max)
}

/// The mean over the rows of the last quarter of the covered time.
fn last_quarter_mean(t: &[f64], y: &[f64]) -> Option<f64> {
    let end = *t.last()?;
    let from = end - 0.25 * (end - t.first()?);
    let (sum, n) = t
        .iter()
        .zip(y)
        .filter(|(&t, _)| t >= from)
        .fold((0.0, 0usize), |(s, n), (_, &v)| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_skips_the_first_row_and_the_quarter_mean_takes_the_end() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = [100.0, 1.0, 5.0, 2.0, 4.0];
        assert_eq!(peak(&t, &y), Some(5.0));
        // The last quarter of 0..4 s starts at 3 s: rows at 3 and 4 s.
        assert_eq!(last_quarter_mean(&t, &y), Some(3.0));
    }
}
