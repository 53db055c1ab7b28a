//! Exported functions. Conventions (docs/abi.md): the handle comes first, output parameters last
//! and written only on success, every buffer is followed by its length in values, every failure
//! returns a status and sets the message of the handle (or of the calling thread when there is
//! no handle: creation, NULL handle). Arguments are checked in one order: the handle, then NULL
//! pointers in argument order, then counts and lengths, then values, then the handle's state
//! (`GF_NOT_SOLVED`).
//!
//! Every pointer contract below assumes what C cannot check: a non-NULL pointer points to as
//! many valid values as the documented length, a handle came from `gf_solver_create*` and is not
//! destroyed, and no other thread uses the handle during the call.

use super::types::*;
use super::{fail, thread_message};
use crate::domain::check_contact_count;
use crate::error::invalid;
use crate::solver::check_len;
use crate::{Contact, ContactModel, Error, Settings, Solver};
use std::ffi::c_char;
use std::ptr::null;
use std::slice;

/// The default options: outer pyramid, 12 faces, exact method, automatic step, tolerance 1e-4,
/// 100000 iterations, normal force in `[0, INFINITY)`.
#[unsafe(no_mangle)]
pub extern "C" fn gf_options_default() -> GfOptions {
    GfOptions::from_settings(&Settings::default())
}

/// The settings of an optional `options` pointer.
///
/// # Safety
/// `options` is NULL (the defaults) or points to a readable `GfOptions`.
pub(super) unsafe fn settings_from(options: *const GfOptions) -> Result<Settings, Error> {
    // SAFETY: as the caller promises.
    match unsafe { options.as_ref() } {
        None => Ok(Settings::default()),
        Some(o) => o.to_settings(),
    }
}

/// A contact count of a setter, which must equal the solver's.
fn check_len_eq(given: usize, expected: usize) -> Result<(), Error> {
    if given == expected {
        Ok(())
    } else {
        invalid(format!("num_contacts = {given}, the solver was created for {expected}"))
    }
}

/// The core's models of `num_contacts` C models, each checked (the message names the contact);
/// all hard for NULL.
///
/// # Safety
/// `models` is NULL or points to `num_contacts` readable `GfContactModel`s.
pub(super) unsafe fn models_or_hard(
    models: *const GfContactModel,
    num_contacts: usize,
) -> Result<Vec<ContactModel>, Error> {
    if models.is_null() {
        return Ok(vec![ContactModel::Hard; num_contacts]);
    }
    // SAFETY: as the caller promises.
    let given = unsafe { slice::from_raw_parts(models, num_contacts) };
    given
        .iter()
        .enumerate()
        .map(|(i, m)| m.to_model().map_err(|e| e.prefixed(&format!("contact {i}"))))
        .collect()
}

/// Moves a new solver into a handle the caller owns.
///
/// # Safety
/// `out_solver` is non-NULL and writable.
unsafe fn publish(solver: Solver, out_solver: *mut *mut GfSolver) -> GfStatus {
    // SAFETY: as the caller promises.
    unsafe { *out_solver = Box::into_raw(Box::new(GfSolver::new(solver))) };
    GfStatus::GfOk
}

/// Creates a solver for `num_contacts` (1..256) contacts given by their geometry.
///
/// `options` may be NULL (defaults). On success `*out_solver` receives a new handle, owned by the
/// caller and released with `gf_solver_destroy`; on failure it is left untouched and
/// `gf_solver_last_error(NULL)` tells why. The wrench starts at zero.
///
/// # Safety
/// `contacts` is NULL or points to `num_contacts` readable `GfContact`s (read only when
/// `num_contacts` is in range); `options` is NULL or points to a readable `GfOptions`;
/// `out_solver` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_create(
    contacts: *const GfContact,
    num_contacts: usize,
    options: *const GfOptions,
    out_solver: *mut *mut GfSolver,
) -> GfStatus {
    ffi_guard!(null::<GfSolver>(), {
        require!(None, contacts, out_solver);
        // SAFETY: checked non-NULL where required; the rest is the caller's contract.
        unsafe { create_from_geometry(contacts, null(), num_contacts, options, out_solver) }
    })
}

