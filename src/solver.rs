//! The public solver: owns the problem, the methods' state and the last solution, and turns
//! every method's outcome into a checked report.

use crate::analysis::{Analysis, ForceClosure, QualityNorm};
use crate::domain::check_contact_count;
use crate::error::{Error, invalid};
use crate::geometry::contact::{Contact, ContactModel};
use crate::geometry::layout::{HARD, Layout};
use crate::methods::Methods;
use crate::methods::dual_gradient::DualGradient;
use crate::problem::Problem;
use crate::report::{Evaluation, SolveReport, Status};
use crate::settings::Settings;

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
    methods: Methods,
    /// The forces in the methods' coordinates (soft contacts' torsion scaled, see
    /// [`Problem::solver_to_model_forces`]), and as the contact models define them.
    forces: Vec<f64>,
    output: Vec<f64>,
    /// `f_p` in the units of the inputs, for [`Solver::particular_forces`].
    particular: Vec<f64>,
    report: SolveReport,
    /// Status of the forces held: `Optimal`, `MaxIterations` or `Diverged`; else `NotSolved`.
    held: Status,
    /// The grasp analyses' workspace, allocated by the first analysis call.
    analysis: Option<Box<Analysis>>,
}

impl Solver {
    fn allocate(models: &[ContactModel], settings: &Settings) -> Result<Self, Error> {
        settings.validate()?;
        check_contact_count(models.len())?;
        for (i, model) in models.iter().enumerate() {
            model.validate().map_err(|e| e.prefixed(&format!("contact {i}")))?;
        }
        let problem = Problem::new(models, settings);
        let cols = problem.layout().num_forces();
        Ok(Solver {
            settings: *settings,
            methods: Methods::new(&problem, settings),
            problem,
            forces: vec![0.0; cols],
            output: vec![0.0; cols],
            particular: vec![0.0; cols],
            report: SolveReport::default(),
            held: Status::NotSolved,
            analysis: None,
        })
    }

    /// A solver for hard contacts given by their geometry. The wrench starts at zero.
    pub fn new(contacts: &[Contact], settings: &Settings) -> Result<Self, Error> {
        Self::with_models(contacts, &vec![ContactModel::Hard; contacts.len()], settings)
    }

    /// A solver for contacts given by their geometry and one model each (`models.len()` must
    /// equal `contacts.len()`). The wrench starts at zero.
    pub fn with_models(contacts: &[Contact], models: &[ContactModel], settings: &Settings) -> Result<Self, Error> {
        Self::with_contacts(models, |i| contacts[i], contacts.len(), settings)
    }

    /// [`Solver::with_models`] for `n` contacts given one at a time by `contact(i)`.
    pub(crate) fn with_contacts(
        models: &[ContactModel],
        contact: impl Fn(usize) -> Contact,
        n: usize,
        settings: &Settings,
    ) -> Result<Self, Error> {
        check_models(models.len(), n)?;
        let mut s = Self::allocate(models, settings)?;
        s.update_contacts(n, contact)?;
        Ok(s)
    }

    /// A solver for a raw grasp matrix (6 x 3n, column-major: hard contacts) with one friction coefficient per
    /// contact; local frames are whatever the matrix's columns say.
    pub fn from_grasp_matrix(grasp_matrix: &[f64], friction: &[f64], settings: &Settings) -> Result<Self, Error> {
        Self::from_grasp_matrix_with_models(
            grasp_matrix,
            friction,
            &vec![ContactModel::Hard; friction.len()],
            settings,
        )
    }

    /// A solver for a raw grasp matrix (6 x the sum of the models' components, column-major,
    /// contacts in order; a soft contact's fourth column is its torsion's, `[0; n]` for contact
    /// normal `n`) with one friction coefficient and one model per contact (a frictionless
    /// contact's coefficient is ignored).
    pub fn from_grasp_matrix_with_models(
        grasp_matrix: &[f64],
        friction: &[f64],
        models: &[ContactModel],
        settings: &Settings,
    ) -> Result<Self, Error> {
        check_models(models.len(), friction.len())?;
        let mut s = Self::allocate(models, settings)?;
        s.set_grasp_matrix(grasp_matrix, friction)?;
        Ok(s)
    }

