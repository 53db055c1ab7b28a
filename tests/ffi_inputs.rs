//! The bad-input matrix through the C ABI (called from Rust): every case returns its documented
//! status with a readable message, writes nothing it should not, and leaves the handle solving
//! correctly.

mod common;
use common::*;
use graspforce::ffi::*;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

const OK: GfStatus = GfStatus::GfOk;
const INVALID: GfStatus = GfStatus::GfInvalidArgument;
const NULL: GfStatus = GfStatus::GfNullPointer;

fn report_contacts_c() -> Vec<GfContact> {
    report_contacts().iter().map(GfContact::from).collect()
}

fn create(contacts: &[GfContact], options: &GfOptions) -> (GfStatus, *mut GfSolver) {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        let mut h = null_mut();
        let s = gf_solver_create(contacts.as_ptr(), contacts.len(), options, &mut h);
        (s, h)
    }
}

fn message(h: *const GfSolver) -> String {
    // SAFETY: `h` is NULL or live; the message is a NUL-terminated string the library owns.
    unsafe { CStr::from_ptr(gf_solver_last_error(h)) }
        .to_string_lossy()
        .into_owned()
}

/// The handle still solves Example 1 (exact, geometry path) to the known optimum.
fn assert_still_solves(h: *mut GfSolver) {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        let contacts = report_contacts_c();
        assert_eq!(gf_solver_set_contacts(h, contacts.as_ptr(), 3), OK, "{}", message(h));
        assert_eq!(gf_solver_set_wrench(h, EX1.as_ptr()), OK);
        let mut r = std::mem::MaybeUninit::<GfReport>::zeroed();
        assert_eq!(gf_solver_solve(h, r.as_mut_ptr()), OK, "{}", message(h));
        let r = r.assume_init();
        assert!((r.force_norm - 2.4872326232).abs() < 1e-9, "{r:?}");
        let mut f = [0.0; 9];
        assert_eq!(gf_solver_forces(h, f.as_mut_ptr(), 9), OK);
    }
}

/// Cases that create a handle of their own check its message themselves.
const OWN_HANDLE_OUTSIDE_RANGE: &str = "solve: wrench outside range (own handle)";
const OWN_HANDLE_ITERATION_LIMIT: &str = "solve: iteration limit 1 (own handle)";
const OWN_HANDLE_DIVERGING: &str = "solve: diverging step (own handle)";
const OWN_HANDLE: [&str; 3] = [
    OWN_HANDLE_OUTSIDE_RANGE,
    OWN_HANDLE_ITERATION_LIMIT,
    OWN_HANDLE_DIVERGING,
];

type Case = (&'static str, GfStatus, Box<dyn Fn(*mut GfSolver) -> GfStatus>);

fn with_contact(edit: impl Fn(&mut GfContact) + 'static) -> Box<dyn Fn(*mut GfSolver) -> GfStatus> {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        Box::new(move |h| {
            let mut c = report_contacts_c();
            edit(&mut c[1]);
            gf_solver_set_contacts(h, c.as_ptr(), 3)
        })
    }
}

fn with_options(edit: impl Fn(&mut GfOptions) + 'static) -> Box<dyn Fn(*mut GfSolver) -> GfStatus> {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        Box::new(move |_| {
            let mut o = gf_options_default();
            edit(&mut o);
            let (s, h) = create(&report_contacts_c(), &o);
            assert!(h.is_null() || s == OK);
            gf_solver_destroy(h);
            s
        })
    }
}

fn with_wrench(w: [f64; 6]) -> Box<dyn Fn(*mut GfSolver) -> GfStatus> {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe { Box::new(move |h| gf_solver_set_wrench(h, w.as_ptr())) }
}