/// What every constructor checks first, in this order: the contact count, the options, the
/// models (all hard when `models` is NULL).
///
/// # Safety
/// `options` is NULL or readable; `models` is NULL or points to `num_contacts` readable
/// `GfContactModel`s (read only when the count is in range).
unsafe fn settings_and_models(
    options: *const GfOptions,
    models: *const GfContactModel,
    num_contacts: usize,
) -> Result<(Settings, Vec<ContactModel>), Error> {
    check_contact_count(num_contacts)?;
    // SAFETY: as the caller promises.
    let settings = unsafe { settings_from(options) }?;
    // SAFETY: as the caller promises, with the count bounded.
    Ok((settings, unsafe { models_or_hard(models, num_contacts) }?))
}

/// The geometry constructors' body after their NULL checks: the count, the options, the models
/// (all hard when `models` is NULL), then the contacts.
///
/// # Safety
/// `contacts` is non-NULL and points to `num_contacts` readable `GfContact`s when the count is
/// in range, `models` is NULL or points to as many `GfContactModel`s, `options` is NULL or
/// readable, `out_solver` is non-NULL and writable.
unsafe fn create_from_geometry(
    contacts: *const GfContact,
    models: *const GfContactModel,
    num_contacts: usize,
    options: *const GfOptions,
    out_solver: *mut *mut GfSolver,
) -> GfStatus {
    // SAFETY: as the caller promises.
    let (settings, models) = try_core!(None, unsafe { settings_and_models(options, models, num_contacts) });
    // SAFETY: as above.
    let cs = unsafe { slice::from_raw_parts(contacts, num_contacts) };
    let solver = try_core!(
        None,
        Solver::with_contacts(&models, |i| Contact::from(&cs[i]), num_contacts, &settings)
    );
    // SAFETY: as the caller promises.
    unsafe { publish(solver, out_solver) }
}

/// The raw-matrix constructors' body after their NULL checks: the count, the options, the
/// models (all hard when `models` is NULL), then the matrix, whose length they give.
///
/// # Safety
/// `grasp_matrix` and `friction` are non-NULL and point to `6 x num_forces` and `num_contacts`
/// readable doubles when the count is in range and the models valid, `models` is NULL or points
/// to `num_contacts` `GfContactModel`s, `options` is NULL or readable, `out_solver` is non-NULL
/// and writable.
unsafe fn create_from_matrix(
    grasp_matrix: *const f64,
    friction: *const f64,
    models: *const GfContactModel,
    num_contacts: usize,
    options: *const GfOptions,
    out_solver: *mut *mut GfSolver,
) -> GfStatus {
    // SAFETY: as the caller promises.
    let (settings, models) = try_core!(None, unsafe { settings_and_models(options, models, num_contacts) });
    let values = 6 * models.iter().map(ContactModel::components).sum::<usize>();
    // SAFETY: as the caller promises, lengths from the bounded count and valid models.
    let (g, mu) = unsafe {
        (
            slice::from_raw_parts(grasp_matrix, values),
            slice::from_raw_parts(friction, num_contacts),
        )
    };
    let solver = try_core!(None, Solver::from_grasp_matrix_with_models(g, mu, &models, &settings));
    // SAFETY: as the caller promises.
    unsafe { publish(solver, out_solver) }
}

/// Creates a solver for `num_contacts` (1..256) contacts given by their geometry and one model
/// each (`models[i]` for `contacts[i]`): hard, soft finger or frictionless. The forces then have
/// `gf_solver_num_forces` components, each contact's in its model's order, contacts in order.
/// An unknown kind, or a soft contact whose torsion is not finite and positive, is
/// `GF_INVALID_ARGUMENT` naming the contact; a frictionless contact's `friction` is not read.
/// Every friction model and method takes every contact model (with the exact cone a soft
/// finger's set is the elliptic one). Ownership and failure as for `gf_solver_create`.
///
/// # Safety
/// `contacts` and `models` are each NULL or point to `num_contacts` readable values (read only
/// when `num_contacts` is in range); `options` is NULL or points to a readable `GfOptions`;
/// `out_solver` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_create_with_models(
    contacts: *const GfContact,
    models: *const GfContactModel,
    num_contacts: usize,
    options: *const GfOptions,
    out_solver: *mut *mut GfSolver,
) -> GfStatus {
    ffi_guard!(null::<GfSolver>(), {
        require!(None, contacts, models, out_solver);
        // SAFETY: checked non-NULL; the rest is the caller's contract.
        unsafe { create_from_geometry(contacts, models, num_contacts, options, out_solver) }
    })
}

