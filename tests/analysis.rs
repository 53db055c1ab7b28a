//! Grasp analysis (docs/design.md §7): force closure, `max_wrench` and `min_friction` against
//! closed forms, and against independent programs solved by clarabel on seeded random grasps
//! (a linear or second-order cone program for `max_wrench`; bisection on a strict-interior
//! closure test for `min_friction`).

mod common;
use ::clarabel::algebra::CscMatrix;
use ::clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use common::clarabel::{Friction, Reference, clarabel as clarabel_qp, tolerances};
use common::*;
use graspforce::{Contact, Error, FrictionModel, QualityNorm, Settings, Solver};
use std::f64::consts::PI;

fn settings(model: FrictionModel, faces: u32) -> Settings {
    Settings {
        friction_model: model,
        pyramid_faces: faces,
        ..Settings::default()
    }
}

/// The friction models the closed forms are written for, with the faces' coefficient over `mu`.
const MODELS: [(FrictionModel, u32); 4] = [
    (FrictionModel::OuterPyramid, 4),
    (FrictionModel::OuterPyramid, 12),
    (FrictionModel::InnerPyramid, 4),
    (FrictionModel::ExactCone, 12),
];

/// Three contacts at 120 degrees on the unit circle in the plane `z = 0`, normals pointing at
/// the centre turned by `a` about `z`, first tangents in the plane, friction `mu`.
fn tilted_grasp(a: f64, mu: f64) -> Vec<Contact> {
    (0..3)
        .map(|i| {
            let phi = 2.0 * PI * i as f64 / 3.0;
            let normal = [-(phi + a).cos(), -(phi + a).sin(), 0.0];
            let tangent = [-normal[1], normal[0], 0.0];
            contact([phi.cos(), phi.sin(), 0.0], normal, tangent, mu)
        })
        .collect()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-300)
}

#[test]
fn report_grasp_is_force_closure_needing_no_friction_and_holds_anything_unlimited() {
    for (model, faces) in MODELS {
        let mut s = report_solver(&settings(model, faces));
        let c = s.force_closure().unwrap();
        assert!(c.closed, "{model:?}");
        assert_eq!(c.wrench, [0.0; 6]);
        // Normal forces (1, sqrt 3, 1) squeeze with no tangential force: closure for every
        // k > 0, and not at k = 0 (three rays cannot span R^6): the infimum 0, not attained.
        assert_eq!(s.min_friction().unwrap(), 0.0, "{model:?}");
        for k in 0..6 {
            for sign in [1.0, -1.0] {
                let mut d = [0.0; 6];
                d[k] = sign;
                assert_eq!(s.max_wrench(&d).unwrap(), f64::INFINITY, "{model:?} axis {k}");
            }
        }
    }
}

#[test]
fn two_point_fingers_are_never_force_closure_and_the_certificate_is_the_axis_moment() {
    for (model, faces) in MODELS {
        let contacts = [
            contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0; 3], 2.0),
            contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0; 3], 2.0),
        ];
        let mut s = Solver::new(&contacts, &settings(model, faces)).unwrap();
        let c = s.force_closure().unwrap();
        assert!(!c.closed);
        // The moment about the fingers' axis (x).
        assert!((c.wrench[3].abs() - 1.0).abs() < 1e-12, "{:?}", c.wrench);
        assert_eq!(s.min_friction().unwrap(), f64::INFINITY);
        // Forces and the other moments: held without limits.
        for k in [0, 1, 2, 4, 5] {
            let mut d = [0.0; 6];
            d[k] = 1.0;
            assert_eq!(s.max_wrench(&d).unwrap(), f64::INFINITY, "axis {k}");
        }
        // The axis moment only at s = 0.
        assert_eq!(s.max_wrench(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]).unwrap(), 0.0);
    }
}

/// `mu'` of the faces of `model` (the cone: `mu`).
fn mu_face(model: FrictionModel, mu: f64, faces: u32) -> f64 {
    match model {
        FrictionModel::ExactCone => mu,
        m => face_mu(m, mu, faces),
    }
}