fn cases() -> Vec<Case> {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        let mut v: Vec<Case> = vec![
            (
                "create: contacts NULL",
                NULL,
                Box::new(|_| {
                    let mut h = null_mut();
                    gf_solver_create(null(), 3, null(), &mut h)
                }),
            ),
            (
                "create: out_solver NULL",
                NULL,
                Box::new(|_| gf_solver_create(report_contacts_c().as_ptr(), 3, null(), null_mut())),
            ),
            (
                "create: 0 contacts",
                INVALID,
                Box::new(|_| {
                    let mut h = null_mut();
                    gf_solver_create(report_contacts_c().as_ptr(), 0, null(), &mut h)
                }),
            ),
            (
                "create: absurd count",
                INVALID,
                Box::new(|_| {
                    let mut h = null_mut();
                    gf_solver_create(report_contacts_c().as_ptr(), usize::MAX, null(), &mut h)
                }),
            ),
            (
                "create from matrix: NULL matrix",
                NULL,
                Box::new(|_| {
                    let mut h = null_mut();
                    gf_solver_create_from_grasp_matrix(null(), 3, [0.3; 3].as_ptr(), null(), &mut h)
                }),
            ),
            (
                "create from matrix: NULL friction",
                NULL,
                Box::new(|_| {
                    let mut h = null_mut();
                    gf_solver_create_from_grasp_matrix(report_grasp_matrix().as_ptr(), 3, null(), null(), &mut h)
                }),
            ),
            (
                "create from matrix: NaN entry",
                INVALID,
                Box::new(|_| {
                    let mut g = report_grasp_matrix();
                    g[7] = f64::NAN;
                    let mut h = null_mut();
                    gf_solver_create_from_grasp_matrix(g.as_ptr(), 3, [0.3; 3].as_ptr(), null(), &mut h)
                }),
            ),
            (
                "create from matrix: mu = 0",
                INVALID,
                Box::new(|_| {
                    let mut h = null_mut();
                    gf_solver_create_from_grasp_matrix(
                        report_grasp_matrix().as_ptr(),
                        3,
                        [0.3, 0.0, 0.3].as_ptr(),
                        null(),
                        &mut h,
                    )
                }),
            ),
            (
                "set_contacts: NULL handle",
                NULL,
                Box::new(|_| gf_solver_set_contacts(null_mut(), report_contacts_c().as_ptr(), 3)),
            ),
            (
                "set_contacts: NULL contacts",
                NULL,
                Box::new(|h| gf_solver_set_contacts(h, null(), 3)),
            ),
            (
                "set_contacts: other count",
                INVALID,
                Box::new(|h| gf_solver_set_contacts(h, report_contacts_c().as_ptr(), 2)),
            ),
            (
                "set_contacts: count 0",
                INVALID,
                Box::new(|h| gf_solver_set_contacts(h, report_contacts_c().as_ptr(), 0)),
            ),
            ("contact: zero normal", INVALID, with_contact(|c| c.normal = [0.0; 3])),
            (
                "contact: tangent parallel to normal",
                INVALID,
                with_contact(|c| c.tangent = [-2.0, 0.0, 0.0]),
            ),
            ("contact: mu negative", INVALID, with_contact(|c| c.friction = -0.3)),
            ("contact: mu zero", INVALID, with_contact(|c| c.friction = 0.0)),
            ("contact: mu NaN", INVALID, with_contact(|c| c.friction = f64::NAN)),
            (
                "contact: mu +inf",
                INVALID,
                with_contact(|c| c.friction = f64::INFINITY),
            ),
            (
                "contact: position 1e308",
                INVALID,
                with_contact(|c| c.position[0] = 1e308),
            ),
            (
                "set_wrench: NULL handle",
                NULL,
                Box::new(|_| gf_solver_set_wrench(null_mut(), EX1.as_ptr())),
            ),
            (
                "set_wrench: NULL wrench",
                NULL,
                Box::new(|h| gf_solver_set_wrench(h, null())),
            ),
            ("wrench: 1e308", INVALID, with_wrench([0.0, 0.0, 1e308, 0.0, 0.0, 0.0])),
            (
                "solve: NULL handle",
                NULL,
                Box::new(|_| gf_solver_solve(null_mut(), null_mut())),
            ),
            (
                "forces: NULL handle",
                NULL,
                Box::new(|_| gf_solver_forces(null(), [0.0; 9].as_mut_ptr(), 9)),
            ),
            (
                "forces: NULL buffer",
                NULL,
                Box::new(|h| {
                    gf_solver_solve(h, null_mut());
                    gf_solver_forces(h, null_mut(), 9)
                }),
            ),
            (
                "forces: buffer too small",
                GfStatus::GfBufferTooSmall,
                Box::new(|h| {
                    gf_solver_solve(h, null_mut());
                    let mut f = [7.0; 9];
                    let s = gf_solver_forces(h, f.as_mut_ptr(), 8);
                    assert!(f.iter().all(|&x| x == 7.0), "nothing written");
                    s
                }),
            ),
            (
                "forces: len 0",
                GfStatus::GfBufferTooSmall,
                Box::new(|h| {
                    gf_solver_solve(h, null_mut());
                    gf_solver_forces(h, [0.0; 1].as_mut_ptr(), 0)
                }),
            ),
            (
                "forces: before any solve",
                GfStatus::GfNotSolved,
                Box::new(|h| {
                    gf_solver_set_wrench(h, EX2.as_ptr());
                    let mut f = [7.0; 9];
                    let s = gf_solver_forces(h, f.as_mut_ptr(), 9);
                    assert!(f.iter().all(|&x| x == 7.0));
                    s
                }),
            ),
            (
                "object_forces: NULL handle",
                NULL,
                Box::new(|_| gf_solver_object_forces(null(), [0.0; 9].as_mut_ptr(), 9)),
            ),
            (
                "grasp_matrix: NULL out",
                NULL,
                Box::new(|h| gf_solver_grasp_matrix(h, null_mut(), 54)),
            ),
            (
                "grasp_matrix: too small",
                GfStatus::GfBufferTooSmall,
                Box::new(|h| gf_solver_grasp_matrix(h, [0.0; 54].as_mut_ptr(), 53)),
            ),
            (
                "reset_warm_start: NULL handle",
                NULL,
                Box::new(|_| gf_solver_reset_warm_start(null_mut())),
            ),
            ("report: NULL out", NULL, Box::new(|h| gf_solver_report(h, null_mut()))),
            (
                "evaluate: wrong length",
                INVALID,
                Box::new(|h| {
                    let mut e = std::mem::MaybeUninit::<GfEvaluation>::zeroed();
                    gf_solver_evaluate(h, [0.0; 9].as_ptr(), 8, e.as_mut_ptr())
                }),
            ),
            (
                "evaluate: NULL forces",
                NULL,
                Box::new(|h| {
                    let mut e = std::mem::MaybeUninit::<GfEvaluation>::zeroed();
                    gf_solver_evaluate(h, null(), 9, e.as_mut_ptr())
                }),
            ),
            (
                "limits: fmin > fmax",
                INVALID,
                Box::new(|h| gf_solver_set_normal_force_limits(h, [2.0; 3].as_ptr(), [1.0; 3].as_ptr(), 3)),
            ),
            (
                "limits: negative fmax",
                INVALID,
                Box::new(|h| gf_solver_set_normal_force_limits(h, [0.0; 3].as_ptr(), [-1.0; 3].as_ptr(), 3)),
            ),
            (
                "limits: NaN fmin",
                INVALID,
                Box::new(|h| gf_solver_set_normal_force_limits(h, [f64::NAN; 3].as_ptr(), [1.0; 3].as_ptr(), 3)),
            ),
            (
                "limits: NULL max",
                NULL,
                Box::new(|h| gf_solver_set_normal_force_limits(h, [0.0; 3].as_ptr(), null(), 3)),
            ),
            (
                "options: friction_model 3",
                INVALID,
                with_options(|o| o.friction_model = 3),
            ),
            (
                "options: friction_model u32::MAX",
                INVALID,
                with_options(|o| o.friction_model = u32::MAX),
            ),
            ("options: method 4", INVALID, with_options(|o| o.method = 4)),
            (
                "options: cone with adaptive gradient",
                INVALID,
                with_options(|o| {
                    o.friction_model = 2;
                    o.method = 2
                }),
            ),
            (
                "options: cone with dual gradient",
                INVALID,
                with_options(|o| {
                    o.friction_model = 2;
                    o.method = 1
                }),
            ),
            ("options: m = 2", INVALID, with_options(|o| o.pyramid_faces = 2)),
            ("options: m huge", INVALID, with_options(|o| o.pyramid_faces = 1 << 30)),
            (
                "options: max_iterations 0",
                INVALID,
                with_options(|o| o.max_iterations = 0),
            ),
            (
                "options: tolerance NaN",
                INVALID,
                with_options(|o| o.tolerance = f64::NAN),
            ),
            ("options: tolerance 0", INVALID, with_options(|o| o.tolerance = 0.0)),
            (
                "options: step +inf",
                INVALID,
                with_options(|o| o.step_size = f64::INFINITY),
            ),
            (
                "options: fmin > fmax",
                INVALID,
                with_options(|o| {
                    o.min_normal_force = 2.0;
                    o.max_normal_force = 1.0
                }),
            ),
            (
                "options: fmax negative",
                INVALID,
                with_options(|o| o.max_normal_force = -1.0),
            ),
            (
                "options: fmin -inf",
                INVALID,
                with_options(|o| o.min_normal_force = f64::NEG_INFINITY),
            ),
            (
                "options: iteration limit 1 is valid",
                OK,
                with_options(|o| o.max_iterations = 1),
            ),
            (
                "options: exact cone is valid",
                OK,
                with_options(|o| o.friction_model = 2),
            ),
            (
                OWN_HANDLE_OUTSIDE_RANGE,
                GfStatus::GfInfeasible,
                Box::new(|_| {
                    let two = [
                        report_contacts_c()[1],
                        GfContact {
                            position: [1.0, 0.0, 0.0],
                            normal: [-1.0, 0.0, 0.0],
                            tangent: [0.0; 3],
                            friction: 0.3,
                        },
                    ];
                    let mut t = null_mut();
                    assert_eq!(gf_solver_create(two.as_ptr(), 2, null(), &mut t), OK);
                    gf_solver_set_wrench(t, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0].as_ptr());
                    let s = gf_solver_solve(t, null_mut());
                    assert!(message(t).contains("range"), "{}", message(t));
                    gf_solver_destroy(t);
                    s
                }),
            ),
            (
                "solve: infeasible wrench",
                GfStatus::GfInfeasible,
                Box::new(|h| {
                    gf_solver_set_normal_force_limits(h, [0.0; 3].as_ptr(), [0.1; 3].as_ptr(), 3);
                    gf_solver_set_wrench(h, EX1.as_ptr());
                    let s = gf_solver_solve(h, null_mut());
                    gf_solver_set_normal_force_limits(h, [0.0; 3].as_ptr(), [f64::INFINITY; 3].as_ptr(), 3);
                    s
                }),
            ),
            (
                OWN_HANDLE_ITERATION_LIMIT,
                GfStatus::GfMaxIterations,
                Box::new(|_| {
                    let o = GfOptions {
                        max_iterations: 1,
                        ..gf_options_default()
                    };
                    let (s, t) = create(&report_contacts_c(), &o);
                    assert_eq!(s, OK);
                    gf_solver_set_wrench(t, EX2.as_ptr());
                    let s = gf_solver_solve(t, null_mut());
                    assert!(message(t).contains("iteration limit"), "{}", message(t));
                    let mut f = [f64::NAN; 9];
                    assert_eq!(gf_solver_forces(t, f.as_mut_ptr(), 9), GfStatus::GfMaxIterations);
                    assert!(f.iter().all(|x| x.is_finite()), "last iterate written");
                    gf_solver_destroy(t);
                    s
                }),
            ),
            (
                OWN_HANDLE_DIVERGING,
                GfStatus::GfDiverged,
                Box::new(|_| {
                    let o = GfOptions {
                        method: 1,
                        step_size: 5.0,
                        ..gf_options_default()
                    };
                    let (s, t) = create(&report_contacts_c(), &o);
                    assert_eq!(s, OK);
                    gf_solver_set_wrench(t, EX2.as_ptr());
                    let s = gf_solver_solve(t, null_mut());
                    assert!(message(t).contains("diverged"), "{}", message(t));
                    assert_eq!(gf_solver_forces(t, [0.0; 9].as_mut_ptr(), 9), GfStatus::GfDiverged);
                    gf_solver_destroy(t);
                    s
                }),
            ),
        ];
        v.push((
            "num_contacts: NULL out",
            NULL,
            Box::new(|h| gf_solver_num_contacts(h, null_mut())),
        ));
        v.extend(null_pointer_cases());
        v.extend(analysis_cases());
        v
    }
}

