//! Warm starts change nothing but the work done: after any sequence of solves, changes of
//! wrench, limits, contacts or scale, a warm-started solver gives the verdict and forces of a
//! cold one (a fresh solver, or one reset with `reset_warm_start`), within the iteration limit;
//! and along Example 3's rotation it does less work.

mod common;
use common::property::{Grasp, config, grasp, pyramid, solve};
use common::*;
use graspforce::{Contact, FrictionModel, Settings, Solver, Status};
use proptest::prelude::*;

/// Example 3 warm started: each step equals the cold solve, and the whole rotation takes fewer
/// active-set changes than 100 cold solves.
#[test]
fn example3_warm_steps_equal_cold_solves_and_cost_fewer_active_set_changes() {
    let (forces, reports) = example3_rotation(&Settings::default());
    let warm: u32 = reports.iter().map(|r| r.iterations).sum();
    let mut cold_total = 0;
    for k in 0..100 {
        let a = 2.0 * std::f64::consts::PI * k as f64 / 100.0;
        let mut s = report_solver(&Settings::default());
        s.set_wrench(&[a.cos(), a.sin(), 0.0, 0.0, 0.0, 0.0]).unwrap();
        let r = s.solve();
        assert!((r.force_norm - reports[k].force_norm).abs() <= 1e-12 * r.force_norm);
        assert!(max_abs_diff(s.forces().unwrap(), &forces[k]) < 1e-10);
        cold_total += r.iterations;
    }
    println!("Example 3 exact: {warm} active-set changes warm, {cold_total} cold");
    assert!(warm < cold_total);
}

#[test]
fn reset_warm_start_gives_the_cold_answer() {
    let mut s = report_solver(&Settings::default());
    s.set_wrench(&EX2).unwrap();
    let cold = s.solve();
    s.set_wrench(&EX1).unwrap();
    s.solve();
    s.set_wrench(&EX2).unwrap();
    s.reset_warm_start();
    let again = s.solve();
    assert_eq!(again.iterations, cold.iterations);
    assert_eq!(again.force_norm.to_bits(), cold.force_norm.to_bits());
}

/// Regression: on the report's planar grasp the out-of-plane null-space rows are exactly zero,
/// which once made a Givens update keep `|a|` instead of `a` and turned a warm start into a false
/// infeasibility certificate (found by the threads test). Every warm step must equal the cold one.
#[test]
fn warm_started_sequence_with_exact_zeros_matches_cold_solves() {
    let mut warm = report_solver(&Settings::default());
    for k in 0..700 {
        let a = 2.0 * std::f64::consts::PI * (k % 100) as f64 / 100.0;
        let w = [a.cos(), a.sin(), 0.3 * (k % 7) as f64 - 0.9, 0.0, 0.0, 0.0];
        warm.set_wrench(&w).unwrap();
        let r = warm.solve();
        assert_eq!(r.status, Status::Optimal, "step {k}: {r:?}");
        let mut cold = report_solver(&Settings::default());
        cold.set_wrench(&w).unwrap();
        let c = cold.solve();
        assert!((r.force_norm - c.force_norm).abs() <= 1e-12 * c.force_norm, "step {k}");
        assert!(max_abs_diff(warm.forces().unwrap(), cold.forces().unwrap()) < 1e-10);
    }
}

/// Regression (found by the fuzzer): dropping warm-start constraints whose multipliers turned
/// negative counts as iterations, and must stay within the limit too. With one iteration per
/// solve the active set grows by one constraint per (unfinished) solve; the third wrench makes
/// both wrong, and dropping both would take two.
#[test]
fn warm_start_drops_stay_within_the_iteration_limit() {
    let big = 1560729980.46875;
    let c = contact;
    let contacts = [
        c(
            [-0.32159423828125; 3],
            [-2.0, -1.99993896484375, big],
            [big; 3],
            1560729980.51875,
        ),
        c(
            [big, big, -1439270019.53125],
            [big; 3],
            [big, 1560974121.09375, big],
            1560729980.51875,
        ),
        c(
            [big, 1747192382.8125, -1.215087890625],
            [-1.9996337890625, 0.0777587890625, 0.070556640625],
            [0.070556640625, 0.072509765625, 0.070556640625],
            2.04993896484375,
        ),
        c(
            [-2.0, 1.90875244140625, 1.56072998046875],
            [big, 76354980.46875, 0.070556640625],
            [0.070556640625, 1.554931640625, -1970520019.53125],
            1.1125,
        ),
    ];
    let settings = Settings {
        friction_model: FrictionModel::ExactCone,
        max_iterations: 1,
        ..Settings::default()
    };
    let mut s = Solver::new(&contacts, &settings).unwrap();
    let wrenches = [
        [1.56072998046875, big, big, 1.56072998046875, big, big],
        [big, big, big, big, 70556640.625, big],
        [1.24993896484375, 0.064697265625, -1.976318359375, -2.0, -2.0, -2.0],
    ];
    for w in wrenches {
        s.set_wrench(&w).unwrap();
        let r = s.solve();
        assert!(r.iterations <= 1, "{r:?}");
        assert_eq!(r.status, Status::MaxIterations, "{r:?}");
    }
}

