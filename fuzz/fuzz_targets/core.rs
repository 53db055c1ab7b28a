#![no_main]
//! The Rust API: build, solve a few warm-started wrenches, check every outcome, and every
//! warm-started optimum against a cold solve.

use fuzz_input::{Bytes, check, check_against_cold};
use graspforce::Solver;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let n = 1 + usize::from(b.byte() % 16);
    let settings = b.settings();
    let contacts: Vec<_> = (0..n).map(|_| b.contact()).collect();
    let Ok(mut solver) = Solver::new(&contacts, &settings) else { return };
    let mut cold = Solver::new(&contacts, &settings).expect("the same inputs");
    let mu: Vec<f64> = contacts.iter().map(|c| c.friction).collect();
    for _ in 0..3 {
        let w = b.wrench();
        if solver.set_wrench(&w).is_err() {
            continue;
        }
        let report = solver.solve();
        check(&solver, &w, &mu, &report);
        cold.set_wrench(&w).expect("the same wrench");
        check_against_cold(&solver, &report, &mut cold, &w);
    }
});