/// Creates a solver from a raw grasp matrix: `grasp_matrix` holds `6 x 3 num_contacts` values,
/// column-major (column `3i + k` is contact `i`'s component `k` = normal, t1, t2), `friction`
/// holds `num_contacts` coefficients. Ownership and failure as for `gf_solver_create`.
///
/// # Safety
/// `grasp_matrix` is NULL or points to `18 num_contacts` readable doubles, `friction` NULL or
/// to `num_contacts` (both read only when `num_contacts` is in range); `options` is NULL or
/// points to a readable `GfOptions`; `out_solver` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_create_from_grasp_matrix(
    grasp_matrix: *const f64,
    num_contacts: usize,
    friction: *const f64,
    options: *const GfOptions,
    out_solver: *mut *mut GfSolver,
) -> GfStatus {
    ffi_guard!(null::<GfSolver>(), {
        require!(None, grasp_matrix, friction, out_solver);
        // SAFETY: checked non-NULL; the rest is the caller's contract.
        unsafe { create_from_matrix(grasp_matrix, friction, null(), num_contacts, options, out_solver) }
    })
}

/// Creates a solver from a raw grasp matrix and one model per contact: `grasp_matrix` holds
/// `6 x num_forces` values, column-major, `num_forces` the sum of the models' components
/// (hard 3, soft 4, frictionless 1), each contact's columns in its model's order (a soft
/// contact's fourth column is its torsion's, `[0; n]` for its normal `n`); `friction` holds
/// `num_contacts` coefficients (a frictionless contact's is not checked). Rules as for
/// `gf_solver_create_with_models`.
///
/// # Safety
/// `models` and `friction` are each NULL or point to `num_contacts` readable values,
/// `grasp_matrix` NULL or to `6 x num_forces` readable doubles (read only when `num_contacts` is
/// in range and every model is valid); `options` is NULL or points to a readable `GfOptions`;
/// `out_solver` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_create_from_grasp_matrix_with_models(
    grasp_matrix: *const f64,
    friction: *const f64,
    models: *const GfContactModel,
    num_contacts: usize,
    options: *const GfOptions,
    out_solver: *mut *mut GfSolver,
) -> GfStatus {
    ffi_guard!(null::<GfSolver>(), {
        require!(None, grasp_matrix, friction, models, out_solver);
        // SAFETY: checked non-NULL; the rest is the caller's contract.
        unsafe { create_from_matrix(grasp_matrix, friction, models, num_contacts, options, out_solver) }
    })
}

/// Replaces the contact geometry; `num_contacts` must equal the solver's. Allocates nothing.
/// Keeps the warm start (active-set labels, multipliers); drops the held solution. On failure
/// the solver is unchanged.
///
/// # Safety
/// `solver` is NULL or a live handle; `contacts` is NULL or points to `num_contacts` readable
/// `GfContact`s (read only when `num_contacts` equals the solver's).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_set_contacts(
    solver: *mut GfSolver,
    contacts: *const GfContact,
    num_contacts: usize,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        require!(Some(&*h), contacts);
        try_core!(Some(&*h), check_len_eq(num_contacts, h.solver.num_contacts()));
        // SAFETY: non-NULL, the solver's (bounded) count, readable (the contract).
        let cs = unsafe { slice::from_raw_parts(contacts, num_contacts) };
        try_core!(
            Some(&*h),
            h.solver.update_contacts(num_contacts, |i| Contact::from(&cs[i]))
        );
        GfStatus::GfOk
    })
}

