//! The public solver: owns the problem, both methods' state and the last solution.

use crate::domain::check_contact_count;
use crate::error::{Error, invalid};
use crate::geometry::contact::{COMPONENTS, Contact};
use crate::methods::active_set::{ActiveSet, Outcome};
use crate::methods::dual_gradient::DualGradient;
use crate::problem::Problem;
use crate::report::{SolveReport, Status};
use crate::settings::{Method, Settings};

/// Friction-model tolerance of the exact method's acceptance test, relative to `||f||`. The method
/// itself stops at `1e-13`; this is the guarantee behind every [`Status::Optimal`].
pub const EXACT_ACCEPTANCE: f64 = 1e-9;

/// Minimum-force grasp solver for a fixed number of contacts.
///
/// Everything is allocated by the constructors. [`Solver::set_wrench`], [`Solver::solve`],
/// [`Solver::forces`] and [`Solver::set_contacts`] allocate nothing (argument errors excepted:
/// their messages are formatted). Each solve warm-starts from the previous one of this solver.
///
/// A solver is `Send` but is used by one thread at a time (`&mut self`); distinct solvers are
/// independent.
#[derive(Clone, Debug)]
pub struct Solver {
    settings: Settings,
    problem: Problem,
    exact: ActiveSet,
    gradient: DualGradient,
    forces: Vec<f64>,
    /// `f_p` in the units of the inputs, for [`Solver::particular_forces`].
    particular: Vec<f64>,
    report: SolveReport,
    /// Status of the forces held: `Optimal`, `MaxIterations` or `Diverged`; else `NotSolved`.
    held: Status,
}

impl Solver {
    fn allocate(n: usize, settings: &Settings) -> Result<Self, Error> {
        settings.validate()?;
        check_contact_count(n)?;
        let cols = COMPONENTS * n;
        Ok(Solver {
            settings: *settings,
            problem: Problem::new(n, settings),
            exact: ActiveSet::new(cols),
            gradient: DualGradient::new(n, settings.pyramid_faces as usize),
            forces: vec![0.0; cols],
            particular: vec![0.0; cols],
            report: SolveReport::default(),
            held: Status::NotSolved,
        })
    }

    /// A solver for contacts given by their geometry. The wrench starts at zero.
    pub fn new(contacts: &[Contact], settings: &Settings) -> Result<Self, Error> {
        Self::with_contacts(contacts.len(), |i| contacts[i], settings)
    }

    pub(crate) fn with_contacts(
        n: usize,
        contact: impl Fn(usize) -> Contact,
        settings: &Settings,
    ) -> Result<Self, Error> {
        let mut s = Self::allocate(n, settings)?;
        s.update_contacts(n, contact)?;
        Ok(s)
    }

    /// A solver for a raw grasp matrix (6 x 3n, column-major) with one friction coefficient per
    /// contact; local frames are whatever the matrix's columns say.
    pub fn from_grasp_matrix(grasp_matrix: &[f64], friction: &[f64], settings: &Settings) -> Result<Self, Error> {
        let mut s = Self::allocate(friction.len(), settings)?;
        s.set_grasp_matrix(grasp_matrix, friction)?;
        Ok(s)
    }

    /// The settings the solver was created with.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Number of contacts, fixed at creation.
    pub fn num_contacts(&self) -> usize {
        self.problem.num_contacts()
    }

    /// Force components per contact (3: `[fn, ft1, ft2]`).
    pub fn components(&self) -> usize {
        COMPONENTS
    }

    /// New contact geometry (same count). Keeps the active-set labels and multipliers as a warm
    /// start, which suits contacts that move a little between control steps.
    pub fn set_contacts(&mut self, contacts: &[Contact]) -> Result<(), Error> {
        self.update_contacts(contacts.len(), |i| contacts[i])
    }

    pub(crate) fn update_contacts(&mut self, n: usize, contact: impl Fn(usize) -> Contact) -> Result<(), Error> {
        self.problem.set_contacts(n, contact)?;
        self.geometry_changed();
        Ok(())
    }

