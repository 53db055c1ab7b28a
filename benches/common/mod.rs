//! Shared by the benchmarks: the report's grasp, a deterministic random-grasp generator, the
//! peer solvers (Clarabel as QP and SOCP, OSQP as QP) on the same problems, accuracy checks and
//! the side files (`target/graspforce-bench/*.json`) that `scripts/bench_results.py` reads.
//!
//! Problem, in every solver: variables `f` in R^{3n} (local `[fn, ft1, ft2]` per contact),
//! minimise `||f||^2` (`P = 2I`, `q = 0`) subject to `G f = -w` and the friction model: the outer
//! pyramid `cos(theta_k) ft1 + sin(theta_k) ft2 - mu fn <= 0` (docs/design.md §1) or the Coulomb cone
//! `||(ft1, ft2)|| <= mu fn`. A soft finger (docs/design.md §8) adds the moment `tau` (grasp
//! matrix column `[0; n]`), counted in the objective as the force `tau' = mu tau / gamma`
//! (`P`'s entry `2 (mu / gamma)^2`); its set is the outer pyramid's faces
//! `c . (ft1, ft2, tau') <= mu fn` on the documented grid, or `(mu fn, ft1, ft2, tau')` in the
//! second-order cone (the elliptic model).
#![allow(dead_code)]

use clarabel::algebra::CscMatrix as ClarabelCsc;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SupportedConeT};
use graspforce::{Contact, ContactModel, FrictionModel, Settings, SolveReport, Solver, Status};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::PathBuf;

// ---------------------------------------------------------------------------------------------
// The report's grasp (docs/design.md §2)
// ---------------------------------------------------------------------------------------------

/// The report's fixtures, shared with the tests: one definition of the report's grasp.
#[path = "../../tests/common/mod.rs"]
pub mod fixtures;
// Each bench binary uses its own subset of the shared items.
#[allow(unused_imports)]
pub use fixtures::{EX1, EX2, SplitMix, report_grasp_matrix, soft_faces};

/// Friction coefficient of the report's examples.
pub const REPORT_MU: f64 = 0.3;
/// Samples of Example 3's trajectory.
pub const EX3_STEPS: usize = 100;

