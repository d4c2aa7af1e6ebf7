//! The checked-in files written from the variable table must be current: regenerate them with
//! `PLUNGE_REGENERATE=1 cargo test -p plunge-fmu generated_files`.

use crate::documentation::documentation_html;
use crate::model_description::model_description_xml;
use crate::model_description_fmi3::model_description_fmi3_xml;
use std::path::{Path, PathBuf};

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu/ is in the workspace")
        .to_path_buf()
}

/// Compares `path` with `expected`, or writes it when PLUNGE_REGENERATE is set.
fn check_or_regenerate(relative: &str, expected: &str) {
    let path = workspace_root().join(relative);
    if std::env::var_os("PLUNGE_REGENERATE").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, expected).unwrap();
        return;
    }
    let found = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        found == expected,
        "{relative} is stale or missing: run `PLUNGE_REGENERATE=1 cargo test -p plunge-fmu generated_files` \
         and commit the result"
    );
}

#[test]
fn checked_in_model_description_is_current() {
    check_or_regenerate(
        "modelDescription/modelDescription.xml",
        &model_description_xml(),
    );
}

#[test]
fn checked_in_documentation_is_current() {
    check_or_regenerate(
        "modelDescription/documentation/index.html",
        &documentation_html(),
    );
}

#[test]
fn checked_in_fmi3_model_description_is_current() {
    check_or_regenerate(
        "modelDescription/fmi3/modelDescription.xml",
        &model_description_fmi3_xml(),
    );
}
