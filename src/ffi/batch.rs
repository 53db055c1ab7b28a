//! Batch functions: one grasp through many wrenches (`gf_solver_solve_sequence`) and many grasps
//! in parallel (the `gf_batch_` family and its `GfBatch` handle). Same conventions as the
//! solver's functions (docs/abi.md): the handle first, each buffer followed by its length in
//! values (or by the count its length follows from), outputs last and written only on success,
//! arguments checked in the one order (the handle, NULL pointers in argument order, counts and
//! lengths, values).
//!
//! Both calls return `GF_OK` once their arguments pass, whatever each wrench's or grasp's
//! outcome: those are the per-item statuses, and the handle's message names the first item that
//! failed.

use super::solver::{models_or_hard, settings_from};
use super::types::*;
use super::{Failure, Message, MessageSlot, NullArgument, Recover, fail, thread_message};
use crate::batch::{Grasps, check_thread_count, force_offsets};
use crate::error::invalid;
use crate::solver::check_len;
use crate::{Batch, Contact, ContactModel, Error, SolveReport};
use std::ffi::c_char;
use std::fmt::Display;
use std::ptr::null;
use std::slice;

/// Largest `num_threads` of `gf_batch_create`.
pub const GF_MAX_THREADS: usize = 256;

/// Largest `num_wrenches` of `gf_solver_solve_sequence` and `num_grasps` of `gf_batch_solve`
/// (`2^32 - 1`), so that every length derived from them fits a `size_t`.
pub const GF_MAX_BATCH_SIZE: usize = 4294967295;

/// An opaque batch handle: a thread pool and its workers' solvers, for solving many grasps at
/// once with one set of options. Created by `gf_batch_create`, released by `gf_batch_destroy`.
///
/// Thread safety: as `GfSolver`, one thread at a time per handle (every call may update its
/// message); the handle's own threads are its business. Distinct handles are independent.
pub struct GfBatch {
    batch: Batch,
    message: Message,
}

impl<'a> MessageSlot<'a> for &'a GfBatch {
    fn message(self) -> Option<&'a Message> {
        Some(&self.message)
    }
}

/// A caught panic leaves the batch usable: each worker empties a solver cache that the panic
/// left locked, so only the message is set.
impl Recover for *mut GfBatch {
    fn recover(self, err: &Error) -> GfStatus {
        self.cast_const().recover(err)
    }
}

impl Recover for *const GfBatch {
    fn recover(self, err: &Error) -> GfStatus {
        // SAFETY: NULL or the live handle the caller lent for the panicking call, whose borrow
        // has ended.
        match unsafe { self.as_ref() } {
            Some(b) => fail(b, err),
            None => fail(None, err),
        }
    }
}

/// Borrows a batch handle (`as_mut` or `as_ref`), or returns `GF_NULL_POINTER` naming `batch`
/// (message in the thread's slot): the first check of every `gf_batch_` function.
macro_rules! try_batch {
    ($ptr:expr, $borrow:ident) => {
        // SAFETY: NULL or a live handle not used elsewhere during the call (the contract).
        match unsafe { $ptr.$borrow() } {
            Some(b) => b,
            None => return fail(None, &NullArgument("batch")),
        }
    };
}

/// The failure of one item of a batch or sequence, for the handle's message: `wrench 3:
/// infeasible: ...`.
struct Item<'a> {
    what: &'static str,
    index: usize,
    error: &'a Error,
}

impl Display for Item<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {}: {}", self.what, self.index, self.error)
    }
}

impl Failure for Item<'_> {
    fn status(&self) -> GfStatus {
        self.error.status()
    }
}

/// `InvalidArgument` unless `count <= GF_MAX_BATCH_SIZE`.
fn check_batch_size(count: usize, what: &str) -> Result<(), Error> {
    if count > GF_MAX_BATCH_SIZE {
        return invalid(format!("{what} = {count} (must be at most {GF_MAX_BATCH_SIZE})"));
    }
    Ok(())
}

