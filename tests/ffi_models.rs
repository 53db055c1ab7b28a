//! Contact models through the C ABI: the constructors with models, `gf_solver_num_forces`, the
//! lengths that follow the components, and every bad model argument (unknown kind, bad torsion,
//! NULL models, lengths) with its status and message, in the documented check order.

mod common;
use common::*;
use graspforce::ffi::*;
use graspforce::{ContactModel, Settings, Solver};
use std::ffi::CStr;
use std::ptr::{null, null_mut};

const OK: GfStatus = GfStatus::GfOk;
const INVALID: GfStatus = GfStatus::GfInvalidArgument;
const NULL: GfStatus = GfStatus::GfNullPointer;

fn contacts_c() -> Vec<GfContact> {
    report_contacts().iter().map(GfContact::from).collect()
}

fn model(kind: u32, torsion: f64) -> GfContactModel {
    GfContactModel { kind, torsion }
}

fn thread_message() -> String {
    // SAFETY: NULL asks for the thread's message, a NUL-terminated string the library owns.
    unsafe { CStr::from_ptr(gf_solver_last_error(null())) }
        .to_string_lossy()
        .into_owned()
}

fn create(
    contacts: *const GfContact,
    models: *const GfContactModel,
    n: usize,
    options: *const GfOptions,
) -> (GfStatus, *mut GfSolver) {
    let mut h = null_mut();
    // SAFETY: the pointers are NULL or hold `n` values, as each case says.
    let s = unsafe { gf_solver_create_with_models(contacts, models, n, options, &mut h) };
    (s, h)
}

/// The paper's grasp with a soft, a frictionless and a hard contact solves as the Rust API does,
/// with `num_forces` = 4 + 1 + 3 values everywhere a length follows the components.
#[test]
fn mixed_grasp_through_the_c_abi_equals_the_rust_api() {
    let contacts = contacts_c();
    let models = [model(1, 0.05), model(2, 0.0), model(0, 0.0)];
    let options = gf_options_default();
    let (s, h) = create(contacts.as_ptr(), models.as_ptr(), 3, &options);
    assert_eq!(s, OK, "{}", thread_message());
    let rust_models = [
        ContactModel::Soft { torsion: 0.05 },
        ContactModel::Frictionless,
        ContactModel::Hard,
    ];
    let mut rust = Solver::with_models(&report_contacts(), &rust_models, &Settings::default()).unwrap();
    let wrench = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0];
    rust.set_wrench(&wrench).unwrap();
    let want = rust.solve();
    // SAFETY: `h` is live; every buffer holds the length passed with it.
    unsafe {
        let mut nf = 0;
        assert_eq!(gf_solver_num_forces(h, &mut nf), OK);
        assert_eq!(nf, 8);
        assert_eq!(gf_solver_set_wrench(h, wrench.as_ptr()), OK);
        let mut r = std::mem::MaybeUninit::<GfReport>::zeroed();
        assert_eq!(gf_solver_solve(h, r.as_mut_ptr()), OK);
        assert_eq!(r.assume_init().force_norm, want.force_norm);
        let mut f = [f64::NAN; 8];
        assert_eq!(gf_solver_forces(h, f.as_mut_ptr(), 7), GfStatus::GfBufferTooSmall);
        assert!(f.iter().all(|x| x.is_nan()), "nothing written on failure");
        assert_eq!(gf_solver_forces(h, f.as_mut_ptr(), 8), OK);
        assert_eq!(&f[..], rust.forces().unwrap());
        let mut g = vec![0.0; 48];
        assert_eq!(
            gf_solver_grasp_matrix(h, g.as_mut_ptr(), 47),
            GfStatus::GfBufferTooSmall
        );
        assert_eq!(gf_solver_grasp_matrix(h, g.as_mut_ptr(), 48), OK);
        assert_eq!(&g[..], rust.grasp_matrix());
        // The soft contact's torsion column is [0; n].
        assert_eq!(&g[18..21], &[0.0; 3]);
        let mut o = [0.0; 9];
        assert_eq!(gf_solver_object_forces(h, o.as_mut_ptr(), 9), OK);
        let mut e = std::mem::MaybeUninit::<GfEvaluation>::zeroed();
        assert_eq!(gf_solver_evaluate(h, f.as_ptr(), 8, e.as_mut_ptr()), OK);
        assert!(e.assume_init().equilibrium_residual < 1e-12);
        // The raw-matrix constructor with the same models and this matrix: the same forces.
        let mu = [0.3; 3];
        let mut h2 = null_mut();
        let s = gf_solver_create_from_grasp_matrix_with_models(
            g.as_ptr(),
            mu.as_ptr(),
            models.as_ptr(),
            3,
            &options,
            &mut h2,
        );
        assert_eq!(s, OK, "{}", thread_message());
        assert_eq!(gf_solver_set_wrench(h2, wrench.as_ptr()), OK);
        assert_eq!(gf_solver_solve(h2, null_mut()), OK);
        let mut f2 = [0.0; 8];
        assert_eq!(gf_solver_forces(h2, f2.as_mut_ptr(), 8), OK);
        assert!(max_abs_diff(&f, &f2) < 1e-12, "{f:?} vs {f2:?}");
        // set_grasp_matrix reads 6 x num_forces values.
        assert_eq!(gf_solver_set_grasp_matrix(h2, g.as_ptr(), 3, mu.as_ptr()), OK);
        gf_solver_destroy(h2);
        gf_solver_destroy(h);
    }
}

