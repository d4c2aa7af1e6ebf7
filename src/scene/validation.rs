use super::{Basin, Body, BodyMotion, Fluid, FreeSurface, Numerics, Run, Scene, WaterBlock};
use crate::error::SceneError;

/// A check that a value is finite and inside its physical range; the error names the key.
fn require(ok: bool, key: &str, message: impl Into<String>) -> Result<(), SceneError> {
    if ok {
        Ok(())
    } else {
        Err(SceneError::new(key, message))
    }
}

fn positive(value: f64, key: &str) -> Result<(), SceneError> {
    require(
        value.is_finite() && value > 0.0,
        key,
        format!("must be a positive finite number, got {value}"),
    )
}

fn non_negative(value: f64, key: &str) -> Result<(), SceneError> {
    require(
        value.is_finite() && value >= 0.0,
        key,
        format!("must be zero or a positive finite number, got {value}"),
    )
}

fn within_open(value: f64, low: f64, high: f64, key: &str) -> Result<(), SceneError> {
    require(
        value.is_finite() && value > low && value < high,
        key,
        format!("must be in ({low}, {high}), got {value}"),
    )
}

impl Scene {
    /// Rejects non-physical or inconsistent values, naming the key.
    ///
    /// Section by section in the order of `Scene`'s fields, the spacing right after the basin (its limits
    /// depend on the water); the first failed check is the one reported.
    pub fn validate(&self) -> Result<(), SceneError> {
        check_fluid(&self.fluid)?;
        check_basin(&self.basin)?;
        check_spacing(&self.numerics, &self.basin)?;
        check_solver_settings(&self.numerics)?;
        check_free_surface(&self.free_surface)?;
        check_run(&self.run)?;
        if let Some(body) = &self.body {
            check_body(body, &self.basin, self.numerics.dx)?;
        }
        Ok(())
    }
}

/// `[fluid]`: density positive, viscosity and gravity zero or positive.
fn check_fluid(f: &Fluid) -> Result<(), SceneError> {
    positive(f.density, "fluid.density")?;
    non_negative(f.viscosity, "fluid.viscosity")?;
    non_negative(f.gravity, "fluid.gravity")
}

/// `[basin]`: a positive size, water no deeper than the walls, water blocks inside the basin.
fn check_basin(b: &Basin) -> Result<(), SceneError> {
    positive(b.width, "basin.width")?;
    positive(b.height, "basin.height")?;
    non_negative(b.water_depth, "basin.water_depth")?;
    require(
        b.water_depth <= b.height,
        "basin.water_depth",
        format!(
            "water ({} m) deeper than the basin walls are high ({} m)",
            b.water_depth, b.height
        ),
    )?;
    for (k, block) in b.water_blocks.iter().enumerate() {
        check_water_block(k, block, b)?;
    }
    Ok(())
}

/// `basin.water_blocks[k]`: an ordered rectangle inside the basin.
fn check_water_block(k: usize, block: &WaterBlock, b: &Basin) -> Result<(), SceneError> {
    let key = format!("basin.water_blocks[{k}]");
    let [x0, x1] = block.x;
    let [y0, y1] = block.y;
    require(
        [x0, x1, y0, y1].iter().all(|v| v.is_finite()) && x0 < x1 && y0 < y1,
        &format!("{key}.x"),
        "needs x = [x0, x1] and y = [y0, y1] with x0 < x1, y0 < y1",
    )?;
    require(
        x0 >= 0.0 && x1 <= b.width && y0 >= 0.0 && y1 <= b.height,
        &key,
        format!(
            "must lie inside the basin [0, {}] × [0, {}]",
            b.width, b.height
        ),
    )
}

