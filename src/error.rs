//! The one error type of the core. The C layer maps each variant onto a stable `GfStatus` number.

use std::fmt;

/// Why a call into the solver failed.
///
/// Argument errors leave the solver exactly as it was; solve failures leave it usable, with the
/// report of the failed solve available.
/// New kinds may be added: match with a wildcard arm.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// An input was out of its documented domain (non-finite value, zero normal, `mu <= 0`, ...).
    InvalidArgument(String),
    /// An output buffer holds fewer values than the result needs.
    BufferTooSmall {
        /// Values the result needs.
        needed: usize,
        /// Values the caller provided.
        given: usize,
    },
    /// No solution is available: no solve yet, or the inputs changed since, or the last solve failed.
    NotSolved,
    /// No forces of the chosen friction model balance the wrench (wrench outside the range of the
    /// grasp matrix, or a Farkas certificate of the constraints).
    Infeasible(&'static str),
    /// The iteration limit was reached before the method's stop test passed.
    MaxIterations,
    /// The dual gradient's iterates grow without bound: the step size is too large.
    Diverged,
    /// The method stopped but its forces fail the acceptance test (equilibrium or friction model
    /// beyond tolerance), which only round-off on a badly conditioned grasp can cause.
    Numerical,
    /// A bug: a panic was caught at the C boundary.
    Internal(String),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidArgument(msg) => write!(f, "invalid argument: {msg}"),
            Error::BufferTooSmall { needed, given } => {
                write!(f, "buffer too small: {needed} values needed, {given} given")
            }
            Error::NotSolved => write!(
                f,
                "no solution available: solve first (inputs changed, or the last solve failed)"
            ),
            Error::Infeasible(why) => write!(f, "infeasible: {why}"),
            Error::MaxIterations => write!(f, "iteration limit reached before convergence"),
            Error::Diverged => write!(
                f,
                "dual gradient diverged: step size too large (must be below 4/||R||^2)"
            ),
            Error::Numerical => write!(
                f,
                "numerical failure: the forces miss equilibrium or the friction model beyond tolerance"
            ),
            Error::Internal(msg) => write!(f, "internal error: {msg}"),
        }
    }
}

impl std::error::Error for Error {}

impl Error {
    /// An argument error's message prefixed with what it concerns (`"contact 2"`); other errors
    /// unchanged.
    pub(crate) fn prefixed(self, what: &str) -> Error {
        match self {
            Error::InvalidArgument(m) => Error::InvalidArgument(format!("{what}: {m}")),
            other => other,
        }
    }
}

/// Shorthand for argument errors built from a message.
pub(crate) fn invalid<T>(msg: impl Into<String>) -> Result<T, Error> {
    Err(Error::InvalidArgument(msg.into()))
}