    /// New raw grasp matrix and friction coefficients (same contact count).
    pub fn set_grasp_matrix(&mut self, grasp_matrix: &[f64], friction: &[f64]) -> Result<(), Error> {
        self.problem.set_grasp_matrix(grasp_matrix, friction)?;
        self.geometry_changed();
        Ok(())
    }

    /// Per-contact normal-force limits `min[i] <= fn_i <= max[i]` (`max` may be `+inf`),
    /// replacing the settings' uniform ones.
    pub fn set_normal_force_limits(&mut self, min: &[f64], max: &[f64]) -> Result<(), Error> {
        self.problem.set_normal_limits(min, max)?;
        self.geometry_changed();
        Ok(())
    }

    fn geometry_changed(&mut self) {
        self.exact.invalidate();
        if self.settings.method == Method::DualGradient {
            self.gradient.update(&self.problem);
        }
        self.held = Status::NotSolved;
    }

    /// The external wrench `w = [fx fy fz tx ty tz]` to balance (`G f = -w`).
    pub fn set_wrench(&mut self, wrench: &[f64; 6]) -> Result<(), Error> {
        self.problem.set_wrench(wrench)?;
        self.held = Status::NotSolved;
        Ok(())
    }

    /// Drops the held solution and the warm start (after a caught panic they may be half updated).
    pub(crate) fn discard_solution(&mut self) {
        self.reset_warm_start();
        self.held = Status::NotSolved;
    }

    /// Forget the warm start: the next solve starts from `lambda = 0` (`f = f_p`).
    pub fn reset_warm_start(&mut self) {
        self.exact.reset();
        self.gradient.reset();
    }

    /// Solves for the current wrench, warm-started from the previous solve.
    pub fn solve(&mut self) -> SolveReport {
        let outcome = if !self.problem.wrench_in_range() {
            self.problem.update_particular();
            self.forces.copy_from_slice(self.problem.fp());
            Outcome {
                status: Status::Infeasible("the wrench is outside the range of the grasp matrix"),
                iterations: 0,
                kkt: 0.0,
                active: 0,
                scan: None,
            }
        } else {
            match self.settings.method {
                Method::Exact => self
                    .exact
                    .solve(&mut self.problem, &mut self.forces, self.settings.max_iterations),
                Method::DualGradient => {
                    self.gradient
                        .solve(&mut self.problem, &mut self.forces, &self.settings, &mut self.exact)
                }
            }
        };
        let a = self.problem.assess_with(&self.forces, outcome.scan.as_ref());
        let status = match outcome.status {
            Status::Optimal if !self.problem.accepts(&a, self.model_tolerance(a.force_norm)) => Status::Numerical,
            s => s,
        };
        self.held = match status {
            Status::Optimal | Status::MaxIterations | Status::Diverged => status,
            _ => Status::NotSolved,
        };
        // Back from the problem's scale (a power of two: exact).
        let scale = self.problem.scale();
        if scale != 1.0 {
            self.forces.iter_mut().for_each(|x| *x /= scale);
        }
        self.report = SolveReport {
            status,
            iterations: outcome.iterations,
            force_norm: a.force_norm / scale,
            equilibrium_residual: a.equilibrium_residual / scale,
            model_violation: a.model_violation / scale,
            cone_violation: a.cone_violation / scale,
            kkt_residual: outcome.kkt.max(a.model_violation) / scale,
            active_constraints: outcome.active,
        };
        self.report
    }

    /// Largest friction-model violation a successful solve may leave, in force units. Exact:
    /// [`EXACT_ACCEPTANCE`] `* ||f||`. Dual gradient: `eps / alpha`, which the paper's stop test
    /// implies (a violated row `j` moves its multiplier by `alpha * violation_j <= ||lambda' - lambda||`).
    fn model_tolerance(&self, force_norm: f64) -> f64 {
        match self.settings.method {
            Method::Exact => EXACT_ACCEPTANCE * force_norm,
            Method::DualGradient => self.settings.tolerance / self.gradient.step(&self.settings),
        }
    }

