//! Exported functions. Conventions (README "API conventions"): the handle comes first, output
//! parameters last and written only on success, every buffer is followed by its length in
//! values, every failure returns a status and sets the message of the handle (or of the calling
//! thread when there is no handle: creation, NULL handle).

use super::types::*;
use super::{NullArgument, fail, thread_message};
use crate::domain::check_contact_count;
use crate::error::{Error, invalid};
use crate::geometry::contact::Contact;
use crate::settings::Settings;
use crate::solver::{Solver, check_len};
use std::ffi::c_char;
use std::ptr::null;

/// The default options: outer pyramid, 12 faces, exact method, automatic step, tolerance 1e-4,
/// 100000 iterations, normal force in `[0, INFINITY)`.
#[unsafe(no_mangle)]
pub extern "C" fn gf_options_default() -> GfOptions {
    GfOptions::from_settings(&Settings::default())
}

fn settings_from(options: *const GfOptions) -> Result<Settings, Error> {
    // SAFETY: NULL or a valid GfOptions, as documented.
    match unsafe { options.as_ref() } {
        None => Ok(Settings::default()),
        Some(o) => o.to_settings(),
    }
}

fn publish(solver: Solver, out_solver: *mut *mut GfSolver) -> GfStatus {
    // SAFETY: out_solver was checked non-NULL by the caller of this function.
    unsafe { *out_solver = Box::into_raw(Box::new(GfSolver::new(solver))) };
    GfStatus::GfOk
}

/// Creates a solver for `num_contacts` (1..256) contacts given by their geometry.
///
/// `options` may be NULL (defaults). On success `*out_solver` receives a new handle, owned by the
/// caller and released with `gf_solver_destroy`; on failure it is left untouched and
/// `gf_solver_last_error(NULL)` tells why. The wrench starts at zero.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_create(
    contacts: *const GfContact,
    num_contacts: usize,
    options: *const GfOptions,
    out_solver: *mut *mut GfSolver,
) -> GfStatus {
    ffi_guard!(null(), {
        if out_solver.is_null() {
            return fail(None, &NullArgument("out_solver"));
        }
        if contacts.is_null() {
            return fail(None, &NullArgument("contacts"));
        }
        let settings = try_core!(None, settings_from(options));
        try_core!(None, check_contact_count(num_contacts));
        let cs = try_slice!(None, contacts, num_contacts, "contacts");
        let solver = try_core!(
            None,
            Solver::with_contacts(num_contacts, |i| Contact::from(&cs[i]), &settings)
        );
        publish(solver, out_solver)
    })
}

/// Creates a solver from a raw grasp matrix: `grasp_matrix` holds `6 x 3 num_contacts` values,
/// column-major (column `3i + k` is contact `i`'s component `k` = normal, t1, t2), `friction`
/// holds `num_contacts` coefficients. Ownership and failure as for `gf_solver_create`.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_create_from_grasp_matrix(
    grasp_matrix: *const f64,
    num_contacts: usize,
    friction: *const f64,
    options: *const GfOptions,
    out_solver: *mut *mut GfSolver,
) -> GfStatus {
    ffi_guard!(null(), {
        if out_solver.is_null() {
            return fail(None, &NullArgument("out_solver"));
        }
        if grasp_matrix.is_null() || friction.is_null() {
            let which = if grasp_matrix.is_null() {
                "grasp_matrix"
            } else {
                "friction"
            };
            return fail(None, &NullArgument(which));
        }
        let settings = try_core!(None, settings_from(options));
        try_core!(None, check_contact_count(num_contacts));
        let g = try_slice!(None, grasp_matrix, 18 * num_contacts, "grasp_matrix");
        let mu = try_slice!(None, friction, num_contacts, "friction");
        let solver = try_core!(None, Solver::from_grasp_matrix(g, mu, &settings));
        publish(solver, out_solver)
    })
}

/// Replaces the contact geometry; `num_contacts` must equal the solver's. Allocates nothing.
/// Keeps the warm start (active-set labels, multipliers); drops the held solution. On failure
/// the solver is unchanged.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_set_contacts(
    solver: *mut GfSolver,
    contacts: *const GfContact,
    num_contacts: usize,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        if contacts.is_null() {
            return fail(Some(&*h), &NullArgument("contacts"));
        }
        try_core!(Some(&*h), check_len_eq(num_contacts, h.solver.num_contacts()));
        let cs = try_slice!(Some(&*h), contacts, num_contacts, "contacts");
        try_core!(
            Some(&*h),
            h.solver.update_contacts(num_contacts, |i| Contact::from(&cs[i]))
        );
        GfStatus::GfOk
    })
}

