//! Errors of a run against closed-form answers, for summary.json.

use crate::summary::Summary;
use crate::timeseries::TimeSeries;
use plunge::Simulation;

/// Errors against closed-form answers, where the scene has one: hydrostatics for a still layer without a
/// body, buoyancy for a fixed, fully submerged body (settled: the second half of the run).
pub fn add_reference_metrics(sim: &Simulation, series: &TimeSeries, summary: &mut Summary) {
    let scene = sim.scene();
    let (rho, g, d) = (
        scene.fluid.density,
        scene.fluid.gravity,
        scene.basin.water_depth,
    );
    if scene.basin.water_blocks.is_empty() && d > 0.0 {
        let p = sim.particles();
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..p.fluid_count {
            let exact = rho * g * (d - p.position[i].y);
            num += (p.pressure[i] - exact).powi(2);
            den += exact * exact;
        }
        if scene.body.is_none() {
            summary
                .metrics
                .insert("hydrostatic_pressure_error".into(), (num / den).sqrt());
            let exact = 0.5 * rho * g * d * d;
            let right = sim.observables().wall_right_force;
            summary
                .metrics
                .insert("right_wall_force_error".into(), (right - exact) / exact);
        }
    }
    if let Some(body) = &scene.body {
        let submerged = body.center[1] + body.radius < d;
        if body.motion == plunge::scene::BodyMotion::Fixed && submerged {
            let t = series.column("t").unwrap_or_default();
            let fy = series.column("force_y").unwrap_or_default();
            let fx = series.column("force_x").unwrap_or_default();
            let half = 0.5 * scene.run.t_end;
            let settled: Vec<usize> = (0..t.len()).filter(|&k| t[k] >= half).collect();
            if !settled.is_empty() {
                let n = settled.len() as f64;
                let mean_y = settled.iter().map(|&k| fy[k]).sum::<f64>() / n;
                let mean_x = settled.iter().map(|&k| fx[k]).sum::<f64>() / n;
                let noise = (settled
                    .iter()
                    .map(|&k| (fy[k] - mean_y).powi(2))
                    .sum::<f64>()
                    / n)
                    .sqrt();
                let exact = rho * g * std::f64::consts::PI * body.radius * body.radius;
                summary
                    .metrics
                    .insert("buoyancy_error".into(), (mean_y - exact) / exact);
                summary
                    .metrics
                    .insert("buoyancy_horizontal".into(), mean_x / exact);
                summary
                    .metrics
                    .insert("buoyancy_noise".into(), noise / mean_y.abs().max(1e-12));
            }
        }
    }
}
