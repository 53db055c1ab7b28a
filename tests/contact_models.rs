//! Soft fingers, frictionless contacts and mixed grasps against an independent reference: the
//! `clarabel` QP on the force-space problem written here from the documented models (the
//! torsion as the moment `tau`, its grasp-matrix column `[0; n]`, the objective
//! `sum fn^2 + ft1^2 + ft2^2 + (mu tau / gamma)^2`, the soft pyramids' face grid of
//! docs/design.md §7), and closed forms.

mod common;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use common::{Object, SplitMix, random_contacts, soft_faces};
use graspforce::{Contact, ContactModel, Error, FrictionModel, Settings, Solver, Status};
use std::f64::consts::PI;

/// The inner soft pyramid's `mu' / mu`: one over the largest vertex radius of the polytope
/// `c . x <= 1` over the faces, found by brute force over triples of faces (small `m` only).
fn soft_inner_scale(m: u32) -> f64 {
    let faces = soft_faces(m);
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let cross = |a: &[f64; 3], b: &[f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let mut radius = 0.0f64;
    for (i, a) in faces.iter().enumerate() {
        for (j, b) in faces.iter().enumerate().skip(i + 1) {
            for c in faces.iter().skip(j + 1) {
                let det = dot(a, &cross(b, c));
                if det.abs() < 1e-9 {
                    continue;
                }
                let t = [cross(b, c), cross(c, a), cross(a, b)];
                let v: [f64; 3] = std::array::from_fn(|k| (t[0][k] + t[1][k] + t[2][k]) / det);
                if faces.iter().all(|d| dot(d, &v) <= 1.0 + 1e-9) {
                    radius = radius.max(dot(&v, &v).sqrt());
                }
            }
        }
    }
    1.0 / radius
}

/// One mixed grasp as the reference sees it.
struct Grasp {
    contacts: Vec<Contact>,
    models: Vec<ContactModel>,
    settings: Settings,
    wrench: [f64; 6],
}

fn components(models: &[ContactModel]) -> usize {
    models.iter().map(ContactModel::components).sum()
}

/// What clarabel says: the optimal objective, or infeasible, or unclear.
#[derive(Debug)]
enum Verdict {
    Optimal(f64),
    Infeasible,
    Unclear(SolverStatus),
}

/// `min sum fn^2 + ft^2 + (mu tau / gamma)^2  s.t.  G f = -w`, every model's set (pyramid rows,
/// or with the exact cone `(mu fn, ft1, ft2[, mu tau / gamma])` in a second-order cone) and the
/// normal-force limits, solved by clarabel on the grasp matrix `g` (6 x columns).
fn reference(grasp: &Grasp, g: &[f64], tol: f64) -> Verdict {
    let s = &grasp.settings;
    let m = s.pyramid_faces;
    let inner = s.friction_model == FrictionModel::InnerPyramid;
    let cone = s.friction_model == FrictionModel::ExactCone;
    // Second-order cones, appended after the linear rows: (columns, their coefficients).
    let mut socs: Vec<Vec<(usize, f64)>> = vec![];
    let cols = g.len() / 6;
    let scale = grasp.wrench.iter().fold(0.0f64, |a, x| a.max(x.abs())).max(1e-300);
    let (mut ri, mut ci, mut vi, mut b) = (vec![], vec![], vec![], vec![]);
    for r in 0..6 {
        for c in 0..cols {
            if g[r + 6 * c] != 0.0 {
                ri.push(r);
                ci.push(c);
                vi.push(g[r + 6 * c]);
            }
        }
        b.push(-grasp.wrench[r] / scale);
    }
    let mut rows = 6;
    let mut weights = vec![1.0; cols];
    let mut push = |row: &[(usize, f64)], rhs: f64, b: &mut Vec<f64>, rows: &mut usize| {
        for &(c, v) in row {
            ri.push(*rows);
            ci.push(c);
            vi.push(v);
        }
        b.push(rhs / scale);
        *rows += 1;
    };
    let mut o = 0;
    for (contact, model) in grasp.contacts.iter().zip(&grasp.models) {
        let mu = contact.friction;
        match *model {
            ContactModel::Hard if cone => socs.push(vec![(o, mu), (o + 1, 1.0), (o + 2, 1.0)]),
            ContactModel::Soft { torsion } if cone => {
                socs.push(vec![(o, mu), (o + 1, 1.0), (o + 2, 1.0), (o + 3, mu / torsion)]);
                weights[o + 3] = (mu / torsion).powi(2);
            }
            ContactModel::Hard => {
                let mu_face = if inner { mu * (PI / f64::from(m)).cos() } else { mu };
                for k in 0..m {
                    let t = 2.0 * PI * f64::from(k) / f64::from(m);
                    push(
                        &[(o, -mu_face), (o + 1, t.cos()), (o + 2, t.sin())],
                        0.0,
                        &mut b,
                        &mut rows,
                    );
                }
            }
            ContactModel::Soft { torsion } => {
                let mu_face = if inner { mu * soft_inner_scale(m) } else { mu };
                for c in soft_faces(m) {
                    // c . (ft1, ft2, mu tau / gamma) <= mu' fn.
                    let row = [
                        (o, -mu_face),
                        (o + 1, c[0]),
                        (o + 2, c[1]),
                        (o + 3, c[2] * mu / torsion),
                    ];
                    push(&row, 0.0, &mut b, &mut rows);
                }
                weights[o + 3] = (mu / torsion).powi(2);
            }
            ContactModel::Frictionless => push(&[(o, -1.0)], 0.0, &mut b, &mut rows),
            _ => unreachable!("the three models"),
        }
        if s.min_normal_force > 0.0 {
            push(&[(o, -1.0)], -s.min_normal_force, &mut b, &mut rows);
        }
        if s.max_normal_force.is_finite() {
            push(&[(o, 1.0)], s.max_normal_force, &mut b, &mut rows);
        }
        o += model.components();
    }
    let mut cones = vec![SupportedConeT::ZeroConeT(6), SupportedConeT::NonnegativeConeT(rows - 6)];
    for soc in &socs {
        // The slack -A f = (mu fn, ft1, ...) lies in the cone.
        for &(c, v) in soc {
            ri.push(rows);
            ci.push(c);
            vi.push(-v);
            b.push(0.0);
            rows += 1;
        }
        cones.push(SupportedConeT::SecondOrderConeT(soc.len()));
    }
    let a = CscMatrix::new_from_triplets(rows, cols, ri, ci, vi);
    let mut p = CscMatrix::identity(cols);
    for (x, w) in p.nzval.iter_mut().zip(&weights) {
        *x = 2.0 * w;
    }
    let settings = DefaultSettings {
        verbose: false,
        max_iter: 400,
        tol_gap_abs: tol,
        tol_gap_rel: tol,
        tol_feas: tol,
        tol_ktratio: 1e-2 * tol,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &vec![0.0; cols], &a, &b, &cones, settings).expect("clarabel setup");
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved => Verdict::Optimal(solver.solution.obj_val * scale * scale),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Verdict::Infeasible,
        other => Verdict::Unclear(other),
    }
}

