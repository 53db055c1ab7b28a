#![no_main]
//! The C ABI: hostile pointers, lengths and integers, then the same success checks; then the
//! batch functions against their one-at-a-time equivalents. Solvers are created all hard
//! (`gf_solver_create`, then also batched), with fuzzed models (`gf_solver_create_with_models`:
//! unknown kinds, hostile torsions, NULL models) or from a fuzzed raw grasp matrix with models
//! (`gf_solver_create_from_grasp_matrix_with_models`).

use fuzz_input::{Bytes, check, torsion_accepted};
use graspforce::ContactModel;
use graspforce::ffi::*;
use libfuzzer_sys::fuzz_target;
use std::ptr::{null, null_mut};

const HARD: u32 = GfContactKind::GfContactHard as u32;
const SOFT: u32 = GfContactKind::GfContactSoft as u32;
const FRICTIONLESS: u32 = GfContactKind::GfContactFrictionless as u32;

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let n = usize::from(b.byte() % 9);
    let settings = b.settings();
    let mut options = gf_options_default();
    options.friction_model = u32::from(b.byte() % 4);
    options.method = u32::from(b.byte() % 3);
    options.pyramid_faces = settings.pyramid_faces;
    options.max_iterations = settings.max_iterations;
    options.step_size = settings.step_size;
    options.min_normal_force = settings.min_normal_force;
    options.max_normal_force = settings.max_normal_force;
    // The models before the contacts, so that short inputs reach them.
    let creator = b.byte() % 3;
    let models: Vec<GfContactModel> = (0..n.max(1))
        .map(|_| {
            if creator == 0 {
                GfContactModel {
                    kind: HARD,
                    torsion: 0.0,
                }
            } else {
                model(&mut b)
            }
        })
        .collect();
    let contacts: Vec<GfContact> = (0..n.max(1))
        .map(|_| {
            let c = b.contact();
            GfContact {
                position: c.position,
                normal: c.normal,
                tangent: c.tangent,
                friction: c.friction,
            }
        })
        .collect();
    let null_models = creator != 0 && b.byte() == 255;
    let models_ptr = if null_models { null() } else { models.as_ptr() };
    // Enough values for 4 columns per contact, whatever the models' kinds say.
    let matrix: Vec<f64> = (0..24 * n.max(1)).map(|_| b.f64()).collect();
    let mu: Vec<f64> = contacts.iter().map(|c| c.friction).collect();
    let mut h = null_mut();
    // SAFETY: `contacts`, `models` and `mu` hold at least `n` values (the one extra of n = 0 is
    // never read), `matrix` 24 n >= 6 num_forces; `models_ptr` is NULL or `models`.
    let status = unsafe {
        match creator {
            0 => gf_solver_create(contacts.as_ptr(), n, &options, &mut h),
            1 => gf_solver_create_with_models(contacts.as_ptr(), models_ptr, n, &options, &mut h),
            _ => gf_solver_create_from_grasp_matrix_with_models(
                matrix.as_ptr(),
                mu.as_ptr(),
                models_ptr,
                n,
                &options,
                &mut h,
            ),
        }
    };
    let bad_model = models[..n].iter().any(|m| match m.kind {
        HARD | FRICTIONLESS => false,
        SOFT => !torsion_accepted(m.torsion),
        _ => true,
    });
    if null_models && n > 0 {
        assert_eq!(status, GfStatus::GfNullPointer);
    } else if bad_model {
        assert_eq!(status, GfStatus::GfInvalidArgument, "{:?}", &models[..n]);
    }
    if status != GfStatus::GfOk {
        assert!(h.is_null());
        return;
    }
    let rust_models: Vec<ContactModel> = models[..n]
        .iter()
        .map(|m| match m.kind {
            HARD => ContactModel::Hard,
            SOFT => ContactModel::Soft { torsion: m.torsion },
            _ => ContactModel::Frictionless,
        })
        .collect();
    let nf: usize = rust_models.iter().map(ContactModel::components).sum();
    let mut reported = 0;
    // SAFETY: the live handle created above, a writable output.
    assert_eq!(unsafe { gf_solver_num_forces(h, &mut reported) }, GfStatus::GfOk);
    assert_eq!(reported, nf);
    let mut forces = vec![0.0; nf];
    for _ in 0..3 {
        let w = b.wrench();
        let which = b.byte();
        let wp = if which == 255 { null() } else { w.as_ptr() };
        // SAFETY (the three calls): `h` is the live handle created above; `wp` is NULL or 6
        // values; `forces` holds 3 n >= `len` values.
        if unsafe { gf_solver_set_wrench(h, wp) } != GfStatus::GfOk {
            continue;
        }
        let mut report = std::mem::MaybeUninit::<GfReport>::zeroed();
        let solved = unsafe { gf_solver_solve(h, report.as_mut_ptr()) };
        // SAFETY: written by the solve that ran (zeroed otherwise, a valid GfReport either way).
        let report = unsafe { report.assume_init() };
        assert_eq!(report.status, solved as u32);
        let len = if which == 254 { nf - 1 } else { nf };
        let read = unsafe { gf_solver_forces(h, forces.as_mut_ptr(), len) };
        // The documented check order: a short buffer is refused before the handle's state.
        match solved {
            // Lengths are checked before the state (docs/abi.md, check order): a short buffer is
            // GF_BUFFER_TOO_SMALL whether or not forces are held.
            _ if len < nf => assert_eq!(read, GfStatus::GfBufferTooSmall),
            GfStatus::GfOk => assert_eq!(read, GfStatus::GfOk),
            GfStatus::GfMaxIterations | GfStatus::GfDiverged => assert_eq!(read, solved),
            _ => assert_eq!(read, GfStatus::GfNotSolved),
        }
        if solved == GfStatus::GfOk && read == GfStatus::GfOk {
            // The same independent checks, on the Rust view of the handle.
            // SAFETY: a live handle created above.
            // A copy: the check may build the copy's null-space basis, the handle stays as it is.
            let mut solver = unsafe { graspforce::ffi::solver_of(h) }.clone();
            let report = *solver.report();
            check(&mut solver, &w, &mu[..n], &rust_models, report);
        }
    }
    // SAFETY: the live handle created above, destroyed once.
    unsafe { gf_solver_destroy(h) };
    if creator == 0 {
        batch_calls(&mut b, &contacts[..n], &options);
    }
});