/// Replaces the grasp matrix (`6 x num_forces`, column-major: `6 x 3 num_contacts` for hard
/// contacts) and the friction coefficients; `num_contacts` must equal the solver's. Each contact
/// keeps its model. Same rules as `gf_solver_set_contacts`.
///
/// # Safety
/// `solver` is NULL or a live handle; `grasp_matrix` is NULL or points to `6 x num_forces`
/// readable doubles, `friction` NULL or to `num_contacts` (both read only when `num_contacts`
/// equals the solver's).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_set_grasp_matrix(
    solver: *mut GfSolver,
    grasp_matrix: *const f64,
    num_contacts: usize,
    friction: *const f64,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        require!(Some(&*h), grasp_matrix, friction);
        try_core!(Some(&*h), check_len_eq(num_contacts, h.solver.num_contacts()));
        // SAFETY: non-NULL, lengths of the solver's (bounded) count, readable (the contract).
        let (g, mu) = unsafe {
            (
                slice::from_raw_parts(grasp_matrix, 6 * h.solver.num_forces()),
                slice::from_raw_parts(friction, num_contacts),
            )
        };
        try_core!(Some(&*h), h.solver.set_grasp_matrix(g, mu));
        GfStatus::GfOk
    })
}

/// Per-contact normal-force limits `min[i] <= fn_i <= max[i]` (`max[i]` may be `INFINITY`),
/// replacing the options' uniform limits; `num_contacts` must equal the solver's.
///
/// # Safety
/// `solver` is NULL or a live handle; `min` and `max` are each NULL or point to `num_contacts`
/// readable doubles (read only when `num_contacts` equals the solver's).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_set_normal_force_limits(
    solver: *mut GfSolver,
    min: *const f64,
    max: *const f64,
    num_contacts: usize,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        require!(Some(&*h), min, max);
        try_core!(Some(&*h), check_len_eq(num_contacts, h.solver.num_contacts()));
        // SAFETY: non-NULL, the solver's (bounded) count, readable (the contract).
        let (lo, hi) = unsafe {
            (
                slice::from_raw_parts(min, num_contacts),
                slice::from_raw_parts(max, num_contacts),
            )
        };
        try_core!(Some(&*h), h.solver.set_normal_force_limits(lo, hi));
        GfStatus::GfOk
    })
}

/// Sets the external wrench `w = [fx fy fz tx ty tz]` (6 values) to balance: `G f = -w`.
/// Allocates nothing; drops the held solution; on failure the solver is unchanged.
///
/// # Safety
/// `solver` is NULL or a live handle; `wrench` is NULL or points to 6 readable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_set_wrench(solver: *mut GfSolver, wrench: *const f64) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        require!(Some(&*h), wrench);
        // SAFETY: non-NULL, 6 readable values (the contract).
        let w = unsafe { *wrench.cast::<[f64; 6]>() };
        try_core!(Some(&*h), h.solver.set_wrench(&w));
        GfStatus::GfOk
    })
}

/// Solves for the current wrench, warm-started from this handle's previous solve. Allocates
/// nothing. Returns the solve's status; `out_report` (may be NULL) receives the report of every
/// solve that ran, whatever its status.
///
/// # Safety
/// `solver` is NULL or a live handle; `out_report` is NULL or points to a writable `GfReport`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_solve(solver: *mut GfSolver, out_report: *mut GfReport) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        let report = h.solver.solve();
        // SAFETY: NULL or writable (the contract).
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
///
/// # Safety
/// `solver` is NULL or a live handle; `out_report` is NULL or points to a writable `GfReport`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_report(solver: *const GfSolver, out_report: *mut GfReport) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver, as_ref);
        require!(Some(h), out_report);
        // SAFETY: non-NULL, writable (the contract).
        unsafe { *out_report = GfReport::from(h.solver.report()) };
        GfStatus::GfOk
    })
}

/// Forgets the warm start: the next solve starts from `lambda = 0` (`f = f_p`), as the paper does.
///
/// # Safety
/// `solver` is NULL or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_reset_warm_start(solver: *mut GfSolver) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        h.solver.reset_warm_start();
        GfStatus::GfOk
    })
}

