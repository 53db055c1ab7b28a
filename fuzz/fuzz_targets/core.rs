#![no_main]
//! The Rust API: build (all hard, or one fuzzed model per contact: hard, soft with hostile
//! torsions, frictionless), solve a few warm-started wrenches, then move the contacts a little
//! and solve again (the starts carried across a change of grasp), check every outcome, and every
//! warm-started optimum against a cold solve.

use fuzz_input::{Bytes, check, check_against_cold, torsion_accepted};
use graspforce::{ContactModel, Error, Solver};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let n = 1 + usize::from(b.byte() % 16);
    let settings = b.settings();
    // The models before the contacts, so that short inputs reach them.
    let models: Vec<ContactModel> = if b.byte() < 64 {
        vec![ContactModel::Hard; n]
    } else {
        (0..n).map(|_| b.model()).collect()
    };
    let contacts: Vec<_> = (0..n).map(|_| b.contact()).collect();
    let build = || {
        if models.iter().all(|m| *m == ContactModel::Hard) {
            Solver::new(&contacts, &settings)
        } else {
            Solver::with_models(&contacts, &models, &settings)
        }
    };
    let built = build();
    let bad_torsion = models
        .iter()
        .any(|m| matches!(*m, ContactModel::Soft { torsion } if !torsion_accepted(torsion)));
    if bad_torsion {
        assert!(
            matches!(built, Err(Error::InvalidArgument(_))),
            "a bad torsion was accepted: {models:?}"
        );
    }
    let Ok(mut solver) = built else { return };
    assert_eq!(
        solver.num_forces(),
        models.iter().map(ContactModel::components).sum::<usize>()
    );
    let mut cold = build().expect("the same inputs");
    let mu: Vec<f64> = contacts.iter().map(|c| c.friction).collect();
    for round in 0..4 {
        if round == 3 {
            // The contacts move by a fuzzed fraction of their positions and normals.
            let step = (f64::from(b.byte()) - 127.5) * 1e-4;
            let moved: Vec<_> = contacts
                .iter()
                .map(|c| graspforce::Contact {
                    position: c.position.map(|x| x * (1.0 + step) + step),
                    normal: [c.normal[0] + step, c.normal[1], c.normal[2] - step],
                    ..*c
                })
                .collect();
            let (warm_set, cold_set) = (solver.set_contacts(&moved), cold.set_contacts(&moved));
            assert_eq!(warm_set.is_ok(), cold_set.is_ok(), "{warm_set:?} vs {cold_set:?}");
            if warm_set.is_err() {
                return;
            }
        }
        let w = b.wrench();
        if solver.set_wrench(&w).is_err() {
            continue;
        }
        let report = solver.solve();
        check(&mut solver, &w, &mu, &models, report);
        cold.set_wrench(&w).expect("the same wrench");
        check_against_cold(&solver, &report, &mut cold, &w);
    }
});
