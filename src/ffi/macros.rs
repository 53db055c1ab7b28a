//! The guards every exported function body runs inside.

/// Runs `$body` (an expression of type `GfStatus`) inside a panic boundary. A caught panic becomes
/// `GF_INTERNAL_ERROR`; if the call had a handle, its solution is dropped and its message set.
macro_rules! ffi_guard {
    ($handle:expr, $body:expr) => {{
        match ::std::panic::catch_unwind(::std::panic::AssertUnwindSafe(|| $body)) {
            Ok(status) => status,
            Err(payload) => $crate::ffi::after_panic($handle as *const _, payload),
        }
    }};
}

/// Borrows a handle pointer mutably (`as_mut`, the default) or shared (`as_ref`), or returns
/// `GF_NULL_POINTER` (message in the thread's slot).
macro_rules! try_handle {
    ($ptr:expr) => {
        try_handle!($ptr, as_mut)
    };
    ($ptr:expr, $borrow:ident) => {
        // SAFETY: NULL or a live handle, as every function documents.
        match unsafe { $ptr.$borrow() } {
            Some(h) => {
                h.check_fault();
                h
            }
            None => return $crate::ffi::fail_without_handle(&$crate::ffi::NullArgument("solver")),
        }
    };
}

/// A slice of `$len` values from a C pointer, after a NULL check; `$len` must already be
/// bounded. On NULL, records the failure on `$handle` (or the thread) and returns.
macro_rules! try_slice {
    ($handle:expr, $ptr:expr, $len:expr, $name:literal) => {{
        let ptr = $ptr;
        if ptr.is_null() {
            return $crate::ffi::fail($handle, &$crate::ffi::NullArgument($name));
        }
        // SAFETY: non-NULL, and the caller promises `$len` readable values (documented).
        unsafe { ::std::slice::from_raw_parts(ptr, $len) }
    }};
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
