//! What every method hands back to the solver besides the forces.

use crate::problem::Scan;
use crate::report::Status;

/// The result of one method's solve.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Outcome {
    pub status: Status,
    /// The method's own count: active-set changes, gradient steps or Newton steps.
    pub iterations: u32,
    /// Stationarity, complementarity and dual-sign part of the KKT residual ([`super::kkt`]);
    /// the solver adds primal feasibility from the model violation.
    pub kkt: f64,
    /// Constraints with a positive multiplier.
    pub active: u32,
    /// A scan of the final forces, when the method made one (saves the solver a second pass).
    pub scan: Option<Scan>,
}

impl Outcome {
    /// An outcome decided before any method ran (no iterations, nothing active).
    pub(crate) fn verdict(status: Status) -> Self {
        Outcome {
            status,
            iterations: 0,
            kkt: 0.0,
            active: 0,
            scan: None,
        }
    }

    /// An outcome with its KKT residual and active count as [`super::kkt::Kkt::residual`] gives
    /// them (no scan).
    pub(crate) fn measured(status: Status, iterations: u32, (kkt, active): (f64, u32)) -> Self {
        Outcome {
            status,
            iterations,
            kkt,
            active,
            scan: None,
        }
    }

    /// The same outcome, with the scan of its final forces.
    pub(crate) fn with_scan(self, scan: Scan) -> Self {
        Outcome {
            scan: Some(scan),
            ..self
        }
    }
}

/// A verified optimum of one of the exact cone's Newton methods (the dual method, the cutting
/// planes' polish), its forces held by that method.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Optimum {
    pub steps: u32,
    /// KKT residual ([`super::kkt`]), measured at the final forces.
    pub kkt: f64,
    pub active: u32,
    /// The scan of the final forces that verified them.
    pub scan: Scan,
}

impl Optimum {
    /// The outcome, after `earlier` iterations of other methods.
    pub(crate) fn outcome(self, earlier: u32) -> Outcome {
        Outcome {
            status: Status::Optimal,
            iterations: earlier + self.steps,
            kkt: self.kkt,
            active: self.active,
            scan: Some(self.scan),
        }
    }
}
