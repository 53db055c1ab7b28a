//! Many grasps in parallel: a planner's candidates, each with its own contacts (and contact
//! models) and wrench, solved on a thread pool the batch owns, with results bitwise equal to
//! solving them one by one with a fresh, cold [`Solver`] each.

use crate::domain::MAX_CONTACTS;
use crate::error::{Error, invalid};
use crate::geometry::contact::{Contact, ContactModel};
use crate::geometry::layout::HARD;
use crate::report::SolveReport;
use crate::settings::Settings;
use crate::solver::{Solver, check_len};
use rayon::prelude::*;
use std::sync::{Mutex, MutexGuard};

/// Largest thread count a batch accepts.
pub const MAX_THREADS: usize = 256;

/// Solvers each worker keeps for reuse, one per sequence of contact models (the oldest is dropped
/// when a new sequence needs room), so that a planner's batches of 3 to 6 hard contacts allocate
/// nothing per grasp.
const CACHED_SOLVERS: usize = 8;

/// A thread pool and one solver cache per pool thread, for solving many grasps at once.
///
/// Every grasp is solved cold by a solver of the worker that picks it up: a cached solver of the
/// grasp's contact models (the same kinds and torsions, contact by contact), given the grasp's
/// contacts ([`Solver::set_contacts`]) and reset ([`Solver::reset_warm_start`]), which computes
/// bitwise what a fresh solver computes; a new solver when the worker has none of those models.
/// So results do not depend on the thread count or on which thread took which grasp.
///
/// Calls take `&self`: a batch may be shared between threads, whose calls then share its pool.
///
/// ```
/// use graspforce::{Batch, Contact, Settings, SolveReport, Status};
/// let finger = |y: f64, ny: f64| Contact { position: [0.0, y, 0.0], normal: [0.0, ny, 0.0], tangent: [0.0; 3], friction: 0.5 };
/// let palm = Contact { position: [0.05, 0.0, 0.0], normal: [-1.0, 0.0, 0.0], tangent: [0.0; 3], friction: 0.5 };
/// // Two grasps: three contacts, then the two fingers alone; a weight and a twist about their axis.
/// let contacts = [finger(0.05, -1.0), finger(-0.05, 1.0), palm, finger(0.05, -1.0), finger(-0.05, 1.0)];
/// let offsets = [0, 3, 5];
/// let wrenches = [[0.0, 0.0, -1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0, 0.0]];
/// let batch = Batch::new(2, &Settings::default())?;
/// let mut forces = [0.0; 15];
/// let mut reports = [SolveReport::default(); 2];
/// let mut outcomes = [Ok(()), Ok(())];
/// let first_failure = batch.solve(&contacts, &offsets, &wrenches, &mut forces, &mut reports, &mut outcomes)?;
/// assert_eq!(reports[0].status, Status::Optimal);
/// assert!(matches!(reports[1].status, Status::Infeasible(_)));
/// assert_eq!(first_failure, Some(1));
/// assert!(forces[9..].iter().all(|f| f.is_nan()), "no forces held for the twist");
/// # Ok::<(), graspforce::Error>(())
/// ```
#[derive(Debug)]
pub struct Batch {
    settings: Settings,
    pool: rayon::ThreadPool,
    /// Indexed by the pool thread's index: only that thread locks its entry, so the locks are
    /// never contended.
    workers: Vec<Mutex<Vec<Solver>>>,
}

/// The grasps of one call: contacts `offsets[g] .. offsets[g + 1]` of the whole array (contact `i`
/// is `contact(i)`, so the C layer converts its contacts without copying them) with their models
/// and wrench `wrenches[g]` make grasp `g`.
pub(crate) struct Grasps<'a, C> {
    pub(crate) num_contacts: usize,
    pub(crate) contact: C,
    /// One model per contact; `None`: every contact is hard.
    pub(crate) models: Option<&'a [ContactModel]>,
    pub(crate) offsets: &'a [usize],
    pub(crate) wrenches: &'a [[f64; 6]],
}