/// The grasp matrix of the documented models, built here: hard `[n; p x n], [t1; p x t1],
/// [t2; p x t2]`, soft also `[0; n]`, frictionless `[n; p x n]` alone.
fn grasp_matrix(grasp: &Grasp) -> Vec<f64> {
    let mut g = vec![];
    for (c, model) in grasp.contacts.iter().zip(&grasp.models) {
        let frame = graspforce::contact_frame(&c.normal, &c.tangent).expect("valid frame");
        let column = |e: &[f64; 3]| {
            let p = c.position;
            [
                e[0],
                e[1],
                e[2],
                p[1] * e[2] - p[2] * e[1],
                p[2] * e[0] - p[0] * e[2],
                p[0] * e[1] - p[1] * e[0],
            ]
        };
        let axes = if *model == ContactModel::Frictionless { 1 } else { 3 };
        for e in &frame[..axes] {
            g.extend(column(e));
        }
        if let ContactModel::Soft { .. } = model {
            g.extend([0.0, 0.0, 0.0, frame[0][0], frame[0][1], frame[0][2]]);
        }
    }
    g
}

fn random_model(rng: &mut SplitMix) -> ContactModel {
    match rng.int(0, 4) {
        0 | 1 => ContactModel::Hard,
        2 | 3 => ContactModel::Soft {
            torsion: rng.log_range(0.005, 0.2),
        },
        _ => ContactModel::Frictionless,
    }
}

