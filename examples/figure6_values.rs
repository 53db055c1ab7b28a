//! The values of the paper's Figure 6 through the Rust API: Example 3's wrench `(cos a, sin a,
//! 0, 0, 0, 0)`, `a = 2 pi k / 100`, turned once in 100 steps on the paper's grasp, solved by the
//! exact method (`Settings::default()`) and the paper's dual gradient (`Settings::paper()`),
//! warm (one solver along the turn, from a fresh one at step 0) and cold (`reset_warm_start`
//! before every step).
//!
//! One line per method, mode and step: `method mode k iterations force_norm f1 ... f9`, every
//! number printed with `{:?}` (the shortest text that reads back to the same double), so the
//! Python package's figure script (`python -m graspforce.figures`) can be compared with it bit
//! for bit (python/tests/test_figures.py).
//!
//!     cargo run --release --example figure6_values

use graspforce::{Settings, Solver, Status};

const S3: f64 = 1.7320508075688772;

/// The paper's grasp matrix with exact entries, row by row (contact 3's frame is the paper's
/// left-handed one).
const ROWS: [[f64; 9]; 6] = [
    [-S3 / 2.0, 0.5, 0.0, 1.0, 0.0, 0.0, -S3 / 2.0, 0.5, 0.0],
    [-0.5, -S3 / 2.0, 0.0, 0.0, 1.0, 0.0, 0.5, S3 / 2.0, 0.0],
    [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0],
    [0.0, 0.0, 1.5 * S3, 0.0, 0.0, 0.0, 0.0, 0.0, -1.5 * S3],
    [0.0, 0.0, -0.5, 0.0, 0.0, 1.0, 0.0, 0.0, -0.5],
    [2.0, -S3, 0.0, 0.0, -1.0, 0.0, -2.0, S3, 0.0],
];

/// The number of steps of the turn.
const STEPS: usize = 100;

fn main() {
    let grasp_matrix: Vec<f64> = (0..9).flat_map(|c| ROWS.map(|row| row[c])).collect();
    for (method, settings) in [("exact", Settings::default()), ("dual_gradient", Settings::paper())] {
        for (mode, warm) in [("warm", true), ("cold", false)] {
            let mut solver = Solver::from_grasp_matrix(&grasp_matrix, &[0.3; 3], &settings).expect("the paper's grasp");
            for k in 0..STEPS {
                let a = 2.0 * std::f64::consts::PI * k as f64 / STEPS as f64;
                if !warm {
                    solver.reset_warm_start();
                }
                solver
                    .set_wrench(&[a.cos(), a.sin(), 0.0, 0.0, 0.0, 0.0])
                    .expect("a finite wrench");
                let report = solver.solve();
                assert_eq!(report.status, Status::Optimal, "{method} {mode} step {k}: {report:?}");
                let forces: Vec<String> = solver
                    .forces()
                    .expect("solved")
                    .iter()
                    .map(|f| format!("{f:?}"))
                    .collect();
                println!(
                    "{method} {mode} {k} {} {:?} {}",
                    report.iterations,
                    report.force_norm,
                    forces.join(" ")
                );
            }
        }
    }
}
