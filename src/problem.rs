//! The reduced problem shared by every method: grasp, friction constraints, wrench, `f_p`, `N`.

use crate::domain::check_magnitude;
use crate::error::{Error, invalid};
use crate::friction::{Friction, FrictionSet, Kind, Row, Shape};
use crate::geometry::contact::{Contact, ContactModel, Frame, check_friction, grasp_block, validate_contact};
use crate::geometry::layout::{HARD, Layout};
use crate::geometry::reduction::Reduction;
use crate::linalg::{axpy, column, dot, max, norm, packed_gram};
use crate::report::Evaluation;
use crate::settings::{Settings, check_normal_limits};

/// Problems whose wrench and normal-force minima are all below this in magnitude are solved
/// scaled up by a power of two (exactly: the problem is positively homogeneous in them), so that
/// forces stay far from the range where their squares underflow and relative tolerances fail.
const TINY: f64 = 4.909093465297727e-91; // 2^-300

/// Relative equilibrium tolerance of the acceptance test:
/// `||G f + w|| <= EQUILIBRIUM_TOLERANCE * (||w|| + ||G||_F ||f||)`.
pub const EQUILIBRIUM_TOLERANCE: f64 = 1e-9;

/// The most violated constraint at some forces.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Worst {
    pub contact: usize,
    pub kind: Kind,
    /// Violation per unit row norm (positive: violated).
    pub value: f64,
}

/// One constraint `a . f_i <= rhs` with its row evaluated at the current geometry: valid until
/// the contacts, friction or limits change (methods rebuild theirs then).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Constraint {
    pub contact: usize,
    /// The contact's first component in the force vector ([`Layout::offset`]).
    pub offset: usize,
    /// The contact's components.
    pub width: usize,
    pub kind: Kind,
    /// The row, zero beyond `width`.
    pub a: Row,
    pub rhs: f64,
}

impl Constraint {
    /// `a . v_i` for the contact's part `v_i` of a force-space vector `v`.
    #[inline(always)]
    pub(crate) fn dot(&self, v: &[f64]) -> f64 {
        if self.width == 3 {
            let vi = Layout::hard(v, self.offset);
            return self.a[0] * vi[0] + self.a[1] * vi[1] + self.a[2] * vi[2];
        }
        let vi = &v[self.offset..self.offset + self.width];
        self.a.iter().zip(vi).map(|(a, v)| a * v).sum()
    }

    /// `v_i += coef a` for the contact's part `v_i` of a force-space vector `v`.
    #[inline(always)]
    pub(crate) fn add_to(&self, coef: f64, v: &mut [f64]) {
        axpy(
            coef,
            &self.a[..self.width],
            &mut v[self.offset..self.offset + self.width],
        );
    }

    /// `a . f_i - rhs` (positive: violated) for the forces `f` of all contacts.
    pub(crate) fn value(&self, f: &[f64]) -> f64 {
        self.dot(f) - self.rhs
    }
}

/// One pass over the contacts at some forces.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scan {
    pub worst: Worst,
    /// Largest raw violation of the friction model.
    pub model_violation: f64,
    /// Largest violation of the true Coulomb cone.
    pub cone_violation: f64,
    /// `||f||`, from the same pass.
    pub force_norm: f64,
}

/// Violations within this fraction of each other count as equal in [`Problem::scan`]: the lower
/// contact is taken, so that round-off (another factorisation of the same grasp, another
/// compiler's contraction of a product) does not choose between the mirror-image constraints of
/// a symmetric grasp, which would change the active-set method's path and its count of changes.
const TIE: f64 = 1e-12;