/// The C view of a report, for `Solver::solve_sequence`'s output.
impl From<SolveReport> for GfReport {
    fn from(r: SolveReport) -> Self {
        GfReport::from(&r)
    }
}

/// The C view of a contact, for Rust callers of the C ABI (the converse of the core's
/// `From<&GfContact>`).
impl From<&Contact> for GfContact {
    fn from(c: &Contact) -> Self {
        GfContact {
            position: c.position,
            normal: c.normal,
            tangent: c.tangent,
            friction: c.friction,
        }
    }
}

/// Solves the solver's grasp for each of `num_wrenches` wrenches in order (`wrenches`: 6 values
/// each), warm-started from the previous one, as a loop of `gf_solver_set_wrench` and
/// `gf_solver_solve` would, with one rule added: after a solve that does not return `GF_OK` the
/// warm start is reset (`gf_solver_reset_warm_start`), so the next wrench starts cold. Allocates
/// nothing.
///
/// Wrench `k`'s forces go to `out_forces[k nf .. (k + 1) nf]` (`nf = gf_solver_num_forces`, as
/// `gf_solver_forces` lays them out) as `gf_solver_forces` would give them after its solve: the
/// optimum, or the last iterate after `GF_MAX_ITERATIONS` / `GF_DIVERGED`; a wrench whose solve
/// holds no forces (`GF_INFEASIBLE`, `GF_NUMERICAL_ERROR`) gets NaN in its block. Its report
/// goes to `out_reports[k]`, whose `status` is that wrench's outcome. Afterwards the handle holds
/// the last wrench's wrench, solution, report and warm start, exactly as after that loop.
///
/// Returns `GF_OK` when the arguments pass (checked before any solve: `num_wrenches` at most
/// `GF_MAX_BATCH_SIZE`, `forces_len >= num_wrenches nf`, `reports_len >= num_wrenches`, then
/// every wrench's values as `gf_solver_set_wrench` checks them), whatever the wrenches'
/// outcomes; when one failed, `gf_solver_last_error` names the first (`"wrench 17: infeasible:
/// ..."`), otherwise the message is unchanged. On any other status nothing was written and the
/// handle is unchanged. `num_wrenches = 0` does nothing.
///
/// # Safety
/// `solver` is NULL or a live handle; `wrenches` is NULL or points to `6 num_wrenches` readable
/// doubles; `out_forces` is NULL or writable for `forces_len` doubles, `out_reports` NULL or for
/// `reports_len` `GfReport`s (each read only once `num_wrenches` and the lengths pass).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_solve_sequence(
    solver: *mut GfSolver,
    wrenches: *const f64,
    num_wrenches: usize,
    out_forces: *mut f64,
    forces_len: usize,
    out_reports: *mut GfReport,
    reports_len: usize,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        require!(Some(&*h), wrenches, out_forces, out_reports);
        try_core!(Some(&*h), check_batch_size(num_wrenches, "num_wrenches"));
        let needed = num_wrenches.saturating_mul(h.solver.num_forces());
        // SAFETY: non-NULL; `num_wrenches` bounded, so every length fits; readable or writable
        // for at least these many values (the contract: the slices never exceed the lengths
        // given, and the core checks the lengths against what it needs).
        let (w, f, r) = unsafe {
            (
                slice::from_raw_parts(wrenches.cast::<[f64; 6]>(), num_wrenches),
                slice::from_raw_parts_mut(out_forces, forces_len.min(needed)),
                slice::from_raw_parts_mut(out_reports, reports_len.min(num_wrenches)),
            )
        };
        if let Some((index, status)) = try_core!(Some(&*h), h.solver.solve_sequence(w, f, r)) {
            let error = status.result().unwrap_err();
            fail(
                Some(&*h),
                &Item {
                    what: "wrench",
                    index,
                    error: &error,
                },
            );
        }
        GfStatus::GfOk
    })
}

