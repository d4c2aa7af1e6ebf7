//! The scene an instance simulates: the scene file, the parameters the master set, and the body placed
//! where the inputs put it, with prescribed motion.

use crate::fmu_error::FmuError;
use crate::value_store::{Value, ValueStore};
use crate::variables::{Var, VARIABLES};
use plunge_core::scene::BodyMotion;
use plunge_core::Scene;
use std::path::{Path, PathBuf};

/// File name of the default scene inside the FMU's resources folder.
pub const DEFAULT_SCENE_FILE: &str = "default_scene.toml";

/// Where the scene text comes from: the `scene` parameter, or the default scene in the resources.
pub fn scene_file(store: &ValueStore, resources: Option<&Path>) -> Result<PathBuf, FmuError> {
    let parameter = store.string(Var::ScenePath).to_string_lossy().into_owned();
    if parameter.is_empty() {
        let folder = resources.ok_or_else(|| {
            FmuError::new(
                "the `scene` parameter is empty and the FMU has no usable resource location to read \
                 resources/default_scene.toml from",
            )
        })?;
        return Ok(folder.join(DEFAULT_SCENE_FILE));
    }
    let path = PathBuf::from(&parameter);
    if path.is_absolute() {
        return Ok(path);
    }
    match resources {
        Some(folder) if folder.join(&path).exists() => Ok(folder.join(path)),
        _ => Ok(path),
    }
}

/// The largest scene file read: scenes are a few kB; a bigger file is a wrong path.
pub const MAX_SCENE_FILE_BYTES: u64 = 1 << 20;

/// The text of a scene file: a regular file of at most [`MAX_SCENE_FILE_BYTES`] in UTF-8. A device
/// (`/dev/zero` would be read for ever), a folder or a huge file is refused with the path.
pub fn read_scene_text(path: &Path) -> Result<String, FmuError> {
    use std::io::Read;
    let refuse = |why: String| {
        FmuError::new(format!(
            "cannot read the scene file {}: {why}",
            path.display()
        ))
    };
    let metadata = std::fs::metadata(path).map_err(|e| refuse(e.to_string()))?;
    if !metadata.is_file() {
        return Err(refuse("not a regular file".into()));
    }
    let file = std::fs::File::open(path).map_err(|e| refuse(e.to_string()))?;
    let mut bytes = Vec::new();
    file.take(MAX_SCENE_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| refuse(e.to_string()))?;
    if bytes.len() as u64 > MAX_SCENE_FILE_BYTES {
        return Err(refuse(format!(
            "larger than {MAX_SCENE_FILE_BYTES} bytes, too large for a scene"
        )));
    }
    String::from_utf8(bytes).map_err(|e| refuse(format!("not UTF-8 text ({e})")))
}

/// The `key=value` overrides of the parameters the master has set.
pub fn parameter_overrides(store: &ValueStore) -> Vec<String> {
    VARIABLES
        .iter()
        .filter(|v| store.is_set_by_master(v.var))
        .filter_map(|v| {
            let key = v.scene_key?;
            match store.get(v.var) {
                Value::Real(x) => Some(format!("{key}={x:?}")),
                Value::Integer(n) => Some(format!("{key}={n}")),
                Value::String(_) => None,
            }
        })
        .collect()
}

/// Reads the scene file, applies the parameters the master set, and makes the body prescribed, at the
/// position and velocity of the inputs the master set (the scene's own values otherwise).
pub fn build_scene(store: &ValueStore, resources: Option<&Path>) -> Result<Scene, FmuError> {
    let path = scene_file(store, resources)?;
    let text = read_scene_text(&path)?;
    let mut overrides = parameter_overrides(store);
    // A scene without a body gets the default cylinder (of radius `body.radius` if set).
    overrides.push("body.motion=prescribed".to_string());
    let mut scene = Scene::from_toml_with_overrides(&text, &overrides)
        .map_err(|e| FmuError::new(format!("scene {}: {e}", path.display())))?;
    let body = scene.body.as_mut().expect("the override created the body");
    body.motion = BodyMotion::Prescribed;
    let [x, y] = &mut body.center;
    let [vx, vy] = &mut body.velocity;
    for (var, slot) in [
        (Var::BodyX, x),
        (Var::BodyY, y),
        (Var::BodyVx, vx),
        (Var::BodyVy, vy),
    ] {
        if store.is_set_by_master(var) {
            *slot = store.real(var);
        }
    }
    scene.validate().map_err(|e| {
        FmuError::new(format!(
            "scene {} with the inputs applied: {e}",
            path.display()
        ))
    })?;
    Ok(scene)
}

/// Writes the values in force (the scene's where the master set none) back into the store, so that the
/// getters report what is simulated.
pub fn publish_effective_values(store: &mut ValueStore, scene: &Scene) {
    let body = scene
        .body
        .as_ref()
        .expect("the FMU's scenes always have a body");
    for (var, value) in [
        (Var::FluidDensity, scene.fluid.density),
        (Var::FluidViscosity, scene.fluid.viscosity),
        (Var::FluidGravity, scene.fluid.gravity),
        (Var::BasinWidth, scene.basin.width),
        (Var::BasinHeight, scene.basin.height),
        (Var::BasinWaterDepth, scene.basin.water_depth),
        (Var::BodyRadius, body.radius),
        (Var::NumericsDx, scene.numerics.dx),
        (Var::NumericsDtMax, scene.numerics.dt_max),
        (Var::BodyX, body.center[0]),
        (Var::BodyY, body.center[1]),
        (Var::BodyVx, body.velocity[0]),
        (Var::BodyVy, body.velocity[1]),
    ] {
        store.publish_real(var, value);
    }
    let threads = i32::try_from(scene.numerics.threads).unwrap_or(i32::MAX);
    store.publish_integer(Var::NumericsThreads, threads);
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CString;

    /// A resources folder with the default scene, one per test: the tests run in parallel, and one
    /// writing the file while another reads it gave the reader half a scene.
    fn resources_with_default_scene(test: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "plunge-fmu-scene-test-{}-{test}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(DEFAULT_SCENE_FILE), plunge_core::DEFAULT_SCENE).unwrap();
        dir
    }

    #[test]
    fn unset_parameters_keep_the_scene_values_and_set_ones_override_them() {
        let dir = resources_with_default_scene("overrides");
        let mut store = ValueStore::new();
        store.set_by_master(Var::NumericsDx, Value::Real(0.01));
        store.set_by_master(Var::BodyY, Value::Real(0.15));
        let scene = build_scene(&store, Some(&dir)).unwrap();
        assert_eq!(scene.numerics.dx, 0.01);
        assert_eq!(scene.fluid.density, 1000.0);
        let body = scene.body.unwrap();
        assert_eq!(body.center, [0.5, 0.15]);
        assert_eq!(body.motion, BodyMotion::Prescribed);
    }

    #[test]
    fn a_missing_scene_file_names_the_path() {
        let mut store = ValueStore::new();
        store.set_by_master(
            Var::ScenePath,
            Value::String(CString::new("/no/such/scene.toml").unwrap()),
        );
        let e = build_scene(&store, None).unwrap_err();
        assert!(e.message.contains("/no/such/scene.toml"), "{e}");
    }

    #[test]
    fn a_body_through_the_floor_is_refused_with_the_key() {
        let dir = resources_with_default_scene("floor");
        let mut store = ValueStore::new();
        store.set_by_master(Var::BodyY, Value::Real(0.01));
        let e = build_scene(&store, Some(&dir)).unwrap_err();
        assert!(e.message.contains("body.center"), "{e}");
    }
}
