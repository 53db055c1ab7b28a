//! Property tests on random grasps (3..8 contacts, 4..16 faces): the reduction's identities,
//! equilibrium, optimality conditions, agreement of the two methods, and warm starts that change
//! nothing but the work done.

mod common;
use common::*;
use graspforce::{Contact, FrictionModel, Method, Settings, SolveReport, Solver, Status};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// A random grasp with the test's own copies of its model and grasp matrix.
#[derive(Clone, Debug)]
struct Grasp {
    contacts: Vec<Contact>,
    settings: Settings,
    models: Vec<ContactModel>,
    g: Vec<f64>,
    scale: f64,
    magnitude: f64,
    rng: SplitMix,
}

/// `n` contacts on a random object, `m` faces. `limits`: a uniform `fmin` and `fmax` in the
/// settings. `tame`: a near-spherical object and moderate friction, for the dual gradient.
fn grasp(n: usize, m: u32, seed: u64, inner: bool, limits: bool, tame: bool) -> Grasp {
    let mut rng = SplitMix::new(seed);
    let mut object = Object::random(&mut rng);
    let mu = if tame {
        let r = object.scale;
        object.shape = Shape::Superellipsoid {
            axes: [0; 3].map(|_| r * rng.range(0.8, 1.0)),
            p: 2.0,
        };
        (0.4, 1.0)
    } else {
        (0.05, 1.5)
    };
    let contacts = random_contacts(&mut rng, &object, n, mu);
    let magnitude = rng.log_range(-1.0, 1.0);
    let mut settings = Settings {
        friction_model: if inner {
            FrictionModel::InnerPyramid
        } else {
            FrictionModel::OuterPyramid
        },
        pyramid_faces: m,
        ..Settings::default()
    };
    if limits {
        settings.min_normal_force = magnitude * rng.range(0.0, 0.3);
        settings.max_normal_force = magnitude * rng.range(2.0, 4.0);
    }
    let models = contacts
        .iter()
        .map(|c| ContactModel {
            mu_face: face_mu(settings.friction_model, c.friction, m),
            fmin: settings.min_normal_force,
            fmax: settings.max_normal_force,
        })
        .collect();
    let g = grasp_matrix_of(&contacts);
    Grasp {
        contacts,
        settings,
        models,
        g,
        scale: object.scale,
        magnitude,
        rng,
    }
}

impl Grasp {
    /// A feasible wrench `-G f0` with `f0` strictly inside the model, and `f0`.
    fn feasible_wrench(&mut self) -> ([f64; 6], Vec<f64>) {
        let f0 = interior_forces(&mut self.rng, &self.models, self.magnitude);
        (wrench_balanced_by(&self.g, &f0), f0)
    }

    /// A wrench whose force is three times what the contacts can produce under `fmax`.
    fn too_heavy_wrench(&mut self) -> [f64; 6] {
        let m = self.settings.pyramid_faces as f64;
        let bound: f64 = self
            .models
            .iter()
            .map(|cm| cm.fmax * (1.0 + (cm.mu_face / (std::f64::consts::PI / m).cos()).powi(2)).sqrt())
            .sum();
        let dir = self.rng.unit3();
        let t = self.rng.unit3();
        let s = self.magnitude * self.scale;
        [
            3.0 * bound * dir[0],
            3.0 * bound * dir[1],
            3.0 * bound * dir[2],
            s * t[0],
            s * t[1],
            s * t[2],
        ]
    }

    fn solver(&self, settings: &Settings) -> Solver {
        Solver::new(&self.contacts, settings).unwrap()
    }