/// Example 3: `w = (cos a, sin a, 0, 0, 0, 0)`, `a = 2 pi k / 100`.
pub fn ex3_trajectory() -> Vec<[f64; 6]> {
    (0..EX3_STEPS)
        .map(|k| {
            let a = 2.0 * PI * k as f64 / EX3_STEPS as f64;
            [a.cos(), a.sin(), 0.0, 0.0, 0.0, 0.0]
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Problems
// ---------------------------------------------------------------------------------------------

/// One benchmark problem: grasp matrix (6 x num_forces, column-major), friction and model per
/// contact (hard or soft), wrench.
#[derive(Clone, Debug)]
pub struct Grasp {
    pub name: String,
    pub g: Vec<f64>,
    pub mu: Vec<f64>,
    pub models: Vec<ContactModel>,
    pub wrench: [f64; 6],
}

impl Grasp {
    pub fn report(name: &str, wrench: [f64; 6]) -> Self {
        Grasp {
            name: name.to_string(),
            g: report_grasp_matrix(),
            mu: vec![REPORT_MU; 3],
            models: vec![ContactModel::Hard; 3],
            wrench,
        }
    }

    pub fn num_contacts(&self) -> usize {
        self.mu.len()
    }

    /// A graspforce solver for this grasp, its wrench set, not yet solved.
    pub fn solver(&self, settings: &Settings) -> Solver {
        let mut s =
            Solver::from_grasp_matrix_with_models(&self.g, &self.mu, &self.models, settings).expect("valid grasp");
        s.set_wrench(&self.wrench).expect("valid wrench");
        s
    }

    /// A graspforce solver after one cold solve that must be optimal.
    pub fn solved(&self, settings: &Settings) -> Solver {
        let mut s = self.solver(settings);
        let r = cold_solve(&mut s, &self.wrench);
        assert_eq!(r.status, Status::Optimal, "{}: {settings:?}: {r:?}", self.name);
        s
    }
}

/// The measured unit of a cold solve: forget the warm start, set the wrench, solve.
#[inline]
pub fn cold_solve(s: &mut Solver, w: &[f64; 6]) -> SolveReport {
    s.reset_warm_start();
    s.set_wrench(w).unwrap();
    s.solve()
}

/// Friction model of a case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Model {
    /// The outer pyramid with this many faces (docs/design.md §1).
    Pyramid(u32),
    /// The Coulomb cone.
    Cone,
}

impl Model {
    /// graspforce's settings for this model, exact method.
    pub fn settings(self) -> Settings {
        match self {
            Model::Pyramid(m) => Settings {
                pyramid_faces: m,
                ..Settings::default()
            },
            Model::Cone => Settings {
                friction_model: FrictionModel::ExactCone,
                ..Settings::default()
            },
        }
    }

    /// `m64` or `cone`: a part of benchmark names.
    pub fn label(self) -> String {
        match self {
            Model::Pyramid(m) => format!("m{m}"),
            Model::Cone => "cone".to_string(),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Random grasps
// ---------------------------------------------------------------------------------------------

/// Seed of the scaling benchmarks' grasps.
pub const SCALING_SEED: u64 = 20240601;

/// A random feasible grasp: `n` contacts on an ellipsoid (semi-axes 0.5..1.5) with inward
/// normals and library-chosen tangents, `mu` in 0.3..1.0, wrench = unit weight plus small random
/// forces (0.1) and torques (0.1). Draws again (next sub-seed) until the exact cone and every
/// pyramid of `faces` solve to `Optimal` with at least one active friction constraint, so no case
/// is infeasible or trivial.
pub fn random_grasp(n: usize, seed: u64, faces: &[u32]) -> Grasp {
    random_grasp_of(&vec![ContactModel::Hard; n], seed, faces)
}

/// [`random_grasp`] with the contact models `models` (one per contact; a soft finger's torsion
/// column as the library builds it).
pub fn random_grasp_of(contact_models: &[ContactModel], seed: u64, faces: &[u32]) -> Grasp {
    let n = contact_models.len();
    for attempt in 0u64..10_000 {
        let mut rng = SplitMix::new(seed.wrapping_add(attempt.wrapping_mul(0xD1B5_4A32_D192_ED03)));
        let axes = [0; 3].map(|_| rng.range(0.5, 1.5));
        let contacts: Vec<Contact> = (0..n)
            .map(|_| {
                let u = rng.unit3();
                let t = 1.0 / (0..3).map(|k| (u[k] / axes[k]).powi(2)).sum::<f64>().sqrt();
                let p = u.map(|c| c * t);
                let grad: [f64; 3] = std::array::from_fn(|k| p[k] / (axes[k] * axes[k]));
                let l = (grad[0] * grad[0] + grad[1] * grad[1] + grad[2] * grad[2]).sqrt();
                Contact {
                    position: p,
                    normal: grad.map(|c| -c / l),
                    tangent: [0.0; 3],
                    friction: rng.range(0.3, 1.0),
                }
            })
            .collect();
        let mut wrench = [0.0; 6];
        for w in wrench.iter_mut() {
            *w = rng.range(-0.1, 0.1);
        }
        wrench[2] -= 1.0;
        let mut models = faces.iter().map(|&m| Model::Pyramid(m)).chain([Model::Cone]);
        let mut g = None;
        let ok = models.all(|model| {
            let Ok(mut s) = Solver::with_models(&contacts, contact_models, &model.settings()) else {
                return false;
            };
            let r = cold_solve(&mut s, &wrench);
            g = Some(s.grasp_matrix().to_vec());
            r.status == Status::Optimal && r.active_constraints > 0
        });
        if ok {
            return Grasp {
                name: format!("random n={n} seed={seed} attempt={attempt}"),
                g: g.unwrap(),
                mu: contacts.iter().map(|c| c.friction).collect(),
                models: contact_models.to_vec(),
                wrench,
            };
        }
    }
    panic!("no feasible random grasp with {n} contacts");
}

// ---------------------------------------------------------------------------------------------
// Peer solvers
// ---------------------------------------------------------------------------------------------

/// A general-purpose solver graspforce is compared with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PeerLib {
    Clarabel,
    Osqp,
}

/// A compressed-sparse-column matrix, as both peers take it.
#[derive(Clone, Debug)]
struct Csc {
    rows: usize,
    cols: usize,
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    nzval: Vec<f64>,
}

impl Csc {
    /// From `(row, col, value)` triplets (no duplicates); exact zeros are dropped.
    fn from_triplets(rows: usize, cols: usize, mut t: Vec<(usize, usize, f64)>) -> Self {
        t.retain(|e| e.2 != 0.0);
        t.sort_by_key(|&(r, c, _)| (c, r));
        let mut colptr = vec![0; cols + 1];
        for &(_, c, _) in &t {
            colptr[c + 1] += 1;
        }
        for c in 0..cols {
            colptr[c + 1] += colptr[c];
        }
        Csc {
            rows,
            cols,
            colptr,
            rowval: t.iter().map(|e| e.0).collect(),
            nzval: t.iter().map(|e| e.2).collect(),
        }
    }

    fn clarabel(&self) -> ClarabelCsc<f64> {
        ClarabelCsc::new(
            self.rows,
            self.cols,
            self.colptr.clone(),
            self.rowval.clone(),
            self.nzval.clone(),
        )
    }

    fn osqp(&self) -> osqp::CscMatrix<'static> {
        osqp::CscMatrix {
            nrows: self.rows,
            ncols: self.cols,
            indptr: self.colptr.clone().into(),
            indices: self.rowval.clone().into(),
            data: self.nzval.clone().into(),
        }
    }
}

/// `tau' / tau = mu / gamma` for a soft finger (1 otherwise: no torsion component).
fn torsion_scale(model: &ContactModel, mu: f64) -> f64 {
    match *model {
        ContactModel::Soft { torsion } => mu / torsion,
        _ => 1.0,
    }
}

/// Rows of the equality `G f = -w` (the first 6) and of the friction model, per contact, and
/// the second-order cones' sizes (one per contact for `Model::Cone`).
fn constraint_rows(grasp: &Grasp, model: Model) -> (usize, Vec<(usize, usize, f64)>, Vec<usize>) {
    let vars = grasp.g.len() / 6;
    let mut t: Vec<(usize, usize, f64)> = (0..vars)
        .flat_map(|c| (0..6).map(move |r| (r, c, grasp.g[6 * c + r])))
        .collect();
    let mut row = 6;
    let mut cones = vec![];
    let mut c = 0;
    for (&mu, cm) in grasp.mu.iter().zip(&grasp.models) {
        let width = cm.components();
        assert!(width > 1, "no peer rows for frictionless contacts");
        let ts = torsion_scale(cm, mu);
        match model {
            // Clarabel and OSQP both read these rows as `A f <= 0`.
            Model::Pyramid(m) if width == 3 => {
                for k in 0..m {
                    let th = 2.0 * PI * k as f64 / m as f64;
                    t.extend([(row, c, -mu), (row, c + 1, th.cos()), (row, c + 2, th.sin())]);
                    row += 1;
                }
            }
            Model::Pyramid(m) => {
                for d in soft_faces(m) {
                    t.extend([
                        (row, c, -mu),
                        (row, c + 1, d[0]),
                        (row, c + 2, d[1]),
                        (row, c + 3, d[2] * ts),
                    ]);
                    row += 1;
                }
            }
            // Clarabel's `s = b - A f` in SOC with `b = 0`: `s = (mu fn, ft1, ft2[, tau'])`.
            Model::Cone => {
                t.push((row, c, -mu));
                t.extend((1..width).map(|k| (row + k, c + k, if k == 3 { -ts } else { -1.0 })));
                cones.push(width);
                row += width;
            }
        }
        c += width;
    }
    (row, t, cones)
}

/// The same problem laid out for one peer; the wrench enters only through `b` (Clarabel) or
/// `l = u` (OSQP) of the first six rows, so the solve phase can update it in place.
pub struct Peer {
    pub lib: PeerLib,
    pub model: Model,
    vars: usize,
    rows: usize,
    /// Sizes of the second-order cones after the equality rows (`Model::Cone`).
    cones: Vec<usize>,
    p: Csc,
    a: Csc,
}

/// Clarabel's settings: defaults (tolerances 1e-8), quiet, presolve off so `update_b` is allowed
/// (presolve would only drop rows with infinite bounds, of which there are none).
fn clarabel_settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        presolve_enable: false,
        ..DefaultSettings::default()
    }
}

/// OSQP's settings: tight tolerances, polish on, no warm start (each solve is cold, like
/// graspforce's measured solves), quiet, and rho adapted every 25 iterations: OSQP's default
/// interval is a fraction of the measured setup time, which makes its iteration count (and so
/// its time) depend on the machine's load.
fn osqp_settings() -> osqp::Settings {
    osqp::Settings::default()
        .adaptive_rho_interval(Some(25))
        .eps_abs(1e-8)
        .eps_rel(1e-8)
        .polish(true)
        .max_iter(1_000_000)
        .warm_start(false)
        .verbose(false)
}

impl Peer {
    /// `None` when the peer cannot take the model (OSQP has no cones).
    pub fn new(lib: PeerLib, grasp: &Grasp, model: Model) -> Option<Self> {
        if lib == PeerLib::Osqp && model == Model::Cone {
            return None;
        }
        let vars = grasp.g.len() / 6;
        let (rows, t, cones) = constraint_rows(grasp, model);
        // P = 2 D^2: D the objective's scale, mu / gamma on a soft finger's torsion.
        let mut p = vec![];
        for (&mu, cm) in grasp.mu.iter().zip(&grasp.models) {
            let j = p.len();
            p.extend((0..cm.components()).map(|k| {
                (
                    j + k,
                    j + k,
                    2.0 * if k == 3 { torsion_scale(cm, mu).powi(2) } else { 1.0 },
                )
            }));
        }
        Some(Peer {
            lib,
            model,
            vars,
            rows,
            cones,
            p: Csc::from_triplets(vars, vars, p),
            a: Csc::from_triplets(rows, vars, t),
        })
    }

    /// The peers that take `model`.
    pub fn all(grasp: &Grasp, model: Model) -> Vec<Peer> {
        [PeerLib::Clarabel, PeerLib::Osqp]
            .into_iter()
            .filter_map(|lib| Peer::new(lib, grasp, model))
            .collect()
    }

    /// `clarabel_qp`, `clarabel_socp` or `osqp_qp`.
    pub fn name(&self) -> &'static str {
        match (self.lib, self.model) {
            (PeerLib::Clarabel, Model::Pyramid(_)) => "clarabel_qp",
            (PeerLib::Clarabel, Model::Cone) => "clarabel_socp",
            (PeerLib::Osqp, _) => "osqp_qp",
        }
    }

    /// Setup for wrench `w`, as a user calls it (`DefaultSolver::new` / `Problem::new`).
    /// Matrix assembly in CSC form is outside (it would be done once per grasp).
    pub fn setup(&self, w: &[f64; 6]) -> PeerInstance {
        match self.lib {
            PeerLib::Clarabel => {
                let mut b = vec![0.0; self.rows];
                b[..6].iter_mut().zip(w).for_each(|(b, w)| *b = -w);
                let friction = self.rows - 6;
                let cones: Vec<SupportedConeT<f64>> = match self.model {
                    Model::Pyramid(_) => vec![SupportedConeT::ZeroConeT(6), SupportedConeT::NonnegativeConeT(friction)],
                    Model::Cone => std::iter::once(SupportedConeT::ZeroConeT(6))
                        .chain(self.cones.iter().map(|&k| SupportedConeT::SecondOrderConeT(k)))
                        .collect(),
                };
                let s = DefaultSolver::new(
                    &self.p.clarabel(),
                    &vec![0.0; self.vars],
                    &self.a.clarabel(),
                    &b,
                    &cones,
                    clarabel_settings(),
                )
                .expect("clarabel setup");
                PeerInstance::Clarabel(Box::new(s))
            }
            PeerLib::Osqp => {
                let (mut l, mut u) = (vec![f64::NEG_INFINITY; self.rows], vec![0.0; self.rows]);
                osqp_wrench(&mut l, &mut u, w);
                let prob = osqp::Problem::new(
                    self.p.osqp(),
                    &vec![0.0; self.vars],
                    self.a.osqp(),
                    &l,
                    &u,
                    &osqp_settings(),
                )
                .expect("osqp setup");
                PeerInstance::Osqp { prob, l, u }
            }
        }
    }

    /// Setup and solve, the whole path a user calls for one problem.
    pub fn setup_and_solve(&self, w: &[f64; 6]) -> PeerInstance {
        let mut inst = self.setup(w);
        inst.solve();
        inst
    }
}