/// The pointer arguments not covered above, each NULL in turn, and the count rules of the
/// remaining setters.
fn null_pointer_cases() -> Vec<Case> {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        let g = report_grasp_matrix;
        vec![
            (
                "create from matrix: NULL out_solver",
                NULL,
                Box::new(move |_| {
                    gf_solver_create_from_grasp_matrix(g().as_ptr(), 3, [0.3; 3].as_ptr(), null(), null_mut())
                }),
            ),
            (
                "create: 1 contact is valid",
                OK,
                Box::new(|_| {
                    let mut t = null_mut();
                    let s = gf_solver_create(report_contacts_c().as_ptr(), 1, null(), &mut t);
                    gf_solver_destroy(t);
                    s
                }),
            ),
            (
                "set_grasp_matrix: NULL handle",
                NULL,
                Box::new(move |_| gf_solver_set_grasp_matrix(null_mut(), g().as_ptr(), 3, [0.3; 3].as_ptr())),
            ),
            (
                "set_grasp_matrix: NULL matrix",
                NULL,
                Box::new(|h| gf_solver_set_grasp_matrix(h, null(), 3, [0.3; 3].as_ptr())),
            ),
            (
                "set_grasp_matrix: NULL friction",
                NULL,
                Box::new(move |h| gf_solver_set_grasp_matrix(h, g().as_ptr(), 3, null())),
            ),
            (
                "set_grasp_matrix: other count",
                INVALID,
                Box::new(move |h| gf_solver_set_grasp_matrix(h, g().as_ptr(), 2, [0.3; 3].as_ptr())),
            ),
            (
                "limits: NULL handle",
                NULL,
                Box::new(|_| gf_solver_set_normal_force_limits(null_mut(), [0.0; 3].as_ptr(), [1.0; 3].as_ptr(), 3)),
            ),
            (
                "limits: NULL min",
                NULL,
                Box::new(|h| gf_solver_set_normal_force_limits(h, null(), [1.0; 3].as_ptr(), 3)),
            ),
            (
                "limits: absurd count",
                INVALID,
                Box::new(|h| gf_solver_set_normal_force_limits(h, [0.0; 3].as_ptr(), [1.0; 3].as_ptr(), usize::MAX)),
            ),
            (
                "object_forces: NULL buffer",
                NULL,
                Box::new(|h| {
                    gf_solver_solve(h, null_mut());
                    gf_solver_object_forces(h, null_mut(), 9)
                }),
            ),
            (
                "object_forces: too small",
                GfStatus::GfBufferTooSmall,
                Box::new(|h| {
                    gf_solver_solve(h, null_mut());
                    gf_solver_object_forces(h, [0.0; 9].as_mut_ptr(), 8)
                }),
            ),
            (
                "grasp_matrix: NULL handle",
                NULL,
                Box::new(|_| gf_solver_grasp_matrix(null(), [0.0; 54].as_mut_ptr(), 54)),
            ),
            (
                "report: NULL handle",
                NULL,
                Box::new(|_| {
                    let mut r = std::mem::MaybeUninit::<GfReport>::zeroed();
                    gf_solver_report(null(), r.as_mut_ptr())
                }),
            ),
            (
                "evaluate: NULL handle",
                NULL,
                Box::new(|_| {
                    let mut e = std::mem::MaybeUninit::<GfEvaluation>::zeroed();
                    gf_solver_evaluate(null(), [0.0; 9].as_ptr(), 9, e.as_mut_ptr())
                }),
            ),
            (
                "evaluate: NULL out",
                NULL,
                Box::new(|h| gf_solver_evaluate(h, [0.0; 9].as_ptr(), 9, null_mut())),
            ),
            (
                "num_contacts: NULL handle",
                NULL,
                Box::new(|_| {
                    let mut n = 0usize;
                    gf_solver_num_contacts(null(), &mut n)
                }),
            ),
        ]
    }
}

/// Puts recognisable messages in the handle's and the thread's slot.
fn set_markers(h: *mut GfSolver) -> (String, String) {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        assert_eq!(gf_solver_set_wrench(h, [f64::NAN; 6].as_ptr()), INVALID);
        let mut t = null_mut();
        assert_eq!(
            gf_solver_create(report_contacts_c().as_ptr(), 300, null(), &mut t),
            INVALID
        );
        (message(h), message(null()))
    }
}

#[test]
fn every_bad_input_has_its_status_message_and_leaves_the_handle_usable() {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        let cases = cases();
        assert!(cases.len() >= 40, "{} cases", cases.len());
        let (s, h) = create(&report_contacts_c(), &gf_options_default());
        assert_eq!(s, OK);
        for (name, want, call) in &cases {
            let markers = set_markers(h);
            assert_eq!(gf_solver_set_wrench(h, EX1.as_ptr()), OK);
            let got = call(h);
            assert_eq!(got, *want, "{name}: {}", message(h));
            if got != OK && !OWN_HANDLE.contains(name) {
                // The failure replaced the marker message of the handle or of the thread.
                assert!(markers != (message(h), message(null())), "{name}: no message");
            }
            assert_still_solves(h);
        }
        gf_solver_destroy(h);
        println!("{} bad-input cases", cases.len());
    }
}