/// A C contact model: a kind (now and then unknown) and a torsion (now and then hostile).
fn model(b: &mut Bytes) -> GfContactModel {
    GfContactModel {
        kind: b.model_kind(),
        torsion: b.torsion(),
    }
}

thread_local! {
    /// One batch of two threads for every run (a pool per run would be thread churn); it lives
    /// as long as the fuzzing thread.
    static BATCH: *mut GfBatch = {
        let mut batch = null_mut();
        // SAFETY: default options, a writable output.
        assert_eq!(unsafe { gf_batch_create(2, null(), &mut batch) }, GfStatus::GfOk);
        batch
    };
}

/// What a caller keeps of one solve: the held forces, NaN when none are held, and the report.
fn one_solve(h: *mut GfSolver, w: &[f64; 6], forces: &mut [f64]) -> GfReport {
    let mut report = GfReport::default();
    // SAFETY: a live handle; 6 wrench values; `forces` is the handle's force count.
    unsafe {
        assert_eq!(gf_solver_set_wrench(h, w.as_ptr()), GfStatus::GfOk);
        gf_solver_solve(h, &mut report);
        let read = gf_solver_forces(h, forces.as_mut_ptr(), forces.len());
        if !matches!(read, GfStatus::GfOk | GfStatus::GfMaxIterations | GfStatus::GfDiverged) {
            forces.fill(f64::NAN);
        }
    }
    report
}

fn bits(f: &[f64]) -> Vec<u64> {
    f.iter().map(|x| x.to_bits()).collect()
}