/// The grasps of one [`Batch::solve_with_models`] call: every grasp's contacts in one array, one
/// model per contact, `num_grasps + 1` offsets (grasp `g` is `offsets[g] .. offsets[g + 1]`) and
/// one wrench per grasp.
#[derive(Clone, Copy, Debug)]
pub struct GraspSet<'a> {
    /// Every grasp's contacts, grasp after grasp.
    pub contacts: &'a [Contact],
    /// One model per contact, in the order of `contacts`.
    pub models: &'a [ContactModel],
    /// `wrenches.len() + 1` entries from 0 to `contacts.len()`.
    pub offsets: &'a [usize],
    /// Grasp `g`'s external wrench `[fx, fy, fz, tx, ty, tz]`.
    pub wrenches: &'a [[f64; 6]],
}

impl Batch {
    /// A batch solving with `settings` on `num_threads` threads (0: rayon's default, the
    /// `RAYON_NUM_THREADS` environment variable or else one per logical CPU), at most
    /// [`MAX_THREADS`]. Settings are validated as [`Solver::new`] does; a pool the operating
    /// system cannot start is [`Error::Internal`].
    pub fn new(num_threads: usize, settings: &Settings) -> Result<Self, Error> {
        check_thread_count(num_threads)?;
        settings.validate()?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(num_threads)
            .thread_name(|i| format!("graspforce-batch-{i}"))
            .build()
            .map_err(|e| Error::Internal(format!("the batch's thread pool did not start: {e}")))?;
        let workers = (0..pool.current_num_threads())
            .map(|_| Mutex::new(Vec::new()))
            .collect();
        Ok(Batch {
            settings: *settings,
            pool,
            workers,
        })
    }

    /// The settings every grasp is solved with.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Threads of the pool.
    pub fn num_threads(&self) -> usize {
        self.workers.len()
    }

    /// Solves grasp `g` (hard contacts `contacts[offsets[g] .. offsets[g + 1]]`, wrench
    /// `wrenches[g]`) for every `g`, in parallel: [`Batch::solve_with_models`] with every contact
    /// a [`ContactModel::Hard`], so grasp `g`'s forces are
    /// `forces_out[3 offsets[g] .. 3 offsets[g + 1]]` (`[fn, ft1, ft2]` per contact) and
    /// `forces_out` holds at least `3 contacts.len()` values.
    pub fn solve(
        &self,
        contacts: &[Contact],
        offsets: &[usize],
        wrenches: &[[f64; 6]],
        forces_out: &mut [f64],
        reports_out: &mut [SolveReport],
        outcomes_out: &mut [Result<(), Error>],
    ) -> Result<Option<usize>, Error> {
        let grasps = Grasps {
            num_contacts: contacts.len(),
            contact: |i: usize| contacts[i],
            models: None,
            offsets,
            wrenches,
        };
        self.solve_with(grasps, forces_out, reports_out, outcomes_out)
    }