fn check_len_eq(given: usize, expected: usize) -> Result<(), Error> {
    if given == expected {
        Ok(())
    } else {
        invalid(format!("num_contacts = {given}, the solver was created for {expected}"))
    }
}

/// Replaces the grasp matrix (`6 x 3 num_contacts`, column-major) and the friction coefficients;
/// `num_contacts` must equal the solver's. Same rules as `gf_solver_set_contacts`.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_set_grasp_matrix(
    solver: *mut GfSolver,
    grasp_matrix: *const f64,
    num_contacts: usize,
    friction: *const f64,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        try_core!(Some(&*h), check_len_eq(num_contacts, h.solver.num_contacts()));
        let g = try_slice!(Some(&*h), grasp_matrix, 18 * num_contacts, "grasp_matrix");
        let mu = try_slice!(Some(&*h), friction, num_contacts, "friction");
        try_core!(Some(&*h), h.solver.set_grasp_matrix(g, mu));
        GfStatus::GfOk
    })
}

/// Per-contact normal-force limits `min[i] <= fn_i <= max[i]` (`max[i]` may be `INFINITY`),
/// replacing the options' uniform limits; `num_contacts` must equal the solver's.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_set_normal_force_limits(
    solver: *mut GfSolver,
    min: *const f64,
    max: *const f64,
    num_contacts: usize,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        try_core!(Some(&*h), check_len_eq(num_contacts, h.solver.num_contacts()));
        let lo = try_slice!(Some(&*h), min, num_contacts, "min");
        let hi = try_slice!(Some(&*h), max, num_contacts, "max");
        try_core!(Some(&*h), h.solver.set_normal_force_limits(lo, hi));
        GfStatus::GfOk
    })
}

/// Sets the external wrench `w = [fx fy fz tx ty tz]` (6 values) to balance: `G f = -w`.
/// Allocates nothing; drops the held solution; on failure the solver is unchanged.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_set_wrench(solver: *mut GfSolver, wrench: *const f64) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        let w = try_slice!(Some(&*h), wrench, 6, "wrench");
        let w: [f64; 6] = std::array::from_fn(|k| w[k]);
        try_core!(Some(&*h), h.solver.set_wrench(&w));
        GfStatus::GfOk
    })
}

/// Solves for the current wrench, warm-started from this handle's previous solve. Allocates
/// nothing. Returns the solve's status; `out_report` (may be NULL) receives the report of every
/// solve that ran, whatever its status.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_solve(solver: *mut GfSolver, out_report: *mut GfReport) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        let report = h.solver.solve();
        // SAFETY: NULL or a writable GfReport, as documented.
        if let Some(out) = unsafe { out_report.as_mut() } {
            *out = GfReport::from(&report);
        }
        match report.status.result() {
            Ok(()) => GfStatus::GfOk,
            Err(e) => fail(Some(&*h), &e),
        }
    })
}

/// Copies the report of the last solve into `out_report` (all zero with status `GF_NOT_SOLVED`
/// before any solve).
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_report(solver: *const GfSolver, out_report: *mut GfReport) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver, as_ref);
        // SAFETY: NULL or a writable GfReport, as documented.
        match unsafe { out_report.as_mut() } {
            Some(out) => *out = GfReport::from(h.solver.report()),
            None => return fail(Some(h), &NullArgument("out_report")),
        }
        GfStatus::GfOk
    })
}

/// Forgets the warm start: the next solve starts from `lambda = 0` (`f = f_p`), as the report does.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_reset_warm_start(solver: *mut GfSolver) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        h.solver.reset_warm_start();
        GfStatus::GfOk
    })
}

/// Writes the held forces into `out` with their status; the shared rule of the force readers.
fn write_held(h: &GfSolver, out: *mut f64, len: usize, object_frame: bool) -> GfStatus {
    let (f, status) = match h.solver.last_iterate() {
        Ok(held) => held,
        Err(e) => return fail(Some(h), &e),
    };
    if out.is_null() {
        return fail(Some(h), &NullArgument("out_forces"));
    }
    try_core!(Some(h), check_len(len, f.len()));
    // SAFETY: non-NULL and, as documented, writable for `len >= f.len()` values.
    let out = unsafe { std::slice::from_raw_parts_mut(out, f.len()) };
    if object_frame {
        try_core!(Some(h), h.solver.object_forces(out));
    } else {
        out.copy_from_slice(f);
    }
    match status.result() {
        Ok(()) => GfStatus::GfOk,
        Err(e) => fail(Some(h), &e),
    }
}