#[test]
fn messages_name_the_problem() {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        let mut h = null_mut();
        assert_eq!(gf_solver_create(null(), 3, null(), &mut h), NULL);
        assert!(h.is_null(), "out_solver untouched on failure");
        assert!(message(null()).contains("contacts"), "{}", message(null()));
        let (_, h) = create(&report_contacts_c(), &gf_options_default());
        let mut c = report_contacts_c();
        c[2].normal = [0.0; 3];
        assert_eq!(gf_solver_set_contacts(h, c.as_ptr(), 3), INVALID);
        assert!(
            message(h).contains("contact 2") && message(h).contains("normal is zero"),
            "{}",
            message(h)
        );
        gf_solver_destroy(h);
    }
}

#[test]
fn status_strings_cover_every_value_and_unknowns() {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        for s in 0..=9u32 {
            let text = CStr::from_ptr(gf_status_string(s)).to_str().unwrap();
            assert!(!text.is_empty() && text != "unknown status", "{s}");
        }
        for s in [10u32, 99, u32::MAX] {
            assert_eq!(CStr::from_ptr(gf_status_string(s)).to_str().unwrap(), "unknown status");
        }
        let v = CStr::from_ptr(gf_version()).to_str().unwrap();
        assert_eq!(v, env!("CARGO_PKG_VERSION"));
        gf_solver_destroy(null_mut());
    }
}

#[test]
fn report_and_object_forces_through_the_c_api() {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        let (_, h) = create(&report_contacts_c(), &gf_options_default());
        let mut r = std::mem::MaybeUninit::<GfReport>::zeroed();
        assert_eq!(gf_solver_report(h, r.as_mut_ptr()), OK);
        assert_eq!(r.assume_init().status, GfStatus::GfNotSolved as u32);
        assert_eq!(gf_solver_set_wrench(h, EX1.as_ptr()), OK);
        assert_eq!(gf_solver_solve(h, null_mut()), OK);
        let mut world = [0.0; 9];
        assert_eq!(gf_solver_object_forces(h, world.as_mut_ptr(), 9), OK);
        // The contact forces balance the weight: their object-frame sum is (0, 0, 1).
        let sum: Vec<f64> = (0..3).map(|k| world[k] + world[3 + k] + world[6 + k]).collect();
        assert!(
            sum[0].abs() < 1e-12 && sum[1].abs() < 1e-12 && (sum[2] - 1.0).abs() < 1e-12,
            "{sum:?}"
        );
        let mut n = 0usize;
        assert_eq!(gf_solver_num_contacts(h, &mut n), OK);
        assert_eq!(n, 3);
        gf_solver_destroy(h);
    }
}

/// The hostile values of the issue in every double a caller passes.
const HOSTILE: [f64; 4] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e308];

/// The documented verdict on one hostile value in one field. Directions (normal, tangent) are
/// normalised, so a finite 1e308 in them is a valid direction; every other double must be
/// finite and at most 1e100 in magnitude; `max_normal_force` may be `+inf`; `step_size` and
/// `tolerance` only need to be finite (and the tolerance positive).
fn verdict(field: &str, x: f64) -> GfStatus {
    let finite_direction = matches!(field, "normal" | "tangent") && x.is_finite();
    let any_finite = matches!(field, "step_size" | "tolerance") && x.is_finite();
    let unlimited = field == "max_normal_force" && x == f64::INFINITY;
    if finite_direction || any_finite || unlimited {
        OK
    } else {
        INVALID
    }
}

#[test]
fn nan_inf_and_1e308_in_every_double_field_get_their_documented_status() {
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        let (_, h) = create(&report_contacts_c(), &gf_options_default());
        let mut checked = 0;
        for &x in &HOSTILE {
            for (field, k) in [("position", 0), ("normal", 1), ("tangent", 2), ("friction", 3)] {
                for component in 0..if k == 3 { 1 } else { 3 } {
                    let mut c = report_contacts_c();
                    match k {
                        0 => c[0].position[component] = x,
                        1 => c[0].normal[component] = x,
                        2 => c[0].tangent[component] = x,
                        _ => c[0].friction = x,
                    }
                    let got = gf_solver_set_contacts(h, c.as_ptr(), 3);
                    assert_eq!(got, verdict(field, x), "{field}[{component}] = {x}: {}", message(h));
                    assert_still_solves(h);
                    checked += 1;
                }
            }
            for component in 0..6 {
                let mut w = EX1;
                w[component] = x;
                assert_eq!(
                    gf_solver_set_wrench(h, w.as_ptr()),
                    INVALID,
                    "wrench[{component}] = {x}"
                );
                assert_still_solves(h);
                checked += 1;
            }
            for field in ["step_size", "tolerance", "min_normal_force", "max_normal_force"] {
                let mut o = gf_options_default();
                match field {
                    "step_size" => o.step_size = x,
                    "tolerance" => o.tolerance = x,
                    "min_normal_force" => o.min_normal_force = x,
                    _ => o.max_normal_force = x,
                }
                let (got, t) = create(&report_contacts_c(), &o);
                assert_eq!(got, verdict(field, x), "{field} = {x}: {}", message(null()));
                gf_solver_destroy(t);
                let limits = |v: f64| {
                    if field == "min_normal_force" {
                        ([v; 3], [f64::INFINITY; 3])
                    } else {
                        ([0.0; 3], [v; 3])
                    }
                };
                if field.ends_with("normal_force") {
                    let (lo, hi) = limits(x);
                    assert_eq!(
                        gf_solver_set_normal_force_limits(h, lo.as_ptr(), hi.as_ptr(), 3),
                        verdict(field, x),
                        "{field} = {x}"
                    );
                    let (lo, hi) = limits(if field == "min_normal_force" {
                        0.0
                    } else {
                        f64::INFINITY
                    });
                    assert_eq!(gf_solver_set_normal_force_limits(h, lo.as_ptr(), hi.as_ptr(), 3), OK);
                    assert_still_solves(h);
                }
                checked += 1;
            }
        }
        gf_solver_destroy(h);
        assert_eq!(checked, 4 * (10 + 6 + 4));
    }
}

/// Where a failure's message goes: the handle's slot, or the thread's (creation, NULL handle).
#[derive(Clone, Copy, Debug)]
enum Slot {
    Handle,
    Thread,
}

type OrderCase = (
    &'static str,
    GfStatus,
    Slot,
    &'static str,
    Box<dyn Fn(*mut GfSolver) -> GfStatus>,
);