/// Each bad model argument, alone and after an earlier mistake: the documented order (NULL
/// pointers in argument order, then counts, then values) decides status and message, and no
/// handle is written.
#[test]
fn bad_model_arguments_get_their_status_and_message() {
    let contacts = contacts_c();
    let good = [model(0, 0.0), model(1, 0.02), model(2, 0.0)];
    let options = gf_options_default();
    type Case = (
        &'static str,
        Vec<GfContactModel>,
        bool,
        usize,
        *const GfOptions,
        GfStatus,
        &'static str,
    );
    let cases: Vec<Case> = vec![
        ("NULL models", vec![], true, 3, &options, NULL, "models"),
        (
            "NULL models before the count",
            vec![],
            true,
            0,
            &options,
            NULL,
            "models",
        ),
        ("count 0", good.to_vec(), false, 0, &options, INVALID, "num_contacts"),
        (
            "unknown kind",
            vec![good[0], model(3, 0.0), good[2]],
            false,
            3,
            &options,
            INVALID,
            "contact 1: contact model kind 3",
        ),
        (
            "huge kind",
            vec![good[0], good[1], model(u32::MAX, 0.0)],
            false,
            3,
            &options,
            INVALID,
            "contact 2: contact model kind 4294967295",
        ),
        (
            "zero torsion",
            vec![good[0], model(1, 0.0), good[2]],
            false,
            3,
            &options,
            INVALID,
            "contact 1: soft contact torsion 0",
        ),
        (
            "negative torsion",
            vec![model(1, -1.0), good[1], good[2]],
            false,
            3,
            &options,
            INVALID,
            "contact 0: soft contact torsion -1",
        ),
        (
            "NaN torsion",
            vec![good[0], model(1, f64::NAN), good[2]],
            false,
            3,
            &options,
            INVALID,
            "contact 1: soft contact torsion NaN",
        ),
        (
            "infinite torsion",
            vec![good[0], model(1, f64::INFINITY), good[2]],
            false,
            3,
            &options,
            INVALID,
            "torsion inf",
        ),
        (
            "unknown kind before bad options",
            vec![model(9, 0.0); 3],
            false,
            3,
            &{
                let mut o = gf_options_default();
                o.pyramid_faces = 1;
                o
            },
            INVALID,
            "pyramid_faces",
        ),
    ];
    for (name, models, null_models, n, opts, status, needle) in cases {
        let models_ptr = if null_models { null() } else { models.as_ptr() };
        let (s, h) = create(contacts.as_ptr(), models_ptr, n, opts);
        let m = thread_message();
        assert_eq!(s, status, "{name}: {m}");
        assert!(h.is_null(), "{name}: no handle on failure");
        assert!(m.contains(needle), "{name}: {m:?} should contain {needle:?}");
    }
    // A torsion is ignored for the other kinds; a frictionless contact's friction is not checked.
    let mut c = contacts.clone();
    c[2].friction = f64::NAN;
    let models = [model(0, f64::NAN), model(1, 0.01), model(2, -5.0)];
    let (s, h) = create(c.as_ptr(), models.as_ptr(), 3, &options);
    assert_eq!(s, OK, "{}", thread_message());
    // SAFETY: a live handle.
    unsafe { gf_solver_destroy(h) };
}