#[test]
fn tilted_normals_need_tan_a_over_mu_of_friction() {
    // By the grasp's three-fold symmetry a closure force can be averaged into a symmetric one:
    // equal normal forces fn, in-plane tangential ft1 = -tan(a) fn cancelling the normals'
    // moment about z. Force closure iff tan a < k mu' along the in-plane tangent (a face of
    // every even pyramid).
    for (model, faces) in MODELS {
        for (a, mu) in [(0.2, 0.5), (0.6, 0.9), (0.05, 0.1)] {
            let mut s = Solver::new(&tilted_grasp(a, mu), &settings(model, faces)).unwrap();
            let expected = a.tan() / mu_face(model, mu, faces);
            let k = s.min_friction().unwrap();
            assert!(close(k, expected, 1e-9), "{model:?} a {a}: {k} vs {expected}");
            assert_eq!(s.force_closure().unwrap().closed, expected < 1.0, "{model:?} a {a}");
        }
    }
}

#[test]
fn tilted_grasp_lifts_its_limit_in_closed_form() {
    // Lifting (w = s e_z): equal ft2 = -s/3 (the moments of z forces cancel only so), fn = fmax,
    // ft1 = -tan(a) fmax. The 4-faced pyramids bound |ft1| and |ft2| by mu' fn separately; the
    // cone bounds their norm.
    let (a, mu, fmax) = (0.3, 0.8, 2.5);
    for (model, faces) in MODELS.into_iter().filter(|&(_, m)| m == 4 || m == 12) {
        let mut s = Solver::new(&tilted_grasp(a, mu), &settings(model, faces)).unwrap();
        s.set_normal_force_limits(&[0.0; 3], &[fmax; 3]).unwrap();
        let mu_f = mu_face(model, mu, faces);
        let expected = match (model, faces) {
            (FrictionModel::ExactCone, _) => 3.0 * fmax * (mu * mu - a.tan().powi(2)).sqrt(),
            (_, 4) => 3.0 * fmax * mu_f,
            _ => continue,
        };
        for sign in [1.0, -1.0] {
            let m = s.max_wrench(&[0.0, 0.0, sign, 0.0, 0.0, 0.0]).unwrap();
            assert!(close(m, expected, 1e-10), "{model:?}: {m} vs {expected}");
            // The direction's length divides the multiple.
            let m2 = s.max_wrench(&[0.0, 0.0, 4.0 * sign, 0.0, 0.0, 0.0]).unwrap();
            assert!(close(m2, expected / 4.0, 1e-10), "{model:?}: {m2}");
        }
    }
}

#[test]
fn one_contact_pushes_between_its_limits_only() {
    // A contact at the origin with normal +z: the object feels f = (ft1, ft2, fn) (frame t1 = x),
    // and G f = -w: w = s d needs fn = -s d_z, ft = -s d_xy.
    for (model, faces) in MODELS {
        let c = [contact([0.0; 3], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], 0.5)];
        let mut s = Solver::new(&c, &settings(model, faces)).unwrap();
        s.set_normal_force_limits(&[1.0], &[2.0]).unwrap();
        assert_eq!(s.max_wrench(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.0]).unwrap(), 2.0);
        // Pulling is impossible, and fmin = 1 excludes s = 0.
        assert!(matches!(
            s.max_wrench(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
            Err(Error::Infeasible(_))
        ));
        // Sliding at 45 degrees needs mu >= 1: only s = 0, which fmin excludes.
        assert!(matches!(
            s.max_wrench(&[1.0, 0.0, -1.0, 0.0, 0.0, 0.0]),
            Err(Error::Infeasible(_))
        ));
        s.set_normal_force_limits(&[0.0], &[2.0]).unwrap();
        assert_eq!(s.max_wrench(&[1.0, 0.0, -1.0, 0.0, 0.0, 0.0]).unwrap(), 0.0);
        s.set_normal_force_limits(&[0.0], &[f64::INFINITY]).unwrap();
        assert_eq!(s.max_wrench(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.0]).unwrap(), f64::INFINITY);
        assert!(!s.force_closure().unwrap().closed);
    }
}

