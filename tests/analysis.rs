//! Grasp analysis (docs/design.md §7): force closure, `max_wrench` and `min_friction` against
//! closed forms (point and soft fingers, frictionless contacts), and against independent
//! programs solved by clarabel on seeded random grasps, all hard and mixed (hard, soft,
//! frictionless; a linear or second-order cone program for `max_wrench`; bisection on a
//! strict-interior closure test for `min_friction`; cone membership for frictionless grasps);
//! epsilon of frictionless and soft-pyramid grasps against brute-force hulls.

mod common;
use ::clarabel::algebra::CscMatrix;
use ::clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use common::clarabel::{Friction, Reference, clarabel as clarabel_qp, tolerances};
use common::*;
use graspforce::{Contact, ContactModel as Model, Error, FrictionModel, QualityNorm, Settings, Solver};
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

// ---- Soft fingers and frictionless contacts: closed forms ----

/// Two fingers at `(-1, 0, 0)` and `(1, 0, 0)` squeezing along x, their normals in the xy-plane
/// at the angles `a[0]`, `a[1]` to that line, first tangents in the plane, friction `mu`, each of
/// model `model`.
fn finger_pair(a: [f64; 2], mu: [f64; 2], model: Model, settings: &Settings) -> Solver {
    let (s0, c0) = a[0].sin_cos();
    let (s1, c1) = a[1].sin_cos();
    let contacts = [
        contact([-1.0, 0.0, 0.0], [c0, s0, 0.0], [-s0, c0, 0.0], mu[0]),
        contact([1.0, 0.0, 0.0], [-c1, s1, 0.0], [s1, c1, 0.0], mu[1]),
    ];
    Solver::with_models(&contacts, &[model; 2], settings).unwrap()
}

/// The models the soft closed forms are written for: the outer pyramid's extent along each
/// tangent and its pure torsion are the elliptic set's (faces at 0, pi/2, pi, 3 pi/2 and the poles).
const SOFT_MODELS: [(FrictionModel, u32); 3] = [
    (FrictionModel::ExactCone, 12),
    (FrictionModel::OuterPyramid, 4),
    (FrictionModel::OuterPyramid, 12),
];

#[test]
fn two_soft_fingers_are_force_closure_and_two_point_fingers_never() {
    let soft = Model::Soft { torsion: 0.05 };
    for (model, faces) in MODELS {
        let settings = settings(model, faces);
        let mut s = finger_pair([0.0; 2], [0.5; 2], soft, &settings);
        let c = s.force_closure().unwrap();
        assert!(c.closed, "{model:?}");
        // Opposed normals squeeze with no friction: closure for every k > 0.
        assert_eq!(s.min_friction().unwrap(), 0.0, "{model:?}");
        let mut s = finger_pair([0.0; 2], [0.5; 2], Model::Hard, &settings);
        let c = s.force_closure().unwrap();
        assert!(!c.closed && (c.wrench[3].abs() - 1.0).abs() < 1e-12, "{model:?}: {c:?}");
        assert_eq!(s.min_friction().unwrap(), f64::INFINITY);
    }
}

#[test]
fn two_soft_fingers_need_nguyens_friction() {
    // Balanced forces of two contacts are opposite, f2 = -f1, and their moment
    // (p1 - p2) x f1 = -2 x x f1 can only be cancelled by the torsions tau_i n_i, which lie in
    // the xy-plane: f1 has no y component. Its tangential part at contact 1 is then at least
    // tan(a1) fn1 along the in-plane tangent (contact 2 likewise), which needs k mu_i' >= tan a_i;
    // above, the squeeze along the line is strictly inside both sets: Nguyen's test.
    let soft = Model::Soft { torsion: 0.08 };
    for (model, faces) in SOFT_MODELS {
        for (a, mu) in [
            ([0.3, 0.5], [0.6, 0.9]),
            ([0.4, 0.1], [0.5, 0.3]),
            ([0.2, 0.2], [0.1, 0.4]),
        ] {
            let mut s = finger_pair(a, mu, soft, &settings(model, faces));
            let expected = (a[0].tan() / mu[0]).max(a[1].tan() / mu[1]);
            let k = s.min_friction().unwrap();
            assert!(close(k, expected, 1e-9), "{model:?} {faces} {a:?}: {k} vs {expected}");
            assert_eq!(s.force_closure().unwrap().closed, expected < 1.0, "{model:?} {a:?}");
        }
    }
}