/// The grasp, its friction sets, the wrench and the reduction, held for every method: they read
/// it through its methods, and only the solver changes it.
#[derive(Clone, Debug)]
pub(crate) struct Problem {
    layout: Layout,
    models: Vec<ContactModel>,
    /// Of the models: fixed at creation, asked on the hot paths.
    uniform_width: Option<usize>,
    has_torsion: bool,
    /// `gamma / mu` of each soft contact (1 for the others): the torsion is `tau = k tau'`, and
    /// its grasp-matrix column is `k` times the model's.
    torsion_scale: Vec<f64>,
    /// Per contact when any is soft (else empty): for a soft finger, the lower triangle (packed
    /// by rows) of `T_i = sum_k b_k b_k^T` over its tangential and torsion range columns, the
    /// curvature a soft finger on its cone's surface loses in part (see the exact cone's dual
    /// Newton method); fixed by the geometry.
    tangential_grams: Vec<[f64; 21]>,
    /// The contact frames of the geometry being loaded, checked before any is used.
    frames: Vec<Frame>,
    /// The grasp matrix in the solver's coordinates (soft contacts' torsion scaled to `tau'`),
    /// and as the contact models define it (the same when no contact is soft).
    g: Vec<f64>,
    g_model: Vec<f64>,
    g_norm: f64,
    sets: Vec<FrictionSet>,
    friction: Friction,
    red: Reduction,
    /// The wrench, and below the normal-force limits in `sets`, times `scale`.
    w: [f64; 6],
    /// A power of two, 1 unless the problem is tiny (see [`TINY`]).
    scale: f64,
    /// The largest normal-force minimum, as given.
    largest_fmin: f64,
    /// `f_p` of the current wrench once [`Problem::update_particular`] ran after its last change:
    /// a warm start that keeps its active set does without it.
    fp: Vec<f64>,
    fp_stale: bool,
    outside: f64,
}

impl Problem {
    /// Buffers for contacts of these (validated) models; the grasp is loaded separately.
    pub(crate) fn new(models: &[ContactModel], settings: &Settings) -> Self {
        let layout = Layout::from_models(models);
        let cols = layout.num_forces();
        let friction = Friction::new(settings.friction_model, settings.pyramid_faces);
        let sets = models
            .iter()
            .map(|model| {
                let mut lim = FrictionSet {
                    mu: 1.0,
                    inv_row_norm: 1.0,
                    fmin: settings.min_normal_force,
                    fmax: settings.max_normal_force,
                    shape: shape(model),
                };
                friction.set_mu(&mut lim, 1.0);
                lim
            })
            .collect();
        let has_torsion = models.iter().any(|m| matches!(m, ContactModel::Soft { .. }));
        let mut p = Problem {
            uniform_width: layout.uniform_width(),
            has_torsion,
            layout,
            models: models.to_vec(),
            torsion_scale: vec![1.0; models.len()],
            tangential_grams: vec![[0.0; 21]; if has_torsion { models.len() } else { 0 }],
            frames: vec![[[0.0; 3]; 3]; models.len()],
            g: vec![0.0; 6 * cols],
            g_model: vec![0.0; 6 * cols],
            g_norm: 0.0,
            sets,
            friction,
            red: Reduction::new(cols),
            w: [0.0; 6],
            scale: 1.0,
            largest_fmin: settings.min_normal_force,
            fp: vec![0.0; cols],
            fp_stale: true,
            outside: 0.0,
        };
        p.rescale(&[0.0; 6]);
        p
    }

    /// Sets the wrench `w` (as given) and chooses the scale from it and the normal-force minima.
    fn rescale(&mut self, w: &[f64; 6]) {
        let size = w.iter().fold(self.largest_fmin, |m, x| max(m, x.abs()));
        let scale = power_of_two_scale(size);
        if scale != self.scale {
            let ratio = scale / self.scale;
            for lim in self.sets.iter_mut() {
                lim.fmin *= ratio;
                lim.fmax *= ratio;
            }
            self.scale = scale;
        }
        self.w = w.map(|x| x * scale);
    }

    /// The factor the problem is solved at: forces, residuals and violations of the methods are
    /// `scale` times those of the problem as given.
    pub(crate) fn scale(&self) -> f64 {
        self.scale
    }

    pub(crate) fn num_contacts(&self) -> usize {
        self.layout.num_contacts()
    }

    /// Where each contact's components sit in the force vector.
    pub(crate) fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The contacts' models.
    pub(crate) fn models(&self) -> &[ContactModel] {
        &self.models
    }

