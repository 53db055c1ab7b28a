//! What a solve says about itself.

use crate::error::Error;

/// Outcome of a solve. New outcomes may be added: match with a wildcard arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Status {
    /// No solve has run since the solver was created or its inputs changed.
    NotSolved,
    /// The forces are the method's optimum and pass the acceptance test.
    Optimal,
    /// No forces of the friction model balance the wrench; the reason says which test proved it.
    Infeasible(&'static str),
    /// The iteration limit was reached; the forces are the last iterate.
    MaxIterations,
    /// The dual gradient diverged (step too large); the forces are the last iterate.
    Diverged,
    /// The method stopped, but its forces fail the acceptance test.
    Numerical,
}

impl Status {
    /// `Ok` for [`Status::Optimal`], the matching [`Error`] otherwise.
    pub fn result(self) -> Result<(), Error> {
        match self {
            Status::Optimal => Ok(()),
            Status::NotSolved => Err(Error::NotSolved),
            Status::Infeasible(why) => Err(Error::Infeasible(why)),
            Status::MaxIterations => Err(Error::MaxIterations),
            Status::Diverged => Err(Error::Diverged),
            Status::Numerical => Err(Error::Numerical),
        }
    }
}

/// Figures of one solve. Residuals are absolute, in the units of the inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveReport {
    /// Outcome.
    pub status: Status,
    /// Gradient steps (dual gradient) or active-set changes (exact; 0 when a warm start's active
    /// set was already optimal); on the exact cone, dual Newton steps plus, if that method handed
    /// over, cutting planes and polish steps.
    pub iterations: u32,
    /// `||f||`.
    pub force_norm: f64,
    /// `||G f + w||`.
    pub equilibrium_residual: f64,
    /// Largest `a . f_i - rhs` over the chosen model's constraints (faces as in docs/design.md §1,
    /// `fmin - fn`, `fn - fmax`), 0 if all hold.
    pub model_violation: f64,
    /// Largest violation of the contacts' exact sets, 0 if all forces lie in them:
    /// `||ft|| - mu fn` (hard), `||(ft1, ft2, mu tau / gamma)|| - mu fn` (soft finger), `-fn`
    /// (frictionless).
    pub cone_violation: f64,
    /// Optimality residual of the reduced problem in the paper's scaling: the largest of
    /// `||2h + R^T lambda||_2` (the 2-norm does not depend on which orthonormal null-space basis
    /// `N` is used), `max |lambda_j (R h + b)_j|`, `max (R h + b)_j^+`, `max (-lambda_j)^+`.
    pub kkt_residual: f64,
    /// Constraints with a positive multiplier.
    pub active_constraints: u32,
}

impl Default for SolveReport {
    fn default() -> Self {
        SolveReport {
            status: Status::NotSolved,
            iterations: 0,
            force_norm: 0.0,
            equilibrium_residual: 0.0,
            model_violation: 0.0,
            cone_violation: 0.0,
            kkt_residual: 0.0,
            active_constraints: 0,
        }
    }
}

/// Figures of a force vector against the grasp, the wrench and the friction model: what
/// [`crate::Solver::evaluate`] returns for forces computed elsewhere, and what every solve's
/// acceptance test and report are computed from (same meaning as in [`SolveReport`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Evaluation {
    /// `||f||`.
    pub force_norm: f64,
    /// `||G f + w||`.
    pub equilibrium_residual: f64,
    /// Largest violation of the solver's friction model.
    pub model_violation: f64,
    /// Largest violation of the contacts' exact sets (see [`SolveReport::cone_violation`]).
    pub cone_violation: f64,
}