/// Regression (found by the fuzzer): after an infeasible solve whose active set held two nearly
/// parallel cone planes, the warm start's multipliers came out NaN and the next solve panicked.
/// A non-finite warm start now gives way to a cold one.
#[test]
fn a_singular_warm_start_falls_back_to_a_cold_start() {
    let c = contact;
    let z = [0.0; 3];
    let contacts = [
        c(
            [0.697998046875, 0.6903076171875, 0.5504150390625],
            [1e-308, -2.0, 1.5450439453125],
            z,
            2.2650146484375e99,
        ),
        c(
            [1.5347900390625, 1e-308, 1.53125],
            [1.5450439453125, -0.5255126953125, -0.5255126953125],
            [-1.98602294921875, -2.0, -2.0],
            1.9998779296875,
        ),
        c(
            [1.99993896484375, -1.9915771484375, -1986145019.53125],
            [-2.0, -2.0, -1.078125],
            z,
            1.12452392578125,
        ),
        c(
            [-1.07452392578125, -1.07452392578125, 1.08172607421875],
            [1.230712890625, -2.0, -2.0],
            z,
            2.05,
        ),
        c(
            [-2.0; 3],
            [1.9998779296875, -2.057296525813545e304, -5.894157720920748e-260],
            z,
            1986145019.58125,
        ),
        c([-2.0; 3], [-1.99725341796875, -2.0, -2.0], z, 1.128125),
        c(
            [1.074462890625, -1.07452392578125, -1.07452392578125],
            [-1.07452392578125; 3],
            z,
            1.12452392578125,
        ),
        c(
            [-1.07452392578125, -2.0, 1.5450439453125],
            [0.02960205078125, -1.47064208984375, 1.5450439453125],
            [-2.0, 1e-308, 1e-308],
            0.5755126953125,
        ),
    ];
    let settings = Settings {
        friction_model: FrictionModel::ExactCone,
        max_iterations: 1377,
        ..Settings::default()
    };
    let mut s = Solver::new(&contacts, &settings).unwrap();
    let w = [
        1e-308,
        0.58502197265625,
        0.58819580078125,
        0.58819580078125,
        0.58819580078125,
        0.58819580078125,
    ];
    s.set_wrench(&w).unwrap();
    assert!(matches!(s.solve().status, Status::Infeasible(_)));
    s.set_wrench(&[-1.07452392578125, -2.0, -2.0, -2.0, -2.0, 1.9998779296875])
        .unwrap();
    let r = s.solve();
    assert!(r.iterations <= settings.max_iterations, "{r:?}");
    // Forces are held exactly when the solve succeeded.
    assert_eq!(s.forces().is_ok(), r.status == Status::Optimal, "{r:?}");
}