#[test]
fn soft_pinch_holds_along_the_axes_in_closed_form() {
    // Opposed fingers at x = -1 and 1, first tangents y, normal forces up to fmax: a force along
    // x is one finger's push; along y or z, and a moment about y or z (lever 1), both fingers'
    // full friction; the moment about their axis, both torsions, gamma fmax each.
    let (mu, gamma, fmax) = (0.6, 0.05, 2.0);
    let contacts = [
        contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], mu),
        contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], mu),
    ];
    let expected = [
        fmax,
        2.0 * mu * fmax,
        2.0 * mu * fmax,
        2.0 * gamma * fmax,
        2.0 * mu * fmax,
        2.0 * mu * fmax,
    ];
    for (model, faces) in SOFT_MODELS {
        let settings = settings(model, faces);
        let mut s = Solver::with_models(&contacts, &[Model::Soft { torsion: gamma }; 2], &settings).unwrap();
        s.set_normal_force_limits(&[0.0; 2], &[fmax; 2]).unwrap();
        let mut hard = Solver::new(&contacts, &settings).unwrap();
        hard.set_normal_force_limits(&[0.0; 2], &[fmax; 2]).unwrap();
        for (k, &want) in expected.iter().enumerate() {
            for sign in [1.0, -1.0] {
                let mut d = [0.0; 6];
                d[k] = sign;
                let got = s.max_wrench(&d).unwrap();
                assert!(close(got, want, 1e-10), "{model:?} {faces} axis {k}: {got} vs {want}");
                // Point fingers hold the same, but nothing about their axis.
                let want_hard = if k == 3 { 0.0 } else { want };
                assert!(
                    close(hard.max_wrench(&d).unwrap(), want_hard, 1e-10),
                    "{model:?} axis {k}"
                );
            }
        }
    }
}

/// A grasp of `n` frictionless contacts on a random object.
fn frictionless_case(rng: &mut SplitMix, n: usize, model: FrictionModel) -> Case {
    let object = Object::random(rng);
    let contacts = random_contacts(rng, &object, n, (0.2, 1.0));
    let models = vec![Model::Frictionless; n];
    Case {
        g: mixed_grasp_matrix(&contacts, &models),
        contacts,
        models,
        model,
        faces: 4,
        length: object.scale,
    }
}

#[test]
fn frictionless_grasps_of_fewer_than_seven_contacts_are_never_force_closure() {
    // Six or fewer wrenches cannot positively span R^6. The certificate w has w . c_i >= 0 for
    // every contact wrench c_i = (n_i, p_i x n_i): no pushes make G f = -w.
    let mut rng = SplitMix::new(0x6e6f_6672);
    for case_no in 0..120 {
        let (model, faces) = MODELS[case_no % MODELS.len()];
        let mut case = frictionless_case(&mut rng, 1 + case_no % 6, model);
        case.faces = faces;
        let mut s = case.solver();
        let c = s.force_closure().unwrap();
        assert!(!c.closed, "case {case_no}");
        assert!((norm(&c.wrench) - 1.0).abs() < 1e-12);
        for column in case.g.chunks(6) {
            assert!(dot(&c.wrench, column) >= -1e-9 * norm(column), "case {case_no}: {c:?}");
        }
        assert_eq!(s.min_friction().unwrap(), f64::INFINITY, "case {case_no}");
    }
}

