//! The shared test vectors (`tests/data/vectors.txt`, written by `tests/data/make_vectors.py`)
//! through the Rust API: every verdict, every expected norm, and the acceptance figures of every
//! success. The C++ and Python suites read the same file.

use graspforce::{Contact, FrictionModel, Method, Settings, SolveReport, Solver, Status};
use std::path::PathBuf;

enum Grasp {
    Contacts(Vec<Contact>),
    /// Column-major 6 x 3n grasp matrix and the friction coefficients.
    Matrix(Vec<f64>, Vec<f64>),
}

struct Case {
    name: String,
    grasp: Grasp,
    settings: Settings,
    wrench: [f64; 6],
    feasible: bool,
    /// Expected `||f||` and its absolute tolerance.
    norm: Option<(f64, f64)>,
}

fn number(token: &str) -> f64 {
    token.parse().unwrap_or_else(|_| panic!("bad number {token:?}"))
}

fn numbers(tokens: &[&str]) -> Vec<f64> {
    tokens.iter().map(|t| number(t)).collect()
}

/// The non-comment lines of the file, split into blank-separated tokens.
fn token_lines(text: &str) -> impl Iterator<Item = Vec<&str>> {
    text.lines()
        .map(|l| l.split_whitespace().collect::<Vec<_>>())
        .filter(|t| !t.is_empty() && !t[0].starts_with('#'))
}

fn read_contact(tokens: &[&str]) -> Contact {
    let v = numbers(tokens);
    assert_eq!(v.len(), 10, "contact line {tokens:?}");
    Contact {
        position: [v[0], v[1], v[2]],
        normal: [v[3], v[4], v[5]],
        tangent: [v[6], v[7], v[8]],
        friction: v[9],
    }
}

/// Row-major rows of the file to the column-major matrix of the API.
fn column_major(rows: &[Vec<f64>]) -> Vec<f64> {
    let cols = rows[0].len();
    (0..cols).flat_map(|c| rows.iter().map(move |r| r[c])).collect()
}

fn options(tokens: &[&str]) -> Settings {
    Settings {
        friction_model: match tokens[0] {
            "0" => FrictionModel::OuterPyramid,
            "1" => FrictionModel::InnerPyramid,
            "2" => FrictionModel::ExactCone,
            other => panic!("friction model {other}"),
        },
        pyramid_faces: tokens[1].parse().unwrap(),
        method: match tokens[2] {
            "0" => Method::Exact,
            "1" => Method::DualGradient,
            other => panic!("method {other}"),
        },
        ..Settings::default()
    }
}

fn read_case<'a>(name: &str, lines: &mut impl Iterator<Item = Vec<&'a str>>) -> Case {
    let mut case = Case {
        name: name.to_string(),
        grasp: Grasp::Contacts(vec![]),
        settings: Settings::default(),
        wrench: [0.0; 6],
        feasible: true,
        norm: None,
    };
    while let Some(t) = lines.next() {
        match t[0] {
            "contacts" => {
                let n: usize = t[1].parse().unwrap();
                case.grasp = Grasp::Contacts((0..n).map(|_| read_contact(&lines.next().unwrap())).collect());
            }
            "grasp_matrix" => {
                let rows: Vec<Vec<f64>> = (0..6).map(|_| numbers(&lines.next().unwrap())).collect();
                let friction = lines.next().unwrap();
                assert_eq!(friction[0], "friction");
                case.grasp = Grasp::Matrix(column_major(&rows), numbers(&friction[1..]));
            }
            "options" => case.settings = options(&t[1..]),
            "normal_limits" => {
                case.settings.min_normal_force = number(t[1]);
                case.settings.max_normal_force = number(t[2]);
            }
            "wrench" => case.wrench = numbers(&t[1..]).try_into().unwrap(),
            "expect" => case.feasible = t[1] == "feasible",
            "expect_norm" if t[1] == "-" => case.norm = None,
            "expect_norm" => case.norm = Some((number(t[1]), number(t[2]))),
            "end" => return case,
            other => panic!("case {name}: unknown keyword {other}"),
        }
    }
    panic!("case {name}: no `end`")
}

fn load() -> Vec<Case> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/vectors.txt");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = token_lines(&text);
    let mut cases = vec![];
    while let Some(t) = lines.next() {
        assert_eq!(t[0], "case", "expected `case`, found {t:?}");
        cases.push(read_case(t[1], &mut lines));
    }
    cases
}

fn solve(case: &Case) -> (Solver, SolveReport) {
    let mut solver = match &case.grasp {
        Grasp::Contacts(c) => Solver::new(c, &case.settings),
        Grasp::Matrix(g, mu) => Solver::from_grasp_matrix(g, mu, &case.settings),
    }
    .unwrap_or_else(|e| panic!("{}: {e}", case.name));
    solver.set_wrench(&case.wrench).unwrap();
    let report = solver.solve();
    (solver, report)
}

fn check(case: &Case) {
    let (solver, r) = solve(case);
    let name = &case.name;
    if !case.feasible {
        assert!(matches!(r.status, Status::Infeasible(_)), "{name}: {r:?}");
        assert!(
            solver.forces().is_err(),
            "{name}: forces held after an infeasible solve"
        );
        return;
    }
    assert_eq!(r.status, Status::Optimal, "{name}: {r:?}");
    let f = solver.forces().unwrap();
    let norm = f.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((norm - r.force_norm).abs() <= 1e-12 * norm, "{name}: {norm} vs {r:?}");
    let w_norm = case.wrench.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(r.equilibrium_residual <= 1e-9 * (w_norm + norm), "{name}: {r:?}");
    assert!(r.model_violation <= 1e-9 * norm, "{name}: {r:?}");
    if let Some((want, tol)) = case.norm {
        assert!(
            (r.force_norm - want).abs() <= tol,
            "{name}: ||f|| = {} (want {want} +- {tol})",
            r.force_norm
        );
    }
}

#[test]
fn every_vector_gets_its_verdict_and_norm() {
    let cases = load();
    assert!(cases.len() >= 40, "only {} cases", cases.len());
    for case in &cases {
        check(case);
    }
    let infeasible = cases.iter().filter(|c| !c.feasible).count();
    let with_norm = cases.iter().filter(|c| c.norm.is_some()).count();
    println!(
        "{} vectors: {infeasible} infeasible, {with_norm} with expected norms",
        cases.len()
    );
    assert!(infeasible >= 5 && with_norm >= 7);
}

#[test]
fn grasp_matrix_cases_load_the_matrix_verbatim() {
    for case in load() {
        if let Grasp::Matrix(g, _) = &case.grasp {
            assert_eq!(solve(&case).0.grasp_matrix(), &g[..], "{}", case.name);
        }
    }
}