/// Calls with two or more mistakes at once: the status and the message name the first mistake in
/// the documented order (the handle, then NULL pointers in argument order, then counts and
/// lengths, then values, then the handle's state).
fn order_cases() -> Vec<OrderCase> {
    let g = report_grasp_matrix;
    let nan3 = [f64::NAN; 3];
    let bad_options = GfOptions {
        friction_model: 7,
        ..gf_options_default()
    };
    // SAFETY: every pointer is NULL or a buffer at least as long as the length passed with it;
    // the handles are the live one of the test or NULL.
    unsafe {
        vec![
            (
                "NULL handle before NULL buffer",
                NULL,
                Slot::Thread,
                "`solver`",
                Box::new(|_| gf_solver_set_wrench(null_mut(), null())),
            ),
            (
                "NULL handle before NULL buffer and length (reader)",
                NULL,
                Slot::Thread,
                "`solver`",
                Box::new(|_| gf_solver_forces(null(), null_mut(), 0)),
            ),
            (
                "NULL handle before a wrong count",
                NULL,
                Slot::Thread,
                "`solver`",
                Box::new(move |_| gf_solver_set_normal_force_limits(null_mut(), nan3.as_ptr(), null(), 7)),
            ),
            (
                "NULL pointers in argument order (limits)",
                NULL,
                Slot::Handle,
                "`min`",
                Box::new(|h| gf_solver_set_normal_force_limits(h, null(), null(), 3)),
            ),
            (
                "NULL buffer before a wrong count (limits)",
                NULL,
                Slot::Handle,
                "`max`",
                Box::new(move |h| gf_solver_set_normal_force_limits(h, nan3.as_ptr(), null(), 2)),
            ),
            (
                "wrong count before NaN values (limits)",
                INVALID,
                Slot::Handle,
                "num_contacts = 2",
                Box::new(move |h| gf_solver_set_normal_force_limits(h, nan3.as_ptr(), nan3.as_ptr(), 2)),
            ),
            (
                "NULL matrix before a wrong count",
                NULL,
                Slot::Handle,
                "`grasp_matrix`",
                Box::new(|h| gf_solver_set_grasp_matrix(h, null(), 2, null())),
            ),
            (
                "NULL friction before a wrong count",
                NULL,
                Slot::Handle,
                "`friction`",
                Box::new(move |h| gf_solver_set_grasp_matrix(h, g().as_ptr(), 2, null())),
            ),
            (
                "NULL contacts before count 0",
                NULL,
                Slot::Handle,
                "`contacts`",
                Box::new(|h| gf_solver_set_contacts(h, null(), 0)),
            ),
            (
                "create: NULL contacts before NULL out_solver, count, options",
                NULL,
                Slot::Thread,
                "`contacts`",
                Box::new(move |_| gf_solver_create(null(), 0, &bad_options, null_mut())),
            ),
            (
                "create: NULL out_solver before count and options",
                NULL,
                Slot::Thread,
                "`out_solver`",
                Box::new(move |_| gf_solver_create(report_contacts_c().as_ptr(), 0, &bad_options, null_mut())),
            ),
            (
                "create: count before options",
                INVALID,
                Slot::Thread,
                "num_contacts = 0",
                Box::new(move |_| gf_solver_create(report_contacts_c().as_ptr(), 0, &bad_options, &mut null_mut())),
            ),
            (
                "create: options before contact values",
                INVALID,
                Slot::Thread,
                "friction_model = 7",
                Box::new(move |_| {
                    let mut c = report_contacts_c();
                    c[0].friction = f64::NAN;
                    gf_solver_create(c.as_ptr(), 3, &bad_options, &mut null_mut())
                }),
            ),
            (
                "create from matrix: NULL friction before NULL out_solver",
                NULL,
                Slot::Thread,
                "`friction`",
                Box::new(move |_| gf_solver_create_from_grasp_matrix(g().as_ptr(), 0, null(), null(), null_mut())),
            ),
            (
                "create from matrix: count before values",
                INVALID,
                Slot::Thread,
                "num_contacts = 300",
                Box::new(move |_| {
                    gf_solver_create_from_grasp_matrix(g().as_ptr(), 300, nan3.as_ptr(), &bad_options, &mut null_mut())
                }),
            ),
            (
                "reader: NULL buffer before length and state",
                NULL,
                Slot::Handle,
                "`out_forces`",
                Box::new(|h| gf_solver_forces(h, null_mut(), 0)),
            ),
            (
                "reader: length before state",
                GfStatus::GfBufferTooSmall,
                Slot::Handle,
                "9 values needed, 8 given",
                Box::new(|h| gf_solver_forces(h, [0.0; 9].as_mut_ptr(), 8)),
            ),
            (
                "object frame reader: length before state",
                GfStatus::GfBufferTooSmall,
                Slot::Handle,
                "9 values needed, 8 given",
                Box::new(|h| gf_solver_object_forces(h, [0.0; 9].as_mut_ptr(), 8)),
            ),
            (
                "grasp_matrix: NULL buffer before length",
                NULL,
                Slot::Handle,
                "`out`",
                Box::new(|h| gf_solver_grasp_matrix(h, null_mut(), 0)),
            ),
            (
                "evaluate: NULL pointers in argument order",
                NULL,
                Slot::Handle,
                "`forces`",
                Box::new(|h| gf_solver_evaluate(h, null(), 8, null_mut())),
            ),
            (
                "evaluate: NULL output before length",
                NULL,
                Slot::Handle,
                "`out_evaluation`",
                Box::new(|h| gf_solver_evaluate(h, [f64::NAN; 9].as_ptr(), 8, null_mut())),
            ),
            (
                "evaluate: length before values",
                INVALID,
                Slot::Handle,
                "len = 8",
                Box::new(|h| {
                    gf_solver_evaluate(
                        h,
                        [f64::NAN; 9].as_ptr(),
                        8,
                        std::mem::MaybeUninit::<GfEvaluation>::zeroed().as_mut_ptr(),
                    )
                }),
            ),
            (
                "limits: values once the count is right",
                INVALID,
                Slot::Handle,
                "NaN",
                Box::new(move |h| gf_solver_set_normal_force_limits(h, nan3.as_ptr(), nan3.as_ptr(), 3)),
            ),
            (
                "report: NULL handle before NULL output",
                NULL,
                Slot::Thread,
                "`solver`",
                Box::new(|_| gf_solver_report(null(), null_mut())),
            ),
            (
                "num_contacts: NULL handle before NULL output",
                NULL,
                Slot::Thread,
                "`solver`",
                Box::new(|_| gf_solver_num_contacts(null(), null_mut())),
            ),
        ]
    }
}

#[test]
fn the_first_mistake_in_the_documented_order_decides_status_and_message() {
    let (s, h) = create(&report_contacts_c(), &gf_options_default());
    assert_eq!(s, OK);
    for (name, want, slot, names, call) in order_cases().into_iter().chain(analysis_order_cases()) {
        // A fresh handle state without a held solution: the state check comes last.
        // SAFETY: the live handle of the test, 6 values.
        assert_eq!(unsafe { gf_solver_set_wrench(h, EX1.as_ptr()) }, OK);
        let got = call(h);
        let msg = match slot {
            Slot::Handle => message(h),
            Slot::Thread => message(null()),
        };
        assert_eq!(got, want, "{name}: {msg}");
        assert!(
            msg.contains(names),
            "{name}: the {slot:?} message {msg:?} does not name {names:?}"
        );
        assert_still_solves(h);
    }
    // SAFETY: the live handle of the test, destroyed once.
    unsafe { gf_solver_destroy(h) };
}

// ---------------------------------------------------------------------------------------------
// Batch functions: gf_solver_solve_sequence and the gf_batch_ family
// ---------------------------------------------------------------------------------------------

/// The pointer arguments of `gf_batch_solve`, in argument order, for the cases that set some NULL.
const BATCH_POINTERS: [&str; 6] = [
    "contacts",
    "offsets",
    "wrenches",
    "out_forces",
    "out_reports",
    "out_statuses",
];

/// NULL for an argument named in `nulls`, `p` otherwise.
fn nullable(nulls: &[&str], name: &str, p: *const u8) -> *const u8 {
    if nulls.contains(&name) { null() } else { p }
}

