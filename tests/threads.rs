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
    // SAFETY: every handle is live and used by one thread at a time, every buffer holds the length passed.
    unsafe {
        let mut h = null_mut();
        let g = report_grasp_matrix();
        assert_eq!(
            gf_solver_create_from_grasp_matrix(g.as_ptr(), 3, [0.3; 3].as_ptr(), null(), &mut h),
            GfStatus::GfOk
        );
        Handle(h)
    }
}

fn wrench(k: usize) -> [f64; 6] {
    let a = 2.0 * std::f64::consts::PI * (k % 100) as f64 / 100.0;
    [a.cos(), a.sin(), 0.3 * (k % 7) as f64 - 0.9, 0.0, 0.0, 0.0]
}

/// Solves `count` warm-started steps and folds every force bit pattern into one digest.
fn digest(h: &Handle, count: usize) -> u64 {
    // SAFETY: every handle is live and used by one thread at a time, every buffer holds the length passed.
    unsafe {
        let mut acc = 0xcbf29ce484222325u64;
        let mut f = [0.0; 9];
        for k in 0..count {
            assert_eq!(gf_solver_set_wrench(h.0, wrench(k).as_ptr()), GfStatus::GfOk);
            let mut r = std::mem::MaybeUninit::<GfReport>::zeroed();
            let status = gf_solver_solve(h.0, r.as_mut_ptr());
            assert_eq!(
                status,
                GfStatus::GfOk,
                "step {k}: {:?} {:?}",
                wrench(k),
                r.assume_init()
            );
            assert_eq!(gf_solver_forces(h.0, f.as_mut_ptr(), 9), GfStatus::GfOk);
            for x in f {
                acc = (acc ^ x.to_bits()).wrapping_mul(0x100000001b3);
            }
        }
        acc
    }
}

const SOLVES: usize = 100_000;

#[test]
fn eight_threads_with_own_handles_match_the_single_threaded_run_bitwise() {
    // SAFETY: every handle is live and used by one thread at a time, every buffer holds the length passed.
    unsafe {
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
}

#[test]
fn same_inputs_give_bitwise_same_outputs() {
    // SAFETY: every handle is live and used by one thread at a time, every buffer holds the length passed.
    unsafe {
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
}

/// One handle shared by threads must be serialised by the caller (here a mutex): then every
/// solve is still optimal, but which warm start each solve gets depends on the interleaving, so
/// results agree with a private handle to round-off, not bitwise.
#[test]
fn a_shared_handle_behind_a_mutex_stays_correct() {
    // SAFETY: every handle is live and used by one thread at a time, every buffer holds the length passed.
    unsafe {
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
                        // Every call must succeed: a failure on both handles would otherwise
                        // leave two equal, untouched buffers.
                        {
                            let h = shared.lock().unwrap();
                            assert_eq!(gf_solver_set_wrench(h.0, w.as_ptr()), GfStatus::GfOk);
                            assert_eq!(gf_solver_solve(h.0, null_mut()), GfStatus::GfOk);
                            assert_eq!(gf_solver_forces(h.0, f.as_mut_ptr(), 9), GfStatus::GfOk);
                        }
                        assert_eq!(gf_solver_set_wrench(private.0, w.as_ptr()), GfStatus::GfOk);
                        assert_eq!(gf_solver_reset_warm_start(private.0), GfStatus::GfOk);
                        assert_eq!(gf_solver_solve(private.0, null_mut()), GfStatus::GfOk);
                        assert_eq!(gf_solver_forces(private.0, g.as_mut_ptr(), 9), GfStatus::GfOk);
                        assert!(f.iter().any(|&x| x != 0.0), "{w:?}: forces written");
                        assert!(max_abs_diff(&f, &g) < 1e-10, "{f:?} {g:?}");
                    }
                    gf_solver_destroy(private.0);
                });
            }
        });
        gf_solver_destroy(shared.into_inner().unwrap().0);
    }
}

/// The message of the handle's last failure.
fn message(h: &Handle) -> String {
    // SAFETY: a live handle; the message is a NUL-terminated string the library owns.
    unsafe { std::ffi::CStr::from_ptr(gf_solver_last_error(h.0)) }
        .to_string_lossy()
        .into_owned()
}

/// Solves Example 1 on `h`, returning the report and the forces.
fn solve_example_1(h: &Handle) -> (GfReport, [f64; 9]) {
    // SAFETY: a live handle, buffers of the lengths passed.
    unsafe {
        assert_eq!(gf_solver_set_wrench(h.0, EX1.as_ptr()), GfStatus::GfOk);
        let mut r = std::mem::MaybeUninit::<GfReport>::zeroed();
        assert_eq!(gf_solver_solve(h.0, r.as_mut_ptr()), GfStatus::GfOk, "{}", message(h));
        let mut f = [0.0; 9];
        assert_eq!(gf_solver_forces(h.0, f.as_mut_ptr(), 9), GfStatus::GfOk);
        (r.assume_init(), f)
    }
}

