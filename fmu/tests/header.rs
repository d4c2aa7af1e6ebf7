//! include/plunge.h must be what cbindgen writes from the current exports: regenerate it with
//! `PLUNGE_REGENERATE=1 cargo test -p plunge-fmu --test header`.

use std::path::Path;

#[test]
fn checked_in_header_is_current() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config =
        cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).expect("fmu/cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen reads the crate");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let generated = String::from_utf8(generated).unwrap();
    let path = crate_dir.parent().unwrap().join("include/plunge.h");
    if std::env::var_os("PLUNGE_REGENERATE").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let found = std::fs::read_to_string(&path).unwrap_or_default();
    for name in [
        "fmi2Instantiate",
        "fmi2DoStep",
        "fmi2DeSerializeFMUstate",
        "fmi2GetStringStatus",
        "fmi3InstantiateCoSimulation",
        "fmi3DoStep",
        "fmi3GetDirectionalDerivative",
        "fmi3DeserializeFMUState",
    ] {
        assert!(
            generated.contains(&format!(" {name}(")),
            "cbindgen lost {name}"
        );
    }
    assert!(
        found == generated,
        "include/plunge.h is stale or missing: run `PLUNGE_REGENERATE=1 cargo test -p plunge-fmu --test header` \
         and commit the result"
    );
}
