//! Batch solving, in the safe Rust API: `Solver::solve_sequence` (one grasp, many wrenches) is a
//! loop of `set_wrench` + `solve` with its reset rule, and `Batch::solve` (many grasps in
//! parallel) is a loop of fresh, cold solvers, bit for bit, on 1 and 2 threads; both check
//! their arguments before any work. `Batch::solve_with_models` (contacts of every model) is a
//! loop of fresh `Solver::with_models`, bit for bit, through Rust and through the C ABI.

mod candidates;
mod common;
use candidates::*;
use common::*;
use graspforce::ContactModel as Model;
use graspforce::{
    Batch, Contact, Error, FrictionModel, GraspSet, Method, Settings, SolveReport, Solver, Status, force_offsets,
};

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

/// The reference of a batch: each grasp by a fresh solver of its models (`None`: all hard), cold,
/// refused inputs as `Err` with NaN forces and the default report.
fn one_by_one(
    c: &Candidates,
    models: Option<&[Model]>,
    settings: &Settings,
) -> (Vec<f64>, Vec<SolveReport>, Vec<Result<(), Error>>) {
    let hard = vec![Model::Hard; c.contacts.len()];
    let models = models.unwrap_or(&hard);
    let starts = force_offsets(models, &c.offsets).unwrap();
    let mut forces = vec![0.0; starts[c.num_grasps()]];
    let mut reports = vec![];
    let mut outcomes = vec![];
    for g in 0..c.num_grasps() {
        let out = &mut forces[starts[g]..starts[g + 1]];
        let grasp_models = &models[c.offsets[g]..c.offsets[g + 1]];
        let solved = Solver::with_models(c.grasp(g), grasp_models, settings).and_then(|mut s| {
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

/// Counts of outcomes: optimal, infeasible, refused, other.
fn tally(outcomes: &[Result<(), Error>]) -> [usize; 4] {
    let mut tally = [0usize; 4];
    for o in outcomes {
        tally[match o {
            Ok(()) => 0,
            Err(Error::Infeasible(_)) => 1,
            Err(Error::InvalidArgument(_)) => 2,
            Err(_) => 3,
        }] += 1;
    }
    tally
}

#[test]
fn a_batch_equals_fresh_solvers_one_by_one_on_one_and_two_threads() {
    let c = candidates(0xba7c4, 200, (1, 8), true);
    for settings in settings_cases() {
        let (forces, reports, outcomes) = one_by_one(&c, None, &settings);
        let tally = tally(&outcomes);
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
    let (forces, reports, outcomes) = one_by_one(&c, None, &settings);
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

/// Seeded models for the candidates' contacts: 40% hard, 40% soft (torsion 0.002 to 0.02, the
/// size of a fingertip's patch on the candidates' objects), 20% frictionless; with `hostile`,
/// about one contact in 100 is a soft one whose torsion the library refuses (0, negative, NaN,
/// infinite, above 1e100).
fn mixed_models(c: &Candidates, seed: u64, hostile: bool) -> Vec<Model> {
    let mut rng = SplitMix::new(seed);
    let refused = [0.0, -0.01, f64::NAN, f64::INFINITY, 1e101];
    (0..c.contacts.len())
        .map(|_| {
            let kind = rng.uniform();
            if hostile && rng.chance(0.01) {
                Model::Soft {
                    torsion: refused[rng.int(0, refused.len() - 1)],
                }
            } else if kind < 0.4 {
                Model::Hard
            } else if kind < 0.8 {
                Model::Soft {
                    torsion: rng.range(0.002, 0.02),
                }
            } else {
                Model::Frictionless
            }
        })
        .collect()
}

#[test]
fn a_mixed_batch_equals_fresh_solvers_with_models_on_one_and_two_threads() {
    let c = candidates(0x50f7, 200, (1, 8), true);
    let models = mixed_models(&c, 0x50f7, true);
    let grasps = GraspSet {
        contacts: &c.contacts,
        models: &models,
        offsets: &c.offsets,
        wrenches: &c.wrenches,
    };
    let mixed = |g: usize| models[c.offsets[g]..c.offsets[g + 1]].iter().any(|m| *m != Model::Hard);
    for settings in settings_cases() {
        let (forces, reports, outcomes) = one_by_one(&c, Some(&models), &settings);
        let tally = tally(&outcomes);
        let mixed_optimal = (0..c.num_grasps()).filter(|&g| mixed(g) && outcomes[g].is_ok()).count();
        let torsion_refused = outcomes
            .iter()
            .filter(|o| matches!(o, Err(Error::InvalidArgument(m)) if m.contains("torsion")))
            .count();
        println!(
            "{settings:?}: optimal / infeasible / refused / other {tally:?}, {mixed_optimal} mixed optimal, {torsion_refused} bad torsions"
        );
        assert!(
            // The dual gradient's iteration limit stops most of its solves (the fourth count).
            tally[0] >= 10 && tally[1] >= 20 && tally[2] >= 10 && mixed_optimal >= 5 && torsion_refused >= 3,
            "every kind of grasp present: {tally:?}, {mixed_optimal} mixed optimal, {torsion_refused} bad torsions"
        );
        let (hard_forces, hard_reports, _) = one_by_one(&c, None, &settings);
        for threads in [1, 2] {
            let batch = Batch::new(threads, &settings).unwrap();
            // Mixed, mixed again (the workers' solvers reused), then all hard on the same workers.
            for call in 0..3 {
                let name = format!("{settings:?}, {threads} threads, call {call}");
                let mut r = vec![SolveReport::default(); c.num_grasps()];
                let mut o = vec![Ok(()); c.num_grasps()];
                if call < 2 {
                    let mut f = vec![7.0; forces.len()];
                    let first = batch.solve_with_models(grasps, &mut f, &mut r, &mut o).unwrap();
                    assert_eq!(first, outcomes.iter().position(Result::is_err), "{name}");
                    assert_eq!(force_bits(&f), force_bits(&forces), "{name}");
                    for g in 0..c.num_grasps() {
                        assert_eq!(bits(&r[g]), bits(&reports[g]), "{name}, grasp {g}");
                        assert_eq!(o[g], outcomes[g], "{name}, grasp {g}");
                    }
                } else {
                    let mut f = vec![7.0; hard_forces.len()];
                    batch
                        .solve(&c.contacts, &c.offsets, &c.wrenches, &mut f, &mut r, &mut o)
                        .unwrap();
                    assert_eq!(force_bits(&f), force_bits(&hard_forces), "{name}");
                    for g in 0..c.num_grasps() {
                        assert_eq!(bits(&r[g]), bits(&hard_reports[g]), "{name}, grasp {g}");
                    }
                }
            }
        }
    }
}

#[test]
fn force_offsets_are_the_sums_of_the_components_and_checked() {
    let soft = Model::Soft { torsion: 0.01 };
    let models = [
        Model::Hard,
        soft,
        Model::Frictionless,
        soft,
        Model::Frictionless,
        Model::Hard,
    ];
    // Grasps {hard, soft} = 3 + 4, {frictionless} = 1, {soft, frictionless, hard} = 4 + 1 + 3.
    assert_eq!(force_offsets(&models, &[0, 2, 3, 6]), Ok(vec![0, 7, 8, 16]));
    assert_eq!(force_offsets(&models, &[0, 6]), Ok(vec![0, 16]));
    assert_eq!(force_offsets(&[], &[0]), Ok(vec![0]));
    // The torsion is a value of the solve, not of the layout.
    assert_eq!(
        force_offsets(&[Model::Soft { torsion: f64::NAN }], &[0, 1]),
        Ok(vec![0, 4])
    );
    for (offsets, says) in [
        (&[][..], "no offsets"),
        (&[1, 6][..], "offsets[0] = 1"),
        (&[0, 3, 3, 6][..], "grasp 1 must have"),
        (&[0, 5][..], "offsets[1] = 5 (must be num_contacts = 6)"),
    ] {
        let e = force_offsets(&models, offsets).unwrap_err();
        assert!(e.to_string().contains(says), "{offsets:?}: {e}");
    }
}

#[test]
fn a_mixed_batch_checks_its_models_and_lengths_before_any_work() {
    let c = candidates(0x0ff, 4, (3, 3), false); // 12 contacts, offsets 0 3 6 9 12
    let models: Vec<Model> = (0..12)
        .map(|i| [Model::Hard, Model::Soft { torsion: 0.01 }, Model::Frictionless][i % 3])
        .collect(); // 8 components per grasp, 32 in all
    let batch = Batch::new(1, &Settings::default()).unwrap();
    let cases: [(&str, &[usize], usize, usize, &str); 5] = [
        ("too few offsets", &c.offsets[..4], 12, 32, "4 offsets for 4 grasps"),
        (
            "a model short",
            &c.offsets,
            11,
            32,
            "11 contact models given for 12 contacts",
        ),
        (
            "offsets before models",
            &c.offsets[..4],
            11,
            32,
            "4 offsets for 4 grasps",
        ),
        ("forces too short", &c.offsets, 12, 31, "32 values needed, 31 given"),
        ("forces before offsets", &[1, 3, 6, 9, 12], 12, 31, "32 values needed"),
    ];
    for (name, offsets, nm, nf, says) in cases {
        let mut f = vec![7.0; 36];
        let mut r = vec![SolveReport::default(); 4];
        let mut o = vec![Err(Error::NotSolved); 4];
        let grasps = GraspSet {
            contacts: &c.contacts,
            models: &models[..nm],
            offsets,
            wrenches: &c.wrenches,
        };
        let e = batch
            .solve_with_models(grasps, &mut f[..nf], &mut r, &mut o)
            .unwrap_err();
        assert!(e.to_string().contains(says), "{name}: {e}");
        assert!(f.iter().all(|&x| x == 7.0), "{name}: forces written");
        assert!(
            o.iter().all(|x| *x == Err(Error::NotSolved)),
            "{name}: outcomes written"
        );
    }
    // The exact length suffices, and each grasp's forces fill its 8 values.
    let mut f = vec![7.0; 32];
    let (mut r, mut o) = (vec![SolveReport::default(); 4], vec![Ok(()); 4]);
    let grasps = GraspSet {
        contacts: &c.contacts,
        models: &models,
        offsets: &c.offsets,
        wrenches: &c.wrenches,
    };
    batch.solve_with_models(grasps, &mut f, &mut r, &mut o).unwrap();
    assert!(f.iter().all(|&x| x != 7.0));
}

/// `gf_batch_solve_with_models` gives the Rust API's one-by-one results bit for bit (1 and 2
/// threads), `gf_batch_force_offsets` the Rust offsets; an unknown kind fails the call with
/// nothing written, a refused torsion fails its grasp only.
#[test]
fn through_the_c_abi_a_mixed_batch_gives_the_same_bits() {
    use graspforce::ffi::*;
    use std::ffi::CStr;
    let c = candidates(0xcab2, 200, (1, 8), true);
    let models = mixed_models(&c, 0xcab2, true);
    let settings = settings_cases()[1];
    let options = GfOptions {
        friction_model: GfFrictionModel::ExactCone as u32,
        max_normal_force: settings.max_normal_force,
        ..gf_options_default()
    };
    let (forces, reports, outcomes) = one_by_one(&c, Some(&models), &settings);
    let contacts: Vec<GfContact> = c.contacts.iter().map(GfContact::from).collect();
    let c_models: Vec<GfContactModel> = models
        .iter()
        .map(|m| match *m {
            Model::Hard => GfContactModel { kind: 0, torsion: 0.0 },
            Model::Soft { torsion } => GfContactModel { kind: 1, torsion },
            _ => GfContactModel {
                kind: 2,
                torsion: f64::NAN,
            },
        })
        .collect();
    let (ng, nc) = (c.num_grasps(), c.contacts.len());
    let starts = force_offsets(&models, &c.offsets).unwrap();
    let message = |b: *const GfBatch| {
        // SAFETY: NULL or a live handle; the message is copied before the next call.
        unsafe { CStr::from_ptr(gf_batch_last_error(b)) }
            .to_string_lossy()
            .into_owned()
    };
    // SAFETY (every block): each buffer holds the length passed with it; the handle lives until
    // destroyed.
    let mut c_starts = vec![0usize; ng + 1];
    let status = unsafe {
        gf_batch_force_offsets(
            c_models.as_ptr(),
            nc,
            c.offsets.as_ptr(),
            ng,
            c_starts.as_mut_ptr(),
            c_starts.len(),
        )
    };
    assert_eq!((status, &c_starts), (GfStatus::GfOk, &starts));
    let status =
        unsafe { gf_batch_force_offsets(c_models.as_ptr(), nc, c.offsets.as_ptr(), ng, c_starts.as_mut_ptr(), ng) };
    assert_eq!(status, GfStatus::GfBufferTooSmall, "{}", message(std::ptr::null()));
    for threads in [1, 2] {
        let mut b = std::ptr::null_mut();
        assert_eq!(unsafe { gf_batch_create(threads, &options, &mut b) }, GfStatus::GfOk);
        let (mut f, mut r, mut s) = (vec![7.0; starts[ng]], vec![GfReport::default(); ng], vec![99u32; ng]);
        let solve = |m: &[GfContactModel], f: &mut [f64], r: &mut [GfReport], s: &mut [u32]| unsafe {
            gf_batch_solve_with_models(
                b,
                contacts.as_ptr(),
                if m.is_empty() { std::ptr::null() } else { m.as_ptr() },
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
            )
        };
        // Refused calls first: nothing is written.
        let mut unknown = c_models.clone();
        unknown[5].kind = 3;
        let refusals: [(&[GfContactModel], usize, GfStatus, &str); 3] = [
            (&[], f.len(), GfStatus::GfNullPointer, "models"),
            (
                &unknown,
                f.len(),
                GfStatus::GfInvalidArgument,
                "contact 5: contact model kind 3",
            ),
            (&c_models, f.len() - 1, GfStatus::GfBufferTooSmall, "values needed"),
        ];
        for (m, nf, status, says) in refusals {
            assert_eq!(solve(m, &mut f[..nf], &mut r, &mut s), status);
            assert!(message(b).contains(says), "{}", message(b));
            assert!(
                f.iter().all(|&x| x == 7.0) && s.iter().all(|&x| x == 99),
                "{says}: written"
            );
        }
        assert_eq!(solve(&c_models, &mut f, &mut r, &mut s), GfStatus::GfOk);
        let first = outcomes.iter().position(Result::is_err).unwrap();
        assert!(message(b).starts_with(&format!("grasp {first}: ")), "{}", message(b));
        unsafe { gf_batch_destroy(b) };
        assert_eq!(force_bits(&f), force_bits(&forces), "{threads} threads");
        for g in 0..ng {
            assert_eq!(
                format!("{:?}", r[g]),
                format!("{:?}", GfReport::from(&reports[g])),
                "grasp {g}"
            );
            let expected = match &outcomes[g] {
                Ok(()) => GfStatus::GfOk,
                Err(Error::InvalidArgument(_)) => GfStatus::GfInvalidArgument,
                Err(Error::Infeasible(_)) => GfStatus::GfInfeasible,
                Err(Error::MaxIterations) => GfStatus::GfMaxIterations,
                Err(Error::Numerical) => GfStatus::GfNumericalError,
                Err(e) => panic!("unexpected outcome {e:?}"),
            };
            assert_eq!(s[g], expected as u32, "grasp {g}");
        }
    }
}