    /// Whether every contact is hard (what the exact cone's methods take).
    pub(crate) fn all_hard(&self) -> bool {
        self.uniform_width == Some(HARD)
    }

    /// The number of components of every contact, when all contacts have the same (all hard,
    /// all soft or all frictionless): per-contact tables then split into fixed-size chunks.
    pub(crate) fn uniform_width(&self) -> Option<usize> {
        self.uniform_width
    }

    /// [`Problem::tangential_gram`] of every contact, in contact order (empty when none is
    /// soft).
    pub(crate) fn tangential_grams(&self) -> &[[f64; 21]] {
        &self.tangential_grams
    }

    /// Whether some contact is a soft finger, whose torsion the solver holds scaled.
    pub(crate) fn has_torsion(&self) -> bool {
        self.has_torsion
    }

    /// The equilibrium columns of contact `i` among [`Problem::range_rows`]' columns (one per
    /// component).
    pub(crate) fn contact_columns(&self, i: usize) -> &[[f64; 6]] {
        let (columns, _) = self.red.range_rows();
        &columns[self.layout.range(i)]
    }

    /// Whether every contact's set is a cone: no normal-force limits (no minimum, not even a
    /// frictionless contact's `fn >= 0` made positive, and no maximum), so that projections onto
    /// the sets are positively homogeneous.
    pub(crate) fn conic(&self) -> bool {
        self.sets.iter().all(|lim| lim.fmin == 0.0 && !lim.has_max())
    }

    /// Every contact's friction set (coefficient, limits), in contact order.
    pub(crate) fn friction_sets(&self) -> &[FrictionSet] {
        &self.sets
    }

    /// The friction model's rows (the pyramids' face tables and their `O(1)` lookups).
    pub(crate) fn friction(&self) -> &Friction {
        &self.friction
    }

    /// Contact `i`'s friction set.
    pub(crate) fn friction_set(&self, i: usize) -> &FrictionSet {
        &self.sets[i]
    }

    /// Pyramid faces of the friction model for a hard contact (0 for the exact cone).
    pub(crate) fn faces(&self) -> usize {
        self.friction.faces()
    }

    /// Pyramid faces of contact `i` (0 for the exact cone and frictionless contacts).
    pub(crate) fn contact_faces(&self, i: usize) -> usize {
        self.friction.faces_of(self.sets[i].shape)
    }

    /// `sum a a^T` over the rows of contact `i` (4 x 4, zero beyond its components): its block
    /// of `A^T A`.
    pub(crate) fn row_gram(&self, i: usize) -> [[f64; 4]; 4] {
        self.friction.gram(&self.sets[i])
    }

    fn check_count(&self, n: usize) -> Result<(), Error> {
        if n == self.num_contacts() {
            Ok(())
        } else {
            invalid(format!(
                "{n} contacts given, the solver was created for {}",
                self.num_contacts()
            ))
        }
    }

    /// Loads the geometry of `n` contacts, contact `i` being `contact(i)` (so callers holding
    /// another representation convert without allocating). Everything is checked before anything
    /// changes.
    pub(crate) fn set_contacts(&mut self, n: usize, contact: impl Fn(usize) -> Contact) -> Result<(), Error> {
        self.check_count(n)?;
        for i in 0..n {
            let c = contact(i);
            self.frames[i] = validate_contact(&c, &self.models[i]).map_err(|e| prefix(e, i))?;
            check_magnitude(&c.position, "contact position").map_err(|e| prefix(e, i))?;
        }
        for i in 0..n {
            let c = contact(i);
            let columns = self.layout.range(i);
            grasp_block(
                &c.position,
                &self.frames[i],
                &mut self.g_model[6 * columns.start..6 * columns.end],
            );
            self.set_friction(i, c.friction);
        }
        self.scale_torsion();
        self.reduce();
        Ok(())
    }

    /// Contact `i`'s friction coefficient (any value for a frictionless contact, which has
    /// none) and its torsion scale.
    fn set_friction(&mut self, i: usize, mu: f64) {
        let mu = if self.models[i].has_friction() { mu } else { 1.0 };
        self.friction.set_mu(&mut self.sets[i], mu);
        if let ContactModel::Soft { torsion } = self.models[i] {
            self.torsion_scale[i] = torsion / mu;
        }
    }