/// Writes the held forces into `out` with their status; the shared rule of the force readers
/// (after the handle check: NULL `out`, then `len`, then the held solution).
///
/// # Safety
/// `out` is NULL or writable for `len` doubles.
unsafe fn write_held(h: &GfSolver, out_forces: *mut f64, len: usize, object_frame: bool) -> GfStatus {
    require!(Some(h), out_forces);
    // Object-frame forces are 3-vectors, one per contact, whatever the contact's components.
    let n = if object_frame {
        3 * h.solver.num_contacts()
    } else {
        h.solver.num_forces()
    };
    try_core!(Some(h), check_len(len, n));
    let (f, status) = try_core!(Some(h), h.solver.last_iterate());
    // SAFETY: non-NULL and writable for `len >= n` values (the contract).
    let out = unsafe { slice::from_raw_parts_mut(out_forces, n) };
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

/// Reads the forces in local contact frames, each contact's components in its model's order
/// (`[fn, ft1, ft2]` hard, `[fn, ft1, ft2, tau]` soft, `[fn]` frictionless): `num_forces` values
/// (`gf_solver_num_forces`; `3 num_contacts` for hard contacts) into `out_forces` (`len` = its
/// capacity in values). Returns `GF_OK` only after a solve
/// that returned `GF_OK`. After `GF_MAX_ITERATIONS` or `GF_DIVERGED` writes the last iterate and
/// returns that status. Otherwise (no solve, inputs changed since, other failure) writes nothing
/// and returns `GF_NOT_SOLVED`. Allocates nothing.
///
/// # Safety
/// `solver` is NULL or a live handle; `out_forces` is NULL or writable for `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_forces(solver: *const GfSolver, out_forces: *mut f64, len: usize) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver, as_ref);
        // SAFETY: `out_forces` as the caller promises.
        unsafe { write_held(h, out_forces, len, false) }
    })
}

/// Reads the forces in the object frame (3 values per contact, whatever its model: the force
/// each contact applies to the object; a soft finger's torsion is a moment, not part of it).
/// Same rules as `gf_solver_forces`.
///
/// # Safety
/// `solver` is NULL or a live handle; `out_forces` is NULL or writable for `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_object_forces(
    solver: *const GfSolver,
    out_forces: *mut f64,
    len: usize,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver, as_ref);
        // SAFETY: `out_forces` as the caller promises.
        unsafe { write_held(h, out_forces, len, true) }
    })
}

/// Reads the grasp matrix: `6 x num_forces` values, column-major (a soft contact's torsion column
/// is `[0; n]`), into `out` (`len` = its capacity in values).
///
/// # Safety
/// `solver` is NULL or a live handle; `out` is NULL or writable for `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_grasp_matrix(solver: *const GfSolver, out: *mut f64, len: usize) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver, as_ref);
        require!(Some(h), out);
        let g = h.solver.grasp_matrix();
        try_core!(Some(h), check_len(len, g.len()));
        // SAFETY: non-NULL and writable for `len >= g.len()` values (the contract).
        unsafe { slice::from_raw_parts_mut(out, g.len()) }.copy_from_slice(g);
        GfStatus::GfOk
    })
}

/// Checks forces computed elsewhere (`num_forces` local components in `forces`, `len` values)
/// against this solver's grasp, wrench and friction model; writes the figures to `out_evaluation`.
///
/// # Safety
/// `solver` is NULL or a live handle; `forces` is NULL or points to `len` readable doubles (read
/// only when `len` is the expected count); `out_evaluation` is NULL or points to a writable
/// `GfEvaluation`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_evaluate(
    solver: *const GfSolver,
    forces: *const f64,
    len: usize,
    out_evaluation: *mut GfEvaluation,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver, as_ref);
        require!(Some(h), forces, out_evaluation);
        let n = h.solver.num_forces();
        if len != n {
            return fail(
                Some(h),
                &Error::InvalidArgument(format!("len = {len}, {n} force values expected")),
            );
        }
        // SAFETY: non-NULL, `len` (bounded by the solver) readable values (the contract).
        let f = unsafe { slice::from_raw_parts(forces, n) };
        let e = try_core!(Some(h), h.solver.evaluate(f));
        // SAFETY: non-NULL, writable (the contract).
        unsafe { *out_evaluation = GfEvaluation::from(&e) };
        GfStatus::GfOk
    })
}

