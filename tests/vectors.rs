//! The shared test vectors (`tests/data/vectors.json`, grasp format of docs/grasp-format.md,
//! written by `tests/data/make_vectors.py`) through the Rust API: every verdict, every expected
//! norm and force, and the acceptance figures of every success. The C++ and Python suites read the
//! same file and assert the same counts.

mod common;
use common::{S3, report_contacts, report_grasp_matrix};
use graspforce::{Contact, ContactModel, FrictionModel, Method, Settings, SolveReport, Solver, Status};
use serde::Deserialize;
use std::path::PathBuf;

/// What the file holds; a regenerated file with other counts must update these (and the C++ and
/// Python readers' copies), so a file that parses to less fails.
const GRASPS: usize = 66;
const CASES: usize = 92;
const INFEASIBLE_CASES: usize = 11;
const CASES_WITH_NORM: usize = 16;
const CASES_WITH_FORCES: usize = 14;
const MATRIX_GRASPS: usize = 3;
const MATRIX_CASES: usize = 13;
const LIMITED_GRASPS: usize = 29;
const PER_CONTACT_LIMITED_GRASPS: usize = 6;
const CONE_CASES: usize = 27;
/// Grasps with at least one soft finger, and with at least one frictionless contact.
const SOFT_GRASPS: usize = 18;
const FRICTIONLESS_GRASPS: usize = 15;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    format: String,
    version: u32,
    #[serde(default)]
    description: String,
    grasps: Vec<Grasp>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Grasp {
    name: String,
    contacts: Option<Vec<ContactSpec>>,
    /// Columns of `G` (6 numbers each): the column-major 6 x columns matrix.
    grasp_matrix: Option<Vec<[f64; 6]>>,
    friction: Option<Vec<f64>>,
    models: Option<Vec<Model>>,
    normal_force_limits: Option<Limits>,
    #[serde(default)]
    options: Options,
    cases: Vec<Case>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactSpec {
    position: [f64; 3],
    normal: [f64; 3],
    #[serde(default)]
    tangent: [f64; 3],
    friction: Option<f64>,
    #[serde(default)]
    model: Model,
}

/// A contact's force model (docs/grasp-format.md, MODEL).
#[derive(Deserialize, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum Model {
    // Struct variants, so that `deny_unknown_fields` refuses e.g. a torsion on a hard contact.
    Hard {},
    Soft { torsion: f64 },
    Frictionless {},
}

/// A contact without `model` is hard.
impl Default for Model {
    fn default() -> Self {
        Model::Hard {}
    }
}

/// One value for every contact, or one per contact.
#[derive(Deserialize, Clone)]
#[serde(untagged)]
enum PerContact<T> {
    Uniform(T),
    Each(Vec<T>),
}

impl Model {
    fn library(&self) -> ContactModel {
        match *self {
            Model::Hard {} => ContactModel::Hard,
            Model::Soft { torsion } => ContactModel::Soft { torsion },
            Model::Frictionless {} => ContactModel::Frictionless,
        }
    }

    fn is_soft(&self) -> bool {
        matches!(self, Model::Soft { .. })
    }
}

impl<T: Clone> PerContact<T> {
    fn expand(&self, n: usize) -> Vec<T> {
        match self {
            PerContact::Uniform(v) => vec![v.clone(); n],
            PerContact::Each(v) => {
                assert_eq!(v.len(), n, "one limit per contact");
                v.clone()
            }
        }
    }

    fn is_each(&self) -> bool {
        matches!(self, PerContact::Each(_))
    }
}

/// `max: null` is an unbounded maximum (JSON has no infinity); `min` is a number (0 when
/// omitted), never null.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Limits {
    #[serde(default)]
    min: PerContact<f64>,
    max: Option<PerContact<Option<f64>>>,
}

impl<T: Default> Default for PerContact<T> {
    fn default() -> Self {
        PerContact::Uniform(T::default())
    }
}

