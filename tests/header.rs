//! The committed header is exactly what cbindgen generates from the C ABI module, and its
//! version macros are Cargo.toml's version. `GRASPFORCE_BLESS=1 cargo test --test header`
//! rewrites it.

use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The version macros, from the version cargo compiles this crate with (Cargo.toml's).
fn version_macros() -> String {
    let part = |s: &str| s.parse::<u32>().unwrap();
    let (major, minor, patch) = (
        part(env!("CARGO_PKG_VERSION_MAJOR")),
        part(env!("CARGO_PKG_VERSION_MINOR")),
        part(env!("CARGO_PKG_VERSION_PATCH")),
    );
    format!(
        r#"
/** Version of this header; equals the string returned by gf_version(). */
#define GF_VERSION "{version}"
/** Major version of this header: the number in the soname (libgraspforce.so.{major}). */
#define GF_VERSION_MAJOR {major}
/** Minor version of this header. */
#define GF_VERSION_MINOR {minor}
/** Patch version of this header. */
#define GF_VERSION_PATCH {patch}
/**
 * Version of this header as one number, major * 10000 + minor * 100 + patch; equals
 * gf_version_number() of the matching library. A caller checks at run time that
 * gf_version_number() >= GF_VERSION_NUMBER (docs/abi.md).
 */
#define GF_VERSION_NUMBER (GF_VERSION_MAJOR * 10000 + GF_VERSION_MINOR * 100 + GF_VERSION_PATCH)
"#,
        version = env!("CARGO_PKG_VERSION"),
    )
}

/// The header cbindgen generates from `src/ffi/mod.rs` and the modules it declares: the core's
/// items are not parsed at all.
fn generate() -> String {
    let mut config = cbindgen::Config::from_file(root().join("cbindgen.toml")).expect("cbindgen.toml");
    config.after_includes = Some(version_macros());
    let mut out = Vec::new();
    cbindgen::Builder::new()
        .with_src(root().join("src/ffi/mod.rs"))
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut out);
    String::from_utf8(out).unwrap()
}

fn committed() -> String {
    std::fs::read_to_string(root().join("include/graspforce.h")).unwrap_or_default()
}

#[test]
fn committed_header_matches_generated() {
    let generated = generate();
    if std::env::var_os("GRASPFORCE_BLESS").is_some() {
        std::fs::write(root().join("include/graspforce.h"), &generated).unwrap();
    }
    assert!(
        committed() == generated,
        "include/graspforce.h is stale: run `GRASPFORCE_BLESS=1 cargo test --test header` and commit it"
    );
}

/// `[package] version` of Cargo.toml, read from the file (not from what cargo passed).
fn cargo_toml_version() -> (String, [u32; 3]) {
    let manifest = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    let package = &manifest[manifest.find("[package]").unwrap()..];
    let line = package.lines().find(|l| l.starts_with("version = ")).unwrap();
    let version = line.trim_start_matches("version = ").trim_matches('"').to_string();
    let parts: Vec<u32> = version.split('.').map(|p| p.parse().unwrap()).collect();
    (version, [parts[0], parts[1], parts[2]])
}

/// The value of `#define NAME value` in the committed header.
fn define<'a>(header: &'a str, name: &str) -> &'a str {
    let prefix = format!("#define {name} ");
    let line = header
        .lines()
        .find(|l| l.starts_with(&prefix))
        .unwrap_or_else(|| panic!("no {name}"));
    &line[prefix.len()..]
}

#[test]
fn header_and_library_versions_are_cargo_toml_version() {
    let (version, [major, minor, patch]) = cargo_toml_version();
    let header = committed();
    assert_eq!(define(&header, "GF_VERSION"), format!("\"{version}\""));
    assert_eq!(define(&header, "GF_VERSION_MAJOR"), major.to_string());
    assert_eq!(define(&header, "GF_VERSION_MINOR"), minor.to_string());
    assert_eq!(define(&header, "GF_VERSION_PATCH"), patch.to_string());
    let library = unsafe { std::ffi::CStr::from_ptr(graspforce::ffi::gf_version()) };
    assert_eq!(library.to_str().unwrap(), version);
    // The documented formula, on the file's numbers (0.2.0 is 200).
    assert_eq!(
        graspforce::ffi::gf_version_number(),
        major * 10000 + minor * 100 + patch
    );
}

#[test]
fn header_holds_only_the_c_api() {
    let header = committed();
    // Every macro, type and function the header declares carries the C API's prefix.
    for line in header.lines() {
        let declared = line
            .strip_prefix("#define ")
            .or_else(|| line.strip_prefix("typedef struct "))
            .or_else(|| line.strip_prefix("enum "));
        if let Some(name) = declared.and_then(|d| d.split([' ', ';']).next()) {
            assert!(
                name.starts_with("GF_") || name.starts_with("Gf") || name == "GRASPFORCE_H",
                "{line}"
            );
        }
    }
}