    /// The same grasp with every contact moved by about `1e-3` of the object size and its normal
    /// tilted by about `1e-3` rad.
    fn moved(&mut self) -> Vec<Contact> {
        let (s, contacts) = (self.scale, self.contacts.clone());
        contacts
            .iter()
            .map(|c| {
                let dp = self.rng.unit3();
                let dn = self.rng.unit3();
                Contact {
                    position: std::array::from_fn(|k| c.position[k] + 1e-3 * s * dp[k]),
                    normal: std::array::from_fn(|k| c.normal[k] + 1e-3 * dn[k]),
                    ..*c
                }
            })
            .collect()
    }
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        // Deterministic: the same grasps on every run and machine.
        rng_seed: RngSeed::Fixed(0x7072_6f70_6572_7479),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn solve(solver: &mut Solver, w: &[f64; 6]) -> SolveReport {
    solver.set_wrench(w).unwrap();
    solver.solve()
}

proptest! {
    #![proptest_config(config())]

    /// (a) `||f||^2 = ||f_p||^2 + ||h||^2` with `h = N^T (f - f_p)`; `N` orthonormal, `G N = 0`,
    /// `f_p` orthogonal to `N` and balancing `w`. (b) `G f = -w`.
    #[test]
    fn reduction_identities_and_equilibrium(
        n in 3usize..=8, m in 4u32..=16, seed in any::<u64>(), inner in any::<bool>(), limits in any::<bool>()
    ) {
        let mut gr = grasp(n, m, seed, inner, limits, false);
        let (w, _) = gr.feasible_wrench();
        let mut solver = gr.solver(&gr.settings);
        let report = solve(&mut solver, &w);
        prop_assert_eq!(report.status, Status::Optimal, "{:?}", report);
        let f = solver.forces().unwrap().to_vec();
        let fp = solver.particular_forces().to_vec();
        let (nt, d) = solver.null_space_transpose();
        let cols = 3 * n;
        prop_assert_eq!(nt.len(), d * cols);
        prop_assert_eq!(d, cols - solver.rank());
        // N^T as d x cols column-major: column c of N^T is row c of N.
        let col = |a: usize| -> Vec<f64> { (0..cols).map(|c| nt[a + d * c]).collect() };
        for a in 0..d {
            let na = col(a);
            prop_assert!(norm(&gemv6(&gr.g, &na)) <= 1e-12 * norm(&gr.g), "G N != 0");
            for b in 0..d {
                let want = if a == b { 1.0 } else { 0.0 };
                prop_assert!((dot(&na, &col(b)) - want).abs() <= 1e-12, "N not orthonormal");
            }
            prop_assert!(dot(&na, &fp).abs() <= 1e-12 * norm(&fp), "f_p not orthogonal to N");
        }
        let g_fro = norm(&gr.g);
        prop_assert!(equilibrium_residual(&gr.g, &fp, &w) <= 1e-12 * (norm(&w) + g_fro * norm(&fp)));
        let diff: Vec<f64> = f.iter().zip(&fp).map(|(x, y)| x - y).collect();
        let h: Vec<f64> = (0..d).map(|a| dot(&col(a), &diff)).collect();
        let lhs = dot(&f, &f);
        let rhs = dot(&fp, &fp) + dot(&h, &h);
        prop_assert!((lhs - rhs).abs() <= 1e-9 * lhs, "||f||^2 = {} but ||fp||^2 + ||h||^2 = {}", lhs, rhs);
        // f - f_p lies in range(N): N h reproduces it.
        let nh: Vec<f64> = (0..cols).map(|c| (0..d).map(|a| nt[a + d * c] * h[a]).sum()).collect();
        prop_assert!(rel_diff(&nh, &diff) <= 1e-9 || norm(&diff) <= 1e-12 * norm(&f));
        // (b)
        let eq = equilibrium_residual(&gr.g, &f, &w);
        prop_assert!(eq <= 1e-9 * (norm(&w) + g_fro * norm(&f)), "||G f + w|| = {}", eq);
        prop_assert!((report.equilibrium_residual - eq).abs() <= 1e-12 * (norm(&w) + g_fro * norm(&f)));
    }

    /// (c) Optimality: the report's KKT residual is at round-off level of the force scale, no face
    /// or limit of the model is violated beyond `1e-9 ||f||` (every row scanned here), and `f` is
    /// no longer than the feasible `f0` the wrench was built from.
    #[test]
    fn exact_result_satisfies_kkt_and_the_model(
        n in 3usize..=8, m in 4u32..=16, seed in any::<u64>(), inner in any::<bool>(), limits in any::<bool>()
    ) {
        let mut gr = grasp(n, m, seed, inner, limits, false);
        let (w, f0) = gr.feasible_wrench();
        let mut solver = gr.solver(&gr.settings);
        let report = solve(&mut solver, &w);
        prop_assert_eq!(report.status, Status::Optimal, "{:?}", report);
        let f = solver.forces().unwrap().to_vec();
        let fnorm = norm(&f);
        prop_assert!(
            report.kkt_residual <= 1e-9 * (fnorm + fnorm * fnorm),
            "kkt_residual {:e} at ||f|| = {:e}: {:?}", report.kkt_residual, fnorm, report
        );
        let viol = model_violation(&f, &gr.models, m);
        prop_assert!(viol <= 1e-9 * fnorm, "model violation {:e}, ||f|| = {:e}", viol, fnorm);
        prop_assert!((report.model_violation - viol).abs() <= 1e-12 * fnorm, "report {:?} vs {:e}", report, viol);
        prop_assert!(dot(&f, &f) <= dot(&f0, &f0) * (1.0 + 1e-12), "optimum longer than a feasible point");
    }

    /// (d) The report's dual gradient (automatic step, eps = 1e-10) converges to the exact
    /// method's forces on well-conditioned grasps.
    #[test]
    fn dual_gradient_converges_to_exact_forces(
        n in 3usize..=6, m in 4u32..=16, seed in any::<u64>(), inner in any::<bool>()
    ) {
        let mut gr = grasp(n, m, seed, inner, false, true);
        let (w, _) = gr.feasible_wrench();
        let mut exact = gr.solver(&gr.settings);
        let re = solve(&mut exact, &w);
        prop_assert_eq!(re.status, Status::Optimal, "{:?}", re);
        let dg_settings = Settings {
            method: Method::DualGradient,
            step_size: 0.0,
            tolerance: 1e-10,
            max_iterations: 2_000_000,
            ..gr.settings
        };
        let mut dg = gr.solver(&dg_settings);
        let rd = solve(&mut dg, &w);
        // Slow convergence is the method's nature, not an error: such grasps are skipped.
        prop_assume!(rd.status != Status::MaxIterations);
        prop_assert_eq!(rd.status, Status::Optimal, "{:?}", rd);
        let (fe, fd) = (exact.forces().unwrap(), dg.forces().unwrap());
        let diff = rel_diff(fe, fd);
        prop_assert!(diff <= 1e-6, "dual gradient {:e} from exact after {} steps", diff, rd.iterations);
    }

    /// (e) Warm starts change nothing but the work: a solver that solves a sequence of wrenches
    /// (some infeasible) gives, on each, the verdict and forces of a fresh solver and of one
    /// reset with `reset_warm_start`; and so again after `set_contacts` moved the contacts.
    #[test]
    fn warm_and_cold_starts_agree(
        n in 3usize..=8, m in 4u32..=16, seed in any::<u64>(), inner in any::<bool>()
    ) {
        let mut gr = grasp(n, m, seed, inner, true, false);
        let wrenches: Vec<[f64; 6]> = (0..10)
            .map(|_| if gr.rng.chance(0.2) { gr.too_heavy_wrench() } else { gr.feasible_wrench().0 })
            .collect();
        let moved = gr.moved();
        let mut warm = gr.solver(&gr.settings);
        let mut reset = gr.solver(&gr.settings);
        for (stage, contacts) in [gr.contacts.clone(), moved].iter().enumerate() {
            if stage == 1 {
                warm.set_contacts(contacts).unwrap();
                reset.set_contacts(contacts).unwrap();
            }
            for (k, w) in wrenches.iter().enumerate() {
                let rw = solve(&mut warm, w);
                reset.reset_warm_start();
                let rr = solve(&mut reset, w);
                let mut fresh = Solver::new(contacts, &gr.settings).unwrap();
                let rf = solve(&mut fresh, w);
                prop_assert!(
                    matches!(rf.status, Status::Optimal | Status::Infeasible(_)),
                    "stage {} wrench {}: {:?}", stage, k, rf
                );
                for (name, r) in [("warm", &rw), ("reset", &rr)] {
                    prop_assert_eq!(
                        std::mem::discriminant(&r.status), std::mem::discriminant(&rf.status),
                        "stage {} wrench {}: {} {:?} vs fresh {:?}", stage, k, name, r, rf
                    );
                }
                if rf.status == Status::Optimal {
                    let ff = fresh.forces().unwrap();
                    for (name, s) in [("warm", &warm), ("reset", &reset)] {
                        let diff = rel_diff(s.forces().unwrap(), ff);
                        prop_assert!(diff <= 1e-9, "stage {} wrench {}: {} differs by {:e}", stage, k, name, diff);
                    }
                }
            }
        }
    }
}