/// The batch functions on the run's contacts: a sequence of fuzzed wrenches against the loop of
/// single solves with its reset rule, and the contacts cut into grasps by fuzzed offsets (now
/// and then invalid ones) against a new handle per grasp, bit for bit; the batch uses the
/// default options (its handle is shared by the runs).
fn batch_calls(b: &mut Bytes, contacts: &[GfContact], options: &GfOptions) {
    let n = contacts.len();
    let wrenches: Vec<[f64; 6]> = (0..1 + b.byte() % 4).map(|_| b.wrench()).collect();
    let (mut seq, mut one) = (null_mut(), null_mut());
    // SAFETY: `contacts` holds n values (n >= 1: the handle above was created from them).
    unsafe {
        assert_eq!(
            gf_solver_create(contacts.as_ptr(), n, options, &mut seq),
            GfStatus::GfOk
        );
        assert_eq!(
            gf_solver_create(contacts.as_ptr(), n, options, &mut one),
            GfStatus::GfOk
        );
    }
    let nf = 3 * n;
    let mut forces = vec![7.0; nf * wrenches.len()];
    let mut reports = vec![GfReport::default(); wrenches.len()];
    // SAFETY: live handle; buffers of the lengths passed.
    let status = unsafe {
        gf_solver_solve_sequence(
            seq,
            wrenches.as_ptr().cast(),
            wrenches.len(),
            forces.as_mut_ptr(),
            forces.len(),
            reports.as_mut_ptr(),
            reports.len(),
        )
    };
    if status == GfStatus::GfOk {
        let mut expected = vec![0.0; nf];
        for (k, w) in wrenches.iter().enumerate() {
            let r = one_solve(one, w, &mut expected);
            if r.status != GfStatus::GfOk as u32 {
                // SAFETY: the live handle.
                unsafe { gf_solver_reset_warm_start(one) };
            }
            assert_eq!(format!("{r:?}"), format!("{:?}", reports[k]), "wrench {k}");
            assert_eq!(bits(&expected), bits(&forces[k * nf..(k + 1) * nf]), "wrench {k}");
        }
    } else {
        assert_eq!(
            status,
            GfStatus::GfInvalidArgument,
            "only a wrench's values can be refused"
        );
        assert!(forces.iter().all(|&x| x == 7.0), "nothing written");
    }
    // SAFETY: live handles, destroyed once.
    unsafe {
        gf_solver_destroy(seq);
        gf_solver_destroy(one);
    }

    let mut offsets = vec![0];
    while offsets[offsets.len() - 1] < n {
        let last = offsets[offsets.len() - 1];
        offsets.push((last + 1 + usize::from(b.byte() % 3)).min(n));
    }
    let hostile = b.byte();
    if hostile == 253 {
        offsets[1] = 0; // an empty grasp
    }
    let grasps = offsets.len() - 1;
    let wrenches: Vec<[f64; 6]> = (0..grasps).map(|_| b.wrench()).collect();
    let (mut f, mut r, mut st) = (vec![7.0; nf], vec![GfReport::default(); grasps], vec![99u32; grasps]);
    let status = BATCH.with(|&batch| {
        // SAFETY: the thread's live batch; buffers of the lengths passed.
        unsafe {
            gf_batch_solve(
                batch,
                contacts.as_ptr(),
                n,
                offsets.as_ptr(),
                grasps,
                wrenches.as_ptr().cast(),
                f.as_mut_ptr(),
                f.len(),
                r.as_mut_ptr(),
                r.len(),
                st.as_mut_ptr(),
                st.len(),
            )
        }
    });
    if hostile == 253 {
        assert_eq!(status, GfStatus::GfInvalidArgument);
        assert!(
            f.iter().all(|&x| x == 7.0) && st.iter().all(|&s| s == 99),
            "nothing written"
        );
        return;
    }
    assert_eq!(status, GfStatus::GfOk);
    for g in 0..grasps {
        let (a, z) = (offsets[g], offsets[g + 1]);
        let mut h = null_mut();
        let mut expected = vec![0.0; 3 * (z - a)];
        // SAFETY: `z - a` contacts from `a`; NULL options (the batch's defaults).
        let created = unsafe { gf_solver_create(contacts[a..].as_ptr(), z - a, null(), &mut h) };
        let report = if created == GfStatus::GfOk {
            // SAFETY: a valid pointer to 6 values, the live handle.
            if unsafe { gf_solver_set_wrench(h, wrenches[g].as_ptr()) } == GfStatus::GfOk {
                one_solve(h, &wrenches[g], &mut expected)
            } else {
                expected.fill(f64::NAN);
                GfReport::default()
            }
        } else {
            expected.fill(f64::NAN);
            GfReport::default()
        };
        // SAFETY: NULL or the live handle, destroyed once.
        unsafe { gf_solver_destroy(h) };
        assert_eq!(format!("{report:?}"), format!("{:?}", r[g]), "grasp {g}");
        assert_eq!(bits(&expected), bits(&f[3 * a..3 * z]), "grasp {g}");
        assert!(st[g] == report.status || (report.status == GfStatus::GfNotSolved as u32 && st[g] == 3));
    }
    batch_models_calls(b, contacts, &offsets, &wrenches, (&f[..], &r[..], &st[..]));
}