/// Creates a batch: a pool of `num_threads` threads (0: rayon's default, the `RAYON_NUM_THREADS`
/// environment variable or else one per logical CPU; at most `GF_MAX_THREADS`) solving every
/// grasp with `options` (NULL: the defaults). On success `*out_batch` receives a new handle,
/// owned by the caller and released with `gf_batch_destroy`; on failure it is left untouched
/// and `gf_batch_last_error(NULL)` tells why (`GF_INTERNAL_ERROR` if the system cannot start the
/// threads).
///
/// # Safety
/// `options` is NULL or points to a readable `GfOptions`; `out_batch` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_batch_create(
    num_threads: usize,
    options: *const GfOptions,
    out_batch: *mut *mut GfBatch,
) -> GfStatus {
    ffi_guard!(null::<GfBatch>(), {
        require!(None, out_batch);
        try_core!(None, check_thread_count(num_threads));
        // SAFETY: NULL or readable (the contract).
        let settings = try_core!(None, unsafe { settings_from(options) });
        let batch = try_core!(None, Batch::new(num_threads, &settings));
        let handle = Box::new(GfBatch {
            batch,
            message: Message::new(),
        });
        // SAFETY: checked non-NULL; writable (the contract).
        unsafe { *out_batch = Box::into_raw(handle) };
        GfStatus::GfOk
    })
}

/// Writes the batch's thread count to `out_num_threads`.
///
/// # Safety
/// `batch` is NULL or a live handle; `out_num_threads` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_batch_num_threads(batch: *const GfBatch, out_num_threads: *mut usize) -> GfStatus {
    ffi_guard!(batch, {
        let b = try_batch!(batch, as_ref);
        require!(b, out_num_threads);
        // SAFETY: non-NULL, writable (the contract).
        unsafe { *out_num_threads = b.batch.num_threads() };
        GfStatus::GfOk
    })
}

/// Solves `num_grasps` grasps in parallel, each cold, with the batch's options. Grasp `g` has
/// the contacts `contacts[offsets[g] .. offsets[g + 1]]` and the wrench
/// `wrenches[6 g .. 6 g + 6]`; `offsets` holds `num_grasps + 1` entries, starts at 0, never
/// decreases, ends at `num_contacts` and gives every grasp 1 to `GF_MAX_CONTACTS` contacts.
/// Results are bitwise those of solving each grasp alone with a new `gf_solver_create` handle
/// (`gf_solver_set_wrench`, `gf_solver_solve`, `gf_solver_forces`), whatever the thread count.
///
/// Outputs, per grasp: its forces at `out_forces[3 offsets[g] .. 3 offsets[g + 1]]` (every
/// contact's `[fn, ft1, ft2]`; NaN when its solve holds none, as `gf_solver_solve_sequence`
/// writes them), its report at `out_reports[g]`, its status at `out_statuses[g]` (a `GfStatus`
/// value: the solve's, or `GF_INVALID_ARGUMENT` for a grasp whose contacts or wrench are
/// refused, whose report is then the no-solve one: `GF_NOT_SOLVED`, all zero).
///
/// Returns `GF_OK` when the call's arguments pass, whatever each grasp's outcome; when a grasp
/// failed, `gf_batch_last_error` names the first (lowest index: `"grasp 12: infeasible: ..."`),
/// otherwise the message is unchanged. Checked before any work, in this order: the NULL
/// pointers, `num_grasps <= GF_MAX_BATCH_SIZE` and `num_contacts <= GF_MAX_CONTACTS num_grasps`,
/// `forces_len >= 3 num_contacts`, `reports_len >= num_grasps`, `statuses_len >= num_grasps`,
/// the offsets' values; on any status but `GF_OK` nothing was written.
///
/// # Safety
/// `batch` is NULL or a live handle; `contacts` is NULL or points to `num_contacts` readable
/// `GfContact`s, `offsets` to `num_grasps + 1` readable `size_t`, `wrenches` to `6 num_grasps`
/// readable doubles; `out_forces`, `out_reports` and `out_statuses` are NULL or writable for
/// `forces_len`, `reports_len` and `statuses_len` values (each read only once the counts and
/// lengths pass).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_batch_solve(
    batch: *mut GfBatch,
    contacts: *const GfContact,
    num_contacts: usize,
    offsets: *const usize,
    num_grasps: usize,
    wrenches: *const f64,
    out_forces: *mut f64,
    forces_len: usize,
    out_reports: *mut GfReport,
    reports_len: usize,
    out_statuses: *mut u32,
    statuses_len: usize,
) -> GfStatus {
    ffi_guard!(batch, {
        let b = try_batch!(batch, as_mut);
        require!(&*b, contacts, offsets, wrenches, out_forces, out_reports, out_statuses);
        let call = BatchCall {
            contacts,
            models: null(),
            num_contacts,
            offsets,
            num_grasps,
            wrenches,
            out_forces,
            forces_len,
            out_reports,
            reports_len,
            out_statuses,
            statuses_len,
        };
        // SAFETY: the caller's contract, forwarded.
        unsafe { solve_batch(b, call) }
    })
}

