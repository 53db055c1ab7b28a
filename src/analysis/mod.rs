//! Grasp analysis: force closure with a certificate, the largest holdable multiple of a wrench,
//! the friction a grasp needs, and the Ferrari-Canny epsilon quality, with the solver's friction
//! model, contacts and limits (docs/design.md §7).
//!
//! Each analysis is a small linear program over the contacts' generators (pyramid edges and
//! vertices), in a workspace sized once per solver; the smooth sets (the exact cone, the soft
//! fingers' elliptic set) enter through column generation (their best edge for the current duals
//! is closed-form) and their support function. Every contact model enters with every friction
//! model: hard, soft finger and frictionless contacts (`sets.rs`).

mod closure;
mod epsilon;
mod lp;
mod max_wrench;
mod polish;
mod sets;

use crate::error::Error;
use crate::geometry::layout::Layout;
use crate::problem::Problem;
use crate::settings::FrictionModel;
pub use epsilon::QualityNorm;
use epsilon::{Contacts, End, Epa, POLYHEDRAL_GAP, check_torque_scale};
use lp::{Lp, LpEnd};
use sets::{ContactSet, Local, SetTables};

/// The verdict of [`Solver::force_closure`](crate::Solver::force_closure) (fields may be added).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct ForceClosure {
    /// Whether forces in the friction sets (normal-force limits ignored) resist every external
    /// wrench.
    pub closed: bool,
    /// When not closed: a unit external wrench `w` (convention `G f = -w`) that no forces in the
    /// friction sets hold, the certificate of the verdict. Zero when closed.
    pub wrench: [f64; 6],
}

/// The exact cone's epsilon interval is grown until `upper - lower <= CONE_WIDTH upper`.
const CONE_WIDTH: f64 = 1e-6;

/// A pyramid's epsilon lower bound above this fraction of the wrench space's size shows a ball
/// in the space, hence force closure, without the squeeze program.
const BALL_MARGIN: f64 = 1e-9;

/// Room the column generation has per contact, beyond the starting edges.
const GENERATED_EDGES: usize = 128;

/// The analyses' buffers, sized for one solver's contacts and friction model.
#[derive(Clone, Debug)]
pub(crate) struct Analysis {
    tables: SetTables,
    model: FrictionModel,
    work: Work,
    /// The epsilon quality's polytope, allocated by its first call.
    epa: Option<Box<Epa>>,
}

/// The linear program and the buffers around it.
#[derive(Clone, Debug)]
struct Work {
    lp: Lp,
    /// Which contact each column's generator belongs to (`usize::MAX` for other columns), and
    /// the generator's local force, for rebuilding forces from a solution.
    origin: Vec<(usize, Local)>,
    /// One column being built.
    column: Vec<f64>,
    /// Each contact's force in the squeeze program's last solution.
    forces: Vec<Local>,
    /// The squeeze program's weights `c_i` of the contacts' normal forces (see `closure.rs`).
    weights: Vec<f64>,
    /// `max_wrench`'s Newton system on its dual, one entry per contact (`polish.rs`).
    parts: Vec<polish::Part>,
    /// `max_wrench`'s row of each contact's minimum and maximum.
    limit_rows: Vec<[usize; 2]>,
}

impl Analysis {
    /// Buffers for the problem's contacts with the given model (the problem's pyramid faces;
    /// ignored for the cone).
    pub(crate) fn new(problem: &Problem, model: FrictionModel) -> Self {
        let n = problem.num_contacts();
        let tables = SetTables::new(model, problem.faces());
        // Generators a program may add per contact on average, beyond the starting ones (a
        // pyramid's need no more than its generators).
        let most = (0..n)
            .map(|i| tables.set(problem.friction_set(i)).generators())
            .fold(0, usize::max);
        let per_contact = 8 + most.min(GENERATED_EDGES);
        let rows = 7 + 2 * n;
        let columns = n * (per_contact + 2) + 2;
        Analysis {
            tables,
            model,
            work: Work {
                lp: Lp::new(rows, columns),
                origin: vec![(usize::MAX, [0.0; 4]); columns],
                column: vec![0.0; rows],
                weights: vec![1.0; n],
                forces: vec![[0.0; 4]; n],
                parts: vec![polish::Part::default(); n],
                limit_rows: vec![[usize::MAX; 2]; n],
            },
            epa: None,
        }
    }
}

