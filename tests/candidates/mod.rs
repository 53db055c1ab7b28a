//! A grasp planner's candidate grasps, seeded: contacts on random objects, all grasps' contacts in
//! one array with offsets, one wrench per grasp. Shared by `tests/batch.rs` and
//! `benches/batch.rs` (which includes this file by path); both import the fixtures of
//! `tests/common` into their crate root, where `use super::*` finds them.

use super::*;
use graspforce::{Contact, FrictionModel};

/// Normal-force limit of the candidates' settings: wrenches far above it are infeasible.
pub const CANDIDATE_FMAX: f64 = 10.0;

/// The grasps of one batch call.
pub struct Candidates {
    pub contacts: Vec<Contact>,
    /// `num_grasps + 1` entries: grasp `g` is `contacts[offsets[g]..offsets[g + 1]]`.
    pub offsets: Vec<usize>,
    pub wrenches: Vec<[f64; 6]>,
}

impl Candidates {
    pub fn num_grasps(&self) -> usize {
        self.wrenches.len()
    }

    /// Grasp `g`'s contacts.
    pub fn grasp(&self, g: usize) -> &[Contact] {
        &self.contacts[self.offsets[g]..self.offsets[g + 1]]
    }
}

/// `count` grasps of `sizes.0..=sizes.1` contacts (friction 0.2..1.0). Wrenches: 60% balanced by
/// forces strictly inside the outer pyramid and below [`CANDIDATE_FMAX`] (feasible for the exact
/// method on the outer pyramid), 15% a thousand times heavier than any limited grasp holds
/// (infeasible), 25% a random unit wrench (either). With `hostile`, about one grasp in ten is
/// refused instead: a zero normal, `mu = 0`, a position of 1e308 or a NaN in the wrench.
pub fn candidates(seed: u64, count: usize, sizes: (usize, usize), hostile: bool) -> Candidates {
    let mut rng = SplitMix::new(seed);
    let mut c = Candidates {
        contacts: vec![],
        offsets: vec![0],
        wrenches: vec![],
    };
    for _ in 0..count {
        let object = Object::random(&mut rng);
        let n = rng.int(sizes.0, sizes.1);
        let mut contacts = random_contacts(&mut rng, &object, n, (0.2, 1.0));
        let kind = rng.uniform();
        let mut wrench = if kind < 0.6 {
            let models = limited_models(&contacts, FrictionModel::OuterPyramid);
            wrench_balanced_by(&grasp_matrix_of(&contacts), &interior_forces(&mut rng, &models, 1.0))
        } else if kind < 0.75 {
            let d = rng.unit3();
            let heavy = 1e3 * CANDIDATE_FMAX;
            [heavy * d[0], heavy * d[1], heavy * d[2], 0.0, 0.0, 0.0]
        } else {
            std::array::from_fn(|_| rng.normal())
        };
        if hostile && rng.chance(0.1) {
            let i = rng.int(0, n - 1);
            match rng.int(0, 3) {
                0 => contacts[i].normal = [0.0; 3],
                1 => contacts[i].friction = 0.0,
                2 => contacts[i].position[1] = 1e308,
                _ => wrench[rng.int(0, 5)] = f64::NAN,
            }
        }
        c.contacts.extend(contacts);
        c.offsets.push(c.contacts.len());
        c.wrenches.push(wrench);
    }
    c
}

/// The contacts' pyramids of 12 faces (`model`) with the normal force in `[0, CANDIDATE_FMAX]`.
pub fn limited_models(contacts: &[Contact], model: FrictionModel) -> Vec<ContactModel> {
    contacts
        .iter()
        .map(|c| ContactModel {
            mu_face: face_mu(model, c.friction, 12),
            fmin: 0.0,
            fmax: CANDIDATE_FMAX,
        })
        .collect()
}