/// `gf_batch_solve` on two grasps of the report's three contacts (offsets `offsets`, counts and
/// lengths as given, the pointers named in `nulls` NULL), with sentinel-filled outputs large
/// enough for any length given: a call that does not return `GF_OK` must leave them untouched.
fn batch_call(
    b: *mut GfBatch,
    nulls: &[&str],
    num_contacts: usize,
    offsets: &[usize],
    num_grasps: usize,
    wrench: [f64; 6],
    lengths: [usize; 3],
) -> GfStatus {
    let contacts: Vec<GfContact> = report_contacts_c().into_iter().cycle().take(6).collect();
    let wrenches = [EX1, wrench];
    let (mut f, mut r, mut s) = (vec![7.0; 18], vec![GfReport::default(); 2], vec![99u32; 2]);
    let pick = |name: &str, p: *const u8| nullable(nulls, name, p);
    // SAFETY: every pointer is NULL or a buffer at least as long as the length passed with it
    // (18 forces, 2 reports, 2 statuses; the cases' lengths never exceed them); `b` is live or NULL.
    let status = unsafe {
        gf_batch_solve(
            b,
            pick("contacts", contacts.as_ptr().cast()).cast(),
            num_contacts,
            pick("offsets", offsets.as_ptr().cast()).cast(),
            num_grasps,
            pick("wrenches", wrenches.as_ptr().cast()).cast(),
            pick("out_forces", f.as_mut_ptr().cast()).cast_mut().cast(),
            lengths[0],
            pick("out_reports", r.as_mut_ptr().cast()).cast_mut().cast(),
            lengths[1],
            pick("out_statuses", s.as_mut_ptr().cast()).cast_mut().cast(),
            lengths[2],
        )
    };
    if status != OK {
        assert!(f.iter().all(|&x| x == 7.0), "forces written on failure");
        assert!(
            r.iter().all(|x| *x == GfReport::default()),
            "reports written on failure"
        );
        assert!(s.iter().all(|&x| x == 99), "statuses written on failure");
    }
    status
}

/// `gf_solver_solve_sequence` on two wrenches (the second given), pointers named in `nulls` NULL;
/// a failure must leave the outputs untouched.
fn sequence_call(
    h: *mut GfSolver,
    nulls: &[&str],
    num_wrenches: usize,
    wrench: [f64; 6],
    lengths: [usize; 2],
) -> GfStatus {
    let wrenches = [EX1, wrench];
    let (mut f, mut r) = (vec![7.0; 18], vec![GfReport::default(); 2]);
    let pick = |name: &str, p: *const u8| nullable(nulls, name, p);
    // SAFETY: as in `batch_call`: 2 wrenches, 18 forces, 2 reports, lengths never above them.
    let status = unsafe {
        gf_solver_solve_sequence(
            h,
            pick("wrenches", wrenches.as_ptr().cast()).cast(),
            num_wrenches,
            pick("out_forces", f.as_mut_ptr().cast()).cast_mut().cast(),
            lengths[0],
            pick("out_reports", r.as_mut_ptr().cast()).cast_mut().cast(),
            lengths[1],
        )
    };
    if status != OK {
        assert!(f.iter().all(|&x| x == 7.0), "forces written on failure");
        assert!(
            r.iter().all(|x| *x == GfReport::default()),
            "reports written on failure"
        );
    }
    status
}

type BatchCase = (
    &'static str,
    GfStatus,
    Slot,
    &'static str,
    Box<dyn Fn(*mut GfBatch, *mut GfSolver) -> GfStatus>,
);

fn batch_message(b: *const GfBatch) -> String {
    // SAFETY: `b` is NULL or live; the message is a NUL-terminated string the library owns.
    unsafe { CStr::from_ptr(gf_batch_last_error(b)) }
        .to_string_lossy()
        .into_owned()
}

