//! Batch solving, in the safe Rust API: `Solver::solve_sequence` (one grasp, many wrenches) is a
//! loop of `set_wrench` + `solve` with its reset rule, and `Batch::solve` (many grasps in
//! parallel) is a loop of fresh, cold solvers, bit for bit, on 1 and 2 threads; both check
//! their arguments before any work.

mod candidates;
mod common;
use candidates::*;
use common::*;
use graspforce::{Batch, Contact, Error, FrictionModel, Method, Settings, SolveReport, Solver, Status};

/// Settings of the comparisons: the default exact method with the candidates' limit, the exact
/// cone, and the paper's gradient with an iteration limit low enough that some solves stop at it
/// (so the sequence writes last iterates and resets after them).
fn settings_cases() -> Vec<Settings> {
    let limited = Settings {
        max_normal_force: CANDIDATE_FMAX,
        ..Settings::default()
    };
    vec![
        limited,
        Settings {
            friction_model: FrictionModel::ExactCone,
            ..limited
        },
        Settings {
            method: Method::DualGradient,
            max_iterations: 300,
            ..limited
        },
    ]
}

/// Bitwise identity of reports (the `Debug` form of a float is its shortest round trip: equal
/// strings are equal bits, `-0.0` included).
fn bits(r: &SolveReport) -> String {
    format!("{r:?}")
}

/// Forces as bits, so that NaN blocks compare equal to NaN blocks.
fn force_bits(f: &[f64]) -> Vec<u64> {
    f.iter().map(|x| x.to_bits()).collect()
}

/// What a caller looping over the wrenches writes for one wrench: the rule `solve_sequence`
/// documents, spelled out with the one-wrench API.
fn loop_step(s: &mut Solver, w: &[f64; 6], out: &mut [f64]) -> SolveReport {
    s.set_wrench(w).unwrap();
    let r = s.solve();
    match s.last_iterate() {
        Ok((f, _)) => out.copy_from_slice(f),
        Err(_) => out.fill(f64::NAN),
    }
    if r.status != Status::Optimal {
        s.reset_warm_start();
    }
    r
}

/// A trajectory of one grasp: wrenches drifting smoothly (warm starts matter), with heavy and
/// random ones mixed in (failures, after which the next wrench starts cold).
fn trajectory(contacts: &[Contact], rng: &mut SplitMix) -> Vec<[f64; 6]> {
    let g = grasp_matrix_of(contacts);
    let models = limited_models(contacts, FrictionModel::InnerPyramid);
    let (a, b) = (interior_forces(rng, &models, 1.0), interior_forces(rng, &models, 1.0));
    (0..120)
        .map(|k| match k % 13 {
            5 => [1e5, 0.0, 0.0, 0.0, 0.0, 0.0],
            9 => std::array::from_fn(|_| rng.normal()),
            _ => {
                let t = 0.5 + 0.5 * (0.2 * k as f64).sin();
                let f: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x * (1.0 - t) + y * t).collect();
                wrench_balanced_by(&g, &f)
            }
        })
        .collect()
}

