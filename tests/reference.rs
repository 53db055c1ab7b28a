//! An independent reference: the `clarabel` conic solver on the force-space problem of docs/design.md §1,
//! `min ||f||^2  s.t.  G f = -w,  pyramid faces,  fmin <= fn <= fmax`, against graspforce's exact
//! method on hundreds of seeded random grasps (2..20 contacts on random convex objects, 3..64
//! faces, both pyramids, normal-force limits, feasible and infeasible wrenches), and the default
//! (the dual Newton method, handing over to the active set) against `Method::ActiveSet` alone.
//!
//! Run with `cargo test --release --test reference -- --nocapture` to see the summary line.

mod common;
use common::clarabel::{Friction, Reference, tolerances};
use common::*;
use graspforce::{Contact, FrictionModel, Method, Settings, Solver, Status};

/// Cases compared (not counting the regenerated borderline ones).
const CASES: usize = 1000;
/// Fixed seed of the whole run.
const SEED: u64 = 0x6772_6173_7066_6f72;
/// Relative gap allowed between the two optimal objectives `||f||^2`.
const OBJECTIVE_GAP: f64 = 1e-10;
/// Relative difference allowed between the default's forces and `Method::ActiveSet`'s.
const ALONE_FORCE_GAP: f64 = 1e-9;
/// Relative perturbation of `mu`, `fmin` and `fmax` used to prove a free case's verdict clear.
const MARGIN: f64 = 1e-3;

/// How the wrench of a case was made, hence what its verdict must be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// `w = -G f0` with `f0` strictly inside every constraint: feasible with a margin.
    Feasible,
    /// A random wrench: whatever the verdict, it is proven clear by perturbing the model.
    Free,
    /// Every contact has an `fmax`, the wrench's force is 3 times what they can produce together.
    TooHeavy,
    /// Two contacts (always collinear), plus a torque about their axis: `w` is outside range(G).
    AxisTorque,
    /// All friction pyramids lie inside one open half-space `d . f > 0`, the wrench's force points
    /// along `+d`, so `sum f_i = -w_F` is impossible.
    HalfSpace,
}

#[derive(Clone, Debug)]
struct Case {
    kind: Kind,
    contacts: Vec<Contact>,
    settings: Settings,
    /// Per-contact limits set with `set_normal_force_limits` (replacing the settings' ones).
    per_contact: Option<(Vec<f64>, Vec<f64>)>,
    wrench: [f64; 6],
    /// Build the solver from the test's own grasp matrix instead of the geometry.
    from_matrix: bool,
    /// Length scale of the object.
    scale: f64,
    /// Force level of the case (interior forces, limits and wrenches are drawn around it).
    magnitude: f64,
}

impl Case {
    fn models(&self) -> Vec<ContactModel> {
        let s = &self.settings;
        self.contacts
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let (fmin, fmax) = match &self.per_contact {
                    Some((lo, hi)) => (lo[i], hi[i]),
                    None => (s.min_normal_force, s.max_normal_force),
                };
                ContactModel {
                    mu_face: face_mu(s.friction_model, c.friction, s.pyramid_faces),
                    fmin,
                    fmax,
                }
            })
            .collect()
    }
}

/// Normal-force limits `(fmin, fmax)` for one contact at force level `m` (or none).
fn random_limits(rng: &mut SplitMix, m: f64, need_max: bool) -> (f64, f64) {
    let fmin = if rng.chance(0.5) { m * rng.range(0.05, 0.5) } else { 0.0 };
    let fmax = if need_max || rng.chance(0.5) {
        (2.0 * fmin).max(m * rng.range(1.5, 5.0))
    } else {
        f64::INFINITY
    };
    (fmin, fmax)
}