/// Every batch function's mistakes, one or several at once: the first in the documented order
/// (the handle, NULL pointers in argument order, counts and lengths, values) decides the status
/// and the message. `Slot::Handle` is the batch's message for `gf_batch_*`, the solver's for the
/// sequence.
fn batch_cases() -> Vec<BatchCase> {
    let good = [0usize, 3, 6];
    let big = GF_MAX_BATCH_SIZE + 1;
    let nan = [0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0];
    let all_null = &BATCH_POINTERS[..];
    let bad_options = GfOptions {
        friction_model: 7,
        ..gf_options_default()
    };
    let mut v: Vec<BatchCase> = vec![
        (
            "sequence: NULL handle before NULL buffers",
            NULL,
            Slot::Thread,
            "`solver`",
            Box::new(|_, _| sequence_call(null_mut(), &["wrenches", "out_forces", "out_reports"], 2, EX2, [18, 2])),
        ),
        (
            "sequence: NULL wrenches before NULL outputs",
            NULL,
            Slot::Handle,
            "`wrenches`",
            Box::new(|_, h| sequence_call(h, &["wrenches", "out_reports"], 2, EX2, [18, 2])),
        ),
        (
            "sequence: NULL out_forces",
            NULL,
            Slot::Handle,
            "`out_forces`",
            Box::new(|_, h| sequence_call(h, &["out_forces"], 2, EX2, [18, 2])),
        ),
        (
            "sequence: NULL out_reports before a count",
            NULL,
            Slot::Handle,
            "`out_reports`",
            Box::new(move |_, h| sequence_call(h, &["out_reports"], big, EX2, [18, 2])),
        ),
        (
            "sequence: count before lengths",
            INVALID,
            Slot::Handle,
            "num_wrenches = 4294967296",
            Box::new(move |_, h| sequence_call(h, &[], big, EX2, [0, 0])),
        ),
        (
            "sequence: forces length before reports length",
            GfStatus::GfBufferTooSmall,
            Slot::Handle,
            "18 values needed, 17 given",
            Box::new(|_, h| sequence_call(h, &[], 2, EX2, [17, 1])),
        ),
        (
            "sequence: reports length",
            GfStatus::GfBufferTooSmall,
            Slot::Handle,
            "2 values needed, 1 given",
            Box::new(|_, h| sequence_call(h, &[], 2, EX2, [18, 1])),
        ),
        (
            "sequence: lengths before wrench values",
            GfStatus::GfBufferTooSmall,
            Slot::Handle,
            "17 given",
            Box::new(move |_, h| sequence_call(h, &[], 2, nan, [17, 2])),
        ),
        (
            "sequence: wrench values",
            INVALID,
            Slot::Handle,
            "wrench 1 contains NaN",
            Box::new(move |_, h| sequence_call(h, &[], 2, nan, [18, 2])),
        ),
        (
            "sequence: a failed wrench is an outcome",
            OK,
            Slot::Handle,
            "wrench 1: infeasible",
            Box::new(|_, h| {
                // SAFETY: the live solver, 3 limits each.
                unsafe { gf_solver_set_normal_force_limits(h, [0.0; 3].as_ptr(), [10.0; 3].as_ptr(), 3) };
                let s = sequence_call(h, &[], 2, [1e3, 0.0, 0.0, 0.0, 0.0, 0.0], [18, 2]);
                // SAFETY: as above.
                unsafe { gf_solver_set_normal_force_limits(h, [0.0; 3].as_ptr(), [f64::INFINITY; 3].as_ptr(), 3) };
                s
            }),
        ),
        // SAFETY (this and the next three): NULL or writable outputs, readable options.
        (
            "create: NULL out_batch before count and options",
            NULL,
            Slot::Thread,
            "`out_batch`",
            Box::new(move |_, _| unsafe { gf_batch_create(GF_MAX_THREADS + 1, &bad_options, null_mut()) }),
        ),
        (
            "create: thread count before options",
            INVALID,
            Slot::Thread,
            "num_threads = 257",
            Box::new(move |_, _| unsafe { gf_batch_create(GF_MAX_THREADS + 1, &bad_options, &mut null_mut()) }),
        ),
        (
            "create: options",
            INVALID,
            Slot::Thread,
            "friction_model = 7",
            Box::new(move |_, _| unsafe { gf_batch_create(1, &bad_options, &mut null_mut()) }),
        ),
        (
            "num_threads: NULL handle before NULL output",
            NULL,
            Slot::Thread,
            "`batch`",
            Box::new(|_, _| unsafe { gf_batch_num_threads(null(), null_mut()) }),
        ),
        (
            "num_threads: NULL output",
            NULL,
            Slot::Handle,
            "`out_num_threads`",
            Box::new(|b, _| unsafe { gf_batch_num_threads(b, null_mut()) }),
        ),
        (
            "solve: NULL handle before NULL buffers",
            NULL,
            Slot::Thread,
            "`batch`",
            Box::new(move |_, _| batch_call(null_mut(), all_null, 6, &good, 2, EX2, [18, 2, 2])),
        ),
        (
            "solve: NULL out_statuses before a count",
            NULL,
            Slot::Handle,
            "`out_statuses`",
            Box::new(move |b, _| batch_call(b, &["out_statuses"], 6, &good, big, EX2, [18, 2, 2])),
        ),
        (
            "solve: grasp count before contact count and lengths",
            INVALID,
            Slot::Handle,
            "num_grasps = 4294967296",
            Box::new(move |b, _| batch_call(b, &[], 600, &good, big, EX2, [0, 0, 0])),
        ),
        (
            "solve: contact count before lengths",
            INVALID,
            Slot::Handle,
            "num_contacts = 600",
            Box::new(move |b, _| batch_call(b, &[], 600, &good, 2, EX2, [0, 0, 0])),
        ),
        (
            "solve: forces length first",
            GfStatus::GfBufferTooSmall,
            Slot::Handle,
            "18 values needed, 17 given",
            Box::new(move |b, _| batch_call(b, &[], 6, &good, 2, EX2, [17, 1, 1])),
        ),
        (
            "solve: reports length before statuses length",
            GfStatus::GfBufferTooSmall,
            Slot::Handle,
            "2 values needed, 1 given",
            Box::new(move |b, _| batch_call(b, &[], 6, &good, 2, EX2, [18, 1, 1])),
        ),
        (
            "solve: statuses length before offsets",
            GfStatus::GfBufferTooSmall,
            Slot::Handle,
            "1 given",
            Box::new(|b, _| batch_call(b, &[], 6, &[1, 3, 6], 2, EX2, [18, 2, 1])),
        ),
        (
            "solve: offsets not from 0",
            INVALID,
            Slot::Handle,
            "offsets[0] = 1",
            Box::new(|b, _| batch_call(b, &[], 6, &[1, 3, 6], 2, EX2, [18, 2, 2])),
        ),
        (
            "solve: an empty grasp",
            INVALID,
            Slot::Handle,
            "grasp 1 must have 1..=256",
            Box::new(|b, _| batch_call(b, &[], 6, &[0, 3, 3], 2, EX2, [18, 2, 2])),
        ),
        (
            "solve: offsets not ending at num_contacts",
            INVALID,
            Slot::Handle,
            "offsets[2] = 5",
            Box::new(|b, _| batch_call(b, &[], 6, &[0, 3, 5], 2, EX2, [18, 2, 2])),
        ),
        (
            "solve: a refused grasp is an outcome",
            OK,
            Slot::Handle,
            "grasp 1: invalid argument: wrench contains NaN",
            Box::new(move |b, _| batch_call(b, &[], 6, &good, 2, nan, [18, 2, 2])),
        ),
    ];
    // Each pointer NULL alone, and with every later one NULL too: the first NULL one is named.
    for (k, name) in BATCH_POINTERS.iter().enumerate() {
        v.push((
            name,
            NULL,
            Slot::Handle,
            name,
            Box::new(move |b, _| batch_call(b, &BATCH_POINTERS[k..], 6, &good, 2, EX2, [18, 2, 2])),
        ));
    }
    v
}

#[test]
fn batch_functions_check_in_the_documented_order_and_write_nothing_on_failure() {
    let (s, h) = create(&report_contacts_c(), &gf_options_default());
    assert_eq!(s, OK);
    let mut b = null_mut();
    // SAFETY: valid options, writable output; the handles are live until destroyed below.
    unsafe {
        assert_eq!(gf_batch_create(2, null(), &mut b), OK);
        let mut threads = 0usize;
        assert_eq!(gf_batch_num_threads(b, &mut threads), OK);
        assert_eq!(threads, 2);
    }
    let cases = batch_cases();
    for (name, want, slot, names, call) in &cases {
        // SAFETY: the live solver, 6 values.
        assert_eq!(unsafe { gf_solver_set_wrench(h, EX1.as_ptr()) }, OK);
        let got = call(b, h);
        let msg = match slot {
            Slot::Thread => message(null()),
            Slot::Handle if name.starts_with("sequence") => message(h),
            Slot::Handle => batch_message(b),
        };
        assert_eq!(got, *want, "{name}: {msg}");
        assert!(
            msg.contains(names),
            "{name}: the {slot:?} message {msg:?} does not name {names:?}"
        );
        assert_still_solves(h);
        assert_eq!(
            batch_call(b, &[], 6, &[0, 3, 6], 2, EX2, [18, 2, 2]),
            OK,
            "{name}: the batch still solves"
        );
    }
    println!("{} batch cases", cases.len());
    // SAFETY: live handles, destroyed once; NULL is a no-op.
    unsafe {
        gf_batch_destroy(b);
        gf_batch_destroy(null_mut());
    }
}

// ---- Grasp analysis: force closure, max_wrench, min_friction ----