#[test]
fn frictionless_grasps_hold_what_the_cone_of_their_wrenches_holds() {
    // Closure iff the wrenches positively span R^6 (full rank and a balanced strictly positive
    // combination, clarabel's LP); min_friction is 0 then (friction plays no part) and +inf
    // otherwise. Without limits, w = d is held iff -d is in the cone of the wrenches (clarabel's
    // feasibility LP): max_wrench is +inf, else 0.
    let mut rng = SplitMix::new(0x636f_6e65);
    let (mut closed, mut open, mut open_held) = (0, 0, 0);
    for case_no in 0..CASES {
        let model = [FrictionModel::OuterPyramid, FrictionModel::ExactCone][case_no % 2];
        let n = rng.int(7, 14);
        let case = frictionless_case(&mut rng, n, model);
        let mut s = case.solver();
        let reference = full_rank(&case) && closure_by_margin(&case, 1.0);
        assert_eq!(s.force_closure().unwrap().closed, reference, "case {case_no}");
        let k = s.min_friction().unwrap();
        assert_eq!(k, if reference { 0.0 } else { f64::INFINITY }, "case {case_no}");
        if reference {
            closed += 1;
        } else {
            open += 1;
        }
        for _ in 0..3 {
            let d: [f64; 6] = std::array::from_fn(|k| rng.range(-1.0, 1.0) * if k < 3 { 1.0 } else { case.length });
            let forces = case.num_forces();
            let mut rows = Rows::default();
            equilibrium(&mut rows, &case, Some((forces, &d)));
            rows.row(&[(forces, 1.0)], 1.0);
            rows.row(&[(forces, -1.0)], -1.0);
            for i in 0..forces {
                rows.row(&[(i, -1.0)], 0.0);
            }
            let (status, _) = clarabel_lp(rows, forces + 1, vec![0.0; forces + 1], &cones(forces + 2, &[]));
            let want = match status {
                SolverStatus::Solved => f64::INFINITY,
                SolverStatus::PrimalInfeasible => 0.0,
                other => panic!("case {case_no}: clarabel {other:?}"),
            };
            assert_eq!(s.max_wrench(&d).unwrap(), want, "case {case_no} {d:?}");
            open_held += usize::from(!reference && want > 0.0);
        }
    }
    println!("frictionless: {closed} closed, {open} open, {open_held} directions held by open grasps");
    assert!(
        closed >= 10 && open >= 10 && open_held >= 10,
        "{closed} {open} {open_held}"
    );
}

// ---- Against independent programs on random grasps ----

/// Cases of each random comparison.
const CASES: usize = 200;

/// A random grasp with its contact models and friction model.
struct Case {
    contacts: Vec<Contact>,
    models: Vec<Model>,
    /// The grasp matrix of the documented models (a soft finger's torsion as the moment `tau`,
    /// its column `[0; n]`), 6 x the forces' components.
    g: Vec<f64>,
    model: FrictionModel,
    faces: u32,
    length: f64,
}

impl Case {
    /// Contact `i`'s first component.
    fn offset(&self, i: usize) -> usize {
        self.models[..i].iter().map(Model::components).sum()
    }

    fn num_forces(&self) -> usize {
        self.g.len() / 6
    }

    fn solver(&self) -> Solver {
        Solver::with_models(&self.contacts, &self.models, &settings(self.model, self.faces)).unwrap()
    }
}

/// The grasp matrix of mixed models from the hard one's columns (`[n; p x n], [t1; ..], [t2; ..]`
/// per contact, docs/design.md §8): a frictionless contact keeps its normal's column, a soft
/// finger's gains `[0; n]`.
fn mixed_grasp_matrix(contacts: &[Contact], models: &[Model]) -> Vec<f64> {
    let hard = grasp_matrix_of(contacts);
    let mut g = vec![];
    for (i, model) in models.iter().enumerate() {
        let block = &hard[18 * i..18 * i + 18];
        match model {
            Model::Frictionless => g.extend(&block[..6]),
            Model::Soft { .. } => {
                g.extend(block);
                g.extend([0.0, 0.0, 0.0, block[0], block[1], block[2]]);
            }
            _ => g.extend(block),
        }
    }
    g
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
        models: vec![Model::Hard; n],
        contacts,
        model,
        faces,
        length: object.scale,
    }
}

/// A random grasp of 2..6 contacts, each hard, soft (a torsion length of 1% to 30% of the
/// object's size) or frictionless, with the outer pyramid or the elliptic model (the inner soft
/// pyramid's coefficient is not in closed form: it has its own test below).
fn random_mixed_case(rng: &mut SplitMix, case: usize) -> Case {
    let n = rng.int(2, 6);
    let object = Object::random(rng);
    let contacts = random_contacts(rng, &object, n, (0.2, 1.0));
    let models: Vec<Model> = (0..n)
        .map(|_| match rng.int(0, 7) {
            0..=2 => Model::Soft {
                torsion: object.scale * rng.log_range(-2.0, -0.5),
            },
            3..=5 => Model::Hard,
            _ => Model::Frictionless,
        })
        .collect();
    let (model, faces) = match case % 2 {
        0 => (FrictionModel::OuterPyramid, rng.int(3, 12) as u32),
        _ => (FrictionModel::ExactCone, 12),
    };
    Case {
        g: mixed_grasp_matrix(&contacts, &models),
        models,
        contacts,
        model,
        faces,
        length: object.scale,
    }
}

