//! The guards every exported function body runs inside, and its argument checks in the one order
//! the header documents: the handle, then NULL pointers in argument order, then counts and
//! lengths, then values.

/// Runs `$body` (an expression of type `GfStatus`) inside a panic boundary. A caught panic becomes
/// `GF_INTERNAL_ERROR` and the message of the handle (or of the thread, for a NULL pointer of
/// either mutability). A `*mut GfSolver` handle also drops its solution and warm start; a
/// `*const GfSolver` handle only gets the message (see [`Recover`](crate::ffi::Recover)).
macro_rules! ffi_guard {
    ($handle:expr, $body:expr) => {{
        match ::std::panic::catch_unwind(::std::panic::AssertUnwindSafe(|| $body)) {
            Ok(status) => status,
            Err(payload) => $crate::ffi::after_panic($handle, payload),
        }
    }};
}

/// Borrows a handle pointer mutably (`as_mut`, the default) or shared (`as_ref`), or returns
/// `GF_NULL_POINTER` naming `solver` (message in the thread's slot). The first check of every
/// function that takes a handle.
macro_rules! try_handle {
    ($ptr:expr) => {
        try_handle!($ptr, as_mut)
    };
    ($ptr:expr, $borrow:ident) => {
        // SAFETY: NULL or a live handle not used elsewhere during the call (the contract of
        // every exported function).
        match unsafe { $ptr.$borrow() } {
            Some(h) => {
                #[cfg(feature = "fault-injection")]
                h.check_fault();
                h
            }
            None => return $crate::ffi::fail(None, &$crate::ffi::NullArgument("solver")),
        }
    };
}

/// The NULL checks of required pointer arguments, in the order given (argument order): the first
/// NULL one returns `GF_NULL_POINTER` naming that argument, with the message on `$handle` (or
/// the thread's slot for `None`).
macro_rules! require {
    ($handle:expr, $($ptr:ident),+) => {
        $(
            if $ptr.is_null() {
                return $crate::ffi::fail($handle, &$crate::ffi::NullArgument(stringify!($ptr)));
            }
        )+
    };
}

/// Unwraps a core `Result`, recording the error on `$handle` (or the thread) and returning its status.
macro_rules! try_core {
    ($handle:expr, $result:expr) => {
        match $result {
            Ok(v) => v,
            Err(e) => return $crate::ffi::fail($handle, &e),
        }
    };
}