/// `numerics.dx` against the basin: there is water, at least 4 particles over its depth and 8 over the
/// width, and at most 5e7 particles in the basin.
fn check_spacing(n: &Numerics, b: &Basin) -> Result<(), SceneError> {
    positive(n.dx, "numerics.dx")?;
    let filled = b.water_depth > 0.0 || !b.water_blocks.is_empty();
    require(filled, "basin.water_depth", "the scene has no water")?;
    if b.water_depth > 0.0 {
        require(
            n.dx <= b.water_depth / 4.0,
            "numerics.dx",
            format!(
                "spacing {} m too coarse for water {} m deep (needs at least 4 particles over the depth)",
                n.dx, b.water_depth
            ),
        )?;
    }
    require(
        n.dx <= b.width / 8.0,
        "numerics.dx",
        format!(
            "spacing {} m too coarse for a basin {} m wide",
            n.dx, b.width
        ),
    )?;
    require(
        (b.width / n.dx) * (b.height / n.dx) <= 5.0e7,
        "numerics.dx",
        format!("spacing {} m gives more than 5e7 particles", n.dx),
    )
}

/// The rest of `[numerics]`: kernel size, time step, solver tolerances and limits, shifting, threads.
fn check_solver_settings(n: &Numerics) -> Result<(), SceneError> {
    require(
        n.h_over_dx.is_finite() && (1.0..=2.0).contains(&n.h_over_dx),
        "numerics.h_over_dx",
        format!("must be between 1 and 2, got {}", n.h_over_dx),
    )?;
    require(
        n.cfl.is_finite() && n.cfl > 0.0 && n.cfl <= 1.0,
        "numerics.cfl",
        format!("must be in (0, 1], got {}", n.cfl),
    )?;
    positive(n.dt_max, "numerics.dt_max")?;
    non_negative(n.sync_interval, "numerics.sync_interval")?;
    within_open(n.ppe_tolerance, 0.0, 1.0, "numerics.ppe_tolerance")?;
    within_open(
        n.response_tolerance,
        0.0,
        1.0,
        "numerics.response_tolerance",
    )?;
    within_open(
        n.separation_test_tolerance,
        0.0,
        1.0,
        "numerics.separation_test_tolerance",
    )?;
    require(
        (0.0..1.0).contains(&n.response_force_tolerance),
        "numerics.response_force_tolerance",
        format!("must be in [0, 1), got {}", n.response_force_tolerance),
    )?;
    require(
        (1..=64).contains(&n.ilu_blocks),
        "numerics.ilu_blocks",
        format!("must be from 1 to 64, got {}", n.ilu_blocks),
    )?;
    require(
        n.multigrid_cell.is_finite() && (1.5..=64.0).contains(&n.multigrid_cell),
        "numerics.multigrid_cell",
        format!(
            "must be from 1.5 to 64 particle spacings, got {}",
            n.multigrid_cell
        ),
    )?;
    require(
        (1..=8).contains(&n.multigrid_sweeps),
        "numerics.multigrid_sweeps",
        format!("must be from 1 to 8, got {}", n.multigrid_sweeps),
    )?;
    require(
        n.jacobi_trial_iterations <= 100,
        "numerics.jacobi_trial_iterations",
        format!("must be from 0 to 100, got {}", n.jacobi_trial_iterations),
    )?;
    require(
        n.ppe_max_iterations > 0,
        "numerics.ppe_max_iterations",
        "must be at least 1",
    )?;
    require(
        n.added_mass_refresh > 0,
        "numerics.added_mass_refresh",
        "must be at least 1 (steps between the added-mass solves)",
    )?;
    require(
        n.density_invariance.is_finite() && (0.0..=1.0).contains(&n.density_invariance),
        "numerics.density_invariance",
        format!("must be in [0, 1], got {}", n.density_invariance),
    )?;
    non_negative(n.shifting_coefficient, "numerics.shifting_coefficient")?;
    non_negative(n.artificial_viscosity, "numerics.artificial_viscosity")?;
    non_negative(n.shifting_max, "numerics.shifting_max")?;
    within_open(
        n.free_surface_threshold,
        0.0,
        2.0,
        "numerics.free_surface_threshold",
    )?;
    require(
        n.threads <= 1024,
        "numerics.threads",
        "more than 1024 threads",
    )
}