/// Clarabel's cones for `rows` rows of linear constraints (`s >= 0`) after the 6 equality rows,
/// then the second-order cones of the given sizes.
fn cones(rows: usize, socs: &[usize]) -> Vec<SupportedConeT<f64>> {
    let mut c = vec![SupportedConeT::ZeroConeT(6)];
    if rows > 0 {
        c.push(SupportedConeT::NonnegativeConeT(rows));
    }
    c.extend(socs.iter().map(|&k| SupportedConeT::SecondOrderConeT(k)));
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

/// The friction rows of every contact with every coefficient multiplied by `k` (a soft finger's
/// torsion length too: docs/design.md §7), as `a . f_i + margin t <= 0`: a hard contact's pyramid
/// faces `-k mu' fn + cos ft1 + sin ft2`, a soft finger's `-k mu fn + c . (ft1, ft2, mu tau /
/// gamma)` over the documented face grid (outer pyramid), a frictionless contact's `-fn`; with the
/// cone, second-order cone rows `(k mu fn - t, ft1, ft2[, mu tau / gamma])`, after every linear
/// row. Variables `f` at [`Case::offset`], `t` at column `margin`. Returns the cones' sizes.
fn friction_rows(rows: &mut Rows, case: &Case, k: f64, margin: Option<usize>) -> Vec<usize> {
    let cone = case.model == FrictionModel::ExactCone;
    let t = |v: f64| margin.map(|c| (c, v));
    let mut socs = vec![];
    for pass in [false, true] {
        for (i, (c, model)) in case.contacts.iter().zip(&case.models).enumerate() {
            let o = case.offset(i);
            // (torsion column, mu / gamma) of a soft finger.
            let torsion = match *model {
                Model::Soft { torsion } => Some((o + 3, c.friction / torsion)),
                _ => None,
            };
            let linear: Vec<Vec<(usize, f64)>> = match (model, cone) {
                (Model::Frictionless, _) => vec![vec![(o, -1.0)]],
                (_, true) => vec![],
                (Model::Soft { .. }, false) => {
                    assert_eq!(case.model, FrictionModel::OuterPyramid, "the outer soft pyramid only");
                    let (tc, scale) = torsion.unwrap();
                    soft_faces(case.faces)
                        .iter()
                        .map(|f| vec![(o, -k * c.friction), (o + 1, f[0]), (o + 2, f[1]), (tc, f[2] * scale)])
                        .collect()
                }
                _ => (0..case.faces)
                    .map(|j| {
                        let theta = 2.0 * PI * j as f64 / case.faces as f64;
                        let mu = k * face_mu(case.model, c.friction, case.faces);
                        vec![(o, -mu), (o + 1, theta.cos()), (o + 2, theta.sin())]
                    })
                    .collect(),
            };
            if !pass {
                for mut e in linear {
                    e.extend(t(1.0));
                    rows.row(&e, 0.0);
                }
            } else if cone && *model != Model::Frictionless {
                // s = b - A x in the cone: A x = -(k mu fn - t, ft1, ft2[, mu tau / gamma]).
                let mut e = vec![(o, -k * c.friction)];
                e.extend(t(1.0));
                rows.row(&e, 0.0);
                rows.row(&[(o + 1, -1.0)], 0.0);
                rows.row(&[(o + 2, -1.0)], 0.0);
                if let Some((tc, scale)) = torsion {
                    rows.row(&[(tc, -scale)], 0.0);
                }
                socs.push(model.components());
            }
        }
    }
    socs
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
        let mut e: Vec<(usize, f64)> = (0..case.num_forces()).map(|c| (c, case.g[r + 6 * c] * scale)).collect();
        if let Some((col, d)) = extra {
            e.push((col, d[r] * scale));
        }
        rows.row(&e, 0.0);
    }
}