fn generate(seed: u64) -> Case {
    let mut rng = SplitMix::new(seed);
    let u = rng.uniform();
    let kind = if u < 0.05 {
        Kind::TooHeavy
    } else if u < 0.085 {
        Kind::AxisTorque
    } else if u < 0.12 {
        Kind::HalfSpace
    } else if u < 0.25 {
        Kind::Free
    } else {
        Kind::Feasible
    };
    let n = if kind == Kind::AxisTorque { 2 } else { rng.int(2, 20) };
    let faces = rng.int(3, 64) as u32;
    let friction_model = if rng.chance(0.5) {
        FrictionModel::OuterPyramid
    } else {
        FrictionModel::InnerPyramid
    };
    let object = Object::random(&mut rng);
    // HalfSpace: inward normals within 45 degrees of d, and edge slope mu' / cos(pi/m) <= 0.8 < 1.
    let (_, d) = object.surface_point(&mut rng);
    let contacts = if kind == Kind::HalfSpace {
        let mu_max = 0.8 * (std::f64::consts::PI / faces as f64).cos();
        let mut cs = Vec::with_capacity(n);
        while cs.len() < n {
            let (position, normal) = object.surface_point(&mut rng);
            if dot(&normal, &d) >= std::f64::consts::FRAC_1_SQRT_2 {
                cs.push(Contact {
                    position,
                    normal,
                    tangent: random_tangent(&mut rng, &normal),
                    friction: rng.range(0.05, mu_max),
                });
            }
        }
        cs
    } else {
        random_contacts(&mut rng, &object, n, (0.05, 1.5))
    };
    let need_max = kind == Kind::TooHeavy;
    let mut case = base_case(&mut rng, kind, contacts, faces, friction_model, object.scale, need_max);
    let models = case.models();
    let g = grasp_matrix_of(&case.contacts);
    let m = case.magnitude;
    match kind {
        Kind::Feasible => {
            let f0 = interior_forces(&mut rng, &models, m);
            case.wrench = wrench_balanced_by(&g, &f0);
        }
        Kind::Free => {
            let a = rng.range(0.5, 3.0) * m * (n as f64).sqrt();
            for k in 0..3 {
                case.wrench[k] = a * rng.normal();
                case.wrench[3 + k] = a * object.scale * rng.normal();
            }
        }
        Kind::TooHeavy => {
            let bound: f64 = models
                .iter()
                .map(|cm| cm.fmax * (1.0 + (cm.mu_face / (std::f64::consts::PI / faces as f64).cos()).powi(2)).sqrt())
                .sum();
            let dir = rng.unit3();
            for (k, dk) in dir.iter().enumerate() {
                case.wrench[k] = 3.0 * bound * dk;
                case.wrench[3 + k] = m * object.scale * rng.normal();
            }
        }
        Kind::AxisTorque => {
            let f0 = interior_forces(&mut rng, &models, m);
            case.wrench = wrench_balanced_by(&g, &f0);
            let p = (case.contacts[0].position, case.contacts[1].position);
            let axis: [f64; 3] = std::array::from_fn(|k| p.1[k] - p.0[k]);
            let len = norm(&axis);
            let t = rng.range(0.5, 2.0) * m * object.scale * if rng.chance(0.5) { 1.0 } else { -1.0 };
            for (wk, ak) in case.wrench[3..].iter_mut().zip(&axis) {
                *wk += t * ak / len;
            }
        }
        Kind::HalfSpace => {
            // Every pyramid force has d . f >= fn (cos 45 - 0.8 sin 45) > 0, but sum f_i = -w_F
            // would need d . (sum f_i) = -d . w_F < -0.2 m.
            let side = rng.unit3();
            let a = rng.range(0.5, 2.0);
            for k in 0..3 {
                case.wrench[k] = m * (a * d[k] + 0.3 * side[k]);
                case.wrench[3 + k] = m * object.scale * rng.normal();
            }
            assert!(dot(&case.wrench[..3], &d) >= 0.2 * m);
        }
    }
    case
}

fn base_case(
    rng: &mut SplitMix,
    kind: Kind,
    contacts: Vec<Contact>,
    faces: u32,
    friction_model: FrictionModel,
    scale: f64,
    need_max: bool,
) -> Case {
    let n = contacts.len();
    let m = rng.log_range(-1.0, 2.0);
    let mut settings = Settings {
        friction_model,
        pyramid_faces: faces,
        ..Settings::default()
    };
    let mut per_contact = None;
    let limits = rng.uniform();
    if limits < 0.3 || (need_max && limits < 0.6) {
        let (lo, hi) = random_limits(rng, m, need_max);
        settings.min_normal_force = lo;
        settings.max_normal_force = hi;
    } else if limits < 0.55 || need_max {
        let (lo, hi): (Vec<f64>, Vec<f64>) = (0..n).map(|_| random_limits(rng, m, need_max)).unzip();
        per_contact = Some((lo, hi));
    }
    Case {
        kind,
        contacts,
        settings,
        per_contact,
        wrench: [0.0; 6],
        from_matrix: rng.chance(0.2),
        scale,
        magnitude: m,
    }
}