    /// Solves every grasp of `grasps` in parallel (grasp `g`: contacts
    /// `contacts[offsets[g] .. offsets[g + 1]]` with the models of the same range, wrench
    /// `wrenches[g]`), each bitwise as a fresh [`Solver::with_models`] of the grasp would solve
    /// it cold.
    ///
    /// `grasps.models` holds one model per contact. `grasps.offsets` holds
    /// `grasps.wrenches.len() + 1` entries: it starts at 0, ends at `grasps.contacts.len()` and
    /// gives each grasp 1 to [`MAX_CONTACTS`] contacts. The forces are laid out contact by
    /// contact, each contact's components as its model defines them (3 hard, 4 soft, 1
    /// frictionless): grasp `g`'s forces go to `forces_out[s[g] .. s[g + 1]]` with `s` =
    /// [`force_offsets`]`(models, offsets)`, as [`Solver::solve_sequence`] writes them (NaN when
    /// the solve holds none); its report to `reports_out[g]`, and its outcome to
    /// `outcomes_out[g]`: `Ok` for an optimum, otherwise the error [`crate::Status::result`]
    /// gives, or the [`Error::InvalidArgument`] of a grasp whose contacts, models (a soft
    /// contact's torsion) or wrench are refused (its report is then the default, no-solve one).
    ///
    /// Returns the first grasp whose outcome is an `Err` (`None` when every grasp is optimal).
    /// `Err` only for the call's own arguments, checked before any work in this order: the
    /// count of `offsets`, the count of `models`, the output lengths (`s[num_grasps]` forces,
    /// one report and one outcome per grasp), the offsets' values. Nothing is written then.
    ///
    /// ```
    /// use graspforce::{Batch, Contact, ContactModel, GraspSet, Settings, SolveReport, Status};
    /// let finger = |y: f64, ny: f64| Contact { position: [0.0, y, 0.0], normal: [0.0, ny, 0.0], tangent: [0.0; 3], friction: 0.5 };
    /// // Two soft fingers hold a twist about their axis that two hard ones cannot.
    /// let contacts = [finger(0.05, -1.0), finger(-0.05, 1.0), finger(0.05, -1.0), finger(-0.05, 1.0)];
    /// let soft = ContactModel::Soft { torsion: 0.01 };
    /// let models = [soft, soft, ContactModel::Hard, ContactModel::Hard];
    /// let offsets = [0, 2, 4];
    /// let twist = [0.0, 0.0, 0.0, 0.0, 0.001, 0.0];
    /// let grasps = GraspSet { contacts: &contacts, models: &models, offsets: &offsets, wrenches: &[twist; 2] };
    /// let starts = graspforce::force_offsets(&models, &offsets)?;
    /// assert_eq!(starts, [0, 8, 14]);
    /// let batch = Batch::new(2, &Settings::default())?;
    /// let mut forces = vec![0.0; starts[2]];
    /// let mut reports = [SolveReport::default(); 2];
    /// let mut outcomes = [Ok(()), Ok(())];
    /// assert_eq!(batch.solve_with_models(grasps, &mut forces, &mut reports, &mut outcomes)?, Some(1));
    /// assert_eq!(reports[0].status, Status::Optimal);
    /// assert!(matches!(reports[1].status, Status::Infeasible(_)));
    /// # Ok::<(), graspforce::Error>(())
    /// ```
    pub fn solve_with_models(
        &self,
        grasps: GraspSet<'_>,
        forces_out: &mut [f64],
        reports_out: &mut [SolveReport],
        outcomes_out: &mut [Result<(), Error>],
    ) -> Result<Option<usize>, Error> {
        let GraspSet {
            contacts,
            models,
            offsets,
            wrenches,
        } = grasps;
        let grasps = Grasps {
            num_contacts: contacts.len(),
            contact: |i: usize| contacts[i],
            models: Some(models),
            offsets,
            wrenches,
        };
        self.solve_with(grasps, forces_out, reports_out, outcomes_out)
    }