/// The raw-matrix constructor with models checks NULLs in argument order before it reads a
/// model, and reads the matrix only after every model is valid.
#[test]
fn raw_matrix_with_models_checks_in_order() {
    let g = report_grasp_matrix();
    let mu = [0.3; 3];
    let models = [model(0, 0.0); 3];
    let unknown = [model(7, 0.0); 3];
    let options = gf_options_default();
    let cases: [(*const f64, *const f64, *const GfContactModel, usize, GfStatus, &str); 5] = [
        (null(), mu.as_ptr(), null(), 3, NULL, "grasp_matrix"),
        (g.as_ptr(), null(), null(), 3, NULL, "friction"),
        (g.as_ptr(), mu.as_ptr(), null(), 3, NULL, "models"),
        (g.as_ptr(), mu.as_ptr(), models.as_ptr(), 300, INVALID, "num_contacts"),
        // An unknown kind is refused before the matrix, whose length the kinds give, is read.
        (
            g.as_ptr(),
            mu.as_ptr(),
            unknown.as_ptr(),
            3,
            INVALID,
            "contact 0: contact model kind 7",
        ),
    ];
    for (gp, mp, models, n, status, needle) in cases {
        let mut h = null_mut();
        // SAFETY: the pointers are NULL or hold the values the count implies.
        let s = unsafe { gf_solver_create_from_grasp_matrix_with_models(gp, mp, models, n, &options, &mut h) };
        let m = thread_message();
        assert_eq!(s, status, "{m}");
        assert!(h.is_null() && m.contains(needle), "{m:?} should contain {needle:?}");
    }
    let (mut nf, h) = (0usize, null::<GfSolver>());
    // SAFETY: a NULL handle is refused before anything is written.
    assert_eq!(unsafe { gf_solver_num_forces(h, &mut nf) }, GfStatus::GfNullPointer);
    assert_eq!(nf, 0);
}

/// The grasp analyses of a mixed grasp (two opposed soft fingers and a frictionless palm
/// contact) through the C ABI: the Rust API's answers, bit for bit, for every friction model.
#[test]
fn analyses_of_a_mixed_grasp_through_the_c_abi_equal_the_rust_api() {
    let rust_contacts = [
        contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.6),
        contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.6),
        contact([0.0, 0.0, -0.5], [0.0, 0.0, 1.0], [0.0; 3], 0.6),
    ];
    let rust_models = [
        ContactModel::Soft { torsion: 0.05 },
        ContactModel::Soft { torsion: 0.05 },
        ContactModel::Frictionless,
    ];
    let contacts: Vec<GfContact> = rust_contacts.iter().map(GfContact::from).collect();
    let models = [model(1, 0.05), model(1, 0.05), model(2, 0.0)];
    for (friction_model, faces) in [
        (graspforce::FrictionModel::OuterPyramid, 8),
        (graspforce::FrictionModel::InnerPyramid, 4),
        (graspforce::FrictionModel::ExactCone, 8),
    ] {
        let options = GfOptions {
            friction_model: friction_model as u32,
            pyramid_faces: faces,
            ..gf_options_default()
        };
        let settings = Settings {
            friction_model,
            pyramid_faces: faces,
            ..Settings::default()
        };
        let mut rust = Solver::with_models(&rust_contacts, &rust_models, &settings).unwrap();
        let (s, h) = create(contacts.as_ptr(), models.as_ptr(), 3, &options);
        assert_eq!(s, OK, "{}", thread_message());
        let direction = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0];
        let (mut closed, mut w, mut k, mut m, mut lo, mut hi) = (9u32, [0.0; 6], 0.0, 0.0, 0.0, 0.0);
        // SAFETY: live handle, outputs writable, `w` holds 6 values.
        unsafe {
            assert_eq!(gf_solver_force_closure(h, &mut closed, w.as_mut_ptr(), 6), OK);
            assert_eq!(gf_solver_min_friction(h, &mut k), OK);
            assert_eq!(gf_solver_max_wrench(h, direction.as_ptr(), &mut m), OK);
            assert_eq!(gf_solver_epsilon_quality(h, 0, 0.5, &mut lo, &mut hi), OK);
            gf_solver_destroy(h);
        }
        let c = rust.force_closure().unwrap();
        assert_eq!((closed == 1, w), (c.closed, c.wrench), "{friction_model:?}");
        assert!(c.closed, "two soft fingers and a palm hold any wrench");
        assert_eq!(k.to_bits(), rust.min_friction().unwrap().to_bits());
        assert_eq!(m.to_bits(), rust.max_wrench(&direction).unwrap().to_bits());
        let (l, u) = rust.epsilon_quality(graspforce::QualityNorm::L1, 0.5).unwrap();
        assert_eq!((lo.to_bits(), hi.to_bits()), (l.to_bits(), u.to_bits()));
    }
}
