//! Many grasps in parallel: a planner's candidates, each with its own contacts and wrench, solved
//! on a thread pool the batch owns, with results bitwise equal to solving them one by one with a
//! fresh, cold [`Solver`] each.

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

/// Solvers each worker keeps for reuse, one per contact count (the oldest is dropped when a new
/// count needs room), so that a planner's batches of 3 to 6 contacts allocate nothing per grasp.
const CACHED_SOLVERS: usize = 8;

/// A thread pool and one solver cache per pool thread, for solving many grasps at once.
///
/// Every grasp is solved cold by a solver of the worker that picks it up: a cached solver of the
/// grasp's contact count, given the grasp's contacts ([`Solver::set_contacts`]) and reset
/// ([`Solver::reset_warm_start`]), which computes bitwise what a fresh solver computes; a new
/// solver when the worker has none of that count. So results do not depend on the thread count
/// or on which thread took which grasp.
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
/// is `contact(i)`, so the C layer converts its contacts without copying them) and wrench
/// `wrenches[g]` make grasp `g`.
pub(crate) struct Grasps<'a, C> {
    pub(crate) num_contacts: usize,
    pub(crate) contact: C,
    pub(crate) offsets: &'a [usize],
    pub(crate) wrenches: &'a [[f64; 6]],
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

    /// Solves grasp `g` (contacts `contacts[offsets[g] .. offsets[g + 1]]`, wrench `wrenches[g]`)
    /// for every `g`, in parallel.
    ///
    /// `offsets` holds `wrenches.len() + 1` entries: it starts at 0, ends at `contacts.len()` and
    /// gives each grasp 1 to [`MAX_CONTACTS`] contacts. Grasp `g`'s forces go to
    /// `forces_out[3 offsets[g] .. 3 offsets[g + 1]]` (`[fn, ft1, ft2]` per contact) as
    /// [`Solver::solve_sequence`] writes them (NaN when the solve holds none), its report to
    /// `reports_out[g]`, and its outcome to `outcomes_out[g]`: `Ok` for an optimum, otherwise the
    /// error [`crate::Status::result`] gives, or the [`Error::InvalidArgument`] of a grasp whose
    /// contacts or wrench are refused (its report is then the default, no-solve one).
    ///
    /// Returns the first grasp whose outcome is an `Err` (`None` when every grasp is optimal).
    /// `Err` only for the call's own arguments, checked before any work in this order: the
    /// count of `offsets`, the output lengths (`3 contacts.len()` forces, one report and one
    /// outcome per grasp), the offsets' values. Nothing is written then.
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
        check_len(forces_out.len(), HARD * num_contacts)?;
        check_len(reports_out.len(), num_grasps)?;
        check_len(outcomes_out.len(), num_grasps)?;
        check_offsets(offsets, num_contacts)?;
        // Every contact is a hard finger today: grasp g's forces start at 3 offsets[g]. Contact
        // models will make these the sums of the contacts' component counts.
        let mut blocks = Vec::with_capacity(num_grasps);
        let mut rest = &mut forces_out[..HARD * num_contacts];
        for g in offsets.windows(2) {
            let (block, tail) = std::mem::take(&mut rest).split_at_mut(HARD * (g[1] - g[0]));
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
                    let first = offsets[g];
                    let n = offsets[g + 1] - first;
                    *outcome = match self.solve_grasp(n, |i| contact(first + i), &wrenches[g], forces) {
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

    /// Solves one grasp cold on this worker's solver of its size; `Err` for refused inputs.
    fn solve_grasp(
        &self,
        n: usize,
        contact: impl Fn(usize) -> Contact,
        wrench: &[f64; 6],
        forces: &mut [f64],
    ) -> Result<SolveReport, Error> {
        let mut cache = self.worker();
        let solver = match cache.iter().position(|s| s.num_contacts() == n) {
            Some(k) => {
                let s = &mut cache[k];
                s.update_contacts(n, contact)?;
                s.reset_warm_start();
                s
            }
            None => {
                let s = Solver::with_contacts(&vec![ContactModel::Hard; n], contact, n, &self.settings)?;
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