#[test]
fn analysis_leaves_the_warm_start_and_the_held_solution_alone() {
    for (model, faces) in MODELS {
        let mut s = report_solver(&settings(model, faces));
        s.set_wrench(&EX2).unwrap();
        s.solve();
        let held = s.forces().unwrap().to_vec();
        let mut untouched = s.clone();
        s.force_closure().unwrap();
        s.min_friction().unwrap();
        s.max_wrench(&EX1).unwrap();
        assert_eq!(s.forces().unwrap(), &held[..]);
        // The next solves warm-start exactly as without the analyses: bitwise the same.
        for w in [EX2, EX1] {
            s.set_wrench(&w).unwrap();
            untouched.set_wrench(&w).unwrap();
            assert_eq!(s.solve(), untouched.solve(), "{model:?}");
            assert_eq!(s.forces().unwrap(), untouched.forces().unwrap());
        }
    }
}

#[test]
fn bad_directions_are_invalid_arguments() {
    let mut s = report_solver(&Settings::default());
    for d in [
        [0.0; 6],
        [f64::NAN, 0.0, 0.0, 0.0, 0.0, 1.0],
        [f64::INFINITY, 0.0, 0.0, 0.0, 0.0, 0.0],
    ] {
        assert!(matches!(s.max_wrench(&d), Err(Error::InvalidArgument(_))), "{d:?}");
    }
}

// ---- Against independent programs on random grasps ----

/// Cases of each random comparison.
const CASES: usize = 200;

/// A random grasp of 3..6 contacts with its friction model.
struct Case {
    contacts: Vec<Contact>,
    g: Vec<f64>,
    model: FrictionModel,
    faces: u32,
    length: f64,
}

fn random_case(rng: &mut SplitMix, case: usize) -> Case {
    let n = rng.int(3, 6);
    let object = Object::random(rng);
    let contacts = random_contacts(rng, &object, n, (0.2, 1.0));
    let (model, faces) = match case % 3 {
        0 => (FrictionModel::OuterPyramid, rng.int(3, 12) as u32),
        1 => (FrictionModel::InnerPyramid, rng.int(3, 12) as u32),
        _ => (FrictionModel::ExactCone, 12),
    };
    Case {
        g: grasp_matrix_of(&contacts),
        contacts,
        model,
        faces,
        length: object.scale,
    }
}

/// Clarabel's cones for `rows` rows of linear constraints (`s >= 0`) after the 6 equality rows,
/// plus one three-row second-order cone per contact when `cone`.
fn cones(rows: usize, n: usize, cone: bool) -> Vec<SupportedConeT<f64>> {
    let mut c = vec![SupportedConeT::ZeroConeT(6)];
    if rows > 0 {
        c.push(SupportedConeT::NonnegativeConeT(rows));
    }
    if cone {
        c.extend((0..n).map(|_| SupportedConeT::SecondOrderConeT(3)));
    }
    c
}

/// Triplets of a constraint matrix being built.
#[derive(Default)]
struct Rows {
    ri: Vec<usize>,
    ci: Vec<usize>,
    vi: Vec<f64>,
    b: Vec<f64>,
}

impl Rows {
    fn row(&mut self, entries: &[(usize, f64)], rhs: f64) {
        let r = self.b.len();
        for &(c, v) in entries {
            if v != 0.0 {
                self.ri.push(r);
                self.ci.push(c);
                self.vi.push(v);
            }
        }
        self.b.push(rhs);
    }
}