    /// Quality figures of any forces (`3n` local components) against this grasp, wrench and
    /// friction model: for checking forces computed elsewhere.
    pub fn evaluate(&self, forces: &[f64]) -> Result<Evaluation, Error> {
        if forces.len() != self.forces.len() {
            return invalid(format!(
                "{} force values given, {} expected",
                forces.len(),
                self.forces.len()
            ));
        }
        let scale = self.problem.scale();
        let a = if scale == 1.0 {
            self.problem.assess(forces)
        } else {
            self.problem
                .assess(&forces.iter().map(|x| x * scale).collect::<Vec<_>>())
        };
        Ok(Evaluation {
            force_norm: a.force_norm / scale,
            equilibrium_residual: a.equilibrium_residual / scale,
            model_violation: a.model_violation / scale,
            cone_violation: a.cone_violation / scale,
        })
    }

    /// The report of the last solve.
    pub fn report(&self) -> &SolveReport {
        &self.report
    }

    /// The optimal local forces `[fn, ft1, ft2]` per contact, only after a successful solve.
    pub fn forces(&self) -> Result<&[f64], Error> {
        match self.held {
            Status::Optimal => Ok(&self.forces),
            Status::NotSolved => Err(Error::NotSolved),
            other => Err(other.result().unwrap_err()),
        }
    }

    /// The forces held with their status: the optimum after [`Status::Optimal`], the last iterate
    /// after [`Status::MaxIterations`] or [`Status::Diverged`]; `Err(NotSolved)` otherwise.
    pub fn last_iterate(&self) -> Result<(&[f64], Status), Error> {
        match self.held {
            Status::NotSolved => Err(Error::NotSolved),
            s => Ok((&self.forces, s)),
        }
    }

    /// The held forces in the object frame (`out`: 3 values per contact), under the same rule
    /// as [`Solver::last_iterate`].
    pub fn object_forces(&self, out: &mut [f64]) -> Result<Status, Error> {
        let (f, status) = self.last_iterate()?;
        check_len(out.len(), f.len())?;
        self.problem.object_forces(f, &mut out[..f.len()]);
        Ok(status)
    }

    /// The grasp matrix, 6 x 3n, column-major.
    pub fn grasp_matrix(&self) -> &[f64] {
        self.problem.grasp_matrix()
    }

    /// Rank of the grasp matrix (see [`crate::RANK_TOLERANCE`]).
    pub fn rank(&self) -> usize {
        self.problem.rank()
    }

    /// The particular solution `f_p = -G^+ w` of the current wrench (computed here if no solve
    /// has needed it since the wrench was set).
    pub fn particular_forces(&mut self) -> &[f64] {
        self.problem.update_particular();
        // Back from the problem's scale (a power of two: exact).
        let scale = self.problem.scale();
        for (out, &x) in self.particular.iter_mut().zip(self.problem.fp()) {
            *out = x / scale;
        }
        &self.particular
    }

    /// `N^T`: the orthonormal null-space basis of `G` as a `d x 3n` column-major matrix
    /// (leading dimension `d = 3n - rank`), returned with `d`.
    pub fn null_space_transpose(&self) -> (&[f64], usize) {
        (self.problem.nt(), self.problem.null_dim())
    }

    /// The dual gradient's step for this grasp (given or automatic), and `||R||_2^2`.
    pub fn dual_gradient_step(&self) -> (f64, f64) {
        let mut g = self.gradient.clone();
        g.update(&self.problem);
        (g.step(&self.settings), g.norm_r2())
    }
}

/// Figures of forces checked by [`Solver::evaluate`] (same meaning as in [`SolveReport`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    /// `||f||`.
    pub force_norm: f64,
    /// `||G f + w||`.
    pub equilibrium_residual: f64,
    /// Largest violation of the solver's friction model.
    pub model_violation: f64,
    /// Largest violation of the true Coulomb cone.
    pub cone_violation: f64,
}

/// `BufferTooSmall` unless `given >= needed`.
pub(crate) fn check_len(given: usize, needed: usize) -> Result<(), Error> {
    if given < needed {
        Err(Error::BufferTooSmall { needed, given })
    } else {
        Ok(())
    }
}
