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

// The paper's grasp and Example 3's turn as the Rust tests build them (tests/paper.rs checks the
// same turn against Table 1).
#[path = "../tests/common/mod.rs"]
mod common;

use common::{example3_rotation, report_solver};
use graspforce::{Settings, SolveReport, Status};

/// The number of steps of the turn.
const STEPS: usize = 100;

/// The turn solved cold: `reset_warm_start` before every step.
fn cold_rotation(settings: &Settings) -> (Vec<Vec<f64>>, Vec<SolveReport>) {
    let mut solver = report_solver(settings);
    let (mut forces, mut reports) = (vec![], vec![]);
    for k in 0..STEPS {
        let a = 2.0 * std::f64::consts::PI * k as f64 / STEPS as f64;
        solver.reset_warm_start();
        solver
            .set_wrench(&[a.cos(), a.sin(), 0.0, 0.0, 0.0, 0.0])
            .expect("a finite wrench");
        let report = solver.solve();
        assert_eq!(report.status, Status::Optimal, "cold step {k}: {report:?}");
        forces.push(solver.forces().expect("solved").to_vec());
        reports.push(report);
    }
    (forces, reports)
}

fn main() {
    for (method, settings) in [("exact", Settings::default()), ("dual_gradient", Settings::paper())] {
        for (mode, (forces, reports)) in [
            ("warm", example3_rotation(&settings)),
            ("cold", cold_rotation(&settings)),
        ] {
            assert_eq!(reports.len(), STEPS);
            for (k, (f, report)) in forces.iter().zip(&reports).enumerate() {
                let f: Vec<String> = f.iter().map(|x| format!("{x:?}")).collect();
                println!(
                    "{method} {mode} {k} {} {:?} {}",
                    report.iterations,
                    report.force_norm,
                    f.join(" ")
                );
            }
        }
    }
}