/// The analysis calls' bad inputs (and one valid call of each), in the checking order.
fn analysis_cases() -> Vec<Case> {
    const BUFFER: GfStatus = GfStatus::GfBufferTooSmall;
    let max_wrench = |d: [f64; 6]| -> Box<dyn Fn(*mut GfSolver) -> GfStatus> {
        // SAFETY: the live handle of the test, 6 values, a writable double.
        Box::new(move |h| unsafe { gf_solver_max_wrench(h, d.as_ptr(), &mut 0.0) })
    };
    // SAFETY: the handles are live or NULL as each case says, and every buffer holds the length passed with it.
    unsafe {
        let mut v: Vec<Case> = vec![
            (
                "force_closure: NULL handle",
                NULL,
                Box::new(|_| gf_solver_force_closure(null_mut(), &mut 0, null_mut(), 0)),
            ),
            (
                "force_closure: NULL out_closure",
                NULL,
                Box::new(|h| gf_solver_force_closure(h, null_mut(), null_mut(), 0)),
            ),
            (
                "force_closure: wrench buffer of 5",
                BUFFER,
                Box::new(|h| gf_solver_force_closure(h, &mut 0, [0.0; 6].as_mut_ptr(), 5)),
            ),
            (
                "force_closure: no wrench buffer, length unread",
                OK,
                Box::new(|h| gf_solver_force_closure(h, &mut 0, null_mut(), 0)),
            ),
            (
                "force_closure: wrench buffer of 6",
                OK,
                Box::new(|h| gf_solver_force_closure(h, &mut 0, [0.0; 6].as_mut_ptr(), 6)),
            ),
            (
                "max_wrench: NULL handle",
                NULL,
                Box::new(|_| gf_solver_max_wrench(null_mut(), EX1.as_ptr(), &mut 0.0)),
            ),
            (
                "max_wrench: NULL direction",
                NULL,
                Box::new(|h| gf_solver_max_wrench(h, null(), &mut 0.0)),
            ),
            (
                "max_wrench: NULL out_scale",
                NULL,
                Box::new(|h| gf_solver_max_wrench(h, EX1.as_ptr(), null_mut())),
            ),
            ("max_wrench: zero direction", INVALID, max_wrench([0.0; 6])),
            ("max_wrench: valid", OK, max_wrench(EX2)),
            (
                "min_friction: NULL handle",
                NULL,
                Box::new(|_| gf_solver_min_friction(null_mut(), &mut 0.0)),
            ),
            (
                "min_friction: NULL out_scale",
                NULL,
                Box::new(|h| gf_solver_min_friction(h, null_mut())),
            ),
            (
                "min_friction: valid",
                OK,
                Box::new(|h| gf_solver_min_friction(h, &mut 0.0)),
            ),
        ];
        for (k, x) in HOSTILE.into_iter().enumerate() {
            let mut d = [0.0; 6];
            d[k + 1] = x;
            v.push(("max_wrench: hostile direction", INVALID, max_wrench(d)));
        }
        let epsilon = |norm: u32, t: f64| -> Box<dyn Fn(*mut GfSolver) -> GfStatus> {
            Box::new(move |h| gf_solver_epsilon_quality(h, norm, t, &mut 0.0, &mut 0.0))
        };
        v.extend::<Vec<Case>>(vec![
            (
                "epsilon: NULL handle",
                NULL,
                Box::new(|_| gf_solver_epsilon_quality(null_mut(), 0, 1.0, &mut 0.0, &mut 0.0)),
            ),
            (
                "epsilon: NULL out_lower",
                NULL,
                Box::new(|h| gf_solver_epsilon_quality(h, 0, 1.0, null_mut(), &mut 0.0)),
            ),
            (
                "epsilon: NULL out_upper",
                NULL,
                Box::new(|h| gf_solver_epsilon_quality(h, 0, 1.0, &mut 0.0, null_mut())),
            ),
            ("epsilon: unknown norm 2", INVALID, epsilon(2, 1.0)),
            ("epsilon: unknown norm u32::MAX", INVALID, epsilon(u32::MAX, 1.0)),
            ("epsilon: torque_scale 0", INVALID, epsilon(0, 0.0)),
            ("epsilon: torque_scale -1", INVALID, epsilon(1, -1.0)),
            ("epsilon: L1 valid", OK, epsilon(0, 2.0)),
            ("epsilon: Linf valid", OK, epsilon(1, 0.5)),
        ]);
        for x in HOSTILE {
            v.push(("epsilon: hostile torque_scale", INVALID, epsilon(0, x)));
        }
        v
    }
}

/// Two mistakes at once in the analysis calls: the first in the documented order decides.
fn analysis_order_cases() -> Vec<OrderCase> {
    // SAFETY: every pointer is NULL or a buffer at least as long as the length passed with it;
    // the handles are the live one of the test or NULL.
    unsafe {
        vec![
            (
                "force_closure: NULL out_closure before a short wrench buffer",
                NULL,
                Slot::Handle,
                "`out_closure`",
                Box::new(|h| gf_solver_force_closure(h, null_mut(), [0.0; 6].as_mut_ptr(), 1)),
            ),
            (
                "max_wrench: NULL direction before NULL out_scale",
                NULL,
                Slot::Handle,
                "`direction`",
                Box::new(|h| gf_solver_max_wrench(h, null(), null_mut())),
            ),
            (
                "max_wrench: NULL out_scale before a NaN direction",
                NULL,
                Slot::Handle,
                "`out_scale`",
                Box::new(|h| gf_solver_max_wrench(h, [f64::NAN; 6].as_ptr(), null_mut())),
            ),
            (
                "epsilon: NULL out_upper before an unknown norm",
                NULL,
                Slot::Handle,
                "`out_upper`",
                Box::new(|h| gf_solver_epsilon_quality(h, 9, 1.0, &mut 0.0, null_mut())),
            ),
            (
                "epsilon: unknown norm before a NaN torque_scale",
                INVALID,
                Slot::Handle,
                "norm",
                Box::new(|h| gf_solver_epsilon_quality(h, 9, f64::NAN, &mut 0.0, &mut 0.0)),
            ),
            (
                "min_friction: NULL handle before NULL output",
                NULL,
                Slot::Thread,
                "`solver`",
                Box::new(|_| gf_solver_min_friction(null_mut(), null_mut())),
            ),
        ]
    }
}

#[test]
fn analysis_results_through_the_c_api() {
    // SAFETY: the live handle of the test and buffers of the lengths passed.
    unsafe {
        // Two point fingers: open, with the moment about their axis as the certificate.
        let c = [
            GfContact {
                position: [1.0, 0.0, 0.0],
                normal: [-1.0, 0.0, 0.0],
                tangent: [0.0; 3],
                friction: 0.5,
            },
            GfContact {
                position: [-1.0, 0.0, 0.0],
                normal: [1.0, 0.0, 0.0],
                tangent: [0.0; 3],
                friction: 0.5,
            },
        ];
        let (s, h) = create(&c, &gf_options_default());
        assert_eq!(s, OK);
        let (mut closed, mut w) = (7u32, [0.0; 6]);
        assert_eq!(gf_solver_force_closure(h, &mut closed, w.as_mut_ptr(), 6), OK);
        assert_eq!(closed, 0);
        assert!((w[3].abs() - 1.0).abs() < 1e-12, "{w:?}");
        let mut k = 0.0;
        assert_eq!(gf_solver_min_friction(h, &mut k), OK);
        assert_eq!(k, f64::INFINITY);
        // Limits: pushing along -x with fmax = 2 on each finger.
        assert_eq!(
            gf_solver_set_normal_force_limits(h, [0.0; 2].as_ptr(), [2.0; 2].as_ptr(), 2),
            OK
        );
        let mut scale = 0.0;
        assert_eq!(
            gf_solver_max_wrench(h, [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0].as_ptr(), &mut scale),
            OK
        );
        // The finger at +x pushes along -x up to 2; the other one adds friction only if loaded.
        assert!((scale - 2.0).abs() < 1e-12, "{scale}");
        // Finger 1 must push with at least 1, finger 2 at most 0.5: the x forces cannot balance.
        assert_eq!(
            gf_solver_set_normal_force_limits(h, [1.0, 0.0].as_ptr(), [2.0, 0.5].as_ptr(), 2),
            OK
        );
        let mut untouched = 5.0;
        assert_eq!(
            gf_solver_max_wrench(h, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0].as_ptr(), &mut untouched),
            GfStatus::GfInfeasible
        );
        assert_eq!(untouched, 5.0);
        gf_solver_destroy(h);
    }
}