    /// The solver's grasp matrix from the model's: soft contacts' torsion columns times
    /// `gamma / mu`.
    fn scale_torsion(&mut self) {
        self.g.copy_from_slice(&self.g_model);
        for (i, &k) in self.torsion_scale.iter().enumerate() {
            if self.layout.components(i) == 4 {
                let col = self.layout.offset(i) + 3;
                self.g[6 * col..6 * col + 6].iter_mut().for_each(|x| *x *= k);
            }
        }
    }

    /// Forces in the solver's coordinates to the models' (`tau = (gamma / mu) tau'`), in place.
    pub(crate) fn solver_to_model_forces(&self, f: &mut [f64]) {
        self.convert_torsion(f, |x, k| x * k);
    }

    /// Forces as the models define them to the solver's coordinates (`tau' = tau mu / gamma`).
    pub(crate) fn model_to_solver_forces(&self, f: &mut [f64]) {
        self.convert_torsion(f, |x, k| x / k);
    }

    fn convert_torsion(&self, f: &mut [f64], op: impl Fn(f64, f64) -> f64) {
        if !self.has_torsion {
            return;
        }
        for (i, &k) in self.torsion_scale.iter().enumerate() {
            if self.layout.components(i) == 4 {
                let c = self.layout.offset(i) + 3;
                f[c] = op(f[c], k);
            }
        }
    }

    /// Loads a raw grasp matrix (6 x `num_forces`, column-major) with per-contact friction.
    pub(crate) fn set_grasp_matrix(&mut self, g: &[f64], friction: &[f64]) -> Result<(), Error> {
        self.check_count(friction.len())?;
        if g.len() != self.g.len() {
            return invalid(format!(
                "grasp matrix has {} values, {} expected",
                g.len(),
                self.g.len()
            ));
        }
        check_magnitude(g, "grasp matrix")?;
        for (i, &mu) in friction.iter().enumerate() {
            if self.models[i].has_friction() {
                check_friction(mu).map_err(|e| prefix(e, i))?;
            }
        }
        self.g_model.copy_from_slice(g);
        for (i, &mu) in friction.iter().enumerate() {
            self.set_friction(i, mu);
        }
        self.scale_torsion();
        self.reduce();
        Ok(())
    }

    /// Per-contact normal-force limits.
    pub(crate) fn set_normal_limits(&mut self, min: &[f64], max: &[f64]) -> Result<(), Error> {
        self.check_count(min.len())?;
        self.check_count(max.len())?;
        for (i, (&lo, &hi)) in min.iter().zip(max).enumerate() {
            check_normal_limits(lo, hi).map_err(|e| prefix(e, i))?;
        }
        for ((lim, &lo), &hi) in self.sets.iter_mut().zip(min).zip(max) {
            lim.fmin = lo * self.scale;
            lim.fmax = hi * self.scale;
        }
        self.largest_fmin = min.iter().fold(0.0, |m, &x| m.max(x));
        self.apply_wrench(&self.w.map(|x| x / self.scale));
        Ok(())
    }

    fn reduce(&mut self) {
        self.g_norm = norm(&self.g);
        self.red.compute(&self.g);
        self.outside = self.red.outside(&self.w);
        self.fp_stale = true;
        let (columns, _) = self.red.range_rows();
        for (i, t) in self.tangential_grams.iter_mut().enumerate() {
            let range = self.layout.range(i);
            if range.len() == 4 {
                *t = packed_gram(&columns[range.start + 1..range.end]);
            }
        }
    }

    /// [`Problem::tangential_grams`]'s `T_i` of soft contact `i`.
    pub(crate) fn tangential_gram(&self, i: usize) -> &[f64; 21] {
        &self.tangential_grams[i]
    }

    pub(crate) fn set_wrench(&mut self, w: &[f64; 6]) -> Result<(), Error> {
        check_magnitude(w, "wrench")?;
        self.apply_wrench(w);
        Ok(())
    }

