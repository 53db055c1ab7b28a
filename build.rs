//! Gives the shared library a soname (`libgraspforce.so.<major>`), so installed copies version
//! like any system library. The soname changes only with the major version, and the C ABI never
//! breaks under one soname (docs/abi.md): every 0.x release is `libgraspforce.so.0`, and a C ABI
//! break ends 0.x (1.0.0, `libgraspforce.so.1`).
fn main() {
    let target_os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if target_os == "linux" {
        let major = env!("CARGO_PKG_VERSION_MAJOR");
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libgraspforce.so.{major}");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
