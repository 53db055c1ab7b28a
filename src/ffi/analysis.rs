//! Grasp analysis through the C ABI (docs/design.md §7), with the conventions of `solver.rs`:
//! the handle, then NULL pointers in argument order, then lengths, then values; outputs written
//! only on success. None of these changes the handle's warm start, held solution or wrench.

use super::fail;
use super::types::*;
use crate::solver::check_len;
use crate::{Error, QualityNorm};
use std::slice;

/// Whether the grasp is force closure: `*out_closure` = 1 if forces in the friction sets
/// (normal-force limits ignored) resist every external wrench, else 0. When 0 and `out_wrench`
/// is not NULL, `out_wrench[0..6]` receives a unit external wrench `w` (convention `G f = -w`)
/// that no forces in the friction sets can hold (the verdict's certificate); `wrench_len` must
/// then be >= 6 (it is not read when `out_wrench` is NULL). The first analysis call on a handle
/// allocates its analysis workspace; later ones allocate nothing.
///
/// # Safety
/// `solver` is NULL or a live handle; `out_closure` is NULL or writable; `out_wrench` is NULL or
/// writable for `wrench_len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_force_closure(
    solver: *mut GfSolver,
    out_closure: *mut u32,
    out_wrench: *mut f64,
    wrench_len: usize,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        require!(Some(&*h), out_closure);
        if !out_wrench.is_null() {
            try_core!(Some(&*h), check_len(wrench_len, 6));
        }
        let c = try_core!(Some(&*h), h.solver.force_closure());
        // SAFETY: non-NULL and writable (the contract).
        unsafe { *out_closure = u32::from(c.closed) };
        if !c.closed && !out_wrench.is_null() {
            // SAFETY: non-NULL and writable for `wrench_len >= 6` values (checked above).
            unsafe { slice::from_raw_parts_mut(out_wrench, 6) }.copy_from_slice(&c.wrench);
        }
        GfStatus::GfOk
    })
}

/// The largest `s >= 0` such that the external wrench `s * direction` (6 values, finite, not all
/// zero) can be held with the friction model and the normal-force limits, into `*out_scale`
/// (`INFINITY` when unbounded). `GF_INFEASIBLE` when no `s >= 0` can (normal-force minima above
/// zero can exclude `s = 0`); `*out_scale` is then untouched. On `GF_INFEASIBLE` from a solve,
/// this is the fraction of the wrench the grasp can hold.
///
/// # Safety
/// `solver` is NULL or a live handle; `direction` is NULL or points to 6 readable doubles;
/// `out_scale` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_max_wrench(
    solver: *mut GfSolver,
    direction: *const f64,
    out_scale: *mut f64,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        require!(Some(&*h), direction, out_scale);
        // SAFETY: non-NULL, 6 readable values (the contract).
        let d = unsafe { *direction.cast::<[f64; 6]>() };
        let s = try_core!(Some(&*h), h.solver.max_wrench(&d));
        // SAFETY: non-NULL and writable (the contract).
        unsafe { *out_scale = s };
        GfStatus::GfOk
    })
}

/// The smallest `k >= 0` (an infimum, which a grasp squeezed by its normal forces alone does
/// not attain at 0) such that the grasp is force closure with every contact's friction
/// coefficient multiplied by `k` (a soft finger's torsion length `gamma` with its `mu`; a
/// frictionless contact has none to scale), into `*out_scale`; `INFINITY` when no friction
/// makes it so.
///
/// # Safety
/// `solver` is NULL or a live handle; `out_scale` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_min_friction(solver: *mut GfSolver, out_scale: *mut f64) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        require!(Some(&*h), out_scale);
        let k = try_core!(Some(&*h), h.solver.min_friction());
        // SAFETY: non-NULL and writable (the contract).
        unsafe { *out_scale = k };
        GfStatus::GfOk
    })
}

/// The Ferrari-Canny epsilon quality: bounds `*out_lower <= epsilon <= *out_upper` on the radius
/// of the largest origin-centred ball inside the grasp wrench space, for the normal forces
/// bounded by `norm` (`GF_QUALITY_L1`: their sum <= 1; `GF_QUALITY_LINF`: each <= 1),
/// torques divided by `torque_scale` (a length, finite and > 0); normal-force limits ignored;
/// both 0 when the grasp is not force closure. Pyramids: exact (`upper - lower <= 1e-12
/// upper`); the exact cone: an interval that contains the value, `upper - lower <= 1e-6
/// upper` unless the polytope fills its buffers first (then the interval it reached). The first
/// call on a handle allocates the polytope's buffers; later calls allocate nothing.
/// `GF_MAX_ITERATIONS` when a pyramid's polytope outgrows its buffers.
///
/// # Safety
/// `solver` is NULL or a live handle; `out_lower` and `out_upper` are NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gf_solver_epsilon_quality(
    solver: *mut GfSolver,
    norm: u32,
    torque_scale: f64,
    out_lower: *mut f64,
    out_upper: *mut f64,
) -> GfStatus {
    ffi_guard!(solver, {
        let h = try_handle!(solver);
        require!(Some(&*h), out_lower, out_upper);
        let norm = match GfQuality::try_from(norm) {
            Ok(GfQuality::L1) => QualityNorm::L1,
            Ok(GfQuality::Linf) => QualityNorm::LInfinity,
            Err(n) => {
                return fail(
                    Some(&*h),
                    &Error::InvalidArgument(format!("norm = {n} (must be 0 or 1)")),
                );
            }
        };
        let (lo, hi) = try_core!(Some(&*h), h.solver.epsilon_quality(norm, torque_scale));
        // SAFETY: non-NULL and writable (the contract).
        unsafe {
            *out_lower = lo;
            *out_upper = hi;
        }
        GfStatus::GfOk
    })
}
