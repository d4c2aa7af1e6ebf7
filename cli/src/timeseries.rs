//! `timeseries.csv`: one row per output interval, first column `t`.

use plunge::Observables;

/// The columns present for a run (optional probes and body columns only when the scene has them).
#[derive(Clone, Debug)]
pub struct TimeSeries {
    pub columns: Vec<&'static str>,
    pub rows: Vec<Vec<f64>>,
}

impl TimeSeries {
    pub fn new(first: &Observables) -> Self {
        let mut columns = vec![
            "t",
            "wall_left_force",
            "wall_right_force",
            "runup_left",
            "runup_right",
            "kinetic_energy",
            "potential_energy",
            "max_speed",
            "dt",
            "ppe_iterations",
        ];
        if first.floor_force.is_some() {
            columns.push("floor_force");
        }
        if first.surge_front.is_some() {
            columns.push("surge_front");
        }
        if first.body.is_some() {
            columns.extend([
                "body_x",
                "body_y",
                "body_vx",
                "body_vy",
                "body_ax",
                "body_ay",
                "body_angle",
                "penetration",
                "force_x",
                "force_y",
                "torque",
                "force_pressure_x",
                "force_pressure_y",
                "force_viscous_x",
                "force_viscous_y",
                "added_mass",
            ]);
        }
        if first.force_pairwise.is_some() {
            columns.extend(["force_pairwise_x", "force_pairwise_y"]);
        }
        if let Some(budget) = first.energy_budget {
            columns.extend(budget.columns().map(|(name, _)| name));
            if first.body.is_some() {
                columns.push("body_energy");
            }
        }
        Self {
            columns,
            rows: Vec::new(),
        }
    }

    pub fn push(&mut self, o: &Observables) {
        let row = Self::row(o);
        self.rows.push(row);
    }

    /// Pushes the row at time `t` between two states a step apart, `before` (at t_a ≤ t) and `after` (at
    /// t_b ≥ t): each column linearly interpolated, except `dt` and `ppe_iterations`, which describe the
    /// step that crossed t and are taken from `after`. A step of the solver does not land on output times.
    pub fn push_between(&mut self, before: &Observables, after: &Observables, t: f64) {
        let (a, b) = (Self::row(before), Self::row(after));
        let span = after.t - before.t;
        let s = if span > 0.0 {
            (t - before.t) / span
        } else {
            1.0
        };
        let step_columns = ["dt", "ppe_iterations"];
        let row = self
            .columns
            .iter()
            .zip(a.iter().zip(&b))
            .map(|(name, (&va, &vb))| {
                if *name == "t" {
                    t
                } else if step_columns.contains(name) || s == 1.0 {
                    vb
                } else {
                    va + (vb - va) * s
                }
            })
            .collect();
        self.rows.push(row);
    }

    fn row(o: &Observables) -> Vec<f64> {
        let mut row = vec![
            o.t,
            o.wall_left_force,
            o.wall_right_force,
            o.runup_left,
            o.runup_right,
            o.kinetic_energy,
            o.potential_energy,
            o.max_speed,
            o.dt,
            o.ppe_iterations as f64,
        ];
        row.extend(o.floor_force);
        row.extend(o.surge_front);
        if let Some(b) = o.body {
            row.extend([
                b.x,
                b.y,
                b.vx,
                b.vy,
                b.ax,
                b.ay,
                b.angle,
                b.penetration,
                b.force_x,
                b.force_y,
                b.torque,
                b.force_pressure_x,
                b.force_pressure_y,
                b.force_viscous_x,
                b.force_viscous_y,
                b.added_mass,
            ]);
        }
        row.extend(o.force_pairwise.into_iter().flatten());
        if let Some(budget) = o.energy_budget {
            row.extend(budget.columns().map(|(_, value)| value));
            row.extend(o.body.map(|b| b.energy));
        }
        row
    }

    /// The values of one column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| *c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }

    /// Writes the CSV; numbers in Rust's shortest round-trip form, so equal runs give equal bytes.
    pub fn write(&self, path: &std::path::Path) -> Result<(), String> {
        let mut writer =
            csv::Writer::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
        writer
            .write_record(&self.columns)
            .map_err(|e| e.to_string())?;
        for row in &self.rows {
            writer
                .write_record(row.iter().map(|v| v.to_string()))
                .map_err(|e| e.to_string())?;
        }
        writer.flush().map_err(|e| e.to_string())
    }
}