    /// [`Batch::solve`] over any representation of the contacts.
    pub(crate) fn solve_with<C: Fn(usize) -> Contact + Sync>(
        &self,
        grasps: Grasps<'_, C>,
        forces_out: &mut [f64],
        reports_out: &mut [SolveReport],
        outcomes_out: &mut [Result<(), Error>],
    ) -> Result<Option<usize>, Error> {
        let Grasps {
            num_contacts,
            ref contact,
            models,
            offsets,
            wrenches,
        } = grasps;
        let num_grasps = wrenches.len();
        if offsets.len() != num_grasps + 1 {
            return invalid(format!(
                "{} offsets for {num_grasps} grasps (num_grasps + 1 = {} expected)",
                offsets.len(),
                num_grasps + 1
            ));
        }
        if let Some(m) = models
            && m.len() != num_contacts
        {
            return invalid(format!("{} contact models given for {num_contacts} contacts", m.len()));
        }
        let num_forces = models.map_or(HARD * num_contacts, |m| m.iter().map(ContactModel::components).sum());
        check_len(forces_out.len(), num_forces)?;
        check_len(reports_out.len(), num_grasps)?;
        check_len(outcomes_out.len(), num_grasps)?;
        check_offsets(offsets, num_contacts)?;
        let starts = component_offsets(models, offsets);
        let mut blocks = Vec::with_capacity(num_grasps);
        let mut rest = &mut forces_out[..num_forces];
        for s in starts.windows(2) {
            let (block, tail) = std::mem::take(&mut rest).split_at_mut(s[1] - s[0]);
            blocks.push(block);
            rest = tail;
        }
        self.pool.install(|| {
            blocks
                .into_par_iter()
                .zip(reports_out[..num_grasps].par_iter_mut())
                .zip(outcomes_out[..num_grasps].par_iter_mut())
                .enumerate()
                .for_each(|(g, ((forces, report), outcome))| {
                    let range = offsets[g]..offsets[g + 1];
                    let first = range.start;
                    let grasp_models = models.map(|m| &m[range.clone()]);
                    let grasp = |i| contact(first + i);
                    *outcome = match self.solve_grasp(range.len(), grasp_models, grasp, &wrenches[g], forces) {
                        Ok(r) => {
                            *report = r;
                            r.status.result()
                        }
                        Err(e) => {
                            forces.fill(f64::NAN);
                            *report = SolveReport::default();
                            Err(e)
                        }
                    };
                })
        });
        Ok(outcomes_out[..num_grasps].iter().position(Result::is_err))
    }

    /// Solves one grasp of `n` contacts (with `models`, `None`: all hard) cold on this worker's
    /// solver of those models; `Err` for refused inputs.
    fn solve_grasp(
        &self,
        n: usize,
        models: Option<&[ContactModel]>,
        contact: impl Fn(usize) -> Contact,
        wrench: &[f64; 6],
        forces: &mut [f64],
    ) -> Result<SolveReport, Error> {
        let fits = |s: &Solver| match models {
            Some(m) => s.models() == m,
            None => s.num_contacts() == n && s.layout().all_hard(),
        };
        let mut cache = self.worker();
        let solver = match cache.iter().position(fits) {
            Some(k) => {
                let s = &mut cache[k];
                s.update_contacts(n, contact)?;
                s.reset_warm_start();
                s
            }
            None => {
                let hard;
                let models = match models {
                    Some(m) => m,
                    None => {
                        hard = vec![ContactModel::Hard; n];
                        &hard
                    }
                };
                let s = Solver::with_contacts(models, contact, n, &self.settings)?;
                if cache.len() == CACHED_SOLVERS {
                    cache.remove(0);
                }
                cache.push(s);
                cache.last_mut().expect("just pushed")
            }
        };
        solver.set_wrench(wrench)?;
        Ok(solver.solve_step(forces))
    }

    /// The calling pool thread's solver cache. After a panic in a solve (which rayon passes on
    /// to the caller) the cache may hold a half-updated solver: it is emptied.
    fn worker(&self) -> MutexGuard<'_, Vec<Solver>> {
        let index = rayon::current_thread_index().expect("grasps are solved on the batch's own pool");
        let slot = &self.workers[index];
        slot.lock().unwrap_or_else(|poisoned| {
            let mut cache = poisoned.into_inner();
            cache.clear();
            slot.clear_poison();
            cache
        })
    }
}

/// Where each grasp's forces start in the flat force output of [`Batch::solve_with_models`]:
/// `offsets.len()` entries, entry `g` the components of every contact before `offsets[g]`
/// (`models[i].components()` summed), so grasp `g`'s forces are `s[g] .. s[g + 1]` and the
/// output holds `s[num_grasps]` values. `offsets` is checked as the batch checks it (at least
/// one entry, from 0 to `models.len()`, each grasp 1 to [`MAX_CONTACTS`] contacts).
pub fn force_offsets(models: &[ContactModel], offsets: &[usize]) -> Result<Vec<usize>, Error> {
    if offsets.is_empty() {
        return invalid("no offsets (num_grasps + 1 >= 1 expected)");
    }
    check_offsets(offsets, models.len())?;
    Ok(component_offsets(Some(models), offsets))
}