/// `[free_surface]`: the repulsion's stiffness and damping zero or positive, its range within 1.5 dx.
fn check_free_surface(s: &FreeSurface) -> Result<(), SceneError> {
    non_negative(s.repulsion_stiffness, "free_surface.repulsion_stiffness")?;
    non_negative(s.repulsion_damping, "free_surface.repulsion_damping")?;
    require(
        s.repulsion_range.is_finite() && (0.0..=1.5).contains(&s.repulsion_range),
        "free_surface.repulsion_range",
        format!(
            "must be in [0, 1.5] (units of dx), got {}",
            s.repulsion_range
        ),
    )
}

/// `[run]`: times zero or positive, the output interval positive.
fn check_run(r: &Run) -> Result<(), SceneError> {
    non_negative(r.t_end, "run.t_end")?;
    positive(r.output_interval, "run.output_interval")?;
    non_negative(r.snapshot_interval, "run.snapshot_interval")?;
    non_negative(r.frame_interval, "run.frame_interval")?;
    for t in &r.picture_times {
        require(
            t.is_finite() && *t >= 0.0,
            "run.picture_times",
            format!("times must be finite and non-negative, got {t}"),
        )?;
    }
    Ok(())
}

/// `[body]`: a positive radius and density, finite kinematics, resolved by the spacing `dx`, between
/// the walls and above the floor.
fn check_body(body: &Body, b: &Basin, dx: f64) -> Result<(), SceneError> {
    positive(body.radius, "body.radius")?;
    positive(body.density, "body.density")?;
    require(
        body.center
            .iter()
            .chain(body.velocity.iter())
            .all(|v| v.is_finite())
            && body.angular_velocity.is_finite(),
        "body.center",
        "centre and velocities must be finite",
    )?;
    check_oscillation(body)?;
    require(
        body.radius >= 2.5 * dx,
        "body.radius",
        format!(
            "radius {} m is under 2.5 particle spacings ({} m): the body would not be resolved",
            body.radius, dx
        ),
    )?;
    let [cx, cy] = body.center;
    require(
        cx - body.radius > 0.0 && cx + body.radius < b.width,
        "body.center",
        format!(
            "the cylinder (x = {cx}, r = {}) must lie between the walls (0, {})",
            body.radius, b.width
        ),
    )?;
    require(
        cy - body.radius > 0.0,
        "body.center",
        format!(
            "the cylinder (y = {cy}, r = {}) cuts the floor",
            body.radius
        ),
    )?;
    let highest = highest_body_centre(b, dx);
    require(
        cy <= highest,
        "body.center",
        format!("the cylinder (y = {cy}) is higher than {highest:.4e} m above the floor, the most the neighbour search's cell grid can span at dx = {dx} m"),
    )
}

/// The highest a body's centre may be, in m above the floor. The neighbour search's cell grid spans the
/// basin up to the body, so a body at y = 1e9 m would need terabytes; at most 5e7 cells of dx × dx
/// (as many as the particles a basin may hold) are allowed.
pub fn highest_body_centre(b: &Basin, dx: f64) -> f64 {
    5.0e7 * dx * dx / b.width
}

/// A forced oscillation needs `prescribed` motion, a finite amplitude and a positive frequency.
fn check_oscillation(body: &Body) -> Result<(), SceneError> {
    let amplitude = body.oscillation_amplitude;
    require(
        amplitude.iter().all(|a| a.is_finite()),
        "body.oscillation_amplitude",
        "the amplitude must be finite",
    )?;
    require(
        body.oscillation_frequency.is_finite() && body.oscillation_frequency >= 0.0,
        "body.oscillation_frequency",
        format!(
            "the frequency must be finite and non-negative, not {}",
            body.oscillation_frequency
        ),
    )?;
    let oscillates = amplitude != [0.0, 0.0];
    require(
        !oscillates || body.motion == BodyMotion::Prescribed,
        "body.oscillation_amplitude",
        "a forced oscillation needs `body.motion = \"prescribed\"`",
    )?;
    require(
        !oscillates || body.oscillation_frequency > 0.0,
        "body.oscillation_frequency",
        "an oscillation amplitude needs a positive frequency",
    )
}
