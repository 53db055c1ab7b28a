//! The bad-input matrix through the Rust API: each case is refused with its error and a message
//! naming the problem, and the solver still solves correctly afterwards.

mod common;
use common::*;
use graspforce::{Contact, Error, FrictionModel, Method, Settings, Solver, Status};

type Case = (
    &'static str,
    &'static str,
    Box<dyn Fn(&mut Solver) -> Result<(), Error>>,
);

fn contact_case(name: &'static str, needle: &'static str, edit: fn(&mut Contact)) -> Case {
    (
        name,
        needle,
        Box::new(move |s| {
            let mut c = report_contacts();
            edit(&mut c[1]);
            s.set_contacts(&c)
        }),
    )
}

fn settings_case(name: &'static str, needle: &'static str, edit: fn(&mut Settings)) -> Case {
    (
        name,
        needle,
        Box::new(move |_| {
            let mut settings = Settings::default();
            edit(&mut settings);
            Solver::new(&report_contacts(), &settings).map(|_| ())
        }),
    )
}

fn wrench_case(name: &'static str, value: f64) -> Case {
    (
        name,
        "wrench",
        Box::new(move |s| {
            let mut w = EX1;
            w[3] = value;
            s.set_wrench(&w)
        }),
    )
}

fn cases() -> Vec<Case> {
    vec![
        contact_case("zero normal", "normal is zero", |c| c.normal = [0.0; 3]),
        contact_case("NaN normal", "finite", |c| c.normal[1] = f64::NAN),
        contact_case("inf normal", "finite", |c| c.normal[0] = f64::INFINITY),
        contact_case("tangent parallel", "parallel", |c| c.tangent = [3.0, 0.0, 0.0]),
        contact_case("NaN tangent", "finite", |c| c.tangent[2] = f64::NAN),
        contact_case("-inf tangent", "finite", |c| c.tangent[0] = f64::NEG_INFINITY),
        contact_case("NaN position", "position", |c| c.position[0] = f64::NAN),
        contact_case("inf position", "position", |c| c.position[2] = f64::INFINITY),
        contact_case("1e308 position", "position", |c| c.position[1] = 1e308),
        contact_case("mu = 0", "friction", |c| c.friction = 0.0),
        contact_case("mu < 0", "friction", |c| c.friction = -0.3),
        contact_case("mu NaN", "friction", |c| c.friction = f64::NAN),
        contact_case("mu inf", "friction", |c| c.friction = f64::INFINITY),
        (
            "2 contacts for 3",
            "contacts",
            Box::new(|s| s.set_contacts(&report_contacts()[..2])),
        ),
        ("0 contacts", "contacts", Box::new(|s| s.set_contacts(&[]))),
        (
            "no contacts at creation",
            "num_contacts",
            Box::new(|_| Solver::new(&[], &Settings::default()).map(|_| ())),
        ),
        (
            "257 contacts",
            "num_contacts",
            Box::new(|_| Solver::new(&vec![report_contacts()[0]; 257], &Settings::default()).map(|_| ())),
        ),
        wrench_case("NaN wrench", f64::NAN),
        wrench_case("inf wrench", f64::INFINITY),
        wrench_case("-inf wrench", f64::NEG_INFINITY),
        wrench_case("1e308 wrench", 1e308),
        settings_case("m = 2", "pyramid_faces", |s| s.pyramid_faces = 2),
        settings_case("m = 0", "pyramid_faces", |s| s.pyramid_faces = 0),
        settings_case("m huge", "pyramid_faces", |s| s.pyramid_faces = u32::MAX),
        settings_case("step NaN", "step_size", |s| s.step_size = f64::NAN),
        settings_case("step inf", "step_size", |s| s.step_size = f64::INFINITY),
        settings_case("tolerance 0", "tolerance", |s| s.tolerance = 0.0),
        settings_case("tolerance < 0", "tolerance", |s| s.tolerance = -1e-4),
        settings_case("tolerance NaN", "tolerance", |s| s.tolerance = f64::NAN),
        settings_case("0 iterations", "max_iterations", |s| s.max_iterations = 0),
        settings_case("fmin < 0", "min_normal_force", |s| s.min_normal_force = -1.0),
        settings_case("fmin NaN", "min_normal_force", |s| s.min_normal_force = f64::NAN),
        settings_case("fmin inf", "min_normal_force", |s| s.min_normal_force = f64::INFINITY),
        settings_case("fmin > fmax", "max_normal_force", |s| {
            s.min_normal_force = 2.0;
            s.max_normal_force = 1.0
        }),
        settings_case("fmax < 0", "max_normal_force", |s| s.max_normal_force = -1.0),
        settings_case("fmax NaN", "max_normal_force", |s| s.max_normal_force = f64::NAN),
        settings_case("cone with dual gradient", "exact cone", |s| {
            s.friction_model = FrictionModel::ExactCone;
            s.method = Method::DualGradient
        }),
        (
            "limits: fmin > fmax",
            "max_normal_force",
            Box::new(|s| s.set_normal_force_limits(&[2.0; 3], &[1.0; 3])),
        ),
        (
            "limits: wrong count",
            "contacts",
            Box::new(|s| s.set_normal_force_limits(&[0.0; 2], &[1.0; 2])),
        ),
        (
            "limits: NaN max",
            "max_normal_force",
            Box::new(|s| s.set_normal_force_limits(&[0.0; 3], &[f64::NAN; 3])),
        ),
        (
            "grasp matrix: short",
            "grasp matrix",
            Box::new(|s| s.set_grasp_matrix(&[0.0; 53], &[0.3; 3])),
        ),
        (
            "grasp matrix: NaN",
            "grasp matrix",
            Box::new(|s| {
                let mut g = report_grasp_matrix();
                g[10] = f64::NAN;
                s.set_grasp_matrix(&g, &[0.3; 3])
            }),
        ),
        (
            "grasp matrix: mu 0",
            "friction",
            Box::new(|s| s.set_grasp_matrix(&report_grasp_matrix(), &[0.3, 0.3, 0.0])),
        ),
        (
            "evaluate: wrong length",
            "force values",
            Box::new(|s| s.evaluate(&[0.0; 8]).map(|_| ())),
        ),
        (
            "object forces: short buffer",
            "buffer too small",
            Box::new(|s| {
                s.solve();
                s.object_forces(&mut [0.0; 8]).map(|_| ())
            }),
        ),
        (
            "forces before solving",
            "solve first",
            Box::new(|s| s.forces().map(|_| ())),
        ),
    ]
}

#[test]
fn every_bad_input_is_refused_and_the_solver_stays_usable() {
    let cases = cases();
    assert!(cases.len() >= 40, "{} cases", cases.len());
    let mut s = Solver::new(&report_contacts(), &Settings::default()).unwrap();
    for (name, needle, call) in &cases {
        s.set_wrench(&EX2).unwrap();
        let err = call(&mut s).expect_err(name);
        let message = err.to_string();
        assert!(message.contains(needle), "{name}: {message:?} lacks {needle:?}");
        // Still solving correctly afterwards.
        s.set_contacts(&report_contacts()).unwrap();
        s.set_wrench(&EX1).unwrap();
        let r = s.solve();
        assert_eq!(r.status, Status::Optimal, "{name}");
        assert!((r.force_norm - 2.4872326232).abs() < 1e-9, "{name}");
    }
}