#[test]
fn a_sequence_equals_the_loop_of_single_solves_bit_for_bit() {
    let mut rng = SplitMix::new(0x5e9);
    let grasps = [
        report_contacts().to_vec(),
        random_contacts(&mut rng, &Object::random(&mut SplitMix::new(3)), 6, (0.3, 1.0)),
    ];
    let mut seen = [0usize; 3]; // optimal, infeasible, other
    for settings in settings_cases() {
        for contacts in &grasps {
            let wrenches = trajectory(contacts, &mut rng);
            let mut seq = Solver::new(contacts, &settings).unwrap();
            let mut one = Solver::new(contacts, &settings).unwrap();
            let nf = seq.num_forces();
            let mut forces = vec![7.0; nf * wrenches.len()];
            let mut reports = vec![SolveReport::default(); wrenches.len()];
            let first_failure = seq.solve_sequence(&wrenches, &mut forces, &mut reports).unwrap();
            let mut expected = vec![0.0; nf];
            let mut expected_failure = None;
            for (k, w) in wrenches.iter().enumerate() {
                let r = loop_step(&mut one, w, &mut expected);
                if r.status != Status::Optimal && expected_failure.is_none() {
                    expected_failure = Some((k, r.status));
                }
                let name = format!("{settings:?}, {} contacts, wrench {k}", contacts.len());
                assert_eq!(bits(&reports[k]), bits(&r), "{name}");
                assert_eq!(
                    force_bits(&forces[k * nf..(k + 1) * nf]),
                    force_bits(&expected),
                    "{name}"
                );
                seen[match r.status {
                    Status::Optimal => 0,
                    Status::Infeasible(_) => 1,
                    _ => 2,
                }] += 1;
            }
            assert_eq!(first_failure, expected_failure);
            // The handle holds the last wrench's solution and warm start, as after the loop.
            assert_eq!(bits(seq.report()), bits(one.report()));
            assert_eq!(format!("{:?}", seq.last_iterate()), format!("{:?}", one.last_iterate()));
            let w = wrenches[3];
            seq.set_wrench(&w).unwrap();
            one.set_wrench(&w).unwrap();
            assert_eq!(bits(&seq.solve()), bits(&one.solve()), "the warm starts differ");
        }
    }
    println!("optimal / infeasible / other: {seen:?}");
    assert!(seen.iter().all(|&n| n >= 20), "every outcome exercised: {seen:?}");
}

#[test]
fn a_sequence_checks_its_arguments_before_any_solve() {
    let mut s = Solver::new(&report_contacts(), &Settings::default()).unwrap();
    s.set_wrench(&EX1).unwrap();
    let before = s.solve();
    let wrenches = [EX1, EX2, EX1, [0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0], EX2];
    let mut forces = vec![7.0; 9 * wrenches.len()];
    let mut reports = vec![SolveReport::default(); wrenches.len()];
    let cases: [(usize, usize, &[[f64; 6]], &str); 3] = [
        (9 * 5 - 1, 5, &wrenches[..], "45 values needed, 44 given"),
        (9 * 5, 4, &wrenches[..], "5 values needed, 4 given"),
        (9 * 5, 5, &wrenches[..], "wrench 3 contains NaN"),
    ];
    for (nf, nr, w, says) in cases {
        let e = s.solve_sequence(w, &mut forces[..nf], &mut reports[..nr]).unwrap_err();
        assert!(e.to_string().contains(says), "{e}");
        assert!(forces.iter().all(|&x| x == 7.0), "nothing written");
        assert_eq!(bits(s.report()), bits(&before), "the solver is unchanged");
        assert!(s.forces().is_ok(), "the held solution is kept");
    }
    // No wrench: nothing to do, nothing changes.
    assert_eq!(s.solve_sequence::<SolveReport>(&[], &mut [], &mut []), Ok(None));
    assert_eq!(bits(s.report()), bits(&before));
}

/// The reference of a batch: each grasp by a fresh solver, cold, refused inputs as `Err` with NaN
/// forces and the default report.
fn one_by_one(c: &Candidates, settings: &Settings) -> (Vec<f64>, Vec<SolveReport>, Vec<Result<(), Error>>) {
    let mut forces = vec![0.0; 3 * c.contacts.len()];
    let mut reports = vec![];
    let mut outcomes = vec![];
    for g in 0..c.num_grasps() {
        let out = &mut forces[3 * c.offsets[g]..3 * c.offsets[g + 1]];
        let solved = Solver::new(c.grasp(g), settings).and_then(|mut s| {
            s.set_wrench(&c.wrenches[g])?;
            Ok((s.solve(), s))
        });
        match solved {
            Ok((r, s)) => {
                match s.last_iterate() {
                    Ok((f, _)) => out.copy_from_slice(f),
                    Err(_) => out.fill(f64::NAN),
                }
                reports.push(r);
                outcomes.push(r.status.result());
            }
            Err(e) => {
                out.fill(f64::NAN);
                reports.push(SolveReport::default());
                outcomes.push(Err(e));
            }
        }
    }
    (forces, reports, outcomes)
}

