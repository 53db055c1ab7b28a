//! Threads, determinism and the panic boundary, through the C ABI (called from Rust).

mod common;
use common::*;
use graspforce::ffi::*;
use std::ptr::{null, null_mut};
use std::sync::Mutex;

/// A handle that may move to another thread (the ABI allows it; one thread at a time).
struct Handle(*mut GfSolver);
unsafe impl Send for Handle {}

fn create() -> Handle {
    let mut h = null_mut();
    let g = report_grasp_matrix();
    assert_eq!(
        gf_solver_create_from_grasp_matrix(g.as_ptr(), 3, [0.3; 3].as_ptr(), null(), &mut h),
        GfStatus::GfOk
    );
    Handle(h)
}

fn wrench(k: usize) -> [f64; 6] {
    let a = 2.0 * std::f64::consts::PI * (k % 100) as f64 / 100.0;
    [a.cos(), a.sin(), 0.3 * (k % 7) as f64 - 0.9, 0.0, 0.0, 0.0]
}

/// Solves `count` warm-started steps and folds every force bit pattern into one digest.
fn digest(h: &Handle, count: usize) -> u64 {
    let mut acc = 0xcbf29ce484222325u64;
    let mut f = [0.0; 9];
    for k in 0..count {
        assert_eq!(gf_solver_set_wrench(h.0, wrench(k).as_ptr()), GfStatus::GfOk);
        let mut r = std::mem::MaybeUninit::<GfReport>::zeroed();
        let status = gf_solver_solve(h.0, r.as_mut_ptr());
        assert_eq!(status, GfStatus::GfOk, "step {k}: {:?} {:?}", wrench(k), unsafe {
            r.assume_init()
        });
        assert_eq!(gf_solver_forces(h.0, f.as_mut_ptr(), 9), GfStatus::GfOk);
        for x in f {
            acc = (acc ^ x.to_bits()).wrapping_mul(0x100000001b3);
        }
    }
    acc
}

const SOLVES: usize = 100_000;

#[test]
fn eight_threads_with_own_handles_match_the_single_threaded_run_bitwise() {
    let single = create();
    let want = digest(&single, SOLVES);
    gf_solver_destroy(single.0);
    let threads: Vec<_> = (0..8)
        .map(|_| {
            let h = create();
            std::thread::spawn(move || {
                let d = digest(&h, SOLVES);
                gf_solver_destroy(h.0);
                d
            })
        })
        .collect();
    for t in threads {
        assert_eq!(t.join().unwrap(), want);
    }
}

#[test]
fn same_inputs_give_bitwise_same_outputs() {
    let (a, b) = (create(), create());
    assert_eq!(digest(&a, 1000), digest(&b, 1000));
    // A reset returns to the exact cold path.
    gf_solver_reset_warm_start(a.0);
    let c = create();
    assert_eq!(digest(&a, 10), digest(&c, 10));
    for h in [a, b, c] {
        gf_solver_destroy(h.0);
    }
}

/// One handle shared by threads must be serialised by the caller (here a mutex): then every
/// solve is still optimal, but which warm start each solve gets depends on the interleaving, so
/// results agree with a private handle to round-off, not bitwise.
#[test]
fn a_shared_handle_behind_a_mutex_stays_correct() {
    let shared = Mutex::new(create());
    std::thread::scope(|s| {
        for t in 0..4 {
            let shared = &shared;
            s.spawn(move || {
                let private = create();
                let mut f = [0.0; 9];
                let mut g = [0.0; 9];
                for k in 0..500 {
                    let w = wrench(7 * k + t);
                    {
                        let h = shared.lock().unwrap();
                        gf_solver_set_wrench(h.0, w.as_ptr());
                        assert_eq!(gf_solver_solve(h.0, null_mut()), GfStatus::GfOk);
                        gf_solver_forces(h.0, f.as_mut_ptr(), 9);
                    }
                    gf_solver_set_wrench(private.0, w.as_ptr());
                    gf_solver_reset_warm_start(private.0);
                    gf_solver_solve(private.0, null_mut());
                    gf_solver_forces(private.0, g.as_mut_ptr(), 9);
                    assert!(max_abs_diff(&f, &g) < 1e-10, "{f:?} {g:?}");
                }
                gf_solver_destroy(private.0);
            });
        }
    });
    gf_solver_destroy(shared.into_inner().unwrap().0);
}

#[test]
fn a_panic_inside_an_ffi_call_becomes_internal_error_and_the_handle_survives() {
    let h = create();
    gf_solver_set_wrench(h.0, EX1.as_ptr());
    assert_eq!(gf_solver_solve(h.0, null_mut()), GfStatus::GfOk);
    for call in 0..3 {
        inject_panic_for_tests(h.0);
        let status = match call {
            0 => gf_solver_solve(h.0, null_mut()),
            1 => gf_solver_forces(h.0, [0.0; 9].as_mut_ptr(), 9),
            _ => gf_solver_set_wrench(h.0, EX2.as_ptr()),
        };
        assert_eq!(status, GfStatus::GfInternalError);
        let msg = unsafe { std::ffi::CStr::from_ptr(gf_solver_last_error(h.0)) }
            .to_string_lossy()
            .into_owned();
        assert!(msg.contains("panic") && msg.contains("fault injected"), "{msg}");
        // The solution was dropped; the handle solves again.
        assert_eq!(gf_solver_forces(h.0, [0.0; 9].as_mut_ptr(), 9), GfStatus::GfNotSolved);
        gf_solver_set_wrench(h.0, EX1.as_ptr());
        let mut r = std::mem::MaybeUninit::<GfReport>::zeroed();
        assert_eq!(gf_solver_solve(h.0, r.as_mut_ptr()), GfStatus::GfOk);
        assert!((unsafe { r.assume_init() }.force_norm - 2.4872326232).abs() < 1e-9);
    }
    gf_solver_destroy(h.0);
}

/// Run to run: a child process (this same test binary) computes the digest of the same solves
/// and must print exactly the parent's.
#[test]
fn another_process_computes_bitwise_the_same_forces() {
    const CHILD: &str = "GRASPFORCE_DIGEST_CHILD";
    let h = create();
    let mine = digest(&h, 10_000);
    gf_solver_destroy(h.0);
    if std::env::var_os(CHILD).is_some() {
        println!("digest={mine:016x}");
        return;
    }
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "another_process_computes_bitwise_the_same_forces",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD, "1")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains(&format!("digest={mine:016x}")), "child printed: {text}");
}
