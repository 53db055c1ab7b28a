//! The solution methods of the reduced problem.

pub(crate) mod active_set;
pub(crate) mod cone_dual;
pub(crate) mod cone_polish;
pub(crate) mod dual_gradient;
pub(crate) mod warm_map;