impl Limits {
    /// `(min, max)` of each of `n` contacts; a missing or null maximum is infinite.
    fn per_contact(&self, n: usize) -> (Vec<f64>, Vec<f64>) {
        let min = self.min.expand(n);
        let max = self.max.as_ref().map_or(vec![None; n], |m| m.expand(n));
        (min, max.into_iter().map(|x| x.unwrap_or(f64::INFINITY)).collect())
    }
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum FrictionName {
    OuterPyramid,
    InnerPyramid,
    ExactCone,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum MethodName {
    Exact,
    DualGradient,
}

/// Omitted fields take the library's defaults.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct Options {
    friction_model: Option<FrictionName>,
    pyramid_faces: Option<u32>,
    method: Option<MethodName>,
    step_size: Option<f64>,
    tolerance: Option<f64>,
    max_iterations: Option<u32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    wrench: [f64; 6],
    expect: Expect,
}

#[derive(Deserialize, Clone, Copy, PartialEq, Debug)]
#[serde(rename_all = "snake_case")]
enum Verdict {
    Optimal,
    Infeasible,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Expect {
    status: Verdict,
    force_norm: Option<f64>,
    forces: Option<Vec<f64>>,
    /// Absolute, on `force_norm` and on every component of `forces`.
    tolerance: Option<f64>,
}

fn load() -> File {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/vectors.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let file: File = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(file.format, "graspforce-grasps");
    assert_eq!(file.version, 1);
    file
}

impl Grasp {
    fn num_contacts(&self) -> usize {
        match (&self.contacts, &self.friction) {
            (Some(c), None) => c.len(),
            (None, Some(mu)) => mu.len(),
            _ => panic!("{}: either contacts or grasp_matrix with friction", self.name),
        }
    }

    /// Each contact's model (hard where the file gives none).
    fn models(&self) -> Vec<&Model> {
        const HARD: Model = Model::Hard {};
        match (&self.contacts, &self.models) {
            (Some(c), None) => c.iter().map(|c| &c.model).collect(),
            (None, Some(m)) => {
                assert_eq!(m.len(), self.num_contacts(), "{}: one model per contact", self.name);
                m.iter().collect()
            }
            (None, None) => vec![&HARD; self.num_contacts()],
            (Some(_), Some(_)) => panic!("{}: models belong to the contacts", self.name),
        }
    }

    fn library_models(&self) -> Vec<ContactModel> {
        self.models().into_iter().map(Model::library).collect()
    }

    /// Each contact's friction coefficient (a frictionless contact's is not read: 0 here).
    fn mu(&self) -> Vec<f64> {
        match (&self.contacts, &self.friction) {
            (Some(c), None) => c
                .iter()
                .map(|c| match (c.friction, &c.model) {
                    (Some(mu), _) => mu,
                    (None, Model::Frictionless {}) => 0.0,
                    (None, _) => panic!("{}: a contact with friction needs its coefficient", self.name),
                })
                .collect(),
            (None, Some(mu)) => mu.clone(),
            _ => panic!("{}: either contacts or grasp_matrix with friction", self.name),
        }
    }

    /// The solver's objective `||f||` (docs/design.md §8): a soft finger's torsion counted as the
    /// force `mu tau / gamma`.
    fn objective_norm(&self, f: &[f64]) -> f64 {
        let mut at = 0;
        let mut sum = 0.0;
        for (model, mu) in self.library_models().into_iter().zip(self.mu()) {
            let k = model.components();
            let block = &f[at..at + k];
            sum += block[..k.min(3)].iter().map(|x| x * x).sum::<f64>();
            if let ContactModel::Soft { torsion } = model {
                sum += (mu * block[3] / torsion).powi(2);
            }
            at += k;
        }
        assert_eq!(at, f.len(), "{}: one block per contact", self.name);
        sum.sqrt()
    }

    fn settings(&self) -> Settings {
        let d = Settings::default();
        let o = &self.options;
        let mut s = Settings {
            friction_model: match o.friction_model {
                None => d.friction_model,
                Some(FrictionName::OuterPyramid) => FrictionModel::OuterPyramid,
                Some(FrictionName::InnerPyramid) => FrictionModel::InnerPyramid,
                Some(FrictionName::ExactCone) => FrictionModel::ExactCone,
            },
            pyramid_faces: o.pyramid_faces.unwrap_or(d.pyramid_faces),
            method: match o.method {
                None => d.method,
                Some(MethodName::Exact) => Method::Exact,
                Some(MethodName::DualGradient) => Method::DualGradient,
            },
            step_size: o.step_size.unwrap_or(d.step_size),
            tolerance: o.tolerance.unwrap_or(d.tolerance),
            max_iterations: o.max_iterations.unwrap_or(d.max_iterations),
            ..d
        };
        if let Some((min, max)) = self.uniform_limits() {
            s.min_normal_force = min;
            s.max_normal_force = max;
        }
        s
    }

    fn per_contact_limits(&self) -> bool {
        self.normal_force_limits
            .as_ref()
            .is_some_and(|l| l.min.is_each() || l.max.as_ref().is_some_and(PerContact::is_each))
    }

    /// Per-contact `(min, max)`, unbounded maxima as infinity.
    fn limits(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.num_contacts();
        match &self.normal_force_limits {
            Some(l) => l.per_contact(n),
            None => (vec![0.0; n], vec![f64::INFINITY; n]),
        }
    }