#[test]
fn a_batch_equals_fresh_solvers_one_by_one_on_one_and_two_threads() {
    let c = candidates(0xba7c4, 200, (1, 8), true);
    for settings in settings_cases() {
        let (forces, reports, outcomes) = one_by_one(&c, &settings);
        let mut tally = [0usize; 4]; // optimal, infeasible, refused, other
        for o in &outcomes {
            tally[match o {
                Ok(()) => 0,
                Err(Error::Infeasible(_)) => 1,
                Err(Error::InvalidArgument(_)) => 2,
                Err(_) => 3,
            }] += 1;
        }
        println!("{settings:?}: optimal / infeasible / refused / other {tally:?}");
        assert!(
            tally[0] >= 20 && tally[1] >= 30 && tally[2] >= 10,
            "every kind of grasp present: {tally:?}"
        );
        for threads in [1, 2] {
            let batch = Batch::new(threads, &settings).unwrap();
            assert_eq!(batch.num_threads(), threads);
            // Twice: the second call reuses the workers' solvers of the first.
            for call in 0..2 {
                let mut f = vec![7.0; forces.len()];
                let mut r = vec![SolveReport::default(); c.num_grasps()];
                let mut o = vec![Ok(()); c.num_grasps()];
                let first = batch
                    .solve(&c.contacts, &c.offsets, &c.wrenches, &mut f, &mut r, &mut o)
                    .unwrap();
                let name = format!("{settings:?}, {threads} threads, call {call}");
                assert_eq!(first, outcomes.iter().position(Result::is_err), "{name}");
                assert_eq!(force_bits(&f), force_bits(&forces), "{name}");
                for g in 0..c.num_grasps() {
                    assert_eq!(bits(&r[g]), bits(&reports[g]), "{name}, grasp {g}");
                    assert_eq!(o[g], outcomes[g], "{name}, grasp {g}");
                }
            }
        }
    }
}

/// The batch's reuse rule: a solver given new contacts of its count and reset computes bitwise
/// what a fresh solver computes, whatever it solved before (including refused contacts).
#[test]
fn new_contacts_and_a_reset_equal_a_fresh_solver() {
    let c = candidates(0x2e05e, 300, (2, 5), true);
    for settings in settings_cases() {
        let mut reused: Vec<Solver> = (2..=5)
            .map(|n| Solver::new(&report_contacts_of(n), &settings).unwrap())
            .collect();
        let mut compared = 0;
        for g in 0..c.num_grasps() {
            let contacts = c.grasp(g);
            let Ok(mut fresh) = Solver::new(contacts, &settings) else {
                assert!(reused[contacts.len() - 2].set_contacts(contacts).is_err());
                continue;
            };
            let s = &mut reused[contacts.len() - 2];
            s.set_contacts(contacts).unwrap();
            s.reset_warm_start();
            let w = c.wrenches[g];
            if w.iter().any(|x| x.is_nan()) {
                continue;
            }
            for solver in [&mut *s, &mut fresh] {
                solver.set_wrench(&w).unwrap();
            }
            let (a, b) = (s.solve(), fresh.solve());
            assert_eq!(bits(&a), bits(&b), "{settings:?}, grasp {g}");
            assert_eq!(
                format!("{:?}", s.last_iterate()),
                format!("{:?}", fresh.last_iterate()),
                "{settings:?}, grasp {g}"
            );
            compared += 1;
        }
        assert!(compared >= 250, "{compared}");
    }
}

/// `n` valid contacts (the report's, repeated and shifted) to create a solver of that size.
fn report_contacts_of(n: usize) -> Vec<Contact> {
    (0..n)
        .map(|i| {
            let mut c = report_contacts()[i % 3];
            c.position[2] += 0.1 * (i / 3) as f64;
            c
        })
        .collect()
}