/// `gf_batch_solve` for contacts of any model: `models` holds one `GfContactModel` per contact,
/// in the order of `contacts` (contact `i` has the model `models[i]`, as in
/// `gf_solver_create_with_models`). Results are bitwise those of solving each grasp alone with a
/// new `gf_solver_create_with_models` handle of its contacts and models, whatever the thread
/// count.
///
/// Forces: every contact's components as its model defines them (3 hard `[fn, ft1, ft2]`, 4 soft
/// `[fn, ft1, ft2, tau]`, 1 frictionless `[fn]`), contact after contact, so grasp `g`'s forces
/// are `out_forces[s[g] .. s[g + 1]]` where `s[g]` is the sum of the components of the contacts
/// before `offsets[g]` (`gf_batch_force_offsets` computes these `num_grasps + 1` values; the
/// last, `s[num_grasps]`, is the forces' length). NaN when its solve holds none.
///
/// Statuses and messages as `gf_batch_solve`: a model's kind decides the output layout, so an
/// unknown kind fails the call (`GF_INVALID_ARGUMENT`, `"contact 7: contact model kind 9 ..."`,
/// the index in the whole array) and nothing is written; a soft contact's `torsion` is a value
/// like a friction coefficient, so one that is not finite and positive (at most 1e100) fails its
/// grasp only (status `GF_INVALID_ARGUMENT`, `"grasp 3: invalid argument: contact 1: soft
/// contact torsion ..."`, the index in the grasp). Checked before any work, in this order: the
/// NULL pointers, `num_grasps <= GF_MAX_BATCH_SIZE` and `num_contacts <= GF_MAX_CONTACTS
/// num_grasps`, every model's kind, `forces_len >= s[num_grasps]`, `reports_len >= num_grasps`,
/// `statuses_len >= num_grasps`, the offsets' values.
///
/// # Safety
/// As `gf_batch_solve`, and `models` is NULL or points to `num_contacts` readable
/// `GfContactModel`s (read only once the counts pass).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_batch_solve_with_models(
    batch: *mut GfBatch,
    contacts: *const GfContact,
    models: *const GfContactModel,
    num_contacts: usize,
    offsets: *const usize,
    num_grasps: usize,
    wrenches: *const f64,
    out_forces: *mut f64,
    forces_len: usize,
    out_reports: *mut GfReport,
    reports_len: usize,
    out_statuses: *mut u32,
    statuses_len: usize,
) -> GfStatus {
    ffi_guard!(batch, {
        let b = try_batch!(batch, as_mut);
        require!(
            &*b,
            contacts,
            models,
            offsets,
            wrenches,
            out_forces,
            out_reports,
            out_statuses
        );
        let call = BatchCall {
            contacts,
            models,
            num_contacts,
            offsets,
            num_grasps,
            wrenches,
            out_forces,
            forces_len,
            out_reports,
            reports_len,
            out_statuses,
            statuses_len,
        };
        // SAFETY: the caller's contract, forwarded.
        unsafe { solve_batch(b, call) }
    })
}