/// Equality rows `l = u = -w`.
fn osqp_wrench(l: &mut [f64], u: &mut [f64], w: &[f64; 6]) {
    for k in 0..6 {
        l[k] = -w[k];
        u[k] = -w[k];
    }
}

/// A set-up peer solver.
pub enum PeerInstance {
    Clarabel(Box<DefaultSolver<f64>>),
    Osqp {
        prob: osqp::Problem,
        l: Vec<f64>,
        u: Vec<f64>,
    },
}

/// What a peer's solve gave.
#[derive(Clone, Debug)]
pub struct PeerResult {
    pub x: Vec<f64>,
    pub status: String,
    pub iterations: u32,
    /// The peer's own primal and dual residuals.
    pub r_prim: f64,
    pub r_dual: f64,
}

const WRENCH_ROWS: [usize; 6] = [0, 1, 2, 3, 4, 5];

impl PeerInstance {
    /// Replaces the wrench in place (Clarabel `update_b`, OSQP `update_bounds`).
    pub fn set_wrench(&mut self, w: &[f64; 6]) {
        match self {
            PeerInstance::Clarabel(s) => {
                let b = w.map(|x| -x);
                s.update_b(&std::iter::zip(&WRENCH_ROWS, &b))
                    .expect("clarabel update_b");
            }
            PeerInstance::Osqp { prob, l, u } => {
                osqp_wrench(l, u, w);
                prob.update_bounds(l, u);
            }
        }
    }