/// Regression (found by the fuzzer): a warm start carried across a change of the problem's scale
/// (a 1e-308 wrench after one of size 1, solved at scale 2^1000) was multiplied by the scale
/// ratio, the exact cone's dual overflowed, and infinite forces passed the relative acceptance
/// test as `Optimal` (forces out of equilibrium after unscaling). Now the scale change starts
/// cold, an overflowing dual hands over to the cutting planes, and non-finite forces never pass.
#[test]
fn a_warm_start_across_a_change_of_scale_stays_in_equilibrium() {
    let c = |position, normal, friction| Contact {
        position,
        normal,
        tangent: [0.0; 3],
        friction,
    };
    let (a, b) = (-0.8392333984375, 0.8892333984375);
    let mut contacts = vec![
        c([-1.953125, -2.0, -2.0], [-2.0, a, a], b),
        c([a, 1.96966552734375, a], [a; 3], b),
        c([a; 3], [a; 3], b),
        c([a, a, -0.83892822265625], [a; 3], b),
        c([a; 3], [a, -0.1112060546875, 1e-308], 1.58125),
        c(
            [-0.3046875, -1.99951171875, 1.53125],
            [0.00567626953125, -2.0, 1.25201416015625],
            2.04993896484375,
        ),
        c(
            [0.96868896484375, -1.03472900390625, -2.0],
            [1.56072998046875, 1560729980.46875, 1560729980.46875],
            b,
        ),
    ];
    contacts[6].tangent = [1560729980.46875, 1560729980.46875, -839233398.4375];
    let settings = Settings {
        friction_model: FrictionModel::ExactCone,
        max_iterations: 1809,
        max_normal_force: 16.0809326171875,
        ..Settings::default()
    };
    let mut s = Solver::new(&contacts, &settings).unwrap();
    let tiny = 1e-308;
    for w in [[a; 6], [a, 1.5357666015625, tiny, tiny, tiny, tiny], [tiny; 6]] {
        s.set_wrench(&w).unwrap();
        let r = s.solve();
        assert_eq!(r.status, Status::Optimal, "{r:?}");
        assert!(r.force_norm.is_finite(), "{r:?}");
        // Equilibrium recomputed here from the returned forces.
        let (g, f) = (s.grasp_matrix(), s.forces().unwrap());
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let residual: Vec<f64> = (0..6)
            .map(|k| (0..f.len()).map(|j| g[k + 6 * j] * f[j]).sum::<f64>() + w[k])
            .collect();
        assert!(norm(&residual) <= 1e-9 * (norm(&w) + norm(g) * norm(f)), "{r:?}");
    }
}

/// The warm start's affine map (kept while the active set stays put) is rebuilt whenever
/// what it was built from changes: along Example 3's rotation, warm solves give the cold
/// solves' verdicts and forces before and after the normal-force limits change (a binding
/// minimum makes the limits' right-hand sides part of the map; a maximum below what the rotation
/// needs makes some steps infeasible), after the contacts move, and across a change of the
/// problem's scale (wrenches of 1e-200 and 3e-200, one after the other, with minima of 0.5e-200:
/// the scaled minima differ by a power of two between steps).
#[test]
fn warm_starts_follow_changes_of_limits_geometry_and_scale() {
    let settings = Settings::default();
    let mut warm = report_solver(&settings);
    let mut cold = report_solver(&settings);
    let moved: Vec<Contact> = report_contacts()
        .iter()
        .enumerate()
        .map(|(i, c)| Contact {
            position: [c.position[0], c.position[1], 0.2 * i as f64],
            ..*c
        })
        .collect();
    // The number of optimal steps, each checked against the cold solve.
    let compare = |warm: &mut Solver, cold: &mut Solver, size: f64, stage: &str| {
        let mut optimal = 0;
        for k in 0..100 {
            let a = 2.0 * std::f64::consts::PI * k as f64 / 100.0;
            // Alternating magnitudes: tiny wrenches change the problem's scale at every step.
            let size = if k % 2 == 0 { size } else { 3.0 * size };
            let w = [size * a.cos(), size * a.sin(), 0.0, 0.0, 0.0, 0.0];
            warm.set_wrench(&w).unwrap();
            cold.set_wrench(&w).unwrap();
            cold.reset_warm_start();
            let (rw, rc) = (warm.solve(), cold.solve());
            assert_eq!(
                std::mem::discriminant(&rw.status),
                std::mem::discriminant(&rc.status),
                "{stage} {k}: warm {rw:?} cold {rc:?}"
            );
            if rc.status == Status::Optimal {
                optimal += 1;
                let diff = max_abs_diff(warm.forces().unwrap(), cold.forces().unwrap());
                assert!(diff <= 1e-12 * rc.force_norm, "{stage} {k}: warm differs by {diff:e}");
            }
        }
        optimal
    };
    let unlimited = [f64::INFINITY; 3];
    // (stage, minima, maxima, new contacts, wrench size, least number of optimal steps)
    type Stage<'a> = (&'a str, [f64; 3], [f64; 3], Option<&'a [Contact]>, f64, u32);
    let stages: [Stage; 6] = [
        ("report grasp", [0.0; 3], unlimited, None, 1.0, 100),
        ("minimum normal forces", [0.5, 0.0, 0.5], unlimited, None, 1.0, 100),
        (
            "maximum normal force",
            [0.0; 3],
            [f64::INFINITY, 1.4, f64::INFINITY],
            None,
            1.0,
            40,
        ),
        ("moved contacts", [0.5, 0.0, 0.5], unlimited, Some(&moved), 1.0, 100),
        ("tiny wrenches", [0.5e-200, 0.0, 0.5e-200], unlimited, None, 1e-200, 100),
        ("back to unit wrenches", [0.0; 3], unlimited, None, 1.0, 100),
    ];
    for (stage, min, max, contacts, size, least) in stages {
        for s in [&mut warm, &mut cold] {
            s.set_normal_force_limits(&min, &max).unwrap();
            if let Some(c) = contacts {
                s.set_contacts(c).unwrap();
            }
        }
        let optimal = compare(&mut warm, &mut cold, size, stage);
        assert!(optimal >= least, "{stage}: {optimal} optimal steps");
    }
}

