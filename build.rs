//! Gives the shared library a soname (`libgraspforce.so.<major>`), so installed copies version
//! like any system library.
fn main() {
    let target_os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if target_os == "linux" {
        let major = env!("CARGO_PKG_VERSION_MAJOR");
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libgraspforce.so.{major}");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
