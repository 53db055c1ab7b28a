//! The C ABI as a C compiler sees it: `include/graspforce.h` compiled with
//! `-Wall -Wextra -Wpedantic -Werror` as C99 and as C++17, alone and included twice, and a C
//! program (`tests/c/smoke.c`) linked against the cdylib cargo built for these tests and run;
//! that cdylib, built as users build it, has no test hook.
//! Linux only: it relies on the soname that build.rs sets.
#![cfg(target_os = "linux")]

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A scratch directory of this test binary (`CARGO_TARGET_TMPDIR` is per target directory).
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("c_api").join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The C (or C++) compiler cc picks for this host (honouring CC / CXX), warnings as errors.
fn compiler(cpp: bool, std: &str) -> Command {
    let host = format!("{}-unknown-linux-gnu", std::env::consts::ARCH);
    let tool = cc::Build::new()
        .cpp(cpp)
        .target(&host)
        .host(&host)
        .opt_level(0)
        .debug(false)
        .cargo_metadata(false)
        .cargo_warnings(false)
        .emit_rerun_if_env_changed(false)
        .std(std)
        .warnings(true)
        .extra_warnings(true)
        .flag("-Wpedantic")
        .warnings_into_errors(true)
        .include(root().join("include"))
        .get_compiler();
    // The tool's arguments carry the flags above: -std, -I, -Wall -Wextra -Wpedantic -Werror.
    tool.to_command()
}

fn run(mut cmd: Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    let text = String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{cmd:?} failed:\n{text}");
    text
}

/// The cdylib of this build's profile, `target/<profile>/libgraspforce.so`. Cargo builds only the
/// rlib for integration tests, so this runs `cargo build --lib` for the same profile and target
/// directory (the test binary lives in `target/<profile>/deps/`); it is a no-op when fresh.
fn cdylib() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile_dir = exe.parent().and_then(Path::parent).unwrap();
    let profile = match profile_dir.file_name().and_then(|n| n.to_str()) {
        Some("debug") => "dev",
        Some(other) => other,
        None => panic!("unexpected test binary location {}", exe.display()),
    };
    let mut build = Command::new(env!("CARGO"));
    build
        .args(["build", "--lib", "--profile", profile, "--target-dir"])
        .arg(profile_dir.parent().unwrap())
        .arg("--manifest-path")
        .arg(root().join("Cargo.toml"));
    run(build);
    profile_dir.join("libgraspforce.so")
}

#[test]
fn header_compiles_alone_and_twice_as_c99_and_cxx17() {
    let dir = scratch("header");
    let header = root().join("include/graspforce.h");
    let twice = root().join("tests/c/header_twice.c");
    for (cpp, std, lang) in [(false, "c99", "c"), (true, "c++17", "c++")] {
        let mut alone = compiler(cpp, std);
        alone.args(["-x", lang, "-fsyntax-only"]).arg(&header);
        run(alone);
        let mut both = compiler(cpp, std);
        both.args(["-x", lang, "-c"])
            .arg(&twice)
            .arg("-o")
            .arg(dir.join(format!("twice_{lang}.o")));
        run(both);
    }
}

/// Builds `tests/c/<name>.c` as C99 against the cdylib, runs it and returns its output, which
/// must hold no `FAILED` line.
fn run_c_program(name: &str) -> String {
    let dir = scratch(name);
    // The executable records the soname (libgraspforce.so.0); cargo writes only libgraspforce.so.
    let soname = dir.join("libgraspforce.so.0");
    let _ = std::fs::remove_file(&soname);
    std::os::unix::fs::symlink(cdylib(), &soname).unwrap();
    let exe = dir.join(name);
    let mut build = compiler(false, "c99");
    build
        .arg(root().join(format!("tests/c/{name}.c")))
        .arg(&soname)
        .arg("-lm")
        .arg("-o")
        .arg(&exe);
    run(build);

    let mut program = Command::new(&exe);
    program.env("LD_LIBRARY_PATH", &dir);
    let out = run(program);
    assert!(!out.contains("FAILED"), "{out}");
    out
}

#[test]
fn c_program_links_against_the_cdylib_and_solves_example_1() {
    let out = run_c_program("smoke");
    assert!(out.contains("ex1 norm 2.4872326232"), "{out}");
}

/// The batch functions from C (`tests/c/batch.c`): a batch on two threads and a sequence, each
/// bitwise equal to the one-at-a-time calls.
#[test]
fn c_program_solves_a_batch_and_a_sequence_as_one_at_a_time() {
    let out = run_c_program("batch");
    assert!(out.contains("batch and sequence equal"), "{out}");
}

/// `cargo build --lib` never enables the `fault-injection` feature (only this package's tests,
/// through the self dev-dependency, do), so the shipped library has neither the hook function nor
/// the panic it injects, and the handle check runs nothing extra.
#[test]
fn the_built_cdylib_has_no_panic_injection_hook() {
    let library = std::fs::read(cdylib()).unwrap();
    let holds = |needle: &[u8]| library.windows(needle.len()).any(|w| w == needle);
    // A build with the feature holds the last two: the panic message, and `check_fault` in the
    // debug information.
    assert!(holds(b"gf_solver_solve"), "not the library");
    for needle in [
        &b"inject_panic_for_tests"[..],
        b"fault injected by a test",
        b"check_fault",
    ] {
        assert!(!holds(needle), "{} in the cdylib", String::from_utf8_lossy(needle));
    }
}