#[test]
fn offsets_and_output_lengths_are_checked_before_any_work() {
    let c = candidates(0x0ff, 4, (3, 3), false); // 12 contacts, offsets 0 3 6 9 12
    let batch = Batch::new(1, &Settings::default()).unwrap();
    type Edit = fn(&mut Vec<usize>);
    let cases: [(&str, Edit, usize, usize, usize, &str); 10] = [
        ("too few offsets", |o| o.truncate(4), 36, 4, 4, "4 offsets for 4 grasps"),
        ("too many offsets", |o| o.push(12), 36, 4, 4, "6 offsets for 4 grasps"),
        ("forces too short", |_| (), 35, 4, 4, "36 values needed, 35 given"),
        ("reports too short", |_| (), 36, 3, 4, "4 values needed, 3 given"),
        ("outcomes too short", |_| (), 36, 4, 3, "4 values needed, 3 given"),
        ("not starting at 0", |o| o[0] = 1, 36, 4, 4, "offsets[0] = 1"),
        ("decreasing", |o| o[2] = 2, 36, 4, 4, "grasp 1 must have"),
        ("an empty grasp", |o| o[2] = 3, 36, 4, 4, "grasp 1 must have"),
        ("not ending at num_contacts", |o| o[4] = 11, 36, 4, 4, "offsets[4] = 11"),
        (
            "a length before the offsets",
            |o| o[0] = 1,
            35,
            4,
            4,
            "36 values needed",
        ),
    ];
    for (name, edit, nf, nr, no, says) in cases {
        let mut offsets = c.offsets.clone();
        edit(&mut offsets);
        let mut f = vec![7.0; 36];
        let mut r = vec![SolveReport::default(); 4];
        let mut o = vec![Err(Error::NotSolved); 4];
        let e = batch
            .solve(
                &c.contacts,
                &offsets,
                &c.wrenches,
                &mut f[..nf],
                &mut r[..nr],
                &mut o[..no],
            )
            .unwrap_err();
        assert!(e.to_string().contains(says), "{name}: {e}");
        assert!(f.iter().all(|&x| x == 7.0), "{name}: forces written");
        assert!(
            o.iter().all(|x| *x == Err(Error::NotSolved)),
            "{name}: outcomes written"
        );
    }
    // More than 256 contacts in one grasp.
    let many = vec![report_contacts()[0]; 257];
    let mut f = vec![0.0; 3 * 257];
    let e = batch
        .solve(
            &many,
            &[0, 257],
            &[EX1],
            &mut f,
            &mut [SolveReport::default()],
            &mut [Ok(())],
        )
        .unwrap_err();
    assert!(e.to_string().contains("grasp 0 must have 1..=256"), "{e}");
    // No grasp at all is a valid, empty call.
    assert_eq!(batch.solve(&[], &[0], &[], &mut [], &mut [], &mut []), Ok(None));
}

#[test]
fn a_batch_checks_its_thread_count_and_settings() {
    let e = Batch::new(graspforce::MAX_THREADS + 1, &Settings::default()).unwrap_err();
    assert!(e.to_string().contains("num_threads = 257"), "{e}");
    let bad = Settings {
        pyramid_faces: 2,
        ..Settings::default()
    };
    assert!(matches!(Batch::new(1, &bad), Err(Error::InvalidArgument(_))));
    let default = Batch::new(0, &Settings::default()).unwrap();
    assert!(default.num_threads() >= 1);
    assert_eq!(default.settings(), &Settings::default());
}

