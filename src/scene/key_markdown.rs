//! The scene keys' defaults as a scene file writes them, and the markdown of docs/scenes.md rendered
//! from the table of [`super::key_reference`].

use super::key_reference::SCENE_KEYS;
use super::{Body, Scene};

/// The default of a dotted key as a scene file would write it: from `Scene::default()`, for `[body]`
/// keys from `Body::default()`; `none` for an optional key that is unset by default, `None` for a key
/// that does not exist.
pub fn default_text(dotted: &str) -> Option<String> {
    let scene = toml::Value::try_from(Scene::default()).expect("the default scene serialises");
    if let Some(value) = lookup(&scene, dotted) {
        return Some(value_text(value));
    }
    if let Some(body_key) = dotted.strip_prefix("body.") {
        let body = toml::Value::try_from(Body::default()).expect("the default body serialises");
        return lookup(&body, body_key).map(value_text);
    }
    SCENE_KEYS
        .iter()
        .any(|k| k.key == dotted)
        .then(|| "none".to_string())
}

/// The value at a dotted path of a TOML table.
fn lookup<'a>(table: &'a toml::Value, dotted: &str) -> Option<&'a toml::Value> {
    dotted
        .split('.')
        .try_fold(table, |value, part| value.as_table()?.get(part))
}

/// A default as it reads best in the table: small and large numbers in exponent form (1e-6, 2e5),
/// choices in backticks.
fn value_text(value: &toml::Value) -> String {
    match value {
        toml::Value::Float(x) => number_text(*x),
        toml::Value::String(s) => format!("`{s}`"),
        toml::Value::Array(items) => {
            let items: Vec<String> = items.iter().map(value_text).collect();
            format!("[{}]", items.join(", "))
        }
        other => other.to_string(),
    }
}

fn number_text(x: f64) -> String {
    if x != 0.0 && (x.abs() < 5e-3 || x.abs() >= 1e4) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// docs/scenes.md: every scene key with its default, unit and meaning.
pub fn scene_keys_markdown() -> String {
    let mut text = String::from(
        "# Scene keys\n\
         \n\
         <!-- Generated from src/scene/key_reference.rs and the defaults of Scene::default(): do not edit; \
         regenerate with `PLUNGE_REGENERATE=1 cargo test -p plunge --test docs_scene_keys`. -->\n\
         \n\
         A scene file is TOML with the sections below; `--set section.key=value` overrides a key. Every key \
         has a default, so a file states only what differs; unknown keys and non-physical values are refused \
         with a message naming the key. SI units throughout, y up, gravity along −y. `plunge check SCENE` \
         prints a scene with every default filled in.\n\
         \n\
         | key | default | unit | meaning |\n\
         | --- | --- | --- | --- |\n",
    );
    for row in SCENE_KEYS {
        let default = default_text(row.key).expect("every row names a key");
        text.push_str(&format!(
            "| `{}` | {} | {} | {} |\n",
            row.key,
            default,
            row.unit,
            row.meaning.replace('|', "\\|")
        ));
    }
    text.push_str(
        "\nA scene without `[body]` has no body particles and no body passes; the `body.*` defaults are those \
         of a `[body]` section that leaves the key out.\n",
    );
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    /// The dotted paths of every value of a table; an array (of numbers or of tables) is one key.
    fn leaf_keys(value: &toml::Value, prefix: &str, keys: &mut BTreeSet<String>) {
        match value {
            toml::Value::Table(table) => {
                for (name, item) in table {
                    let path = if prefix.is_empty() {
                        name.clone()
                    } else {
                        format!("{prefix}.{name}")
                    };
                    leaf_keys(item, &path, keys);
                }
            }
            _ => {
                keys.insert(prefix.to_string());
            }
        }
    }

    fn keys_of(scene: &Scene) -> BTreeSet<String> {
        let mut keys = BTreeSet::new();
        leaf_keys(&toml::Value::try_from(scene).unwrap(), "", &mut keys);
        keys
    }

    #[test]
    fn every_key_of_the_default_scene_has_a_row() {
        let rows: BTreeSet<String> = SCENE_KEYS.iter().map(|k| k.key.to_string()).collect();
        let missing: Vec<_> = keys_of(&Scene::default())
            .difference(&rows)
            .cloned()
            .collect();
        assert!(
            missing.is_empty(),
            "keys without a row in SCENE_KEYS: {missing:?}"
        );
    }

    #[test]
    fn every_row_names_a_key_of_a_scene_with_every_optional_key_set() {
        let mut scene = Scene {
            body: Some(Body::default()),
            ..Scene::default()
        };
        scene.run.reference_penetration = Some("reference.csv".into());
        let keys = keys_of(&scene);
        let rows: Vec<&str> = SCENE_KEYS.iter().map(|k| k.key).collect();
        let unknown: Vec<_> = rows.iter().filter(|k| !keys.contains(**k)).collect();
        assert!(unknown.is_empty(), "rows naming no scene key: {unknown:?}");
        assert_eq!(rows.len(), keys.len(), "a key has two rows");
    }

    #[test]
    fn defaults_read_as_a_scene_file_writes_them() {
        assert_eq!(default_text("fluid.viscosity").as_deref(), Some("1e-6"));
        assert_eq!(default_text("numerics.dx").as_deref(), Some("0.01"));
        assert_eq!(
            default_text("numerics.kernel").as_deref(),
            Some("`quartic_spline`")
        );
        assert_eq!(default_text("basin.water_blocks").as_deref(), Some("[]"));
        assert_eq!(
            default_text("run.reference_penetration").as_deref(),
            Some("none")
        );
        assert_eq!(default_text("body.center").as_deref(), Some("[0.5, 0.855]"));
        assert_eq!(default_text("body.motion").as_deref(), Some("`free`"));
        assert_eq!(default_text("numerics.no_such_key"), None);
    }
}
