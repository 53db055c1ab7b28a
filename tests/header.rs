//! The committed header is exactly what cbindgen generates from the code, and its version is
//! the crate's. `GRASPFORCE_BLESS=1 cargo test --test header` rewrites it.

use std::path::PathBuf;

fn generate() -> String {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut out = Vec::new();
    cbindgen::Builder::new()
        .with_crate(&root)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut out);
    String::from_utf8(out).unwrap()
}

#[test]
fn committed_header_matches_generated() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("include/graspforce.h");
    let generated = generate();
    if std::env::var_os("GRASPFORCE_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/graspforce.h is stale: run `GRASPFORCE_BLESS=1 cargo test --test header` and commit it"
    );
}

#[test]
fn header_version_is_crate_version() {
    let header =
        std::fs::read_to_string(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("include/graspforce.h")).unwrap();
    let want = format!("#define GF_VERSION \"{}\"", env!("CARGO_PKG_VERSION"));
    assert!(header.contains(&want), "header lacks {want}");
}
