//! Contact geometry and the reduction it feeds: local frames, the grasp matrix, and
//! `f = f_p + N h` from its SVD.

pub(crate) mod contact;
pub(crate) mod layout;
pub(crate) mod reduction;