/// A solver that solves a sequence of wrenches (some infeasible) gives, on each, the verdict
/// the wrench was built with (feasible or too heavy) and the verdict and forces of a fresh
/// solver and of one reset with `reset_warm_start`; and so again after `set_contacts` moved the
/// contacts.
fn warm_and_cold_starts_agree(mut gr: Grasp) -> Result<(), TestCaseError> {
    let wrenches: Vec<([f64; 6], bool)> = (0..10)
        .map(|_| {
            if gr.rng.chance(0.2) {
                (gr.too_heavy_wrench(), false)
            } else {
                (gr.feasible_wrench().0, true)
            }
        })
        .collect();
    let moved = gr.moved();
    let mut warm = gr.solver(&gr.settings);
    let mut reset = gr.solver(&gr.settings);
    for (stage, contacts) in [gr.contacts.clone(), moved].iter().enumerate() {
        if stage == 1 {
            warm.set_contacts(contacts).unwrap();
            reset.set_contacts(contacts).unwrap();
        }
        for (k, (w, feasible)) in wrenches.iter().enumerate() {
            let rw = solve(&mut warm, w);
            reset.reset_warm_start();
            let rr = solve(&mut reset, w);
            let mut fresh = Solver::new(contacts, &gr.settings).unwrap();
            let rf = solve(&mut fresh, w);
            prop_assert!(
                matches!(rf.status, Status::Optimal | Status::Infeasible(_)),
                "stage {} wrench {}: {:?}",
                stage,
                k,
                rf
            );
            // The moved contacts (1e-3 of the size) keep the too-heavy wrenches infeasible, but
            // may take the interior forces of a feasible one outside the model.
            if stage == 0 || !feasible {
                prop_assert_eq!(
                    rf.status == Status::Optimal,
                    *feasible,
                    "stage {} wrench {}: {:?}",
                    stage,
                    k,
                    rf
                );
            }
            for (name, r) in [("warm", &rw), ("reset", &rr)] {
                prop_assert_eq!(
                    std::mem::discriminant(&r.status),
                    std::mem::discriminant(&rf.status),
                    "stage {} wrench {}: {} {:?} vs fresh {:?}",
                    stage,
                    k,
                    name,
                    r,
                    rf
                );
            }
            if rf.status == Status::Optimal {
                let ff = fresh.forces().unwrap();
                for (name, s) in [("warm", &warm), ("reset", &reset)] {
                    let diff = rel_diff(s.forces().unwrap(), ff);
                    prop_assert!(
                        diff <= 1e-9,
                        "stage {} wrench {}: {} differs by {:e}",
                        stage,
                        k,
                        name,
                        diff
                    );
                }
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    /// Pyramids, 3..8 contacts, 4..16 faces, normal-force limits.
    #[test]
    fn warm_and_cold_starts_agree_on_the_pyramids(
        n in 3usize..=8, m in 4u32..=16, seed in any::<u64>(), inner in any::<bool>()
    ) {
        warm_and_cold_starts_agree(grasp(n, m, seed, pyramid(inner), true, false))?;
    }

    /// The exact cone, 2..8 contacts, normal-force limits.
    #[test]
    fn warm_and_cold_starts_agree_on_the_exact_cone(n in 2usize..=8, seed in any::<u64>()) {
        warm_and_cold_starts_agree(grasp(n, 12, seed, FrictionModel::ExactCone, true, false))?;
    }
}

/// A grasp moved rigidly with its wrench (turned and shifted, the contact frames with it, after
/// a detour through another grasp that is never solved) has the same forces in the contacts'
/// frames: the dual Newton methods (the exact cone, and the pyramids from 5 contacts
/// on) carry their start over to the moved grasp's rows and end without a Newton step, at the
/// forces of a cold solve.
#[test]
fn a_rigidly_moved_grasp_starts_at_its_optimum() {
    let mut rng = SplitMix::new(0x6d6f_7665);
    let (axis, angle, shift) = (rng.unit3(), 0.7, [0.3, -0.2, 0.5]);
    let turn = |v: &[f64; 3]| rotate(&axis, angle, v);
    let moved = |c: &Contact| Contact {
        position: std::array::from_fn(|k| turn(&c.position)[k] + shift[k]),
        normal: turn(&c.normal),
        tangent: turn(&c.tangent),
        ..*c
    };
    let mut checked = 0;
    for (model, n) in [
        (FrictionModel::ExactCone, 4),
        (FrictionModel::ExactCone, 10),
        (FrictionModel::OuterPyramid, 10),
    ] {
        while checked < 8 {
            let object = Object::random(&mut rng);
            // Explicit tangents: an automatic one follows the object's axes, not the motion.
            let contacts: Vec<Contact> = random_contacts(&mut rng, &object, n, (0.5, 1.0))
                .into_iter()
                .map(|c| Contact {
                    tangent: graspforce::contact_frame(&c.normal, &c.tangent).unwrap()[1],
                    ..c
                })
                .collect();
            let settings = Settings {
                friction_model: model,
                ..Settings::default()
            };
            let w: [f64; 6] = std::array::from_fn(|_| rng.range(-0.3, 0.3) * object.scale);
            let Ok(mut s) = Solver::new(&contacts, &settings) else {
                continue;
            };
            s.set_wrench(&w).unwrap();
            if s.solve().status != Status::Optimal {
                continue;
            }
            let before = s.forces().unwrap().to_vec();
            // The wrench about the moved origin: force and moment turned, moment shifted.
            let force = turn(&[w[0], w[1], w[2]]);
            let moment = turn(&[w[3], w[4], w[5]]);
            let carried = cross3(&shift, &force);
            let w2 = [
                force[0],
                force[1],
                force[2],
                moment[0] + carried[0],
                moment[1] + carried[1],
                moment[2] + carried[2],
            ];
            let contacts2: Vec<Contact> = contacts.iter().map(moved).collect();
            // A detour first, never solved: the start still comes from the solved grasp.
            let detour: Vec<Contact> = contacts2.iter().map(moved).collect();
            s.set_contacts(&detour).unwrap();
            s.set_contacts(&contacts2).unwrap();
            s.set_wrench(&w2).unwrap();
            let r = s.solve();
            assert_eq!((r.status, r.iterations), (Status::Optimal, 0), "{model:?} n = {n}");
            let diff = max_abs_diff(s.forces().unwrap(), &before);
            assert!(diff <= 1e-9 * r.force_norm, "{model:?} n = {n}: {diff:e}");
            let mut cold = Solver::new(&contacts2, &settings).unwrap();
            cold.set_wrench(&w2).unwrap();
            cold.solve();
            let diff = max_abs_diff(s.forces().unwrap(), cold.forces().unwrap());
            assert!(
                diff <= 1e-9 * r.force_norm,
                "{model:?} n = {n}: {diff:e} from the cold solve"
            );
            checked += 1;
        }
        checked = 0;
    }
}

/// `v` turned by `angle` about the unit `axis` (Rodrigues).
fn rotate(axis: &[f64; 3], angle: f64, v: &[f64; 3]) -> [f64; 3] {
    let (s, c) = angle.sin_cos();
    let k = cross3(axis, v);
    let along = dot(axis, v) * (1.0 - c);
    std::array::from_fn(|i| v[i] * c + k[i] * s + axis[i] * along)
}

fn cross3(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
