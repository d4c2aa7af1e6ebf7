//! docs/scenes.md must be what `plunge::scene::scene_keys_markdown` renders from the key table and the
//! default scene: regenerate it with `PLUNGE_REGENERATE=1 cargo test -p plunge --test docs_scene_keys`.

use std::path::Path;

#[test]
fn checked_in_scene_key_reference_is_current() {
    let generated = plunge::scene::scene_keys_markdown();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scenes.md");
    if std::env::var_os("PLUNGE_REGENERATE").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let found = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        found == generated,
        "docs/scenes.md is stale or missing: run `PLUNGE_REGENERATE=1 cargo test -p plunge --test docs_scene_keys` \
         and commit the result"
    );
}