    /// One solve (what the timing loops call).
    pub fn solve(&mut self) {
        match self {
            PeerInstance::Clarabel(s) => s.solve(),
            PeerInstance::Osqp { prob, .. } => {
                prob.solve();
            }
        }
    }

    /// One solve, then its result (for the accuracy checks, outside timing).
    pub fn solve_result(&mut self) -> PeerResult {
        match self {
            PeerInstance::Clarabel(s) => {
                s.solve();
                let sol = &s.solution;
                PeerResult {
                    x: sol.x.clone(),
                    status: format!("{:?}", sol.status),
                    iterations: sol.iterations,
                    r_prim: sol.r_prim,
                    r_dual: sol.r_dual,
                }
            }
            PeerInstance::Osqp { prob, .. } => {
                let st = prob.solve();
                let (status, x, r_prim, r_dual, polish) = match &st {
                    osqp::Status::Solved(s) => ("Solved", s.x().to_vec(), s.pri_res(), s.dua_res(), s.polish_status()),
                    osqp::Status::SolvedInaccurate(s) => (
                        "SolvedInaccurate",
                        s.x().to_vec(),
                        s.pri_res(),
                        s.dua_res(),
                        s.polish_status(),
                    ),
                    osqp::Status::MaxIterationsReached(s) => (
                        "MaxIterations",
                        s.x().to_vec(),
                        s.pri_res(),
                        s.dua_res(),
                        s.polish_status(),
                    ),
                    other => panic!("osqp failed: {other:?}"),
                };
                PeerResult {
                    x,
                    status: format!("{status} (polish {polish:?})"),
                    iterations: st.iter(),
                    r_prim,
                    r_dual,
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Accuracy of the peers against graspforce
// ---------------------------------------------------------------------------------------------

/// Solves `grasp` with `peer` (setup + solve, then again through the solve phase) and compares
/// with graspforce's exact optimum of the same model: prints one line and returns a record for
/// the results file. graspforce's `evaluate` measures the peer's forces against the same grasp,
/// wrench and model.
pub fn check_peer(case: &str, grasp: &Grasp, peer: &Peer) -> Record {
    let reference = grasp.solved(&peer.model.settings());
    let gf_norm = reference.report().force_norm;
    let mut inst = peer.setup(&grasp.wrench);
    let first = inst.solve_result();
    inst.set_wrench(&grasp.wrench);
    let again = inst.solve_result();
    let e = reference.evaluate(&first.x).expect("3n forces");
    let rel_obj = (e.force_norm.powi(2) - gf_norm.powi(2)) / gf_norm.powi(2);
    let rel_again = (reference.evaluate(&again.x).unwrap().force_norm - e.force_norm).abs() / gf_norm;
    println!(
        "accuracy {case} {}: objective rel. diff {rel_obj:+.2e} (peer ||f||^2 {:.10}, graspforce {:.10}), \
         equilibrium residual {:.1e}, model violation {:.1e}, status {}, {} iterations, \
         peer residuals prim {:.1e} dual {:.1e}; re-solve differs by {rel_again:.1e}",
        peer.name(),
        e.force_norm.powi(2),
        gf_norm.powi(2),
        e.equilibrium_residual,
        e.model_violation,
        first.status,
        first.iterations,
        first.r_prim,
        first.r_dual,
    );
    Record::new()
        .str("case", case)
        .str("peer", peer.name())
        .num("graspforce_objective", gf_norm.powi(2))
        .num("peer_objective", e.force_norm.powi(2))
        .num("objective_rel_diff", rel_obj)
        .num("equilibrium_residual", e.equilibrium_residual)
        .num("model_violation", e.model_violation)
        .num(
            "graspforce_equilibrium_residual",
            reference.report().equilibrium_residual,
        )
        .num("graspforce_model_violation", reference.report().model_violation)
        .str("status", &first.status)
        .num("iterations", first.iterations as f64)
        .num("peer_r_prim", first.r_prim)
        .num("peer_r_dual", first.r_dual)
}

// ---------------------------------------------------------------------------------------------
// Side outputs for the results script
// ---------------------------------------------------------------------------------------------

/// Prints one graspforce solve's figures (case `case`, configuration `id`) and returns its record
/// for the results file.
pub fn graspforce_record(case: &str, id: &str, r: &SolveReport) -> Record {
    println!(
        "{case} {id}: ||f|| = {:.10}, {} iterations, {} active, equilibrium residual {:.1e}, model violation {:.1e}",
        r.force_norm, r.iterations, r.active_constraints, r.equilibrium_residual, r.model_violation
    );
    Record::new()
        .str("case", case)
        .str("solver", id)
        .num("force_norm", r.force_norm)
        .num("iterations", r.iterations as f64)
        .num("active_constraints", r.active_constraints as f64)
}

/// True under `cargo bench` (criterion's benchmark mode), false under `cargo test --benches`
/// (criterion's test mode), `--list` and `--profile-time`: the side files are written, and the
/// long extra timings run, only when benchmarking.
pub fn benchmarking() -> bool {
    let args: Vec<String> = std::env::args().collect();
    let has = |a: &str| args.iter().any(|x| x == a || x.starts_with(&format!("{a}=")));
    has("--bench") && !has("--test") && !has("--list") && !has("--profile-time")
}

/// One flat JSON object.
#[derive(Clone, Debug, Default)]
pub struct Record(Vec<(String, String)>);

impl Record {
    pub fn new() -> Self {
        Record::default()
    }

    pub fn str(mut self, key: &str, value: &str) -> Self {
        let escaped = value.replace('\\', "\\\\").replace('"', "\\\"");
        self.0.push((key.to_string(), format!("\"{escaped}\"")));
        self
    }

    pub fn num(mut self, key: &str, value: f64) -> Self {
        let v = if value.is_finite() {
            format!("{value:e}")
        } else {
            "null".to_string()
        };
        self.0.push((key.to_string(), v));
        self
    }

    fn json(&self) -> String {
        let mut s = String::from("{");
        for (i, (k, v)) in self.0.iter().enumerate() {
            let _ = write!(s, "{}\"{k}\": {v}", if i > 0 { ", " } else { "" });
        }
        s.push('}');
        s
    }
}

/// Writes `records` as a JSON array to `<target>/graspforce-bench/<name>.json` (benchmark mode
/// only).
pub fn write_records(name: &str, records: &[Record]) {
    if !benchmarking() {
        return;
    }
    let dir =
        PathBuf::from(std::env::var("CARGO_TARGET_DIR").unwrap_or_else(|_| "target".into())).join("graspforce-bench");
    std::fs::create_dir_all(&dir).expect("create target/graspforce-bench");
    let body: Vec<String> = records.iter().map(|r| format!("  {}", r.json())).collect();
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, format!("[\n{}\n]\n", body.join(",\n"))).expect("write side file");
    println!("wrote {}", path.display());
}

/// Median of a non-empty slice (sorts a copy).
pub fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let k = s.len() / 2;
    if s.len() % 2 == 1 {
        s[k]
    } else {
        0.5 * (s[k - 1] + s[k])
    }
}