/// The friction rows of contact `i` (pyramid faces of `k mu'` as `a . f_i + margin t <= 0`,
/// or for the cone the second-order cone rows `(k mu fn - margin t, ft1, ft2)`), variables
/// `f` at columns `3 i..`, `t` at column `t_col`.
fn friction_rows(rows: &mut Rows, case: &Case, k: f64, margin: Option<usize>, cone: bool) {
    let t = |v: f64| margin.map(|c| (c, v));
    for (i, c) in case.contacts.iter().enumerate() {
        if cone {
            continue;
        }
        let mu = k * face_mu(case.model, c.friction, case.faces);
        for j in 0..case.faces {
            let theta = 2.0 * PI * j as f64 / case.faces as f64;
            let mut e = vec![(3 * i, -mu), (3 * i + 1, theta.cos()), (3 * i + 2, theta.sin())];
            e.extend(t(1.0));
            rows.row(&e, 0.0);
        }
    }
    if cone {
        for (i, c) in case.contacts.iter().enumerate() {
            // s = b - A x in the cone: A x = -(k mu fn - t, ft1, ft2).
            let mut e = vec![(3 * i, -k * c.friction)];
            e.extend(t(1.0));
            rows.row(&e, 0.0);
            rows.row(&[(3 * i + 1, -1.0)], 0.0);
            rows.row(&[(3 * i + 2, -1.0)], 0.0);
        }
    }
}

/// `min q . x` over `rows` with clarabel at tight tolerances; the status and `x`.
fn clarabel_lp(rows: Rows, cols: usize, q: Vec<f64>, cones: &[SupportedConeT<f64>]) -> (SolverStatus, Vec<f64>) {
    let a = CscMatrix::new_from_triplets(rows.b.len(), cols, rows.ri, rows.ci, rows.vi);
    let p = CscMatrix::zeros((cols, cols));
    let settings = DefaultSettings {
        verbose: false,
        max_iter: 400,
        tol_gap_abs: 1e-11,
        tol_gap_rel: 1e-11,
        tol_feas: 1e-11,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &q, &a, &rows.b, cones, settings).expect("clarabel setup");
    solver.solve();
    (solver.solution.status, solver.solution.x.clone())
}

/// The equilibrium rows `D G f (+ s D d) = 0` with torque rows divided by the grasp's length.
fn equilibrium(rows: &mut Rows, case: &Case, extra: Option<(usize, &[f64; 6])>) {
    for r in 0..6 {
        let scale = if r < 3 { 1.0 } else { 1.0 / case.length };
        let mut e: Vec<(usize, f64)> = (0..case.g.len() / 6).map(|c| (c, case.g[r + 6 * c] * scale)).collect();
        if let Some((col, d)) = extra {
            e.push((col, d[r] * scale));
        }
        rows.row(&e, 0.0);
    }
}

#[test]
fn max_wrench_agrees_with_clarabel_on_random_grasps() {
    let mut rng = SplitMix::new(0x6d61_7877);
    let (mut values, mut unbounded, mut infeasible, mut worst) = (0, 0, 0, 0.0f64);
    for case_no in 0..CASES {
        let case = random_case(&mut rng, case_no);
        let n = case.contacts.len();
        // One case in six without maxima: unbounded or zero.
        let limited = !rng.chance(1.0 / 6.0);
        let (fmin, fmax): (Vec<f64>, Vec<f64>) = (0..n)
            .map(|_| {
                let hi = if limited && rng.chance(0.85) {
                    rng.range(0.5, 3.0)
                } else {
                    f64::INFINITY
                };
                let lo = if rng.chance(0.3) { rng.range(0.0, 0.4) } else { 0.0 };
                (lo, hi)
            })
            .unzip();
        let d: [f64; 6] = std::array::from_fn(|k| rng.range(-1.0, 1.0) * if k < 3 { 1.0 } else { case.length });
        let mut s = Solver::new(&case.contacts, &settings(case.model, case.faces)).unwrap();
        s.set_normal_force_limits(&fmin, &fmax).unwrap();
        let got = s.max_wrench(&d);

        // min -s over (f, s): G f + s d = 0, friction rows, limits, s >= 0.
        let cone = case.model == FrictionModel::ExactCone;
        let cols = 3 * n + 1;
        let mut rows = Rows::default();
        equilibrium(&mut rows, &case, Some((3 * n, &d)));
        let before = rows.b.len();
        for i in 0..n {
            if fmin[i] > 0.0 {
                rows.row(&[(3 * i, -1.0)], -fmin[i]);
            }
            if fmax[i].is_finite() {
                rows.row(&[(3 * i, 1.0)], fmax[i]);
            }
        }
        rows.row(&[(3 * n, -1.0)], 0.0);
        let cone_start = rows.b.len();
        friction_rows(&mut rows, &case, 1.0, None, cone);
        let linear = if cone {
            cone_start - before
        } else {
            rows.b.len() - before
        };
        let mut q = vec![0.0; cols];
        q[3 * n] = -1.0;
        let (status, x) = clarabel_lp(rows, cols, q, &cones(linear, n, cone));
        match (status, got) {
            (SolverStatus::Solved | SolverStatus::AlmostSolved, Ok(v)) => {
                let gap = (v - x[3 * n]).abs() / x[3 * n].abs().max(1.0);
                worst = worst.max(gap);
                let tol = if status == SolverStatus::Solved { 1e-7 } else { 1e-5 };
                assert!(
                    gap < tol,
                    "case {case_no} {:?}: {v} vs clarabel {}",
                    case.model,
                    x[3 * n]
                );
                values += 1;
            }
            (SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible, Ok(v)) => {
                assert_eq!(v, f64::INFINITY, "case {case_no}");
                unbounded += 1;
            }
            (SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible, Err(Error::Infeasible(_))) => {
                infeasible += 1;
            }
            (status, got) => panic!(
                "case {case_no} {:?}: clarabel {status:?}, graspforce {got:?}",
                case.model
            ),
        }
    }
    println!("max_wrench: {values} values (worst gap {worst:.1e}), {unbounded} unbounded, {infeasible} infeasible");
    assert!(
        values >= CASES / 2 && unbounded >= 5 && infeasible >= 5,
        "{values} {unbounded} {infeasible}"
    );
}