/// The force offsets of checked `offsets` (`None`: every contact hard, 3 components).
fn component_offsets(models: Option<&[ContactModel]>, offsets: &[usize]) -> Vec<usize> {
    let components = |range: std::ops::Range<usize>| match models {
        Some(m) => m[range].iter().map(ContactModel::components).sum(),
        None => HARD * range.len(),
    };
    let mut starts = Vec::with_capacity(offsets.len());
    starts.push(0);
    for w in offsets.windows(2) {
        starts.push(starts[starts.len() - 1] + components(w[0]..w[1]));
    }
    starts
}

/// `InvalidArgument` unless `num_threads <=` [`MAX_THREADS`].
pub(crate) fn check_thread_count(num_threads: usize) -> Result<(), Error> {
    if num_threads > MAX_THREADS {
        return invalid(format!("num_threads = {num_threads} (must be 0..={MAX_THREADS})"));
    }
    Ok(())
}

/// `InvalidArgument` unless `offsets` starts at 0, ends at `num_contacts` and gives every grasp 1
/// to [`MAX_CONTACTS`] contacts.
fn check_offsets(offsets: &[usize], num_contacts: usize) -> Result<(), Error> {
    if offsets[0] != 0 {
        return invalid(format!("offsets[0] = {} (must be 0)", offsets[0]));
    }
    for (g, w) in offsets.windows(2).enumerate() {
        if w[1] <= w[0] || w[1] - w[0] > MAX_CONTACTS {
            return invalid(format!(
                "offsets[{g}] = {}, offsets[{}] = {}: grasp {g} must have 1..={MAX_CONTACTS} contacts",
                w[0],
                g + 1,
                w[1]
            ));
        }
    }
    let last = offsets[offsets.len() - 1];
    if last != num_contacts {
        return invalid(format!(
            "offsets[{}] = {last} (must be num_contacts = {num_contacts})",
            offsets.len() - 1
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A worker whose cache a panic left locked (poisoned) empties it and solves on, bitwise as
    /// before.
    #[test]
    fn a_poisoned_worker_cache_is_emptied_and_the_batch_solves_on() {
        let finger = |y: f64, ny: f64| Contact {
            position: [0.0, y, 0.0],
            normal: [0.0, ny, 0.0],
            tangent: [0.0; 3],
            friction: 0.5,
        };
        let palm = Contact {
            position: [0.05, 0.0, 0.0],
            normal: [-1.0, 0.0, 0.0],
            tangent: [0.0; 3],
            friction: 0.5,
        };
        let contacts = [finger(0.05, -1.0), finger(-0.05, 1.0), palm];
        let wrench = [[0.1, 0.2, -1.0, 0.01, 0.0, 0.02]];
        let batch = Batch::new(1, &Settings::default()).unwrap();
        let solve = || {
            let (mut f, mut r, mut o) = ([0.0; 9], [SolveReport::default()], [Ok(())]);
            batch
                .solve(&contacts, &[0, 3], &wrench, &mut f, &mut r, &mut o)
                .unwrap();
            (f.map(f64::to_bits), format!("{r:?}"), o)
        };
        let before = solve();
        assert_eq!(batch.workers[0].lock().unwrap().len(), 1, "the worker keeps its solver");
        std::thread::scope(|s| {
            let poisoner = s.spawn(|| {
                let _cache = batch.workers[0].lock().unwrap();
                panic!("a solve panicked");
            });
            assert!(poisoner.join().is_err());
        });
        assert!(batch.workers[0].is_poisoned());
        assert_eq!(solve(), before);
        assert!(!batch.workers[0].is_poisoned());
        assert_eq!(batch.workers[0].lock().unwrap().len(), 1, "one new solver");
    }
}
