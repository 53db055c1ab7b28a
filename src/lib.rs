//! # graspforce
//!
//! Minimum-norm contact forces that hold an object in equilibrium inside the friction cones,
//! after "Grasping force optimization using dual methods": grasp matrix `G` from the contacts,
//! `f = -G^+ w + N h`, friction cones as `m`-faced pyramids, `min ||h||^2` subject to
//! `R h + b <= 0`, solved through the dual, either by the paper's projected gradient or by an
//! exact dual active-set method (the default).
//!
//! ```
//! use graspforce::{Contact, Settings, Solver};
//! let s3 = 3f64.sqrt();
//! let contacts = [
//!     Contact { position: [0.5, 1.5 * s3, 0.0], normal: [-s3 / 2.0, -0.5, 0.0], tangent: [0.5, -s3 / 2.0, 0.0], friction: 0.3 },
//!     Contact { position: [-1.0, 0.0, 0.0], normal: [1.0, 0.0, 0.0], tangent: [0.0, 1.0, 0.0], friction: 0.3 },
//!     Contact { position: [0.5, -1.5 * s3, 0.0], normal: [-s3 / 2.0, 0.5, 0.0], tangent: [0.5, s3 / 2.0, 0.0], friction: 0.3 },
//! ];
//! let mut solver = Solver::new(&contacts, &Settings::default()).unwrap();
//! solver.set_wrench(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.0]).unwrap();
//! let report = solver.solve();
//! assert!((report.force_norm - 2.4872326232).abs() < 1e-9);
//! let forces = solver.forces().unwrap(); // [fn, ft1, ft2] per contact
//! assert_eq!(forces.len(), 9);
//! ```

// Index loops read like the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]

mod analysis;
mod batch;
mod domain;
mod error;
pub mod ffi;
mod friction;
mod geometry;
mod linalg;
mod methods;
mod problem;
mod report;
mod settings;
mod solver;

pub use analysis::{ForceClosure, QualityNorm};
pub use domain::{MAX_CONTACTS, MAX_MAGNITUDE, MAX_PYRAMID_FACES};
pub use error::Error;
pub use geometry::contact::{Contact, ContactModel, Frame, contact_frame};
pub use geometry::layout::Layout;
pub use geometry::reduction::RANK_TOLERANCE;
pub use methods::EXACT_ACCEPTANCE;
pub use methods::dual_gradient::AUTO_STEP;
pub use problem::EQUILIBRIUM_TOLERANCE;
pub use report::Evaluation;
pub use report::{SolveReport, Status};
pub use settings::{FrictionModel, Method, Settings};
pub use solver::Solver;

// Many grasps in parallel.
pub use batch::{Batch, MAX_THREADS};

// Many grasps of mixed contact models in parallel.
pub use batch::{GraspSet, force_offsets};

/// Force components per hard-finger contact: `[fn, ft1, ft2]`.
#[deprecated(since = "0.2.0", note = "contacts may differ in components: use `Solver::layout`")]
pub const COMPONENTS: usize = 3;