/// Reads the forces in local contact frames, `[fn, ft1, ft2]` per contact: `3 num_contacts`
/// values into `out_forces` (`len` = its capacity in values). Returns `GF_OK` only after a solve
/// that returned `GF_OK`. After `GF_MAX_ITERATIONS` or `GF_DIVERGED` writes the last iterate and
/// returns that status. Otherwise (no solve, inputs changed since, other failure) writes nothing
/// and returns `GF_NOT_SOLVED`. Allocates nothing.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_forces(solver: *const GfSolver, out_forces: *mut f64, len: usize) -> GfStatus {
    ffi_guard!(solver, write_held(try_handle!(solver, as_ref), out_forces, len, false))
}

/// Reads the forces in the object frame (3 values per contact: the force each contact applies to
/// the object). Same rules as `gf_solver_forces`.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_object_forces(solver: *const GfSolver, out_forces: *mut f64, len: usize) -> GfStatus {
    ffi_guard!(solver, write_held(try_handle!(solver, as_ref), out_forces, len, true))
}

/// Reads the grasp matrix: `6 x 3 num_contacts` values, column-major, into `out` (`len` = its
/// capacity in values).
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_grasp_matrix(solver: *const GfSolver, out: *mut f64, len: usize) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver, as_ref);
        let g = h.solver.grasp_matrix();
        if out.is_null() {
            return fail(Some(h), &NullArgument("out"));
        }
        try_core!(Some(h), check_len(len, g.len()));
        // SAFETY: non-NULL and writable for `len >= g.len()` values, as documented.
        unsafe { std::slice::from_raw_parts_mut(out, g.len()) }.copy_from_slice(g);
        GfStatus::GfOk
    })
}

/// Checks forces computed elsewhere (`3 num_contacts` local components in `forces`, `len` values)
/// against this solver's grasp, wrench and friction model; writes the figures to `out_evaluation`.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_evaluate(
    solver: *const GfSolver,
    forces: *const f64,
    len: usize,
    out_evaluation: *mut GfEvaluation,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver, as_ref);
        if out_evaluation.is_null() {
            return fail(Some(h), &NullArgument("out_evaluation"));
        }
        let n = 3 * h.solver.num_contacts();
        if len != n {
            return fail(
                Some(h),
                &Error::InvalidArgument(format!("len = {len}, {n} force values expected")),
            );
        }
        let f = try_slice!(Some(h), forces, n, "forces");
        let e = try_core!(Some(h), h.solver.evaluate(f));
        // SAFETY: checked non-NULL above; writable as documented.
        unsafe { *out_evaluation = GfEvaluation::from(&e) };
        GfStatus::GfOk
    })
}

/// Writes the solver's contact count to `out_num_contacts`.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_num_contacts(solver: *const GfSolver, out_num_contacts: *mut usize) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver, as_ref);
        // SAFETY: NULL or writable, as documented.
        match unsafe { out_num_contacts.as_mut() } {
            Some(out) => *out = h.solver.num_contacts(),
            None => return fail(Some(h), &NullArgument("out_num_contacts")),
        }
        GfStatus::GfOk
    })
}

/// The message of the last failed call on `solver`, or, for `solver == NULL`, of the calling
/// thread's last failed call that had no handle (creation, NULL handle). Empty if none. Owned by
/// the library, valid until the next call on the same handle (or thread); never NULL.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_last_error(solver: *const GfSolver) -> *const c_char {
    // SAFETY: NULL or a live handle, as documented.
    match unsafe { solver.as_ref() } {
        Some(h) => h.message.as_ptr(),
        None => thread_message(),
    }
}

/// A static, human-readable name for any status integer; unknown values give "unknown status".
#[unsafe(no_mangle)]
pub extern "C" fn gf_status_string(status: u32) -> *const c_char {
    let s: &'static [u8] = match status {
        0 => b"ok\0",
        1 => b"infeasible: no forces of the friction model balance the wrench\0",
        2 => b"iteration limit reached\0",
        3 => b"invalid argument\0",
        4 => b"null pointer\0",
        5 => b"buffer too small\0",
        6 => b"not solved\0",
        7 => b"internal error (caught panic)\0",
        8 => b"dual gradient diverged (step size too large)\0",
        9 => b"numerical error: forces fail the acceptance test\0",
        _ => b"unknown status\0",
    };
    s.as_ptr() as *const c_char
}

/// The library version, e.g. "0.1.0" (static string), equal to the header's `GF_VERSION`.
#[unsafe(no_mangle)]
pub extern "C" fn gf_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr() as *const c_char
}

/// Releases a solver. NULL is a no-op. The handle must not be used afterwards.
#[unsafe(no_mangle)]
pub extern "C" fn gf_solver_destroy(solver: *mut GfSolver) {
    if !solver.is_null() {
        // SAFETY: created by Box::into_raw in `publish`, released once, as documented.
        let owned = unsafe { Box::from_raw(solver) };
        let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(move || drop(owned)));
    }
}