/// `max_wrench` on `CASES` grasps from `random` against clarabel's LP (SOCP for the cone):
/// the same verdict everywhere, values within `1e-7` (clarabel solved) relative.
fn max_wrench_against_clarabel(seed: u64, random: fn(&mut SplitMix, usize) -> Case) {
    let mut rng = SplitMix::new(seed);
    let (mut values, mut unbounded, mut infeasible, mut worst) = (0, 0, 0, 0.0f64);
    for case_no in 0..CASES {
        let case = random(&mut rng, case_no);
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
        let mut s = case.solver();
        s.set_normal_force_limits(&fmin, &fmax).unwrap();
        let got = s.max_wrench(&d);

        // min -s over (f, s): G f + s d = 0, friction rows, limits, s >= 0.
        let forces = case.num_forces();
        let cols = forces + 1;
        let mut rows = Rows::default();
        equilibrium(&mut rows, &case, Some((forces, &d)));
        let before = rows.b.len();
        for i in 0..n {
            let o = case.offset(i);
            if fmin[i] > 0.0 {
                rows.row(&[(o, -1.0)], -fmin[i]);
            }
            if fmax[i].is_finite() {
                rows.row(&[(o, 1.0)], fmax[i]);
            }
        }
        rows.row(&[(forces, -1.0)], 0.0);
        let socs = friction_rows(&mut rows, &case, 1.0, None);
        let linear = rows.b.len() - before - socs.iter().sum::<usize>();
        let mut q = vec![0.0; cols];
        q[forces] = -1.0;
        let (status, x) = clarabel_lp(rows, cols, q, &cones(linear, &socs));
        match (status, got) {
            (SolverStatus::Solved | SolverStatus::AlmostSolved, Ok(v)) => {
                let gap = (v - x[forces]).abs() / x[forces].abs().max(1.0);
                worst = worst.max(gap);
                let tol = if status == SolverStatus::Solved { 1e-7 } else { 1e-5 };
                assert!(
                    gap < tol,
                    "case {case_no} {:?} {:?}: {v} vs clarabel {}",
                    case.model,
                    case.models,
                    x[forces]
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
                "case {case_no} {:?} {:?}: clarabel {status:?}, graspforce {got:?}",
                case.model, case.models
            ),
        }
    }
    println!("max_wrench: {values} values (worst gap {worst:.1e}), {unbounded} unbounded, {infeasible} infeasible");
    assert!(
        values >= CASES / 2 && unbounded >= 5 && infeasible >= 5,
        "{values} {unbounded} {infeasible}"
    );
}

#[test]
fn max_wrench_agrees_with_clarabel_on_random_grasps() {
    max_wrench_against_clarabel(0x6d61_7877, random_case);
}

#[test]
fn max_wrench_agrees_with_clarabel_on_random_mixed_grasps() {
    max_wrench_against_clarabel(0x6d69_7865, random_mixed_case);
}

/// Full rank of the grasp matrix (torque rows over the length), by nalgebra's SVD.
fn full_rank(case: &Case) -> bool {
    let cols = case.num_forces();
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
    let forces = case.num_forces();
    let cols = forces + 1;
    let t = forces;
    let mut rows = Rows::default();
    equilibrium(&mut rows, case, None);
    let before = rows.b.len();
    let normals: Vec<(usize, f64)> = (0..n).map(|i| (case.offset(i), 1.0)).collect();
    rows.row(&normals, 1.0);
    rows.row(&normals.iter().map(|&(c, v)| (c, -v)).collect::<Vec<_>>(), -1.0);
    rows.row(&[(t, 1.0)], 1.0);
    let socs = friction_rows(&mut rows, case, k, Some(t));
    let linear = rows.b.len() - before - socs.iter().sum::<usize>();
    let mut q = vec![0.0; cols];
    q[t] = -1.0;
    let (status, x) = clarabel_lp(rows, cols, q, &cones(linear, &socs));
    matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) && x[t] > MARGIN
}

/// Margins of [`closure_by_margin`] at or below this are clarabel's round-off (1e-12 seen on
/// grasps that are not force closure). The margin grows linearly from zero above the friction
/// threshold, so the cut moves the bisection's answer up by a relative 3e-6 at most on these
/// grasps: the answer is checked from below separately, at a relative 1e-6.
const MARGIN: f64 = 1e-10;