/// `gf_batch_solve_with_models` on the grasps `gf_batch_solve` just solved: with every contact
/// hard it must give that call's outputs bit for bit; with fuzzed models (now and then an
/// unknown kind, which fails the call with nothing written, or a torsion the library refuses,
/// which fails its grasp) the forces fill `gf_batch_force_offsets`' layout and every optimal
/// grasp's forces are finite.
fn batch_models_calls(
    b: &mut Bytes,
    contacts: &[GfContact],
    offsets: &[usize],
    wrenches: &[[f64; 6]],
    hard: (&[f64], &[GfReport], &[u32]),
) {
    let (n, grasps) = (contacts.len(), wrenches.len());
    let solve = |models: &[GfContactModel], len: usize| {
        let (mut f, mut r, mut st) = (vec![7.0; len], vec![GfReport::default(); grasps], vec![99u32; grasps]);
        let status = BATCH.with(|&batch| {
            // SAFETY: the thread's live batch; `models` holds n values; buffers of the lengths passed.
            unsafe {
                gf_batch_solve_with_models(
                    batch,
                    contacts.as_ptr(),
                    models.as_ptr(),
                    n,
                    offsets.as_ptr(),
                    grasps,
                    wrenches.as_ptr().cast(),
                    f.as_mut_ptr(),
                    f.len(),
                    r.as_mut_ptr(),
                    r.len(),
                    st.as_mut_ptr(),
                    st.len(),
                )
            }
        });
        (status, f, r, st)
    };
    let all_hard = vec![
        GfContactModel {
            kind: 0,
            torsion: f64::NAN
        };
        n
    ];
    let (status, f, r, st) = solve(&all_hard, 3 * n);
    assert_eq!(status, GfStatus::GfOk);
    assert_eq!(bits(&f), bits(hard.0));
    assert_eq!(format!("{r:?}"), format!("{:?}", hard.1));
    assert_eq!(st, hard.2);

    let models: Vec<GfContactModel> = (0..n)
        .map(|_| GfContactModel {
            kind: match b.byte() {
                255 => 3,
                k => u32::from(k % 3),
            },
            torsion: b.f64().abs() * 0.05,
        })
        .collect();
    let mut starts = vec![0usize; grasps + 1];
    // SAFETY: n models, grasps + 1 offsets and outputs.
    let counted = unsafe {
        gf_batch_force_offsets(
            models.as_ptr(),
            n,
            offsets.as_ptr(),
            grasps,
            starts.as_mut_ptr(),
            starts.len(),
        )
    };
    let unknown = models.iter().any(|m| m.kind > 2);
    let len = if unknown { 4 * n } else { starts[grasps] };
    let (status, f, r, st) = solve(&models, len);
    if unknown {
        assert_eq!(
            (counted, status),
            (GfStatus::GfInvalidArgument, GfStatus::GfInvalidArgument)
        );
        assert!(
            f.iter().all(|&x| x == 7.0) && st.iter().all(|&s| s == 99),
            "nothing written"
        );
        return;
    }
    assert_eq!((counted, status), (GfStatus::GfOk, GfStatus::GfOk));
    let components: usize = models.iter().map(|m| [3, 4, 1][m.kind as usize]).sum();
    assert_eq!(starts[grasps], components);
    for g in 0..grasps {
        let block = &f[starts[g]..starts[g + 1]];
        // A refused grasp's report is the no-solve one.
        assert!(r[g].status == st[g] || (st[g] == 3 && r[g].status == GfStatus::GfNotSolved as u32));
        if st[g] == GfStatus::GfOk as u32 {
            assert!(block.iter().all(|x| x.is_finite()), "grasp {g}: optimal forces finite");
        } else if st[g] == GfStatus::GfInvalidArgument as u32 || st[g] == GfStatus::GfInfeasible as u32 {
            assert!(block.iter().all(|x| x.is_nan()), "grasp {g}: no forces held");
        }
    }
}