    fn apply_wrench(&mut self, w: &[f64; 6]) {
        self.rescale(w);
        self.outside = self.red.outside(&self.w);
        self.fp_stale = true;
    }

    /// Computes `f_p` for the current wrench, if not done since it changed.
    pub(crate) fn update_particular(&mut self) {
        if self.fp_stale {
            self.red.particular(&self.w, &mut self.fp);
            self.fp_stale = false;
        }
    }

    /// `f_p`; [`Problem::update_particular`] must have run since the wrench or the grasp changed.
    pub(crate) fn fp(&self) -> &[f64] {
        debug_assert!(!self.fp_stale, "f_p read before it was updated");
        &self.fp
    }

    /// The grasp matrix as the contact models define it (a soft contact's torsion column is
    /// `[0; n]`).
    pub(crate) fn grasp_matrix(&self) -> &[f64] {
        &self.g_model
    }

    /// The grasp matrix in the solver's coordinates: a soft contact's torsion column is
    /// `gamma / mu` times `[0; n]`, the column of the scaled torsion `tau'`.
    pub(crate) fn scaled_grasp_matrix(&self) -> &[f64] {
        &self.g
    }

    pub(crate) fn rank(&self) -> usize {
        self.red.rank()
    }

    pub(crate) fn null_dim(&self) -> usize {
        self.red.null_dim()
    }

    /// Builds the null-space basis if not done since the grasp changed: the methods that work
    /// in it (active set, dual gradient) ask for it before they run.
    pub(crate) fn update_null(&mut self) {
        self.red.update_null();
    }

    /// `||N^T g||` without the basis (see [`Reduction::null_part_norm`]); `g` is overwritten.
    pub(crate) fn null_part_norm(&self, g: &mut [f64]) -> f64 {
        self.red.null_part_norm(g)
    }

    /// `N^T` (`d x num_forces`, column-major).
    pub(crate) fn null_basis_transpose(&self) -> &[f64] {
        self.red.nt()
    }

    /// The wrench times [`Problem::scale`].
    pub(crate) fn wrench(&self) -> &[f64; 6] {
        &self.w
    }

    /// Whether products with [`Problem::pseudo_inverse`] lose accuracy on this grasp (see
    /// [`Reduction::ill_conditioned`]); `f_p` is computed without it then.
    pub(crate) fn ill_conditioned(&self) -> bool {
        self.red.ill_conditioned()
    }

    /// Builds [`Problem::pseudo_inverse`] if not done since the grasp changed.
    pub(crate) fn update_pseudo_inverse(&mut self) {
        self.red.update_pseudo_inverse();
    }

    /// `P` with `f_p = P w` ([`Problem::wrench`]), one row per force component
    /// ([`Problem::update_pseudo_inverse`] must have run since the grasp changed).
    pub(crate) fn pseudo_inverse(&self) -> &[[f64; 6]] {
        self.red.pseudo_inverse()
    }

    /// Whether the wrench lies in the range of `G` (within the equilibrium tolerance).
    pub(crate) fn wrench_in_range(&self) -> bool {
        self.outside <= EQUILIBRIUM_TOLERANCE
    }

    /// The equilibrium rows in the reduction's basis (see [`Reduction::range_rows`]).
    pub(crate) fn range_rows(&self) -> (&[[f64; 6]], &[f64; 6]) {
        self.red.range_rows()
    }

    /// `N` (`num_forces x d`, column-major), an orthonormal basis of the null space of `G`.
    pub(crate) fn null_basis(&self) -> &[f64] {
        self.red.n()
    }

    /// `f = f_p + N h`.
    pub(crate) fn force_from_h(&self, h: &[f64], f: &mut [f64]) {
        f.copy_from_slice(self.fp());
        self.add_null_combination(h, f);
    }

    /// `f += N h`.
    pub(crate) fn add_null_combination(&self, h: &[f64], f: &mut [f64]) {
        for (k, &hk) in h.iter().take(self.null_dim()).enumerate() {
            axpy(hk, column(self.null_basis(), f.len(), k), f);
        }
    }