fn random_grasp(seed: u64) -> Grasp {
    let mut rng = SplitMix::new(seed);
    let object = Object::random(&mut rng);
    // 2 to 20 contacts, larger grasps likelier (the larger of two draws): about 10% of the
    // wrenches are then beyond the grasp.
    let n = rng.int(2, 20).max(rng.int(2, 20));
    let contacts = random_contacts(&mut rng, &object, n, (0.4, 1.2));
    let models = (0..n).map(|_| random_model(&mut rng)).collect();
    let mut settings = Settings {
        friction_model: [
            FrictionModel::OuterPyramid,
            FrictionModel::InnerPyramid,
            FrictionModel::ExactCone,
        ][rng.int(0, 2)],
        pyramid_faces: [3, 4, 6, 8, 12][rng.int(0, 4)],
        ..Settings::default()
    };
    if rng.chance(0.3) {
        settings.min_normal_force = rng.range(0.01, 0.3);
    }
    if rng.chance(0.15) {
        settings.max_normal_force = rng.range(1.0, 10.0);
    }
    let direction = rng.unit3();
    let torque = rng.unit3();
    let size = rng.log_range(0.1, 3.0);
    let wrench = [
        size * direction[0],
        size * direction[1],
        size * direction[2],
        0.03 * size * torque[0],
        0.03 * size * torque[1],
        0.03 * size * torque[2],
    ];
    Grasp {
        contacts,
        models,
        settings,
        wrench,
    }
}

#[test]
fn mixed_grasps_agree_with_clarabel() {
    const CASES: u64 = 500;
    let (mut optimal, mut infeasible, mut unclear, mut elliptic) = (0, 0, 0, 0);
    let mut failures = vec![];
    for seed in 0..CASES {
        let grasp = random_grasp(seed);
        let g = grasp_matrix(&grasp);
        elliptic += usize::from(grasp.settings.friction_model == FrictionModel::ExactCone);
        let mut solver = Solver::with_models(&grasp.contacts, &grasp.models, &grasp.settings).expect("valid grasp");
        assert_eq!(solver.num_forces(), components(&grasp.models));
        assert_eq!(solver.grasp_matrix().len(), g.len());
        let built = common::max_abs_diff(solver.grasp_matrix(), &g);
        assert!(built < 1e-14, "seed {seed}: grasp matrix differs by {built}");
        solver.set_wrench(&grasp.wrench).unwrap();
        let report = solver.solve();
        // At 1e-12, or where clarabel cannot get there, at 1e-10 (still tighter than the
        // comparison's 1e-8).
        let verdict = match reference(&grasp, &g, 1e-12) {
            Verdict::Unclear(_) => reference(&grasp, &g, 1e-10),
            v => v,
        };
        match (verdict, report.status) {
            (Verdict::Optimal(want), Status::Optimal) => {
                optimal += 1;
                let f = solver.forces().unwrap();
                let got = objective(&grasp, f);
                let gap = (got - want).abs() / want.max(1e-300);
                if gap > 1e-8 {
                    failures.push(format!(
                        "seed {seed}: objective {got:e} vs clarabel {want:e} (gap {gap:e})"
                    ));
                }
                assert!(
                    (report.force_norm - got.sqrt()).abs() <= 1e-12 * got.sqrt(),
                    "seed {seed}"
                );
                let exact = exact_set_violation(&grasp, f);
                let diff = (report.cone_violation - exact).abs();
                assert!(
                    diff <= 1e-12 * (1.0 + report.force_norm),
                    "seed {seed}: {report:?} vs {exact:e}"
                );
            }
            (Verdict::Infeasible, Status::Infeasible(_)) => infeasible += 1,
            (Verdict::Unclear(st), _) => {
                unclear += 1;
                eprintln!("seed {seed}: clarabel {st:?}, graspforce {:?}", report.status);
            }
            (v, s) => failures.push(format!("seed {seed}: clarabel {v:?}, graspforce {s:?}")),
        }
    }
    assert!(
        failures.is_empty(),
        "{} disagreements:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(unclear <= 5, "{unclear} cases clarabel could not decide");
    eprintln!("{optimal} optimal, {infeasible} infeasible, {unclear} undecided by clarabel; {elliptic} exact cone");
    assert!(elliptic > 100, "{elliptic} grasps on the exact cone");
    assert_eq!(optimal + infeasible + unclear, CASES as usize);
    assert!((25..=75).contains(&infeasible), "{infeasible} infeasible of {CASES}");
}

/// The largest violation of the contacts' exact sets, as the report defines it:
/// `||ft|| - mu fn`, `||(ft, mu tau / gamma)|| - mu fn`, `-fn`.
fn exact_set_violation(grasp: &Grasp, f: &[f64]) -> f64 {
    let mut o = 0;
    let mut worst = 0.0f64;
    for (c, model) in grasp.contacts.iter().zip(&grasp.models) {
        let mu = c.friction;
        let v = match *model {
            ContactModel::Hard => f[o + 1].hypot(f[o + 2]) - mu * f[o],
            ContactModel::Soft { torsion } => f[o + 1].hypot(f[o + 2]).hypot(mu * f[o + 3] / torsion) - mu * f[o],
            _ => -f[o],
        };
        worst = worst.max(v);
        o += model.components();
    }
    worst
}

/// `sum fn^2 + ft^2 + (mu tau / gamma)^2` of forces in the models' components.
fn objective(grasp: &Grasp, f: &[f64]) -> f64 {
    let mut o = 0;
    let mut sum = 0.0;
    for (c, model) in grasp.contacts.iter().zip(&grasp.models) {
        for k in 0..model.components() {
            let weight = match (model, k) {
                (ContactModel::Soft { torsion }, 3) => (c.friction / torsion).powi(2),
                _ => 1.0,
            };
            sum += weight * f[o + k] * f[o + k];
        }
        o += model.components();
    }
    sum
}

/// Two soft fingers on opposite sides of a box, along x, squeezing it.
fn pinch(torsion: f64, settings: &Settings) -> Solver {
    let contacts = [
        common::contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.5),
        common::contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.5),
    ];
    Solver::with_models(&contacts, &[ContactModel::Soft { torsion }; 2], settings).unwrap()
}