/// `min_friction` on `CASES` grasps from `random` against geometric bisection on
/// [`closure_by_margin`], with at least `least_finite` finite answers and at most
/// `numerical_allowed` [`Error::Numerical`] ones.
fn min_friction_against_bisection(
    seed: u64,
    random: fn(&mut SplitMix, usize) -> Case,
    least_finite: usize,
    numerical_allowed: usize,
) {
    let mut rng = SplitMix::new(seed);
    let (mut finite, mut infinite, mut zero, mut numerical, mut worst) = (0, 0, 0, 0, 0.0f64);
    for case_no in 0..CASES {
        let case = random(&mut rng, case_no);
        let mut s = case.solver();
        let k = match s.min_friction() {
            Ok(k) => k,
            // The documented outcome of a program that round-off spoils: counted, and allowed
            // only `numerical_allowed` times.
            Err(Error::Numerical) => {
                println!("case {case_no} {:?} {:?}: numerical", case.model, case.models);
                numerical += 1;
                continue;
            }
            Err(e) => panic!("case {case_no} {:?} {:?}: {e:?}", case.model, case.models),
        };
        // The reference's margin loses precision at large factors (a grasp it closes at 30 can
        // fail its test at 1e6): the bisection starts from the smallest of these that closes.
        let closes = [1e1, 1e2, 1e4, 1e6]
            .into_iter()
            .find(|&k| full_rank(&case) && closure_by_margin(&case, k));
        let Some(mut hi) = closes else {
            assert!(k > 1e5, "case {case_no}: {k}, no closure below 1e6 by the reference");
            infinite += 1;
            continue;
        };
        let mut lo = 1e-6;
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
            "case {case_no} {:?} {:?}: {k} vs bisection [{lo}, {hi}]",
            case.model,
            case.models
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
    println!(
        "min_friction: {finite} finite (worst gap {worst:.1e}), {zero} zero, {infinite} infinite, {numerical} numerical"
    );
    assert!(finite >= least_finite, "{finite}");
    assert!(numerical <= numerical_allowed, "{numerical} numerical");
}

#[test]
fn min_friction_agrees_with_bisection_on_an_independent_closure_test() {
    min_friction_against_bisection(0x6d75_6d69, random_case, CASES / 2, 0);
}

#[test]
fn min_friction_agrees_with_bisection_on_random_mixed_grasps() {
    // Case 19 (a soft finger of torsion length 1e-3 of the object's size beside two hard
    // contacts, needing 11 times their friction) spoils the squeeze program at its infimum by
    // round-off; the verdict just below it decides.
    min_friction_against_bisection(0x6d6d_6978, random_mixed_case, CASES / 4, 0);
}

#[test]
fn open_grasps_certify_a_wrench_no_forces_hold() {
    let mut rng = SplitMix::new(0x6365_7274);
    let mut open = 0;
    for case_no in 0..CASES {
        let case = random_case(&mut rng, case_no);
        let mut s = case.solver();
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

// ---- Epsilon of frictionless and soft contacts against brute-force hulls ----

/// Calls `f` with every `k`-subset of `0..n`, in lexicographic order.
fn for_each_subset(n: usize, k: usize, mut f: impl FnMut(&[usize])) {
    let mut idx: Vec<usize> = (0..k).collect();
    loop {
        f(&idx);
        let Some(j) = (0..k).rev().find(|&j| idx[j] < n - k + j) else {
            return;
        };
        idx[j] += 1;
        for l in j + 1..k {
            idx[l] = idx[l - 1] + 1;
        }
    }
}

/// A unit vector orthogonal to five 6-vectors, `None` when they span less than five dimensions.
fn normal_to(vectors: &[[f64; 6]]) -> Option<[f64; 6]> {
    let m = nalgebra::Matrix6::from_fn(|r, c| if r < 5 { vectors[r][c] } else { 0.0 });
    let svd = m.svd(false, true);
    let v_t = svd.v_t.unwrap();
    let mut order: Vec<usize> = (0..6).collect();
    order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let largest = svd.singular_values[order[0]];
    if svd.singular_values[order[4]] <= 1e-9 * largest {
        return None;
    }
    Some(std::array::from_fn(|c| v_t[(order[5], c)]))
}

/// The distance from the origin (inside) to the nearest facet of the convex hull of `points`:
/// every hyperplane through 6 of them with all of them on one side.
fn hull_distance(points: &[[f64; 6]]) -> f64 {
    let size = points.iter().map(|p| norm(p)).fold(0.0, f64::max);
    let mut best = f64::INFINITY;
    for_each_subset(points.len(), 6, |s| {
        let p0 = points[s[0]];
        let diffs: Vec<[f64; 6]> = s[1..]
            .iter()
            .map(|&j| std::array::from_fn(|k| points[j][k] - p0[k]))
            .collect();
        let Some(u) = normal_to(&diffs) else { return };
        let offset = dot(&u, &p0);
        let side: Vec<f64> = points.iter().map(|p| dot(&u, p) - offset).collect();
        let tol = 1e-10 * size;
        if side.iter().all(|&x| x <= tol) || side.iter().all(|&x| x >= -tol) {
            best = best.min(offset.abs());
        }
    });
    best
}

/// The distance from the origin to the nearest facet of the zonotope `sum_i [0, 1] c_i` (the
/// L-infinity space of frictionless contacts): its facet normals are orthogonal to five of the
/// `c_i`, at the support `sum_i max(0, u . c_i)`.
fn zonotope_distance(generators: &[[f64; 6]]) -> f64 {
    let mut best = f64::INFINITY;
    for_each_subset(generators.len(), 5, |s| {
        let five: Vec<[f64; 6]> = s.iter().map(|&j| generators[j]).collect();
        let Some(u) = normal_to(&five) else { return };
        for sign in [1.0, -1.0] {
            let h: f64 = generators.iter().map(|c| (sign * dot(&u, c)).max(0.0)).sum();
            best = best.min(h);
        }
    });
    best
}

/// The wrench `G_i e` of contact `i`'s local force `e` (model coordinates), torques over `scale`.
fn contact_wrench(case: &Case, i: usize, e: &[f64], scale: f64) -> [f64; 6] {
    let o = case.offset(i);
    std::array::from_fn(|r| {
        let w: f64 = e.iter().enumerate().map(|(c, x)| case.g[r + 6 * (o + c)] * x).sum();
        if r < 3 { w } else { w / scale }
    })
}

/// A polyhedral model's epsilon: exact (its bounds equal to round-off), `want` to 1e-9.
fn assert_epsilon(s: &mut Solver, norm: QualityNorm, torque_scale: f64, want: f64, label: &str) {
    let (lo, hi) = s.epsilon_quality(norm, torque_scale).unwrap();
    assert!(hi - lo <= 1e-12 * hi + 1e-14, "{label}: {lo} {hi}");
    assert!(close(lo, want, 1e-9), "{label}: {lo} vs {want}");
}

#[test]
fn frictionless_epsilon_is_the_distance_to_the_hull_of_the_contact_wrenches() {
    let mut rng = SplitMix::new(0x6570_6672);
    let mut checked = 0;
    for case_no in 0..400 {
        let n = rng.int(7, 9);
        let case = frictionless_case(&mut rng, n, FrictionModel::OuterPyramid);
        let mut s = case.solver();
        if !s.force_closure().unwrap().closed {
            continue;
        }
        let scale = case.length;
        let c: Vec<[f64; 6]> = (0..n).map(|i| contact_wrench(&case, i, &[1.0], scale)).collect();
        for (norm, want) in [
            (QualityNorm::L1, hull_distance(&c)),
            (QualityNorm::LInfinity, zonotope_distance(&c)),
        ] {
            assert_epsilon(&mut s, norm, scale, want, &format!("case {case_no} {norm:?}"));
        }
        checked += 1;
        if checked == 30 {
            break;
        }
    }
    assert!(checked >= 20, "{checked}");
}

#[test]
fn soft_pyramid_epsilon_is_the_distance_to_the_hull_of_its_vertex_wrenches() {
    // With m = 4 the soft finger's pyramid is a box in (ft1, ft2, tau'): |ft1|, |ft2|, |tau'| <= mu' fn
    // (tau = gamma / mu tau'), mu' = mu outer and mu / sqrt 3 inner (the box's circumradius is
    // sqrt 3). The L1 space is the hull of its eight vertices' wrenches per contact (and of a
    // frictionless contact's normal).
    let mut rng = SplitMix::new(0x7370_6570);
    let mut checked = 0;
    for case_no in 0..200 {
        let n = rng.int(2, 3);
        let object = Object::random(&mut rng);
        let contacts = random_contacts(&mut rng, &object, n + 1, (0.5, 1.5));
        let mut models: Vec<Model> = (0..n)
            .map(|_| Model::Soft {
                torsion: object.scale * rng.log_range(-1.5, -0.5),
            })
            .collect();
        models.push(if rng.chance(0.5) {
            Model::Frictionless
        } else {
            Model::Hard
        });
        let inner = case_no % 2 == 1;
        let case = Case {
            g: mixed_grasp_matrix(&contacts, &models),
            contacts,
            models,
            model: if inner {
                FrictionModel::InnerPyramid
            } else {
                FrictionModel::OuterPyramid
            },
            faces: 4,
            length: object.scale,
        };
        let mut s = case.solver();
        if !s.force_closure().unwrap().closed {
            continue;
        }
        let shrink = if inner { 1.0 / 3f64.sqrt() } else { 1.0 };
        let mut points = vec![];
        for (i, (c, model)) in case.contacts.iter().zip(&case.models).enumerate() {
            let mu = c.friction * shrink;
            let signs = [1.0, -1.0];
            match *model {
                Model::Soft { torsion } => {
                    for a in signs {
                        for b in signs {
                            for t in signs {
                                let e = [1.0, a * mu, b * mu, t * torsion * shrink];
                                points.push(contact_wrench(&case, i, &e, case.length));
                            }
                        }
                    }
                }
                Model::Hard => {
                    // The 4-faced pyramid's edges (inner: mu cos(pi / 4) on the faces).
                    let r = if inner { c.friction } else { c.friction * 2f64.sqrt() };
                    for j in 0..4 {
                        let phi = (2 * j + 1) as f64 * PI / 4.0;
                        points.push(contact_wrench(
                            &case,
                            i,
                            &[1.0, r * phi.cos(), r * phi.sin()],
                            case.length,
                        ));
                    }
                }
                _ => points.push(contact_wrench(&case, i, &[1.0], case.length)),
            }
        }
        let want = hull_distance(&points);
        let label = format!("case {case_no} {:?}", case.models);
        assert_epsilon(&mut s, QualityNorm::L1, case.length, want, &label);
        checked += 1;
        if checked == 20 {
            break;
        }
    }
    assert!(checked >= 10, "{checked}");
}

#[test]
fn epsilon_orders_the_soft_models_and_the_norms() {
    // Inner soft pyramid within the elliptic set within the outer one (same m), and the L1 space
    // within the L-infinity one, on mixed grasps: the epsilons are ordered the same way, the
    // elliptic model's interval holds between the fine pyramids', and it is 1e-6 wide. Up to
    // 64 azimuths (2048 vertices per soft finger), every pyramid's epsilon is exact.
    let mut rng = SplitMix::new(0x6f72_6473);
    let (mut positive, mut widths) = (0, vec![]);
    for case_no in 0..60 {
        let case = random_mixed_case(&mut rng, case_no);
        let torque_scale = case.length;
        for norm in [QualityNorm::L1, QualityNorm::LInfinity] {
            let eps = |model, faces| {
                Solver::with_models(&case.contacts, &case.models, &settings(model, faces))
                    .unwrap()
                    .epsilon_quality(norm, torque_scale)
                    .unwrap_or_else(|e| panic!("case {case_no} {norm:?} {model:?} {faces}: {e:?} {:?}", case.models))
            };
            let cone = eps(FrictionModel::ExactCone, 4);
            assert!(cone.0 <= cone.1, "case {case_no} {norm:?}: {cone:?}");
            for faces in [4, 8, 16, 64] {
                let (inner, outer) = (
                    eps(FrictionModel::InnerPyramid, faces),
                    eps(FrictionModel::OuterPyramid, faces),
                );
                for (lo, hi) in [inner, outer] {
                    assert!(hi - lo <= 1e-12 * hi + 1e-14, "case {case_no} {norm:?}: {lo} {hi}");
                }
                assert!(
                    inner.1 <= cone.1 * (1.0 + 1e-12) + 1e-14,
                    "case {case_no} {norm:?} m {faces}: {inner:?} {cone:?}"
                );
                assert!(
                    cone.0 <= outer.0 * (1.0 + 1e-12) + 1e-14,
                    "case {case_no} {norm:?} m {faces}: {cone:?} {outer:?}"
                );
            }
            if cone.1 > 0.0 {
                positive += 1;
                widths.push((cone.1 - cone.0) / cone.1);
            }
        }
        let outer = |norm| {
            Solver::with_models(&case.contacts, &case.models, &settings(FrictionModel::OuterPyramid, 8))
                .unwrap()
                .epsilon_quality(norm, torque_scale)
                .unwrap()
        };
        let (l1, linf) = (outer(QualityNorm::L1), outer(QualityNorm::LInfinity));
        assert!(
            l1.0 <= linf.1 * (1.0 + 1e-12) + 1e-14,
            "case {case_no}: {l1:?} {linf:?}"
        );
    }
    widths.sort_by(f64::total_cmp);
    println!(
        "{positive} positive elliptic epsilons, intervals relative to the upper bound: median {:.1e}, largest {:.1e}",
        widths[widths.len() / 2],
        widths[widths.len() - 1]
    );
    assert!(positive >= 20, "{positive}");
    // The rounds of inscribed polytopes reach the C ABI's width for soft fingers too.
    assert!(widths[widths.len() - 1] <= 1e-6, "{:.3e}", widths[widths.len() - 1]);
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