    /// `h = N^T g` for a force-space vector `g`.
    pub(crate) fn project(&self, g: &[f64], h: &mut [f64]) {
        for (k, hk) in h.iter_mut().take(self.null_dim()).enumerate() {
            *hk = dot(column(self.null_basis(), g.len(), k), g);
        }
    }

    /// The most violated constraint (per unit row norm) at forces `f`, the lowest contact among
    /// those within [`TIE`] of it, with the friction figures a solve report needs, in one pass
    /// over the contacts.
    // Inlined into the methods' loops, which it ends or continues once per step.
    #[inline(always)]
    pub(crate) fn scan(&self, f: &[f64]) -> Scan {
        let mut scan = Scan {
            worst: Worst {
                contact: 0,
                kind: Kind::Face(0),
                value: f64::NEG_INFINITY,
            },
            model_violation: 0.0,
            cone_violation: 0.0,
            force_norm: 0.0,
        };
        let mut squares = 0.0;
        for (i, (lim, &o)) in self.sets.iter().zip(self.layout.starts()).enumerate() {
            // Hard contacts' own path first: the common case, and the shortest.
            let e = if self.all_hard() || lim.shape == Shape::Hard {
                let fi = Layout::hard(f, o);
                squares += fi[0] * fi[0] + fi[1] * fi[1] + fi[2] * fi[2];
                self.friction.examine(lim, fi)
            } else {
                squares += f[o..o + lim.shape.components()].iter().map(|x| x * x).sum::<f64>();
                self.friction.examine_at(lim, f, o)
            };
            if e.value - scan.worst.value > TIE * e.value.abs() {
                scan.worst = Worst {
                    contact: i,
                    kind: e.kind,
                    value: e.value,
                };
            }
            scan.model_violation = max(scan.model_violation, e.violation);
            scan.cone_violation = max(scan.cone_violation, e.cone_violation);
        }
        scan.force_norm = squares.sqrt();
        scan
    }

    /// `a . f_i - rhs` for one constraint.
    pub(crate) fn value(&self, i: usize, kind: Kind, f: &[f64]) -> f64 {
        self.friction.value(kind, &self.sets[i], &f[self.layout.range(i)])
    }

    /// Row (zero beyond the contact's components) and right-hand side of a constraint.
    pub(crate) fn row(&self, i: usize, kind: Kind) -> (Row, f64) {
        self.friction.row(kind, &self.sets[i])
    }

    /// Constraint `kind` of contact `i` with its row.
    #[inline]
    pub(crate) fn constraint(&self, i: usize, kind: Kind) -> Constraint {
        let lim = &self.sets[i];
        let (a, rhs) = if lim.shape == Shape::Hard {
            let (a, rhs) = self.friction.hard_row(kind, lim);
            ([a[0], a[1], a[2], 0.0], rhs)
        } else {
            self.friction.row(kind, lim)
        };
        Constraint {
            contact: i,
            offset: self.layout.offset(i),
            width: lim.shape.components(),
            kind,
            a,
            rhs,
        }
    }

    /// Norm, equilibrium residual and friction violations of `f`.
    pub(crate) fn assess(&self, f: &[f64]) -> Evaluation {
        self.assess_with(f, None)
    }

    /// [`Problem::assess`], reusing the friction figures of a scan of the same forces.
    pub(crate) fn assess_with(&self, f: &[f64], scanned: Option<&Scan>) -> Evaluation {
        // G f + w, a column of G at a time (contiguous).
        let mut r = self.w;
        for (col, &fc) in self.g.as_chunks::<6>().0.iter().zip(f) {
            for k in 0..6 {
                r[k] += col[k] * fc;
            }
        }
        let scan = match scanned {
            Some(scan) => *scan,
            None => self.scan(f),
        };
        Evaluation {
            force_norm: scan.force_norm,
            equilibrium_residual: norm(&r),
            model_violation: scan.model_violation,
            cone_violation: scan.cone_violation,
        }
    }