/// Writes the solver's contact count to `out_num_contacts`.
///
/// # Safety
/// `solver` is NULL or a live handle; `out_num_contacts` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_num_contacts(solver: *const GfSolver, out_num_contacts: *mut usize) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver, as_ref);
        require!(Some(h), out_num_contacts);
        // SAFETY: non-NULL, writable (the contract).
        unsafe { *out_num_contacts = h.solver.num_contacts() };
        GfStatus::GfOk
    })
}

/// Writes the length of the solver's force vector to `out_num_forces`: the sum of its contacts'
/// components (3 per hard contact, 4 per soft finger, 1 per frictionless contact), the length of
/// `gf_solver_forces` and `gf_solver_evaluate` and the grasp matrix's column count.
///
/// # Safety
/// `solver` is NULL or a live handle; `out_num_forces` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_num_forces(solver: *const GfSolver, out_num_forces: *mut usize) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver, as_ref);
        require!(Some(h), out_num_forces);
        // SAFETY: non-NULL, writable (the contract).
        unsafe { *out_num_forces = h.solver.num_forces() };
        GfStatus::GfOk
    })
}

/// The message of the last failed call on `solver`, or, for `solver == NULL`, of the calling
/// thread's last failed call that had no handle (creation, NULL handle). Empty if none. It names
/// its kind once (e.g. "invalid argument: ..."), so callers print it as it is. Owned by the
/// library, valid until the next call on the same handle (or thread); never NULL.
///
/// # Safety
/// `solver` is NULL or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_last_error(solver: *const GfSolver) -> *const c_char {
    // SAFETY: NULL or a live handle (the contract).
    match unsafe { solver.as_ref() } {
        Some(h) => h.message.as_ptr(),
        None => thread_message(),
    }
}

/// A static, human-readable name for any status integer; unknown values give "unknown status".
#[unsafe(no_mangle)]
pub extern "C" fn gf_status_string(status: u32) -> *const c_char {
    GfStatus::try_from(status)
        .map_or(c"unknown status", GfStatus::name)
        .as_ptr()
}

/// The library version, e.g. "0.2.0" (static string), equal to the header's `GF_VERSION`.
#[unsafe(no_mangle)]
pub extern "C" fn gf_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr() as *const c_char
}

/// The library version as one number, `major * 10000 + minor * 100 + patch` (0.2.0 is 200), equal
/// to the header's `GF_VERSION_NUMBER`. A caller compiled against the header checks at run time
/// that `gf_version_number() >= GF_VERSION_NUMBER` (the loaded library has everything the header
/// declared; the soname guarantees the same major).
#[unsafe(no_mangle)]
pub extern "C" fn gf_version_number() -> u32 {
    VERSION_NUMBER
}

/// `gf_version_number()`, from Cargo.toml's version; minor and patch must stay below 100.
const VERSION_NUMBER: u32 = {
    let (minor, patch) = (
        decimal(env!("CARGO_PKG_VERSION_MINOR")),
        decimal(env!("CARGO_PKG_VERSION_PATCH")),
    );
    assert!(
        minor < 100 && patch < 100,
        "the version number needs minor and patch below 100"
    );
    decimal(env!("CARGO_PKG_VERSION_MAJOR")) * 10000 + minor * 100 + patch
};

/// A decimal number of Cargo's version parts, at compile time.
const fn decimal(digits: &str) -> u32 {
    let (bytes, mut i, mut value) = (digits.as_bytes(), 0, 0);
    while i < bytes.len() {
        assert!(bytes[i].is_ascii_digit(), "version parts are decimal numbers");
        value = value * 10 + (bytes[i] - b'0') as u32;
        i += 1;
    }
    value
}

/// Releases a solver. NULL is a no-op. The handle must not be used afterwards.
///
/// # Safety
/// `solver` is NULL or a live handle, not used by another thread during the call and never
/// again after it (destroying a handle twice is undefined behaviour).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_destroy(solver: *mut GfSolver) {
    if !solver.is_null() {
        // SAFETY: created by Box::into_raw in `publish`, released once (the contract).
        let owned = unsafe { Box::from_raw(solver) };
        let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(move || drop(owned)));
    }
}