    /// The contacts' models, fixed at creation.
    pub fn models(&self) -> &[ContactModel] {
        self.problem.models()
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
    #[deprecated(since = "0.2.0", note = "contacts may differ in components: use `Solver::layout`")]
    pub fn components(&self) -> usize {
        HARD
    }

    /// Where each contact's components sit in the force vector ([`Solver::forces`],
    /// [`Solver::evaluate`], the grasp matrix's columns).
    pub fn layout(&self) -> &Layout {
        self.problem.layout()
    }

    /// Length of the force vector: every contact's components, summed.
    pub fn num_forces(&self) -> usize {
        self.problem.layout().num_forces()
    }

    /// New contact geometry (same count). Keeps the active-set labels and multipliers as a warm
    /// start, which suits contacts that move a little between control steps.
    pub fn set_contacts(&mut self, contacts: &[Contact]) -> Result<(), Error> {
        self.update_contacts(contacts.len(), |i| contacts[i])
    }

    pub(crate) fn update_contacts(&mut self, n: usize, contact: impl Fn(usize) -> Contact) -> Result<(), Error> {
        self.methods.before_geometry_change(&self.problem);
        self.problem.set_contacts(n, contact)?;
        self.geometry_changed();
        Ok(())
    }

    /// New raw grasp matrix and friction coefficients (same contact count).
    pub fn set_grasp_matrix(&mut self, grasp_matrix: &[f64], friction: &[f64]) -> Result<(), Error> {
        self.methods.before_geometry_change(&self.problem);
        self.problem.set_grasp_matrix(grasp_matrix, friction)?;
        self.geometry_changed();
        Ok(())
    }

    /// Per-contact normal-force limits `min[i] <= fn_i <= max[i]` (`max` may be `+inf`),
    /// replacing the settings' uniform ones.
    pub fn set_normal_force_limits(&mut self, min: &[f64], max: &[f64]) -> Result<(), Error> {
        self.methods.before_geometry_change(&self.problem);
        self.problem.set_normal_limits(min, max)?;
        self.geometry_changed();
        Ok(())
    }

    fn geometry_changed(&mut self) {
        self.methods.geometry_changed(&mut self.problem);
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
        self.methods.reset();
    }

    /// Solves for the current wrench, warm-started from the previous solve.
    pub fn solve(&mut self) -> SolveReport {
        let outcome = self.methods.solve(&mut self.problem, &mut self.forces, &self.settings);
        let a = self.problem.assess_with(&self.forces, outcome.scan.as_ref());
        let status = match outcome.status {
            Status::Optimal
                if !self
                    .problem
                    .accepts(&a, self.methods.model_tolerance(&self.settings, a.force_norm)) =>
            {
                Status::Numerical
            }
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
        if self.problem.has_torsion() {
            self.output.copy_from_slice(&self.forces);
            self.problem.solver_to_model_forces(&mut self.output);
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

    /// Quality figures of any forces ([`Solver::num_forces`] local components) against this grasp, wrench and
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
        let mut scaled: Vec<f64> = forces.iter().map(|x| x * scale).collect();
        self.problem.model_to_solver_forces(&mut scaled);
        let a = self.problem.assess(&scaled);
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

    /// The optimal local forces, each contact's components in its model's order (`[fn, ft1, ft2]`
    /// hard, `[fn, ft1, ft2, tau]` soft, `[fn]` frictionless), only after a successful solve.
    pub fn forces(&self) -> Result<&[f64], Error> {
        match self.held {
            Status::Optimal => Ok(self.model_forces()),
            Status::NotSolved => Err(Error::NotSolved),
            other => Err(other.result().unwrap_err()),
        }
    }

    /// The held forces as the contact models define them (the methods' own when no contact is
    /// soft: the copy is made only where the torsion needs converting).
    fn model_forces(&self) -> &[f64] {
        if self.problem.has_torsion() {
            &self.output
        } else {
            &self.forces
        }
    }

    /// The forces held with their status: the optimum after [`Status::Optimal`], the last iterate
    /// after [`Status::MaxIterations`] or [`Status::Diverged`]; `Err(NotSolved)` otherwise.
    pub fn last_iterate(&self) -> Result<(&[f64], Status), Error> {
        match self.held {
            Status::NotSolved => Err(Error::NotSolved),
            s => Ok((self.model_forces(), s)),
        }
    }

    /// The held forces in the object frame (`out`: 3 values per contact), under the same rule
    /// as [`Solver::last_iterate`].
    pub fn object_forces(&self, out: &mut [f64]) -> Result<Status, Error> {
        let needed = 3 * self.num_contacts();
        check_len(out.len(), needed)?;
        let (_, status) = self.last_iterate()?;
        // The methods' coordinates: a torsion column has no force rows, whatever its scale.
        self.problem.object_forces(&self.forces, &mut out[..needed]);
        Ok(status)
    }

    /// The grasp matrix, 6 x [`Solver::num_forces`], column-major.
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
        self.problem.solver_to_model_forces(&mut self.particular);
        &self.particular
    }

    /// `N^T`: the orthonormal null-space basis of `G` as a `d x num_forces` column-major matrix
    /// (leading dimension `d = num_forces - rank`), returned with `d`. With soft contacts, of
    /// the grasp matrix in the methods' coordinates, whose torsion columns are `gamma / mu`
    /// times the model's (the torsion enters as the force `mu tau / gamma`).
    pub fn null_space_transpose(&mut self) -> (&[f64], usize) {
        self.problem.update_null();
        (self.problem.null_basis_transpose(), self.problem.null_dim())
    }

    /// The dual gradient's step for this grasp (given or automatic), and `||R||_2^2`, whatever
    /// the solver's method (computed here: this allocates).
    pub fn dual_gradient_step(&mut self) -> (f64, f64) {
        self.problem.update_null();
        let mut g = DualGradient::new(&self.problem);
        g.update(&self.problem);
        (g.step(&self.settings), g.norm_r2())
    }
}

/// One model per contact.
fn check_models(models: usize, contacts: usize) -> Result<(), Error> {
    if models == contacts {
        Ok(())
    } else {
        invalid(format!("{models} contact models given for {contacts} contacts"))
    }
}

/// One grasp, many wrenches: a whole trajectory in one call.
impl Solver {
    /// Solves for each wrench in order, warm-started from the previous one, as a loop of
    /// [`Solver::set_wrench`] and [`Solver::solve`] would, with one rule added: after a solve
    /// that is not [`Status::Optimal`] the warm start is reset, so the next wrench starts cold.
    ///
    /// Wrench `k`'s forces go to `forces_out[k * nf .. (k + 1) * nf]` (`nf` =
    /// [`Solver::num_forces`]) as [`Solver::last_iterate`] holds them (the optimum, or the last
    /// iterate after [`Status::MaxIterations`] / [`Status::Diverged`]); a wrench whose solve
    /// holds no forces (infeasible, numerical failure) gets NaN in its block, so stale values can
    /// never pass for forces. Its report goes to `reports_out[k]`. Afterwards the solver holds
    /// the last wrench's solution, report and warm start, exactly as after that loop.
    ///
    /// Reports are written as any type made from a [`SolveReport`] (the report itself, or the C
    /// layer's struct), so no buffer is needed in between. Returns the first wrench whose solve
    /// was not optimal, with its status (`None` when all were): per-wrench outcomes are the
    /// reports' statuses, not errors.
    ///
    /// Arguments are checked before any solve (buffer lengths, then every wrench's values);
    /// on an `Err` nothing is written and the solver is unchanged. Allocates nothing (argument
    /// errors excepted).
    ///
    /// ```
    /// use graspforce::{Contact, Settings, SolveReport, Solver, Status};
    /// let finger = |y: f64, ny: f64| Contact { position: [0.0, y, 0.0], normal: [0.0, ny, 0.0], tangent: [0.0; 3], friction: 0.5 };
    /// let mut solver = Solver::new(&[finger(0.05, -1.0), finger(-0.05, 1.0)], &Settings::default())?;
    /// // A weight, a twist about the fingers' axis (no forces of theirs make it), the weight again.
    /// let wrenches = [[0.0, 0.0, -1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]];
    /// let mut forces = [0.0; 18];
    /// let mut reports = [SolveReport::default(); 3];
    /// let first_failure = solver.solve_sequence(&wrenches, &mut forces, &mut reports)?;
    /// assert!(matches!(first_failure, Some((1, Status::Infeasible(_)))));
    /// assert!(forces[6..12].iter().all(|f| f.is_nan()));
    /// assert_eq!(reports[2].status, Status::Optimal);
    /// assert_eq!(solver.forces()?, &forces[12..]); // the handle holds the last solution
    /// # Ok::<(), graspforce::Error>(())
    /// ```
    pub fn solve_sequence<R: From<SolveReport>>(
        &mut self,
        wrenches: &[[f64; 6]],
        forces_out: &mut [f64],
        reports_out: &mut [R],
    ) -> Result<Option<(usize, Status)>, Error> {
        let nf = self.num_forces();
        check_len(forces_out.len(), wrenches.len().saturating_mul(nf))?;
        check_len(reports_out.len(), wrenches.len())?;
        check_wrenches(wrenches)?;
        let mut first_failure = None;
        let blocks = forces_out.chunks_exact_mut(nf).zip(reports_out);
        for (k, (w, (f, r))) in wrenches.iter().zip(blocks).enumerate() {
            self.set_wrench(w)?;
            let report = self.solve_step(f);
            if report.status != Status::Optimal && first_failure.is_none() {
                first_failure = Some((k, report.status));
            }
            *r = R::from(report);
        }
        Ok(first_failure)
    }

    /// One step of a sequence: solves, writes the held forces into `out` (NaN when none are
    /// held) and resets the warm start after any outcome but [`Status::Optimal`].
    pub(crate) fn solve_step(&mut self, out: &mut [f64]) -> SolveReport {
        let report = self.solve();
        match self.last_iterate() {
            Ok((f, _)) => out.copy_from_slice(f),
            Err(_) => out.fill(f64::NAN),
        }
        if report.status != Status::Optimal {
            self.reset_warm_start();
        }
        report
    }
}

/// `InvalidArgument` naming the first wrench that is not finite and at most
/// [`crate::MAX_MAGNITUDE`] in magnitude, by its index.
pub(crate) fn check_wrenches(wrenches: &[[f64; 6]]) -> Result<(), Error> {
    match wrenches
        .iter()
        .position(|w| crate::domain::check_magnitude(w, "wrench").is_err())
    {
        Some(k) => crate::domain::check_magnitude(&wrenches[k], &format!("wrench {k}")),
        None => Ok(()),
    }
}

/// Grasp analysis (docs/design.md §7): with the solver's contacts and their models (every one:
/// hard, soft finger, frictionless), friction model and (for [`Solver::max_wrench`])
/// normal-force limits; [`Solver::min_friction`]'s factor multiplies a soft finger's torsion
/// length with its friction coefficient. None of them changes the warm start, the held
/// solution or the wrench. The first call allocates the analyses' workspace (sized for the
/// solver's contacts and model, so that solvers never analysed do not carry it); later calls
/// allocate nothing.
impl Solver {
    /// The workspace, made at the first call for the contacts' models (every model, with every
    /// friction model).
    fn analysis(&mut self) -> (&mut Analysis, &Problem) {
        let (problem, model) = (&self.problem, self.settings.friction_model);
        let analysis = self
            .analysis
            .get_or_insert_with(|| Box::new(Analysis::new(problem, model)));
        (analysis, &self.problem)
    }

    /// Whether the grasp resists every external wrench with forces in the friction sets
    /// (normal-force limits ignored); when it does not, a unit wrench no such forces hold.
    pub fn force_closure(&mut self) -> Result<ForceClosure, Error> {
        let (a, p) = self.analysis();
        a.force_closure(p)
    }

    /// The largest `s >= 0` such that the external wrench `s * direction` can be held with the
    /// friction model and the normal-force limits (`+inf` when unbounded);
    /// [`Error::Infeasible`] when no `s >= 0` can (minima above zero can exclude `s = 0`).
    pub fn max_wrench(&mut self, direction: &[f64; 6]) -> Result<f64, Error> {
        let (a, p) = self.analysis();
        a.max_wrench(p, direction)
    }

    /// The smallest `k >= 0` (an infimum) such that the grasp is force closure with every
    /// friction coefficient multiplied by `k` (a soft finger's torsion length `gamma` with its
    /// `mu`); `+inf` when no friction makes it so.
    pub fn min_friction(&mut self) -> Result<f64, Error> {
        let (a, p) = self.analysis();
        a.min_friction(p)
    }

    /// The Ferrari-Canny epsilon quality: bounds `(lower, upper)` on the radius of the largest
    /// origin-centred ball in the grasp wrench space, the normal forces bounded by `norm`, torques
    /// divided by `torque_scale` (a length, > 0); normal-force limits ignored; `(0, 0)` when the
    /// grasp is not force closure. Pyramids: exact (`upper - lower <= 1e-12 upper`, or the
    /// round-off of unit-size wrenches); the exact cone: an interval that contains the value,
    /// `upper - lower <= 1e-6 upper` unless the polytope fills its buffers first (then the
    /// interval it reached; docs/design.md §7). The first call allocates the polytope's buffers.
    pub fn epsilon_quality(&mut self, norm: QualityNorm, torque_scale: f64) -> Result<(f64, f64), Error> {
        let (a, p) = self.analysis();
        a.epsilon_quality(p, norm, torque_scale)
    }
}

/// `BufferTooSmall` unless `given >= needed`.
pub(crate) fn check_len(given: usize, needed: usize) -> Result<(), Error> {
    if given < needed {
        Err(Error::BufferTooSmall { needed, given })
    } else {
        Ok(())
    }
}