    /// The acceptance test every reported success must pass (`model_tolerance` in force units).
    pub(crate) fn accepts(&self, a: &Evaluation, model_tolerance: f64) -> bool {
        let eq_scale = norm(&self.w) + self.g_norm * a.force_norm;
        // Infinite forces would pass both relative tests.
        a.force_norm.is_finite()
            && a.equilibrium_residual <= EQUILIBRIUM_TOLERANCE * eq_scale
            && a.model_violation <= model_tolerance
    }

    /// Object-frame force of each contact (3 values per contact in `out`): the force rows of
    /// `G` times the local force.
    pub(crate) fn object_forces(&self, f: &[f64], out: &mut [f64]) {
        for (i, o) in out.as_chunks_mut::<3>().0.iter_mut().enumerate() {
            *o = [0.0; 3];
            for c in self.layout.range(i) {
                for (r, or) in o.iter_mut().enumerate() {
                    *or += self.g[r + 6 * c] * f[c];
                }
            }
        }
    }
}

/// 1 for sizes from [`TINY`] up (and for 0), else the power of two that brings `size` to
/// `[1, 2)`, at most `2^1000`.
fn power_of_two_scale(size: f64) -> f64 {
    if size == 0.0 || size >= TINY {
        return 1.0;
    }
    let k = (-size.log2().floor()).min(1000.0) as i32;
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// The friction set's shape of a contact model.
fn shape(model: &ContactModel) -> Shape {
    match model {
        ContactModel::Soft { .. } => Shape::Soft,
        ContactModel::Frictionless => Shape::Frictionless,
        _ => Shape::Hard,
    }
}

fn prefix(e: Error, i: usize) -> Error {
    e.prefixed(&format!("contact {i}"))
}

impl Problem {
    /// Whether a constraint label names a constraint of the current model.
    pub(crate) fn exists(&self, i: usize, kind: Kind) -> bool {
        let lim = &self.sets[i];
        match kind {
            Kind::Face(k) => (k as usize) < self.contact_faces(i),
            Kind::ConePlane { .. } => self.friction.is_cone(),
            Kind::MinNormal => lim.has_min(),
            Kind::MaxNormal => lim.has_max(),
        }
    }
}

impl Problem {
    /// For the analyses: a unit wrench the grasp cannot act along (`u^T G = 0`), when the
    /// rank is below 6.
    pub(crate) fn left_null_vector(&self) -> Option<[f64; 6]> {
        self.red.left_null_vector()
    }
}

#[cfg(test)]
impl Problem {
    /// The grasp reduced again through the SVD, whatever its condition.
    pub(crate) fn reduce_by_svd(&mut self) {
        self.red.compute_by_svd(&self.g);
        self.fp_stale = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infinite_forces_never_pass_the_acceptance_test() {
        let p = Problem::new(&[ContactModel::Hard], &Settings::default());
        let a = Evaluation {
            force_norm: f64::INFINITY,
            equilibrium_residual: f64::INFINITY,
            ..Evaluation::default()
        };
        // Both relative tests alone would pass: inf <= 1e-9 * inf.
        assert!(!p.accepts(&a, f64::INFINITY));
        assert!(p.accepts(&Evaluation::default(), 0.0));
    }

    #[test]
    fn tiny_problems_are_scaled_by_exact_powers_of_two_into_one_to_two() {
        assert_eq!(TINY, 2f64.powi(-300));
        assert_eq!(power_of_two_scale(0.0), 1.0);
        assert_eq!(power_of_two_scale(TINY), 1.0);
        assert_eq!(power_of_two_scale(1e100), 1.0);
        for size in [TINY / 3.0, 1e-200, 1e-300] {
            let s = power_of_two_scale(size);
            assert_eq!(s.to_bits() & ((1u64 << 52) - 1), 0, "{s} is a power of two");
            assert!((1.0..2.0).contains(&(size * s)), "{size} * {s}");
        }
        // Below 2^-1000 (subnormals included) the scale stops at 2^1000.
        for size in [f64::MIN_POSITIVE, 1e-310, 5e-324] {
            assert_eq!(power_of_two_scale(size), 2f64.powi(1000));
        }
    }
}
