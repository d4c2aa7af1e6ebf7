//! Scene files: what to simulate (fluid, basin, body, numerics, run), read from TOML and checked.

mod density_source;
mod key_markdown;
mod key_reference;
mod overrides;
mod scene_definition;
mod validation;

pub use key_markdown::{default_text, scene_keys_markdown};
pub use key_reference::{SceneKey, SCENE_KEYS};
pub use overrides::apply_override;
pub use scene_definition::*;
pub use validation::highest_body_centre;

use crate::error::SceneError;

impl Scene {
    /// Parses a scene from TOML text, applies `key=value` overrides (dotted paths), and validates it.
    ///
    /// Unknown keys are rejected (`deny_unknown_fields`), as are non-physical values; the error names the key.
    pub fn from_toml_with_overrides(text: &str, overrides: &[String]) -> Result<Scene, SceneError> {
        let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| SceneError {
            key: String::new(),
            message: format!(
                "not valid TOML{}: {}",
                e.span()
                    .map_or_else(String::new, |s| line_and_column(text, s.start)),
                e.message()
            ),
        })?;
        for item in overrides {
            apply_override(&mut table, item)?;
        }
        let scene: Scene = serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(
            |e: serde_path_to_error::Error<toml::de::Error>| {
                let path = e.path().to_string();
                let message = e.inner().message().to_string();
                let key = if path == "." {
                    key_from_serde_message(&message)
                } else {
                    path
                };
                SceneError { key, message }
            },
        )?;
        scene.validate()?;
        Ok(scene)
    }

    /// Parses and validates a scene without overrides.
    pub fn from_toml(text: &str) -> Result<Scene, SceneError> {
        Self::from_toml_with_overrides(text, &[])
    }

    /// The scene as TOML text (every key, defaults included).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).expect("a scene always serialises")
    }
}

/// " at line L, column C" of a byte offset into `text` (both counted from 1).
fn line_and_column(text: &str, offset: usize) -> String {
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.len() - before.rfind('\n').map_or(0, |k| k + 1) + 1;
    format!(" at line {line}, column {column}")
}

/// serde's messages put the key in backticks ("unknown field `foo`"); pull it out for the error.
fn key_from_serde_message(message: &str) -> String {
    message
        .split('`')
        .nth(1)
        .map(str::to_string)
        .unwrap_or_default()
}