/// Full rank of the grasp matrix (torque rows over the length), by nalgebra's SVD.
fn full_rank(case: &Case) -> bool {
    let cols = case.g.len() / 6;
    let m = nalgebra::DMatrix::from_fn(6, cols, |r, c| {
        case.g[r + 6 * c] * if r < 3 { 1.0 } else { 1.0 / case.length }
    });
    let sv = m.singular_values();
    let max = sv.max();
    sv.iter().filter(|&&x| x > 1e-10 * max).count() == 6
}

/// Force closure at friction `k mu` by an independent test: full rank, and a positive margin `t`
/// in `max t s.t. G f = 0, sum fn = 1, every friction row + t <= 0` (`t <= 1`): some forces lie
/// strictly inside every set (`t > MARGIN`).
fn closure_by_margin(case: &Case, k: f64) -> bool {
    let n = case.contacts.len();
    let cone = case.model == FrictionModel::ExactCone;
    let cols = 3 * n + 1;
    let t = 3 * n;
    let mut rows = Rows::default();
    equilibrium(&mut rows, case, None);
    let before = rows.b.len();
    rows.row(&(0..n).map(|i| (3 * i, 1.0)).collect::<Vec<_>>(), 1.0);
    rows.row(&(0..n).map(|i| (3 * i, -1.0)).collect::<Vec<_>>(), -1.0);
    rows.row(&[(t, 1.0)], 1.0);
    let cone_start = rows.b.len();
    friction_rows(&mut rows, case, k, Some(t), cone);
    let linear = if cone {
        cone_start - before
    } else {
        rows.b.len() - before
    };
    let mut q = vec![0.0; cols];
    q[t] = -1.0;
    let (status, x) = clarabel_lp(rows, cols, q, &cones(linear, n, cone));
    matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) && x[t] > MARGIN
}

/// Margins of [`closure_by_margin`] at or below this are clarabel's round-off (1e-12 seen on
/// grasps that are not force closure). The margin grows linearly from zero above the friction
/// threshold, so the cut moves the bisection's answer up by a relative 3e-6 at most on these
/// grasps: the answer is checked from below separately, at a relative 1e-6.
const MARGIN: f64 = 1e-10;