/// The C ABI gives the Rust API's results bit for bit: `gf_batch_solve` (statuses the numbers of
/// the outcomes, reports converted) and `gf_solver_solve_sequence`.
#[test]
fn through_the_c_abi_a_batch_and_a_sequence_give_the_same_bits() {
    use graspforce::ffi::*;
    let c = candidates(0xcab1, 200, (1, 8), true);
    let settings = settings_cases()[0];
    let options = GfOptions {
        max_normal_force: settings.max_normal_force,
        ..gf_options_default()
    };
    let (forces, reports, outcomes) = one_by_one(&c, &settings);
    let contacts: Vec<GfContact> = c.contacts.iter().map(GfContact::from).collect();
    let status_of = |o: &Result<(), Error>| match o {
        Ok(()) => GfStatus::GfOk as u32,
        Err(Error::InvalidArgument(_)) => GfStatus::GfInvalidArgument as u32,
        Err(Error::Infeasible(_)) => GfStatus::GfInfeasible as u32,
        Err(e) => panic!("unexpected outcome {e:?}"),
    };
    for threads in [1, 2] {
        let (ng, nc) = (c.num_grasps(), c.contacts.len());
        let (mut f, mut r, mut s) = (vec![0.0; 3 * nc], vec![GfReport::default(); ng], vec![99u32; ng]);
        let mut b = std::ptr::null_mut();
        // SAFETY: every buffer holds the length passed with it; the handle lives until destroyed.
        unsafe {
            assert_eq!(gf_batch_create(threads, &options, &mut b), GfStatus::GfOk);
            let status = gf_batch_solve(
                b,
                contacts.as_ptr(),
                nc,
                c.offsets.as_ptr(),
                ng,
                c.wrenches.as_ptr().cast(),
                f.as_mut_ptr(),
                f.len(),
                r.as_mut_ptr(),
                r.len(),
                s.as_mut_ptr(),
                s.len(),
            );
            assert_eq!(status, GfStatus::GfOk);
            let first = outcomes.iter().position(Result::is_err).unwrap();
            let msg = std::ffi::CStr::from_ptr(gf_batch_last_error(b))
                .to_string_lossy()
                .into_owned();
            assert!(msg.starts_with(&format!("grasp {first}: ")), "{msg}");
            gf_batch_destroy(b);
        }
        assert_eq!(force_bits(&f), force_bits(&forces), "{threads} threads");
        for g in 0..ng {
            assert_eq!(
                format!("{:?}", r[g]),
                format!("{:?}", GfReport::from(&reports[g])),
                "grasp {g}"
            );
            assert_eq!(s[g], status_of(&outcomes[g]), "grasp {g}");
        }
    }

    // One grasp's trajectory through the C ABI and through Rust.
    let contacts = report_contacts();
    let wrenches = trajectory(&contacts, &mut SplitMix::new(17));
    let mut rust = Solver::new(&contacts, &settings).unwrap();
    let mut rust_f = vec![0.0; 9 * wrenches.len()];
    let mut rust_r = vec![SolveReport::default(); wrenches.len()];
    let first = rust
        .solve_sequence(&wrenches, &mut rust_f, &mut rust_r)
        .unwrap()
        .unwrap();
    let (mut f, mut r) = (vec![0.0; rust_f.len()], vec![GfReport::default(); wrenches.len()]);
    let c_grasp = contacts.iter().map(GfContact::from).collect::<Vec<_>>();
    // SAFETY: every buffer holds the length passed with it; the handle lives until destroyed.
    unsafe {
        let mut h = std::ptr::null_mut();
        assert_eq!(gf_solver_create(c_grasp.as_ptr(), 3, &options, &mut h), GfStatus::GfOk);
        let status = gf_solver_solve_sequence(
            h,
            wrenches.as_ptr().cast(),
            wrenches.len(),
            f.as_mut_ptr(),
            f.len(),
            r.as_mut_ptr(),
            r.len(),
        );
        assert_eq!(status, GfStatus::GfOk);
        let msg = std::ffi::CStr::from_ptr(gf_solver_last_error(h))
            .to_string_lossy()
            .into_owned();
        assert!(msg.starts_with(&format!("wrench {}: infeasible", first.0)), "{msg}");
        gf_solver_destroy(h);
    }
    assert_eq!(force_bits(&f), force_bits(&rust_f));
    for k in 0..wrenches.len() {
        assert_eq!(
            format!("{:?}", r[k]),
            format!("{:?}", GfReport::from(&rust_r[k])),
            "wrench {k}"
        );
    }
}