/// Writes where each grasp's forces start in the output of `gf_batch_solve_with_models`:
/// `out_force_offsets[g]` is the sum of the components (3 hard, 4 soft, 1 frictionless) of the
/// contacts before `offsets[g]`, for `g = 0 ..= num_grasps`, so grasp `g`'s forces are
/// `out_force_offsets[g] .. out_force_offsets[g + 1]` and `out_force_offsets[num_grasps]` is the
/// `forces_len` that call needs. Arguments as that call takes them (`models` one per contact,
/// `offsets` `num_grasps + 1` entries from 0 to `num_contacts`, each grasp 1 to
/// `GF_MAX_CONTACTS` contacts), checked in its order (the NULL pointers, the counts, the kinds,
/// `force_offsets_len >= num_grasps + 1`, the offsets' values); a soft contact's torsion is not
/// read. Failures leave the output untouched, with the message in the thread's slot
/// (`gf_batch_last_error(NULL)`).
///
/// # Safety
/// `models` is NULL or points to `num_contacts` readable `GfContactModel`s, `offsets` to
/// `num_grasps + 1` readable `size_t`; `out_force_offsets` is NULL or writable for
/// `force_offsets_len` values (each read only once the counts pass).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_batch_force_offsets(
    models: *const GfContactModel,
    num_contacts: usize,
    offsets: *const usize,
    num_grasps: usize,
    out_force_offsets: *mut usize,
    force_offsets_len: usize,
) -> GfStatus {
    ffi_guard!(null::<GfBatch>(), {
        require!(None, models, offsets, out_force_offsets);
        try_core!(None, check_counts(num_contacts, num_grasps));
        // SAFETY: non-NULL, `num_contacts` readable models (the contract).
        let core_models = try_core!(None, unsafe { models_or_hard(models, num_contacts) });
        try_core!(None, check_len(force_offsets_len, num_grasps + 1));
        // SAFETY: non-NULL; `num_grasps` bounded; readable (the contract).
        let offs = unsafe { slice::from_raw_parts(offsets, num_grasps + 1) };
        let starts = try_core!(None, force_offsets(&core_models, offs));
        // SAFETY: non-NULL, writable for `num_grasps + 1` values (checked length; the contract).
        unsafe { slice::from_raw_parts_mut(out_force_offsets, num_grasps + 1) }.copy_from_slice(&starts);
        GfStatus::GfOk
    })
}

/// The arguments of `gf_batch_solve` and `gf_batch_solve_with_models` after the handle, their
/// pointers checked non-NULL but `models`, which is NULL for `gf_batch_solve` (all hard).
struct BatchCall {
    contacts: *const GfContact,
    models: *const GfContactModel,
    num_contacts: usize,
    offsets: *const usize,
    num_grasps: usize,
    wrenches: *const f64,
    out_forces: *mut f64,
    forces_len: usize,
    out_reports: *mut GfReport,
    reports_len: usize,
    out_statuses: *mut u32,
    statuses_len: usize,
}

/// `InvalidArgument` unless `num_grasps <= GF_MAX_BATCH_SIZE` and `num_contacts <=
/// GF_MAX_CONTACTS num_grasps`.
fn check_counts(num_contacts: usize, num_grasps: usize) -> Result<(), Error> {
    check_batch_size(num_grasps, "num_grasps")?;
    let most = num_grasps.saturating_mul(crate::MAX_CONTACTS);
    if num_contacts > most {
        return invalid(format!(
            "num_contacts = {num_contacts}: {num_grasps} grasps hold at most {most} contacts"
        ));
    }
    Ok(())
}