/// A moment `T` about the fingers' axis, no other load: each finger takes `tau = T / 2` with
/// `fn = T / (2 gamma)` (the outer pyramid has the elliptic set's pure-torsion face: the same
/// optimum; the inner one needs `R` times the normal force). Hard fingers cannot hold it.
#[test]
fn soft_pinch_holds_a_moment_about_its_axis() {
    let (gamma, moment) = (0.02, 0.3);
    for (model, factor) in [
        (FrictionModel::OuterPyramid, 1.0),
        (FrictionModel::InnerPyramid, 1.0 / soft_inner_scale(8)),
        (FrictionModel::ExactCone, 1.0),
    ] {
        let settings = Settings {
            friction_model: model,
            pyramid_faces: 8,
            ..Settings::default()
        };
        let mut solver = pinch(gamma, &settings);
        solver.set_wrench(&[0.0, 0.0, 0.0, moment, 0.0, 0.0]).unwrap();
        assert_eq!(solver.solve().status, Status::Optimal, "{model:?}");
        let f = solver.forces().unwrap();
        assert_eq!(f.len(), 8);
        let want_fn = factor * moment / (2.0 * gamma);
        for i in 0..2 {
            let fi = &f[4 * i..4 * i + 4];
            assert!((fi[0] - want_fn).abs() < 1e-9 * want_fn, "{model:?} finger {i}: {fi:?}");
            assert!(fi[1].abs() < 1e-9 && fi[2].abs() < 1e-9, "{fi:?}");
            assert!((fi[3].abs() - moment / 2.0).abs() < 1e-9, "{fi:?}");
        }
        // G f = -w for the returned moment: both torsions turn the object the same way.
        let mut object = [0.0; 6];
        for (c, &x) in solver.grasp_matrix().chunks(6).zip(f) {
            for r in 0..6 {
                object[r] += c[r] * x;
            }
        }
        assert!((object[3] + moment).abs() < 1e-9, "{object:?}");
    }
    let hard = [
        common::contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.5),
        common::contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.5),
    ];
    let mut solver = Solver::new(&hard, &Settings::default()).unwrap();
    solver.set_wrench(&[0.0, 0.0, 0.0, moment, 0.0, 0.0]).unwrap();
    assert!(matches!(solver.solve().status, Status::Infeasible(_)));
}

