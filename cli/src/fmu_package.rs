//! `plunge fmu`: packs the FMI 2.0 Co-Simulation FMU (`target/fmu/plunge.fmu` by default), or with
//! `--fmi-version 3` the FMI 3.0 one (`target/fmu/plunge-fmi3.fmu`).
//!
//! The archive holds `modelDescription.xml` and `documentation/index.html` (both generated from the FMU's
//! variable table and checked in under `modelDescription/`, FMI 3's XML under `modelDescription/fmi3/`),
//! the release build of the `plunge-fmu` crate (`target/release/libplunge.so`, which exports both
//! standards' functions) as `binaries/linux64/plunge.so` (FMI 2) or `binaries/x86_64-linux/plunge.so`
//! (FMI 3's platform tuple), and `resources/default_scene.toml` (the default scene, which the FMU's
//! parameters override).

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// The file name of the FMI 2 FMU, after its model identifier.
pub const FMU_FILE_NAME: &str = "plunge.fmu";

/// Which standard's FMU to pack.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    Two,
    Three,
}

impl FmiVersion {
    /// From `--fmi-version`: 2 or 3.
    pub fn from_number(n: u8) -> Result<FmiVersion, String> {
        match n {
            2 => Ok(FmiVersion::Two),
            3 => Ok(FmiVersion::Three),
            _ => Err(format!("--fmi-version {n}: 2 or 3")),
        }
    }

    /// The .fmu's file name.
    pub fn file_name(self) -> &'static str {
        match self {
            FmiVersion::Two => FMU_FILE_NAME,
            FmiVersion::Three => "plunge-fmi3.fmu",
        }
    }

    /// The checked-in modelDescription.xml, relative to the workspace root.
    fn model_description(self) -> &'static str {
        match self {
            FmiVersion::Two => "modelDescription/modelDescription.xml",
            FmiVersion::Three => "modelDescription/fmi3/modelDescription.xml",
        }
    }

    /// Where the shared library goes in the archive.
    fn binary_entry(self) -> &'static str {
        match self {
            FmiVersion::Two => "binaries/linux64/plunge.so",
            FmiVersion::Three => "binaries/x86_64-linux/plunge.so",
        }
    }

    /// A function the library must export for this standard.
    fn marker_symbol(self) -> &'static [u8] {
        match self {
            FmiVersion::Two => b"fmi2Instantiate",
            FmiVersion::Three => b"fmi3InstantiateCoSimulation",
        }
    }
}

/// Where `plunge fmu` writes without `--out`, relative to the workspace root.
pub fn default_fmu_path(workspace_root: &Path, version: FmiVersion) -> PathBuf {
    target_dir(workspace_root)
        .join("fmu")
        .join(version.file_name())
}

/// Cargo's target folder: `CARGO_TARGET_DIR` if set, else `<workspace>/target`.
fn target_dir(workspace_root: &Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => {
            let dir = PathBuf::from(dir);
            if dir.is_absolute() {
                dir
            } else {
                workspace_root.join(dir)
            }
        }
        None => workspace_root.join("target"),
    }
}

/// Builds the .fmu at `out` (a file path, or a folder to put the version's file name in) from the
/// release library and the checked-in generated files of `workspace_root`. Returns the path written.
pub fn package_fmu(
    out: &Path,
    workspace_root: &Path,
    version: FmiVersion,
) -> Result<PathBuf, String> {
    package_with_target_dir(out, workspace_root, &target_dir(workspace_root), version)
}

fn package_with_target_dir(
    out: &Path,
    workspace_root: &Path,
    target: &Path,
    version: FmiVersion,
) -> Result<PathBuf, String> {
    let library = target.join("release").join("libplunge.so");
    let model_description = workspace_root.join(version.model_description());
    let documentation = workspace_root
        .join("modelDescription")
        .join("documentation")
        .join("index.html");
    let read = |path: &Path, hint: &str| {
        std::fs::read(path).map_err(|e| format!("cannot read {}: {e}{hint}", path.display()))
    };
    let library_bytes = read(
        &library,
        " (build it first: cargo build --release -p plunge-fmu)",
    )?;
    if !contains(&library_bytes, version.marker_symbol()) {
        return Err(format!(
            "{} does not export the FMI functions: is it the plunge-fmu build?",
            library.display()
        ));
    }
    let model_description_bytes = read(&model_description, "")?;
    let documentation_bytes = read(&documentation, "")?;

    let out = if out.is_dir() {
        out.join(version.file_name())
    } else {
        out.to_path_buf()
    };
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    }
    // Written next to the target and renamed, so a failed run never leaves a half-written FMU behind.
    let partial = out.with_extension("fmu.partial");
    let entries: [(&str, &[u8], u32); 4] = [
        ("modelDescription.xml", &model_description_bytes, 0o644),
        (version.binary_entry(), &library_bytes, 0o755),
        (
            "resources/default_scene.toml",
            plunge::DEFAULT_SCENE.as_bytes(),
            0o644,
        ),
        ("documentation/index.html", &documentation_bytes, 0o644),
    ];
    write_zip(&partial, &entries).map_err(|e| {
        let _ = std::fs::remove_file(&partial);
        format!("cannot write {}: {e}", partial.display())
    })?;
    std::fs::rename(&partial, &out).map_err(|e| {
        format!(
            "cannot move {} to {}: {e}",
            partial.display(),
            out.display()
        )
    })?;
    Ok(out)
}