/// The report and the forces `h` holds (the forces must be readable).
fn held(h: &Handle) -> (GfReport, [f64; 9]) {
    let (mut r, mut f) = (GfReport::default(), [0.0; 9]);
    // SAFETY: a live handle, outputs of the lengths passed.
    unsafe {
        assert_eq!(gf_solver_report(h.0, &mut r), GfStatus::GfOk);
        assert_eq!(
            gf_solver_forces(h.0, f.as_mut_ptr(), 9),
            GfStatus::GfOk,
            "{}",
            message(h)
        );
    }
    (r, f)
}

/// Injects a panic into the next call on `h`, makes the call, and checks that it came back as
/// `GF_INTERNAL_ERROR` with the panic in the handle's message.
fn panic_inside(h: &Handle, name: &str, call: impl FnOnce(*mut GfSolver) -> GfStatus) {
    // SAFETY: a live handle used by this thread only.
    unsafe { inject_panic_for_tests(h.0) };
    assert_eq!(call(h.0), GfStatus::GfInternalError, "{name}");
    let msg = message(h);
    assert!(msg.contains("panic") && msg.contains("fault injected"), "{name}: {msg}");
}

type Call = (&'static str, fn(*mut GfSolver) -> GfStatus);

/// A panic inside a function that may change the handle (`GfSolver *`) drops its solution and
/// its warm start (they may be half updated): the forces are no longer readable, the next solve
/// starts cold, and it solves as a new handle does.
#[test]
fn a_panic_in_a_changing_call_drops_solution_and_warm_start_and_the_handle_survives() {
    let fresh = create();
    let (cold, want) = solve_example_1(&fresh);
    assert!(cold.iterations > 0, "{cold:?}");
    // SAFETY (every call): a live handle, buffers of the lengths passed.
    let calls: [Call; 4] = [
        ("solve", |h| unsafe { gf_solver_solve(h, null_mut()) }),
        ("set_wrench", |h| unsafe { gf_solver_set_wrench(h, EX1.as_ptr()) }),
        ("reset_warm_start", |h| unsafe { gf_solver_reset_warm_start(h) }),
        ("set_grasp_matrix", |h| unsafe {
            gf_solver_set_grasp_matrix(h, report_grasp_matrix().as_ptr(), 3, [0.3; 3].as_ptr())
        }),
    ];
    let h = create();
    for (name, call) in calls {
        solve_example_1(&h);
        // The same wrench again: the warm start is already optimal.
        assert_eq!(solve_example_1(&h).0.iterations, 0, "{name}: warm");
        panic_inside(&h, name, call);
        // SAFETY: a live handle, a buffer of the length passed.
        let read = unsafe { gf_solver_forces(h.0, [0.0; 9].as_mut_ptr(), 9) };
        assert_eq!(read, GfStatus::GfNotSolved, "{name}: solution dropped");
        let (again, f) = solve_example_1(&h);
        assert_eq!(again.iterations, cold.iterations, "{name}: cold start after the panic");
        assert_eq!(f, want, "{name}");
    }
    // SAFETY: live handles, destroyed once.
    unsafe {
        gf_solver_destroy(fresh.0);
        gf_solver_destroy(h.0);
    }
}

/// A panic inside a function that takes `const GfSolver *` changes nothing but the message: the
/// held solution stays readable, bit for bit, and the warm start stays (the same wrench again
/// needs no active-set change).
#[test]
fn a_panic_in_a_reading_call_changes_only_the_message() {
    // SAFETY (every call): a live handle, buffers and outputs of the lengths passed.
    let calls: [Call; 6] = [
        ("forces", |h| unsafe { gf_solver_forces(h, [0.0; 9].as_mut_ptr(), 9) }),
        ("object_forces", |h| unsafe {
            gf_solver_object_forces(h, [0.0; 9].as_mut_ptr(), 9)
        }),
        ("grasp_matrix", |h| unsafe {
            gf_solver_grasp_matrix(h, [0.0; 54].as_mut_ptr(), 54)
        }),
        ("report", |h| unsafe { gf_solver_report(h, &mut GfReport::default()) }),
        ("evaluate", |h| unsafe {
            let mut e = std::mem::MaybeUninit::<GfEvaluation>::zeroed();
            gf_solver_evaluate(h, [1.0; 9].as_ptr(), 9, e.as_mut_ptr())
        }),
        ("num_contacts", |h| unsafe { gf_solver_num_contacts(h, &mut 0) }),
    ];
    let h = create();
    solve_example_1(&h);
    for (name, call) in calls {
        let before = held(&h);
        panic_inside(&h, name, call);
        assert_eq!(held(&h), before, "{name}: the held solution is untouched");
        assert_eq!(solve_example_1(&h).0.iterations, 0, "{name}: the warm start is kept");
    }
    // SAFETY: a live handle, destroyed once.
    unsafe { gf_solver_destroy(h.0) };
}

/// Run to run: a child process (this same test binary) computes the digest of the same solves
/// and must print exactly the parent's.
#[test]
fn another_process_computes_bitwise_the_same_forces() {
    // SAFETY: every handle is live and used by one thread at a time, every buffer holds the length passed.
    unsafe {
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
}