#[test]
fn min_friction_agrees_with_bisection_on_an_independent_closure_test() {
    let mut rng = SplitMix::new(0x6d75_6d69);
    let (mut finite, mut infinite, mut zero, mut worst) = (0, 0, 0, 0.0f64);
    for case_no in 0..CASES {
        let case = random_case(&mut rng, case_no);
        let mut s = Solver::new(&case.contacts, &settings(case.model, case.faces)).unwrap();
        let k = s.min_friction().unwrap();
        let (mut lo, mut hi) = (1e-6, 1e6);
        if !full_rank(&case) || !closure_by_margin(&case, hi) {
            assert!(k > 1e5, "case {case_no}: {k}, no closure below 1e6 by the reference");
            infinite += 1;
            continue;
        }
        if k == 0.0 {
            // Closure for every k > 0 (contacts whose normals cannot squeeze need normal forces
            // of order k, so the reference's absolute margin sees it only at larger k).
            assert!(closure_by_margin(&case, 1e-3), "case {case_no}: no closure at 1e-3");
            zero += 1;
            continue;
        }
        assert!(!closure_by_margin(&case, lo), "case {case_no}: closure at 1e-6, {k}");
        // Geometric bisection to a relative width of 1e-9.
        while hi / lo > 1.0 + 1e-9 {
            let mid = (lo * hi).sqrt();
            if closure_by_margin(&case, mid) {
                hi = mid
            } else {
                lo = mid
            }
        }
        let gap = (k - hi).abs() / hi;
        worst = worst.max(gap);
        assert!(
            gap < 1e-5,
            "case {case_no} {:?}: {k} vs bisection [{lo}, {hi}]",
            case.model
        );
        // Not force closure just below the answer: the answer is not above the infimum.
        assert!(
            !closure_by_margin(&case, k * (1.0 - 1e-6)),
            "case {case_no}: closure below {k}"
        );
        // The verdict at the contacts' own friction follows.
        if (hi - 1.0).abs() > 1e-6 {
            assert_eq!(s.force_closure().unwrap().closed, hi < 1.0, "case {case_no}");
        }
        finite += 1;
    }
    println!("min_friction: {finite} finite (worst gap {worst:.1e}), {zero} zero, {infinite} infinite");
    assert!(finite >= CASES / 2, "{finite}");
}

#[test]
fn open_grasps_certify_a_wrench_no_forces_hold() {
    let mut rng = SplitMix::new(0x6365_7274);
    let mut open = 0;
    for case_no in 0..CASES {
        let case = random_case(&mut rng, case_no);
        let mut s = Solver::new(&case.contacts, &settings(case.model, case.faces)).unwrap();
        let c = s.force_closure().unwrap();
        if c.closed {
            continue;
        }
        open += 1;
        assert!((norm(&c.wrench) - 1.0).abs() < 1e-12);
        let models: Vec<ContactModel> = case
            .contacts
            .iter()
            .map(|ct| ContactModel {
                mu_face: if case.model == FrictionModel::ExactCone {
                    ct.friction
                } else {
                    face_mu(case.model, ct.friction, case.faces)
                },
                fmin: 0.0,
                fmax: f64::INFINITY,
            })
            .collect();
        let friction = match case.model {
            FrictionModel::ExactCone => Friction::Cone,
            _ => Friction::Pyramid(case.faces),
        };
        let r = clarabel_qp(
            &case.g,
            &c.wrench,
            &models,
            friction,
            case.length,
            tolerances(1e-9, 1e-7, None),
        );
        assert!(
            matches!(r, Reference::Infeasible),
            "case {case_no} {:?}: {r:?}",
            case.model
        );
    }
    println!("{open} open grasps certified");
    assert!(open >= 20, "{open}");
}

// ---- Epsilon quality (against qhull's hulls in cpp_tests/test_epsilon.cpp) ----

#[test]
fn epsilon_is_zero_without_closure_and_refuses_bad_torque_scales() {
    let c = [
        contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0; 3], 2.0),
        contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0; 3], 2.0),
    ];
    let mut s = Solver::new(&c, &Settings::default()).unwrap();
    assert_eq!(s.epsilon_quality(QualityNorm::L1, 1.0).unwrap(), (0.0, 0.0));
    for t in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e308] {
        assert!(
            matches!(s.epsilon_quality(QualityNorm::L1, t), Err(Error::InvalidArgument(_))),
            "{t}"
        );
    }
}