/// Clarabel on the pyramid problem at tolerances 1e-12 (certificates 1e-10).
fn clarabel(g: &[f64], w: &[f64; 6], models: &[ContactModel], faces: u32, length: f64) -> Reference {
    let settings = tolerances(1e-12, 1e-10, Some(1e-10));
    common::clarabel::clarabel(g, w, models, Friction::Pyramid(faces), length, settings)
}

/// The verdict of clarabel on the case with every friction coefficient and limit moved by the
/// relative amount `t` towards looser (`t > 0`) or tighter (`t < 0`) constraints.
fn clarabel_perturbed(case: &Case, g: &[f64], t: f64) -> Option<bool> {
    let models: Vec<ContactModel> = case
        .models()
        .iter()
        .map(|cm| ContactModel {
            mu_face: cm.mu_face * (1.0 + t),
            fmin: cm.fmin * (1.0 - t),
            fmax: cm.fmax * (1.0 + t),
        })
        .collect();
    match clarabel(g, &case.wrench, &models, case.settings.pyramid_faces, case.scale) {
        Reference::Feasible(..) => Some(true),
        Reference::Infeasible => Some(false),
        Reference::Unclear(_) => None,
    }
}

/// Outcome of one compared case.
enum Compared {
    Feasible {
        gap: f64,
        force_gap: f64,
        /// Relative force difference from `Method::ActiveSet`.
        alone: f64,
    },
    Infeasible,
    /// Borderline: regenerate (the reason is printed).
    Skipped(String),
}

fn build_solver(case: &Case, g: &[f64]) -> Solver {
    let mut solver = if case.from_matrix {
        let mu: Vec<f64> = case.contacts.iter().map(|c| c.friction).collect();
        Solver::from_grasp_matrix(g, &mu, &case.settings).unwrap()
    } else {
        Solver::new(&case.contacts, &case.settings).unwrap()
    };
    if let Some((lo, hi)) = &case.per_contact {
        solver.set_normal_force_limits(lo, hi).unwrap();
    }
    solver
}

/// The default's verdict and forces `f` (empty when infeasible) against `Method::ActiveSet`'s on
/// the same case (the same verdict, forces equal to [`ALONE_FORCE_GAP`] relative); returns the
/// relative force difference.
fn active_set_alone(case: &Case, g: &[f64], f: &[f64], label: &str) -> f64 {
    let alone = Case {
        settings: Settings {
            method: Method::ActiveSet,
            ..case.settings
        },
        ..case.clone()
    };
    let mut solver = build_solver(&alone, g);
    solver.set_wrench(&case.wrench).unwrap();
    let report = solver.solve();
    if f.is_empty() {
        assert!(
            matches!(report.status, Status::Infeasible(_)),
            "{label}: the active set alone: {report:?}"
        );
        return 0.0;
    }
    assert_eq!(report.status, Status::Optimal, "{label}: the active set alone");
    let gap = rel_diff(f, solver.forces().unwrap());
    assert!(
        gap <= ALONE_FORCE_GAP,
        "{label}: forces differ from the active set's by {gap:e}"
    );
    gap
}

