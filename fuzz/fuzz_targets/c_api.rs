#![no_main]
//! The C ABI: hostile pointers, lengths and integers, then the same success checks.

use fuzz_input::{Bytes, check};
use graspforce::ffi::*;
use libfuzzer_sys::fuzz_target;
use std::ptr::{null, null_mut};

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
    let contacts: Vec<GfContact> = (0..n.max(1))
        .map(|_| {
            let c = b.contact();
            GfContact { position: c.position, normal: c.normal, tangent: c.tangent, friction: c.friction }
        })
        .collect();
    let mut h = null_mut();
    // SAFETY: `contacts` holds at least `n` values (the one extra contact of n = 0 is never read).
    let status = unsafe { gf_solver_create(contacts.as_ptr(), n, &options, &mut h) };
    if status != GfStatus::GfOk {
        assert!(h.is_null());
        return;
    }
    let mut forces = vec![0.0; 3 * n];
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
        let len = if which == 254 { 3 * n - 1 } else { 3 * n };
        let read = unsafe { gf_solver_forces(h, forces.as_mut_ptr(), len) };
        match solved {
            GfStatus::GfOk => assert!(read == GfStatus::GfOk || (len < 3 * n && read == GfStatus::GfBufferTooSmall)),
            GfStatus::GfMaxIterations | GfStatus::GfDiverged => {
                assert!(read == solved || read == GfStatus::GfBufferTooSmall)
            }
            _ => assert_eq!(read, GfStatus::GfNotSolved),
        }
        if solved == GfStatus::GfOk && read == GfStatus::GfOk {
            let mu: Vec<f64> = contacts.iter().map(|c| c.friction).collect();
            // The same independent checks, on the Rust view of the handle.
            // SAFETY: a live handle created above.
            let solver = unsafe { graspforce::ffi::solver_of(h) };
            check(solver, &w, &mu, solver.report());
        }
    }
    // SAFETY: the live handle created above, destroyed once.
    unsafe { gf_solver_destroy(h) };
});
