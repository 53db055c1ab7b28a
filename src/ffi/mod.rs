//! The C ABI: a thin layer over the safe core. Every function checks its arguments in one order
//! (the handle, then NULL pointers in argument order, then counts and lengths, then values; see
//! docs/abi.md), bounds its lengths before building slices, converts and validates C values
//! (enumerations arrive as integers), runs the core inside a panic boundary, and maps [`Error`]
//! onto [`GfStatus`].
//!
//! The functions that take pointers are `unsafe`: the checks above catch NULL, not a dangling
//! pointer or a buffer shorter than its length says, so each states its pointer contract in a
//! `# Safety` section (the header's documentation too).

#[macro_use]
mod macros;
mod solver;
mod types;

pub use solver::*;
pub use types::*;

// Many grasps in parallel, and their handle.
mod batch;
pub use batch::*;
// Grasp analysis (force closure, max_wrench, min_friction).
mod analysis;
pub use analysis::*;

use crate::error::Error;
use std::cell::RefCell;
use std::fmt::Display;
use std::io::Write;

/// Room for one message, NUL included. Messages are written in place: failures allocate nothing.
const MESSAGE_CAPACITY: usize = 512;

/// A NUL-terminated message buffer.
pub(crate) struct Message(RefCell<[u8; MESSAGE_CAPACITY]>);

impl Message {
    pub(crate) const fn new() -> Self {
        Message(RefCell::new([0; MESSAGE_CAPACITY]))
    }

    fn set(&self, what: &dyn Display) {
        let mut buf = self.0.borrow_mut();
        let mut w: &mut [u8] = &mut buf[..MESSAGE_CAPACITY - 1];
        let _ = write!(w, "{what}");
        let end = MESSAGE_CAPACITY - 1 - w.len();
        buf[end] = 0;
    }

    fn as_ptr(&self) -> *const std::ffi::c_char {
        self.0.as_ptr() as *const std::ffi::c_char
    }
}

thread_local! {
    /// Message of this thread's last failure that had no handle to hold it (creation, NULL handle).
    static THREAD_MESSAGE: Message = const { Message::new() };
}

/// A NULL pointer argument, named.
pub(crate) struct NullArgument(pub &'static str);

impl Display for NullArgument {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "null pointer: `{}` must not be NULL", self.0)
    }
}

/// What can fail at the boundary: a core error or a NULL argument.
pub(crate) trait Failure: Display {
    fn status(&self) -> GfStatus;
}

impl Failure for Error {
    fn status(&self) -> GfStatus {
        match self {
            Error::InvalidArgument(_) => GfStatus::GfInvalidArgument,
            Error::BufferTooSmall { .. } => GfStatus::GfBufferTooSmall,
            Error::NotSolved => GfStatus::GfNotSolved,
            Error::Infeasible(_) => GfStatus::GfInfeasible,
            Error::MaxIterations => GfStatus::GfMaxIterations,
            Error::Diverged => GfStatus::GfDiverged,
            Error::Numerical => GfStatus::GfNumericalError,
            Error::Internal(_) => GfStatus::GfInternalError,
        }
    }
}

impl Failure for NullArgument {
    fn status(&self) -> GfStatus {
        GfStatus::GfNullPointer
    }
}

/// Records a failure in the handle's message slot, or the thread's when there is no handle.
pub(crate) fn fail<'a>(handle: impl MessageSlot<'a>, failure: &dyn Failure) -> GfStatus {
    match handle.message() {
        Some(m) => m.set(failure),
        None => THREAD_MESSAGE.with(|m| m.set(failure)),
    }
    failure.status()
}

/// Where [`fail`] records a message: a solver's slot (`Some(&solver)`), the thread's (`None`), or
/// another handle's (`&GfBatch`).
pub(crate) trait MessageSlot<'a> {
    /// The handle's message, or `None` for the thread's.
    fn message(self) -> Option<&'a Message>;
}

impl<'a> MessageSlot<'a> for Option<&'a GfSolver> {
    fn message(self) -> Option<&'a Message> {
        self.map(|h| &h.message)
    }
}

/// What a caught panic leaves behind, by the mutability of the handle the function took.
pub(crate) trait Recover {
    /// Records `err` on the handle (or the thread for NULL) and returns its status.
    fn recover(self, err: &Error) -> GfStatus;
}

/// A function that may change the handle: its solution and warm start may be half updated, so
/// both are dropped.
impl Recover for *mut GfSolver {
    fn recover(self, err: &Error) -> GfStatus {
        // SAFETY: the pointer came from the caller of the panicking function and was NULL or a
        // live handle that the caller lent mutably for the call; the panicking closure's borrow
        // of it has ended.
        match unsafe { self.as_mut() } {
            Some(h) => {
                h.solver.discard_solution();
                fail(Some(&*h), err)
            }
            None => fail(None, err),
        }
    }
}

/// A function that reads the handle (`const GfSolver *`): it changed nothing but the message, so
/// only the message is set, through the message's interior mutability (never a `&mut`).
impl Recover for *const GfSolver {
    fn recover(self, err: &Error) -> GfStatus {
        // SAFETY: as above, with a shared borrow of the handle.
        fail(unsafe { self.as_ref() }, err)
    }
}

/// After a caught panic: the handle recovers as [`Recover`] says, the message says what happened.
pub(crate) fn after_panic(handle: impl Recover, payload: Box<dyn std::any::Any + Send>) -> GfStatus {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    handle.recover(&Error::Internal(format!("panic caught at the C boundary: {what}")))
}

/// Pointer to the thread's message.
pub(crate) fn thread_message() -> *const std::ffi::c_char {
    THREAD_MESSAGE.with(|m| m.as_ptr())
}