fn compare(case: &Case, label: &str) -> Compared {
    let g = grasp_matrix_of(&case.contacts);
    let models = case.models();
    let faces = case.settings.pyramid_faces;
    let w = &case.wrench;

    let mut solver = build_solver(case, &g);
    // The library's grasp matrix is the one docs/design.md §1 defines.
    let g_lib = solver.grasp_matrix();
    assert!(
        max_abs_diff(g_lib, &g) <= 1e-14 * (1.0 + case.scale),
        "{label}: grasp matrix differs from docs/design.md §1"
    );
    solver.set_wrench(w).unwrap();
    let report = solver.solve();

    if case.kind == Kind::Free {
        let (tight, loose) = (
            clarabel_perturbed(case, &g, -MARGIN),
            clarabel_perturbed(case, &g, MARGIN),
        );
        if tight.is_none() || tight != loose {
            return Compared::Skipped(format!(
                "{label}: free wrench within {MARGIN} of the feasibility boundary ({tight:?} / {loose:?})"
            ));
        }
    }
    let reference = clarabel(&g, w, &models, faces, case.scale);
    let expected_feasible = match case.kind {
        Kind::Feasible => Some(true),
        Kind::TooHeavy | Kind::AxisTorque | Kind::HalfSpace => Some(false),
        Kind::Free => None,
    };

    match (&reference, report.status) {
        (Reference::Unclear(st), _) => Compared::Skipped(format!("{label}: clarabel {st:?}")),
        (Reference::Feasible(obj_ref, x_ref), Status::Optimal) => {
            assert_ne!(
                expected_feasible,
                Some(false),
                "{label}: both solvers solved an infeasible case"
            );
            let f = solver.forces().unwrap();
            assert_eq!(f.len(), 3 * case.contacts.len());
            // Checks recomputed by the test, not read from the report.
            let fnorm = norm(f);
            let g_fro = norm(&g);
            let eq = equilibrium_residual(&g, f, w);
            assert!(
                eq <= 1e-9 * (norm(w) + g_fro * fnorm),
                "{label}: equilibrium residual {eq:e} (||w|| = {:e}, ||f|| = {fnorm:e})",
                norm(w)
            );
            let viol = model_violation(f, &models, faces);
            assert!(
                viol <= 1e-9 * fnorm,
                "{label}: model violation {viol:e}, ||f|| = {fnorm:e}"
            );
            assert!(
                (report.force_norm - fnorm).abs() <= 1e-12 * fnorm,
                "{label}: report force_norm"
            );
            let obj = fnorm * fnorm;
            let gap = (obj - obj_ref).abs() / obj.max(*obj_ref);
            assert!(
                gap <= OBJECTIVE_GAP,
                "{label}: ||f||^2 = {obj:.15e} (graspforce) vs {obj_ref:.15e} (clarabel), relative gap {gap:e}\n{case:?}"
            );
            let alone = active_set_alone(case, &g, f, label);
            Compared::Feasible {
                gap,
                force_gap: rel_diff(f, x_ref),
                alone,
            }
        }
        (Reference::Infeasible, Status::Infeasible(_)) => {
            assert_ne!(
                expected_feasible,
                Some(true),
                "{label}: both solvers refused a feasible case"
            );
            assert!(solver.forces().is_err(), "{label}: forces after an infeasible solve");
            active_set_alone(case, &g, &[], label);
            Compared::Infeasible
        }
        (r, s) => panic!(
            "{label}: verdicts differ: clarabel {}, graspforce {s:?} ({report:?})\n{case:?}",
            match r {
                Reference::Feasible(obj, _) => format!("solved, ||f||^2 = {obj:e}"),
                _ => "infeasible".to_string(),
            }
        ),
    }
}