/// Writes the entries with a fixed timestamp, so the same inputs give the same archive bytes.
fn write_zip(path: &Path, entries: &[(&str, &[u8], u32)]) -> zip::result::ZipResult<()> {
    let mut zip = ZipWriter::new(File::create(path)?);
    for (name, bytes, mode) in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(*mode);
        zip.start_file(*name, options)?;
        zip.write_all(bytes)?;
    }
    zip.finish()?.sync_all()?;
    Ok(())
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;

    /// A fake workspace with a stand-in library and the generated files.
    fn workspace(name: &str) -> PathBuf {
        let root =
            std::env::temp_dir().join(format!("plunge-package-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(root.join("target/release")).unwrap();
        std::fs::create_dir_all(root.join("modelDescription/documentation")).unwrap();
        std::fs::write(
            root.join("target/release/libplunge.so"),
            b"\x7fELF...fmi2Instantiate...fmi3InstantiateCoSimulation...",
        )
        .unwrap();
        std::fs::write(
            root.join("modelDescription/modelDescription.xml"),
            "<fmiModelDescription/>",
        )
        .unwrap();
        std::fs::create_dir_all(root.join("modelDescription/fmi3")).unwrap();
        std::fs::write(
            root.join("modelDescription/fmi3/modelDescription.xml"),
            "<fmiModelDescription fmiVersion=\"3.0\"/>",
        )
        .unwrap();
        std::fs::write(
            root.join("modelDescription/documentation/index.html"),
            "<html/>",
        )
        .unwrap();
        root
    }

    #[test]
    fn the_archive_has_the_four_entries_at_the_standard_paths() {
        let root = workspace("entries");
        let out = package_with_target_dir(
            &root.join("target/fmu/plunge.fmu"),
            &root,
            &root.join("target"),
            FmiVersion::Two,
        )
        .unwrap();
        let mut zip = zip::ZipArchive::new(File::open(&out).unwrap()).unwrap();
        let mut names: Vec<String> = zip.file_names().map(str::to_string).collect();
        names.sort();
        assert_eq!(
            names,
            [
                "binaries/linux64/plunge.so",
                "documentation/index.html",
                "modelDescription.xml",
                "resources/default_scene.toml"
            ]
        );
        let mut scene = String::new();
        zip.by_name("resources/default_scene.toml")
            .unwrap()
            .read_to_string(&mut scene)
            .unwrap();
        assert_eq!(scene, plunge::DEFAULT_SCENE);
        assert_eq!(
            zip.by_name("binaries/linux64/plunge.so")
                .unwrap()
                .unix_mode(),
            Some(0o100755)
        );
        assert!(!root.join("target/fmu/plunge.fmu.partial").exists());
    }

    #[test]
    fn packaging_twice_gives_the_same_bytes_and_a_folder_gets_plunge_fmu() {
        let root = workspace("twice");
        std::fs::create_dir_all(root.join("out")).unwrap();
        let target = root.join("target");
        let a =
            package_with_target_dir(&root.join("out"), &root, &target, FmiVersion::Two).unwrap();
        assert_eq!(a, root.join("out/plunge.fmu"));
        let first = std::fs::read(&a).unwrap();
        package_with_target_dir(&a, &root, &target, FmiVersion::Two).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), first);
    }

    #[test]
    fn a_missing_library_says_how_to_build_it() {
        let root = workspace("missing");
        std::fs::remove_file(root.join("target/release/libplunge.so")).unwrap();
        let e = package_with_target_dir(
            &root.join("x.fmu"),
            &root,
            &root.join("target"),
            FmiVersion::Two,
        )
        .unwrap_err();
        assert!(e.contains("cargo build --release -p plunge-fmu"), "{e}");
    }

    #[test]
    fn the_fmi3_archive_has_its_own_xml_and_the_platform_tuple_folder() {
        let root = workspace("fmi3");
        let target = root.join("target");
        std::fs::create_dir_all(root.join("out")).unwrap();
        let out =
            package_with_target_dir(&root.join("out"), &root, &target, FmiVersion::Three).unwrap();
        assert_eq!(out, root.join("out/plunge-fmi3.fmu"));
        let mut zip = zip::ZipArchive::new(File::open(&out).unwrap()).unwrap();
        let mut names: Vec<String> = zip.file_names().map(str::to_string).collect();
        names.sort();
        assert_eq!(
            names,
            [
                "binaries/x86_64-linux/plunge.so",
                "documentation/index.html",
                "modelDescription.xml",
                "resources/default_scene.toml"
            ]
        );
        let mut xml = String::new();
        zip.by_name("modelDescription.xml")
            .unwrap()
            .read_to_string(&mut xml)
            .unwrap();
        assert!(xml.contains("fmiVersion=\"3.0\""), "{xml}");
        assert_eq!(FmiVersion::from_number(3), Ok(FmiVersion::Three));
        assert!(FmiVersion::from_number(1).is_err());
    }
}