/// Squeezing with `F` (the normal force held at `F`), the elliptic model's and the outer
/// pyramid's pinch hold moments about its axis up to `2 gamma F` and no more.
#[test]
fn soft_pinch_moment_limit_is_two_gamma_f() {
    let (gamma, squeeze) = (0.05, 2.0);
    for model in [FrictionModel::OuterPyramid, FrictionModel::ExactCone] {
        let settings = Settings {
            friction_model: model,
            pyramid_faces: 8,
            min_normal_force: squeeze,
            max_normal_force: squeeze,
            ..Settings::default()
        };
        let mut solver = pinch(gamma, &settings);
        let limit = 2.0 * gamma * squeeze;
        let twist = |s: f64| [0.0, 0.0, 0.0, limit * s, 0.0, 0.0];
        solver.set_wrench(&twist(1.0 - 1e-9)).unwrap();
        assert_eq!(solver.solve().status, Status::Optimal, "{model:?}");
        solver.set_wrench(&twist(1.0 + 1e-6)).unwrap();
        assert!(matches!(solver.solve().status, Status::Infeasible(_)), "{model:?}");
    }
}

/// Frictionless contacts hold `w` exactly when `-w` is a non-negative combination of their
/// wrenches `(n_i, p_i x n_i)`: here a box's six faces, one contact each, hold any force but
/// no moment about an axis through the contacts... and a tangential push on a single contact
/// pair is refused.
#[test]
fn frictionless_contacts_push_only() {
    let faces = [
        ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
        ([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        ([0.0, -1.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [0.0, -1.0, 0.0]),
        ([0.0, 0.0, -1.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]),
    ];
    let contacts: Vec<Contact> = faces
        .iter()
        .map(|&(p, n)| common::contact(p, n, [0.0; 3], f64::NAN))
        .collect();
    let models = vec![ContactModel::Frictionless; 6];
    let mut solver = Solver::with_models(&contacts, &models, &Settings::default()).unwrap();
    assert_eq!(solver.num_forces(), 6);
    // Gravity: held by the bottom face alone, fn = 1 (the others push nothing).
    solver.set_wrench(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.0]).unwrap();
    assert_eq!(solver.solve().status, Status::Optimal);
    let f = solver.forces().unwrap();
    let want = [0.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    assert!(common::max_abs_diff(f, &want) < 1e-12, "{f:?}");
    // Every contact wrench passes through the centre: no moment can be held.
    solver.set_wrench(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.1]).unwrap();
    assert!(matches!(solver.solve().status, Status::Infeasible(_)));
    // Two opposed frictionless contacts: no force along the face.
    let mut pair = Solver::with_models(&contacts[..2], &models[..2], &Settings::default()).unwrap();
    pair.set_wrench(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.0]).unwrap();
    assert!(matches!(pair.solve().status, Status::Infeasible(_)));
    pair.set_wrench(&[-1.0, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
    assert_eq!(pair.solve().status, Status::Optimal);
    assert!(common::max_abs_diff(pair.forces().unwrap(), &[1.0, 0.0]) < 1e-12);
}

#[test]
fn bad_models_are_refused_naming_the_contact() {
    let contacts = common::report_contacts();
    for torsion in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e101] {
        let models = [ContactModel::Hard, ContactModel::Soft { torsion }, ContactModel::Hard];
        match Solver::with_models(&contacts, &models, &Settings::default()) {
            Err(Error::InvalidArgument(m)) => assert!(m.contains("contact 1") && m.contains("torsion"), "{m}"),
            other => panic!("torsion {torsion}: {other:?}"),
        }
    }
    match Solver::with_models(&contacts, &[ContactModel::Hard; 2], &Settings::default()) {
        Err(Error::InvalidArgument(m)) => assert!(m.contains("2 contact models given for 3 contacts"), "{m}"),
        other => panic!("{other:?}"),
    }
    // A frictionless contact's friction is not checked; a hard one's is.
    let mut c = contacts;
    c[2].friction = -1.0;
    let models = [ContactModel::Hard, ContactModel::Hard, ContactModel::Frictionless];
    assert!(Solver::with_models(&c, &models, &Settings::default()).is_ok());
    let models = [
        ContactModel::Frictionless,
        ContactModel::Frictionless,
        ContactModel::Hard,
    ];
    assert!(
        matches!(Solver::with_models(&c, &models, &Settings::default()), Err(Error::InvalidArgument(m)) if m.contains("contact 2"))
    );
}

/// Warm starts with mixed models: a trajectory of wrenches solved warm equals each solved cold.
#[test]
fn warm_and_cold_solves_agree_on_mixed_grasps() {
    for seed in 1000..1040 {
        let grasp = random_grasp(seed);
        let mut warm = Solver::with_models(&grasp.contacts, &grasp.models, &grasp.settings).unwrap();
        let mut cold = warm.clone();
        for step in 0..5 {
            let t = 0.3 * f64::from(step);
            let w = grasp.wrench.map(|x| x * (1.0 + 0.1 * t.sin()));
            warm.set_wrench(&w).unwrap();
            cold.set_wrench(&w).unwrap();
            cold.reset_warm_start();
            let (a, b) = (warm.solve(), cold.solve());
            assert_eq!(
                std::mem::discriminant(&a.status),
                std::mem::discriminant(&b.status),
                "seed {seed}"
            );
            if a.status == Status::Optimal {
                let d = common::max_abs_diff(warm.forces().unwrap(), cold.forces().unwrap());
                assert!(d <= 1e-9 * (1.0 + a.force_norm), "seed {seed} step {step}: {d:e}");
            }
        }
    }
}

/// A soft pinch holding a load that twists it about the fingers' axis and pulls it sideways:
/// the outer pyramids' optima rise to the elliptic one as `m` doubles (nested face sets), the
/// inner ones fall to it. Prints the table of docs/design.md §8 with `--nocapture`.
#[test]
fn soft_pyramid_optima_move_monotonically_to_the_elliptic_one() {
    let wrench = [0.0, 0.3, -1.0, 0.02, 0.0, 0.0];
    let norm = |model: FrictionModel, m: u32| {
        let settings = Settings {
            friction_model: model,
            pyramid_faces: m,
            ..Settings::default()
        };
        let mut solver = pinch(0.02, &settings);
        solver.set_wrench(&wrench).unwrap();
        let report = solver.solve();
        assert_eq!(report.status, Status::Optimal, "{model:?} m = {m}");
        report.force_norm
    };
    let elliptic = norm(FrictionModel::ExactCone, 12);
    println!("| m | faces | outer pyramid | inner pyramid |");
    println!("|---|---|---|---|");
    let (mut outer_before, mut inner_before) = (0.0, f64::INFINITY);
    for m in [4u32, 8, 16, 32, 64, 128, 256] {
        let (outer, inner) = (
            norm(FrictionModel::OuterPyramid, m),
            norm(FrictionModel::InnerPyramid, m),
        );
        println!("| {m} | {} | {outer:.10} | {inner:.10} |", soft_faces(m).len());
        let slack = 1e-12 * elliptic;
        assert!(
            outer_before <= outer + slack && outer <= elliptic + slack,
            "outer m = {m}: {outer}"
        );
        assert!(
            inner_before + slack >= inner && inner + slack >= elliptic,
            "inner m = {m}: {inner}"
        );
        (outer_before, inner_before) = (outer, inner);
    }
    println!("| elliptic | | {elliptic:.10} | {elliptic:.10} |");
    // The finest pyramids bracket the elliptic optimum to 1e-3 of it.
    assert!(
        (inner_before - outer_before) < 1e-3 * elliptic,
        "{outer_before} .. {inner_before}"
    );
}

/// Solves of mixed grasps on four threads, each with its own solvers, are bitwise those of one
/// thread.
#[test]
fn mixed_grasps_solve_bitwise_alike_on_every_thread() {
    let run = || -> Vec<u64> {
        let mut bits = vec![];
        for seed in 2000..2060 {
            let grasp = random_grasp(seed);
            let mut solver = Solver::with_models(&grasp.contacts, &grasp.models, &grasp.settings).unwrap();
            solver.set_wrench(&grasp.wrench).unwrap();
            let report = solver.solve();
            bits.push(report.force_norm.to_bits());
            if let Ok(f) = solver.forces() {
                bits.extend(f.iter().map(|x| x.to_bits()));
            }
        }
        bits
    };
    let alone = run();
    let threads: Vec<_> = (0..4).map(|_| std::thread::spawn(run)).collect();
    for t in threads {
        assert_eq!(t.join().unwrap(), alone);
    }
}
