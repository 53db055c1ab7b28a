//! The input domain every interface enforces: how many contacts and faces, how large a value.
//! A leaf module, so that geometry, settings and the problem check against one definition.

use crate::error::{Error, invalid};

/// Inputs larger than this in magnitude are refused: squares of forces must not overflow.
pub const MAX_MAGNITUDE: f64 = 1e100;

/// Largest number of contacts a solver accepts (its buffers grow as `(3n)^2`).
pub const MAX_CONTACTS: usize = 256;

/// Largest number of pyramid faces accepted. At 4096 faces the outer and inner pyramids differ
/// from the true cone by 3e-7 relative, so more faces only cost memory (the dual gradient keeps
/// one multiplier per face and contact).
pub const MAX_PYRAMID_FACES: u32 = 4096;

/// `InvalidArgument` naming `what` unless every value is a number of magnitude at most
/// [`MAX_MAGNITUDE`].
pub(crate) fn check_magnitude(values: &[f64], what: &str) -> Result<(), Error> {
    match values.iter().find(|x| x.is_nan() || x.abs() > MAX_MAGNITUDE) {
        Some(x) => invalid(format!("{what} contains {x} (must be finite, |x| <= 1e100)")),
        None => Ok(()),
    }
}

/// `InvalidArgument` unless `1 <= n <=` [`MAX_CONTACTS`].
pub(crate) fn check_contact_count(n: usize) -> Result<(), Error> {
    if (1..=MAX_CONTACTS).contains(&n) {
        Ok(())
    } else {
        invalid(format!("num_contacts = {n} (must be 1..={MAX_CONTACTS})"))
    }
}