#[test]
fn epsilon_orders_the_models_and_the_norms() {
    // Inner pyramid within the cone within the outer pyramid (same m), and the L1 space within
    // the L-infinity one: the epsilons are ordered the same way.
    let mut rng = SplitMix::new(0x6570_7369);
    let mut positive = 0;
    for _ in 0..100 {
        let n = rng.int(3, 5);
        let object = Object::random(&mut rng);
        let contacts = random_contacts(&mut rng, &object, n, (0.6, 1.5));
        let faces = rng.int(4, 8) as u32;
        let torque_scale = object.scale;
        for norm in [QualityNorm::L1, QualityNorm::LInfinity] {
            let eps = |model| {
                let mut s = Solver::new(&contacts, &settings(model, faces)).unwrap();
                s.epsilon_quality(norm, torque_scale).unwrap()
            };
            let (inner, cone, outer) = (
                eps(FrictionModel::InnerPyramid),
                eps(FrictionModel::ExactCone),
                eps(FrictionModel::OuterPyramid),
            );
            for (lo, hi) in [inner, outer] {
                assert!(hi - lo <= 1e-12 * hi + 1e-14, "{norm:?}: pyramid bounds {lo} {hi}");
            }
            assert!(
                inner.1 <= cone.1 * (1.0 + 1e-12) + 1e-14,
                "{norm:?}: {inner:?} {cone:?}"
            );
            assert!(
                cone.0 <= outer.0 * (1.0 + 1e-12) + 1e-14,
                "{norm:?}: {cone:?} {outer:?}"
            );
            assert!(cone.0 <= cone.1);
            positive += usize::from(cone.0 > 0.0);
        }
        let l1 = Solver::new(&contacts, &settings(FrictionModel::OuterPyramid, faces))
            .unwrap()
            .epsilon_quality(QualityNorm::L1, torque_scale)
            .unwrap();
        let linf = Solver::new(&contacts, &settings(FrictionModel::OuterPyramid, faces))
            .unwrap()
            .epsilon_quality(QualityNorm::LInfinity, torque_scale)
            .unwrap();
        assert!(l1.0 <= linf.1 * (1.0 + 1e-12) + 1e-14, "{l1:?} {linf:?}");
    }
    assert!(positive >= 100, "{positive}");
}

#[test]
fn exact_cone_epsilon_is_1e_6_wide_and_inside_the_fine_pyramids_bounds() {
    // The inscribed and circumscribed pyramids of FACES faces bracket the cone (their spaces
    // inside and around the cone's), so the cone's epsilon lies in [inner, outer], a bracket
    // about (pi / FACES)^2 / 2 of the value wide; the cone's interval contains it.
    const FACES: u32 = 512;
    let mut rng = SplitMix::new(0x636f_6e65);
    let (mut positive, mut met) = (0, 0);
    for _ in 0..30 {
        let n = rng.int(3, 5);
        let object = Object::random(&mut rng);
        let contacts = random_contacts(&mut rng, &object, n, (0.6, 1.5));
        for norm in [QualityNorm::L1, QualityNorm::LInfinity] {
            let eps = |model, faces| {
                let mut s = Solver::new(&contacts, &settings(model, faces)).unwrap();
                s.epsilon_quality(norm, object.scale).unwrap()
            };
            let (lower, upper) = eps(FrictionModel::ExactCone, 8);
            if upper == 0.0 {
                continue;
            }
            positive += 1;
            assert!(0.0 < lower && lower <= upper, "{norm:?}: {lower} {upper}");
            met += usize::from(upper - lower <= 1e-6 * upper);
            let inner = eps(FrictionModel::InnerPyramid, FACES).1;
            let outer = eps(FrictionModel::OuterPyramid, FACES).0;
            assert!(inner <= upper * (1.0 + 1e-12), "{norm:?}: inner {inner} > {upper}");
            assert!(lower <= outer * (1.0 + 1e-12), "{norm:?}: {lower} > outer {outer}");
        }
    }
    println!("{met} of {positive} cone intervals within 1e-6 of their upper bound");
    assert!(positive >= 30, "{positive}");
    assert_eq!(met, positive);
}