#[test]
fn exact_method_agrees_with_clarabel_on_random_grasps() {
    let start = std::time::Instant::now();
    let (mut feasible, mut infeasible, mut skipped) = (0, 0, 0);
    let (mut worst_gap, mut worst_force_gap, mut worst_alone) = (0.0f64, 0.0f64, 0.0f64);
    let mut by_kind = std::collections::BTreeMap::new();
    let mut failures = vec![];
    for index in 0..CASES as u64 {
        let mut attempt = 0u64;
        loop {
            let seed = SEED ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (attempt << 56);
            let case = generate(seed);
            let label = format!(
                "case {index} (seed {seed:#x}, {:?}, n = {}, m = {}, {:?})",
                case.kind,
                case.contacts.len(),
                case.settings.pyramid_faces,
                case.settings.friction_model
            );
            // Every case is run to the end: a failure is recorded, printed, and fails the test below.
            match std::panic::catch_unwind(|| compare(&case, &label)) {
                Ok(Compared::Skipped(why)) => {
                    println!("skipped {why}");
                    skipped += 1;
                    attempt += 1;
                    assert!(attempt < 8, "{label}: too many regenerations");
                    continue;
                }
                Ok(Compared::Feasible { gap, force_gap, alone }) => {
                    feasible += 1;
                    worst_gap = worst_gap.max(gap);
                    worst_force_gap = worst_force_gap.max(force_gap);
                    worst_alone = worst_alone.max(alone);
                }
                Ok(Compared::Infeasible) => infeasible += 1,
                Err(panic) => {
                    let msg = panic
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_default();
                    failures.push(msg.lines().next().unwrap_or("").to_string());
                }
            }
            *by_kind.entry(format!("{:?}", case.kind)).or_insert(0) += 1;
            break;
        }
    }
    println!(
        "reference: {CASES} cases ({feasible} feasible, {infeasible} infeasible, {} failed), {skipped} borderline \
         regenerated, worst relative objective gap {worst_gap:.3e}, worst relative force difference \
         {worst_force_gap:.3e} (from the active set alone {worst_alone:.3e}), kinds {by_kind:?}, {:.2} s",
        failures.len(),
        start.elapsed().as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "{} of {CASES} cases disagree with clarabel:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(infeasible * 20 >= CASES, "too few infeasible cases: {infeasible}");
    assert!(
        skipped * 50 <= CASES,
        "too many borderline cases regenerated: {skipped}"
    );
}

/// Minimal case found by the random comparison (3 contacts, no limits, inner pyramid, m = 39).
///
/// Regression test for a library bug found by this file (fixed in commit 8233134): the exact
/// method reported `Status::Optimal` with `||f||^2` about 1e-3 above the true optimum (its own
/// `kkt_residual` was ~9, not ~1e-14). Cause: `ActiveSet::append` (src/methods/active_set.rs) zeroed
/// `dv[k]` with `givens(dv[k-1], dv[k])` and then set `dv[k-1] = dv[k-1].hypot(dv[k])`; when
/// `dv[k] == 0.0` exactly, `givens` returns `(1, 0)` (no rotation) but `hypot` dropped the sign of
/// a negative `dv[k-1]`, so the new column of `R` no longer equalled `Q^T c` and `Q R = C_A` broke.
/// The multipliers computed from the broken factor were wrong, and the method stopped at a
/// feasible but non-optimal point (about 1% of the random cases above).
#[test]
fn regression_append_keeps_sign_of_rotated_column() {
    let contacts = [
        Contact {
            position: [2.6327708922342357, 1.8000807929888734, -2.1581014761844486],
            normal: [-1.0, 0.0, 0.0],
            tangent: [-0.05232984688815582, -0.09768951400965561, 0.015523757067905913],
            friction: 0.8470878622748355,
        },
        Contact {
            position: [1.735794633911818, 1.8599549468713117, -4.6571989550257635],
            normal: [0.0, 0.0, 1.0],
            tangent: [-1.1123909166262091, -1.5116111863093453, 0.8307697472962614],
            friction: 0.18677093295440528,
        },
        Contact {
            position: [0.9659813430400473, -1.3758916632083635, -4.6571989550257635],
            normal: [0.0, 0.0, 1.0],
            tangent: [0.0, 0.0, 0.0],
            friction: 1.4719323361847398,
        },
    ];
    let wrench = [
        0.7898156639083687,
        3.066510687980286,
        -45.0713470413307,
        -58.32980084637512,
        80.81881467597621,
        7.79793401643016,
    ];
    let settings = Settings {
        friction_model: FrictionModel::InnerPyramid,
        pyramid_faces: 39,
        ..Settings::default()
    };
    let case = Case {
        kind: Kind::Feasible,
        contacts: contacts.to_vec(),
        settings,
        per_contact: None,
        wrench,
        from_matrix: false,
        scale: 5.0,
        magnitude: 40.0,
    };
    let g = grasp_matrix_of(&case.contacts);
    let Reference::Feasible(obj_ref, _) = clarabel(&g, &wrench, &case.models(), 39, case.scale) else {
        panic!("clarabel must solve this feasible case");
    };
    // Independent value (clarabel, tolerances 1e-12): 1506.4204454861.
    assert!((obj_ref - 1506.4204454861).abs() < 1e-7 * obj_ref, "{obj_ref}");
    let mut solver = Solver::new(&contacts, &settings).unwrap();
    solver.set_wrench(&wrench).unwrap();
    let report = solver.solve();
    assert_eq!(report.status, Status::Optimal, "{report:?}");
    let f = solver.forces().unwrap();
    let obj = dot(f, f);
    assert!(
        (obj - obj_ref).abs() <= OBJECTIVE_GAP * obj_ref,
        "||f||^2 = {obj} (graspforce) vs {obj_ref} (clarabel); {report:?}"
    );
    assert!(report.kkt_residual <= 1e-9 * report.force_norm, "{report:?}");
}