/// The checks and the solve of a batch call once its handle and pointers passed.
///
/// # Safety
/// The pointers of `call` satisfy the contract of `gf_batch_solve_with_models` (and are non-NULL
/// but `models`).
unsafe fn solve_batch(b: &mut GfBatch, call: BatchCall) -> GfStatus {
    let BatchCall {
        contacts,
        models,
        num_contacts,
        offsets,
        num_grasps,
        wrenches,
        out_forces,
        forces_len,
        out_reports,
        reports_len,
        out_statuses,
        statuses_len,
    } = call;
    try_core!(&*b, check_counts(num_contacts, num_grasps));
    let core_models = if models.is_null() {
        None
    } else {
        // SAFETY: non-NULL, `num_contacts` readable models (the contract).
        Some(try_core!(&*b, unsafe { models_or_hard(models, num_contacts) }))
    };
    let needed = match &core_models {
        Some(m) => m.iter().map(ContactModel::components).sum(),
        None => num_contacts.saturating_mul(3),
    };
    try_core!(&*b, check_len(forces_len, needed));
    try_core!(&*b, check_len(reports_len, num_grasps));
    try_core!(&*b, check_len(statuses_len, num_grasps));
    // SAFETY: non-NULL; the counts are bounded (so are the lengths) and the buffers hold these
    // many values (the contract).
    let (cs, offs, w, f) = unsafe {
        (
            slice::from_raw_parts(contacts, num_contacts),
            slice::from_raw_parts(offsets, num_grasps + 1),
            slice::from_raw_parts(wrenches.cast::<[f64; 6]>(), num_grasps),
            slice::from_raw_parts_mut(out_forces, needed),
        )
    };
    let mut reports = vec![SolveReport::default(); num_grasps];
    let mut outcomes = vec![Ok(()); num_grasps];
    let grasps = Grasps {
        num_contacts,
        contact: |i: usize| Contact::from(&cs[i]),
        models: core_models.as_deref(),
        offsets: offs,
        wrenches: w,
    };
    let first = try_core!(&*b, b.batch.solve_with(grasps, f, &mut reports, &mut outcomes));
    // SAFETY: non-NULL, writable for `num_grasps` values (checked lengths; the contract).
    let (out_r, out_s) = unsafe {
        (
            slice::from_raw_parts_mut(out_reports, num_grasps),
            slice::from_raw_parts_mut(out_statuses, num_grasps),
        )
    };
    for ((r, s), (report, outcome)) in out_r.iter_mut().zip(out_s).zip(reports.iter().zip(&outcomes)) {
        *r = GfReport::from(report);
        *s = outcome.as_ref().map_or_else(|e| e.status(), |()| GfStatus::GfOk) as u32;
    }
    if let Some(index) = first {
        let error = outcomes[index].as_ref().unwrap_err();
        fail(
            &*b,
            &Item {
                what: "grasp",
                index,
                error,
            },
        );
    }
    GfStatus::GfOk
}

/// The message of the last failed call on `batch` (or of the first failed grasp of its last
/// `gf_batch_solve`), or, for `batch == NULL`, of the calling thread's last failed call that
/// had no handle (creation, NULL handle): the thread slot `gf_solver_last_error(NULL)` reads.
/// Empty if none; owned by the library, valid until the next call on the same handle (or
/// thread); never NULL.
///
/// # Safety
/// `batch` is NULL or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_batch_last_error(batch: *const GfBatch) -> *const c_char {
    // SAFETY: NULL or a live handle (the contract).
    match unsafe { batch.as_ref() } {
        Some(b) => b.message.as_ptr(),
        None => thread_message(),
    }
}

/// Releases a batch and its threads (they finish in the background). NULL is a no-op. The handle
/// must not be used afterwards.
///
/// # Safety
/// `batch` is NULL or a live handle, not used by another thread during the call and never again
/// after it.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_batch_destroy(batch: *mut GfBatch) {
    if !batch.is_null() {
        // SAFETY: created by Box::into_raw in `gf_batch_create`, released once (the contract).
        let owned = unsafe { Box::from_raw(batch) };
        let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(move || drop(owned)));
    }
}

#[cfg(test)]
mod tests {
    // cbindgen only exports literal constants: this one must track the core's.
    #[test]
    fn c_constants_equal_core_constants() {
        assert_eq!(super::GF_MAX_THREADS, crate::MAX_THREADS);
    }
}