    fn uniform_limits(&self) -> Option<(f64, f64)> {
        if self.normal_force_limits.is_none() || self.per_contact_limits() {
            return None;
        }
        let (min, max) = self.limits();
        Some((min[0], max[0]))
    }

    fn contacts(&self) -> Option<Vec<Contact>> {
        self.contacts.as_ref().map(|cs| {
            cs.iter()
                .zip(self.mu())
                .map(|(c, friction)| Contact {
                    position: c.position,
                    normal: c.normal,
                    tangent: c.tangent,
                    friction,
                })
                .collect()
        })
    }

    fn column_major(&self) -> Option<Vec<f64>> {
        self.grasp_matrix.as_ref().map(|cols| {
            let columns: usize = self.library_models().iter().map(ContactModel::components).sum();
            assert_eq!(cols.len(), columns, "{}: one column per force component", self.name);
            cols.iter().flatten().copied().collect()
        })
    }

    fn solver(&self) -> Solver {
        let settings = self.settings();
        let models = self.library_models();
        let mut solver = match (self.contacts(), self.column_major()) {
            (Some(c), None) => Solver::with_models(&c, &models, &settings),
            (None, Some(g)) => Solver::from_grasp_matrix_with_models(&g, &self.mu(), &models, &settings),
            _ => panic!("{}: either contacts or grasp_matrix", self.name),
        }
        .unwrap_or_else(|e| panic!("{}: {e}", self.name));
        if self.per_contact_limits() {
            let (min, max) = self.limits();
            solver.set_normal_force_limits(&min, &max).unwrap();
        }
        solver
    }
}

fn solve(solver: &mut Solver, case: &Case) -> SolveReport {
    solver.set_wrench(&case.wrench).unwrap();
    solver.solve()
}

fn check(grasp: &Grasp, solver: &mut Solver, case: &Case) {
    let r = solve(solver, case);
    let name = format!("{}/{}", grasp.name, case.name);
    let e = &case.expect;
    if e.status == Verdict::Infeasible {
        assert!(matches!(r.status, Status::Infeasible(_)), "{name}: {r:?}");
        assert!(
            solver.forces().is_err(),
            "{name}: forces held after an infeasible solve"
        );
        assert!(
            e.force_norm.is_none() && e.forces.is_none(),
            "{name}: figures of an infeasible case"
        );
        return;
    }
    assert_eq!(r.status, Status::Optimal, "{name}: {r:?}");
    let f = solver.forces().unwrap();
    let norm = grasp.objective_norm(f);
    assert!((norm - r.force_norm).abs() <= 1e-12 * norm, "{name}: {norm} vs {r:?}");
    let w_norm = case.wrench.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(r.equilibrium_residual <= 1e-9 * (w_norm + norm), "{name}: {r:?}");
    assert!(r.model_violation <= 1e-9 * norm, "{name}: {r:?}");
    let tol = || {
        e.tolerance
            .unwrap_or_else(|| panic!("{name}: expected figures need a tolerance"))
    };
    if let Some(want) = e.force_norm {
        assert!(
            (r.force_norm - want).abs() <= tol(),
            "{name}: ||f|| = {} (want {want} +- {})",
            r.force_norm,
            tol()
        );
    }
    if let Some(want) = &e.forces {
        let diff = common::max_abs_diff(f, want);
        assert!(diff <= tol(), "{name}: forces {f:?} differ from {want:?} by {diff:e}");
    }
}

/// Counts of what the file holds, by kind.
#[derive(Debug, Default, PartialEq)]
struct Counts {
    grasps: usize,
    cases: usize,
    infeasible: usize,
    with_norm: usize,
    with_forces: usize,
    matrix_grasps: usize,
    matrix_cases: usize,
    limited: usize,
    per_contact_limited: usize,
    cone_cases: usize,
    soft_grasps: usize,
    frictionless_grasps: usize,
}

impl Counts {
    fn add(&mut self, g: &Grasp) {
        let cases = g.cases.len();
        self.grasps += 1;
        self.cases += cases;
        self.infeasible += g
            .cases
            .iter()
            .filter(|c| c.expect.status == Verdict::Infeasible)
            .count();
        self.with_norm += g.cases.iter().filter(|c| c.expect.force_norm.is_some()).count();
        self.with_forces += g.cases.iter().filter(|c| c.expect.forces.is_some()).count();
        if g.grasp_matrix.is_some() {
            self.matrix_grasps += 1;
            self.matrix_cases += cases;
        }
        self.limited += usize::from(g.normal_force_limits.is_some());
        self.per_contact_limited += usize::from(g.per_contact_limits());
        if matches!(g.options.friction_model, Some(FrictionName::ExactCone)) {
            self.cone_cases += cases;
        }
        let models = g.models();
        self.soft_grasps += usize::from(models.iter().any(|m| m.is_soft()));
        self.frictionless_grasps += usize::from(models.iter().any(|m| **m == Model::Frictionless {}));
    }
}

const EXPECTED: Counts = Counts {
    grasps: GRASPS,
    cases: CASES,
    infeasible: INFEASIBLE_CASES,
    with_norm: CASES_WITH_NORM,
    with_forces: CASES_WITH_FORCES,
    matrix_grasps: MATRIX_GRASPS,
    matrix_cases: MATRIX_CASES,
    limited: LIMITED_GRASPS,
    per_contact_limited: PER_CONTACT_LIMITED_GRASPS,
    cone_cases: CONE_CASES,
    soft_grasps: SOFT_GRASPS,
    frictionless_grasps: FRICTIONLESS_GRASPS,
};

#[test]
fn every_vector_gets_its_verdict_norm_and_forces() {
    let file = load();
    let mut checked = Counts::default();
    for grasp in &file.grasps {
        assert!(!grasp.cases.is_empty(), "{}: a grasp without cases", grasp.name);
        // One solver per grasp: its cases run in order on it, warm started as a user would.
        let mut solver = grasp.solver();
        for case in &grasp.cases {
            check(grasp, &mut solver, case);
        }
        checked.add(grasp);
    }
    println!("vectors.json ({}): {checked:?}", file.description);
    assert_eq!(checked, EXPECTED);
}

#[test]
fn grasp_matrix_cases_load_the_matrix_verbatim() {
    let mut matrices = 0;
    for grasp in load().grasps {
        if let Some(g) = grasp.column_major() {
            assert_eq!(grasp.solver().grasp_matrix(), &g[..], "{}", grasp.name);
            matrices += 1;
        }
    }
    assert_eq!(matrices, MATRIX_GRASPS);
}

/// The file's 17-digit numbers read back to the very doubles they were written from: the
/// report's grasp as computed here from `sqrt(3)`.
#[test]
fn numbers_round_trip_exactly() {
    let file = load();
    let find = |name: &str| file.grasps.iter().find(|g| g.name == name).unwrap();
    assert_eq!(
        find("report_grasp_matrix").column_major().unwrap(),
        report_grasp_matrix()
    );
    assert_eq!(find("report_contacts").contacts().unwrap(), report_contacts());
    let half_s3 = find("report_grasp_matrix").grasp_matrix.as_ref().unwrap()[0][0];
    assert_eq!(half_s3.to_bits(), (-S3 / 2.0).to_bits());
}

#[test]
fn the_format_refuses_what_it_does_not_define() {
    let grasp = |extra: &str| {
        format!(
            r#"{{"format": "graspforce-grasps", "version": 1, "grasps": [{{"name": "g",
            "contacts": [{{"position": [0, 0, 0], "normal": [0, 0, 1], "friction": 0.5{extra}}}],
            "cases": []}}]}}"#
        )
    };
    let parsed = |extra: &str| serde_json::from_str::<File>(&grasp(extra));
    let file = parsed("").unwrap();
    assert_eq!(file.grasps[0].contacts.as_ref().unwrap()[0].model, Model::Hard {});
    assert_eq!(
        parsed(r#", "model": {"kind": "soft", "torsion": 0.01}"#)
            .unwrap()
            .grasps[0]
            .contacts
            .as_ref()
            .unwrap()[0]
            .model,
        Model::Soft { torsion: 0.01 }
    );
    assert!(parsed(r#", "model": {"kind": "frictionless"}"#).is_ok());
    for bad in [
        r#", "model": {"kind": "sticky"}"#,
        r#", "model": {"kind": "hard", "torsion": 0.1}"#,
        r#", "frixion": 0.5"#,
        r#", "position": [0, 0]"#,
    ] {
        assert!(parsed(bad).is_err(), "accepted {bad}");
    }
    // An unbounded maximum is null; a number spelled as a string is refused.
    let limits = |l: &str| serde_json::from_str::<Limits>(l).map(|l| l.per_contact(2));
    let inf = f64::INFINITY;
    assert_eq!(
        limits(r#"{"min": 0.5, "max": null}"#).unwrap(),
        (vec![0.5; 2], vec![inf; 2])
    );
    assert_eq!(limits(r#"{"max": 3}"#).unwrap(), (vec![0.0; 2], vec![3.0; 2]));
    assert_eq!(
        limits(r#"{"min": [0.5, 1], "max": [2, null]}"#).unwrap(),
        (vec![0.5, 1.0], vec![2.0, inf])
    );
    assert!(limits(r#"{"max": "inf"}"#).is_err());
    assert!(limits(r#"{"min": 0, "maximum": 1}"#).is_err());
    assert!(limits(r#"{"min": null}"#).is_err());
}