impl Analysis {
    /// Ferrari-Canny epsilon bounds `(lower, upper)` (0 for a grasp that is not force closure).
    pub(crate) fn epsilon_quality(
        &mut self,
        problem: &Problem,
        norm: QualityNorm,
        torque_scale: f64,
    ) -> Result<(f64, f64), Error> {
        check_torque_scale(torque_scale)?;
        let cone = self.model == FrictionModel::ExactCone;
        // The cone's polytope costs many programs' time, and on a grasp without closure it would
        // grow until its buffers are full: the squeeze program decides first. A pyramid's costs
        // a few programs: it runs first, and a positive lower bound (a ball in the space, so
        // closure) spares the program.
        if cone && !self.force_closure(problem)?.closed {
            return Ok((0.0, 0.0));
        }
        let n = problem.layout().num_contacts();
        let epa = self.epa.get_or_insert_with(|| Box::new(Epa::new(n)));
        let grasp = Grasp::new(problem, &self.tables);
        let space = Contacts {
            grasp: &grasp,
            torque_scale,
            norm,
        };
        if cone {
            return epa.cone_epsilon(&space, CONE_WIDTH);
        }
        let bounds = epa.epsilon(&space, POLYHEDRAL_GAP);
        let shows_ball = matches!(bounds, Ok(b) if b.lower > BALL_MARGIN * b.size);
        if !shows_ball && !self.force_closure(problem)?.closed {
            return Ok((0.0, 0.0));
        }
        let b = bounds?;
        match b.end {
            End::Met => Ok((b.lower, b.upper)),
            End::Full => Err(Error::MaxIterations),
            End::Degenerate => Err(Error::Numerical),
        }
    }
}

/// The grasp as the analyses read it: the grasp matrix with its rows scaled to unit largest
/// entry (feasibility and verdicts do not change; certificates are scaled back), and each
/// contact's set. A soft finger's torsion column is the problem's, in the scaled torsion.
struct Grasp<'a> {
    g: &'a [f64],
    layout: &'a Layout,
    row_scale: [f64; 6],
    problem: &'a Problem,
    tables: &'a SetTables,
}

impl<'a> Grasp<'a> {
    fn new(problem: &'a Problem, tables: &'a SetTables) -> Self {
        let g = problem.scaled_grasp_matrix();
        let mut largest = [0.0f64; 6];
        for col in g.as_chunks::<6>().0 {
            for k in 0..6 {
                largest[k] = largest[k].max(col[k].abs());
            }
        }
        Grasp {
            g,
            layout: problem.layout(),
            row_scale: largest.map(|x| if x > 0.0 { 1.0 / x } else { 1.0 }),
            problem,
            tables,
        }
    }

    fn num_contacts(&self) -> usize {
        self.layout.num_contacts()
    }

    /// Contact `i`'s set with its own coefficient.
    fn set(&self, i: usize) -> ContactSet<'a> {
        self.tables.set(self.problem.friction_set(i))
    }

    /// Contact `i`'s normal-force limits, as given.
    fn limits(&self, i: usize) -> (f64, f64) {
        let s = self.problem.friction_set(i);
        let scale = self.problem.scale();
        (s.fmin / scale, s.fmax / scale)
    }

    /// The scaled wrench `D G_i e` of contact `i`'s local force `e`, into `out[..6]`.
    fn wrench(&self, i: usize, e: &[f64], out: &mut [f64]) {
        out[..6].fill(0.0);
        for (c, &ec) in self.layout.range(i).zip(e) {
            for k in 0..6 {
                out[k] += self.g[6 * c + k] * ec;
            }
        }
        for k in 0..6 {
            out[k] *= self.row_scale[k];
        }
    }

    /// `G_i^T D y` for contact `i` and scaled-row duals `y` (the local dual direction).
    fn local_dual(&self, i: usize, y: &[f64; 6]) -> Local {
        let mut g = [0.0; 4];
        for (gc, c) in g.iter_mut().zip(self.layout.range(i)) {
            *gc = (0..6).map(|k| self.g[6 * c + k] * self.row_scale[k] * y[k]).sum();
        }
        g
    }

    /// The wrench `D y / ||D y||` of scaled-row duals `y`, in the inputs' rows.
    fn unit_wrench(&self, y: &[f64; 6]) -> Result<[f64; 6], Error> {
        let w: [f64; 6] = std::array::from_fn(|k| self.row_scale[k] * y[k]);
        let n = crate::linalg::norm(&w);
        if n > 0.0 && n.is_finite() {
            Ok(w.map(|x| x / n))
        } else {
            Err(Error::Numerical)
        }
    }
}

/// Each contact's force in the program's current solution, `sum_j x_j e_j` over the columns
/// whose `origin` is one of its generators.
fn combined_forces(lp: &Lp, origin: &[(usize, Local)], forces: &mut [Local]) {
    forces.fill([0.0; 4]);
    for (j, &(i, e)) in origin[..lp.num_columns()].iter().enumerate() {
        let x = lp.value(j);
        if i != usize::MAX && x != 0.0 {
            for r in 0..4 {
                forces[i][r] += x * e[r];
            }
        }
    }
}

/// The first six duals of the program (the equilibrium rows').
fn equilibrium_duals(lp: &Lp) -> [f64; 6] {
    std::array::from_fn(|k| lp.dual(k))
}

/// A program that ended other than as expected: round-off on a degenerate program, or a smooth
/// set needing more generators than the workspace holds.
fn numerical(end: LpEnd) -> Error {
    debug_assert!(end != LpEnd::Optimal);
    Error::Numerical
}
