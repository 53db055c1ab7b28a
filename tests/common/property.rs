//! Random grasps for the property tests (`properties.rs`, `warm_start.rs`): contacts on a random
//! convex object, the friction model and limits, and wrenches that are feasible or too heavy by
//! construction.

use super::*;
use graspforce::{Contact, FrictionModel, Settings, SolveReport, Solver};
use proptest::prelude::ProptestConfig;
use proptest::test_runner::RngSeed;

/// A random grasp with the test's own copies of its model and grasp matrix.
#[derive(Clone, Debug)]
pub struct Grasp {
    pub contacts: Vec<Contact>,
    pub settings: Settings,
    /// `mu'` (the cone's own `mu`) and the limits of each contact.
    pub models: Vec<ContactModel>,
    pub g: Vec<f64>,
    pub scale: f64,
    pub magnitude: f64,
    pub rng: SplitMix,
}

/// The pyramid the property tests draw with a boolean.
pub fn pyramid(inner: bool) -> FrictionModel {
    if inner {
        FrictionModel::InnerPyramid
    } else {
        FrictionModel::OuterPyramid
    }
}

/// `n` contacts on a random object, friction `model` (`m` faces for the pyramids). `limits`: a
/// uniform `fmin` and `fmax` in the settings. `tame`: a near-spherical object and moderate
/// friction, for the dual gradient.
pub fn grasp(n: usize, m: u32, seed: u64, model: FrictionModel, limits: bool, tame: bool) -> Grasp {
    let mut rng = SplitMix::new(seed);
    let mut object = Object::random(&mut rng);
    let mu = if tame {
        let r = object.scale;
        object.shape = Shape::Superellipsoid {
            axes: [0; 3].map(|_| r * rng.range(0.8, 1.0)),
            p: 2.0,
        };
        (0.4, 1.0)
    } else {
        (0.05, 1.5)
    };
    let contacts = random_contacts(&mut rng, &object, n, mu);
    let magnitude = rng.log_range(-1.0, 1.0);
    let mut settings = Settings {
        friction_model: model,
        pyramid_faces: m,
        ..Settings::default()
    };
    if limits {
        settings.min_normal_force = magnitude * rng.range(0.0, 0.3);
        settings.max_normal_force = magnitude * rng.range(2.0, 4.0);
    }
    let models = contacts
        .iter()
        .map(|c| ContactModel {
            mu_face: match model {
                FrictionModel::ExactCone => c.friction,
                pyramid => face_mu(pyramid, c.friction, m),
            },
            fmin: settings.min_normal_force,
            fmax: settings.max_normal_force,
        })
        .collect();
    let g = grasp_matrix_of(&contacts);
    Grasp {
        contacts,
        settings,
        models,
        g,
        scale: object.scale,
        magnitude,
        rng,
    }
}

impl Grasp {
    /// A feasible wrench `-G f0` with `f0` strictly inside the model, and `f0`.
    pub fn feasible_wrench(&mut self) -> ([f64; 6], Vec<f64>) {
        let f0 = interior_forces(&mut self.rng, &self.models, self.magnitude);
        (wrench_balanced_by(&self.g, &f0), f0)
    }

    /// A wrench whose force is three times what the contacts can produce under `fmax` (the
    /// outer pyramid's edge bounds the cone's forces too).
    pub fn too_heavy_wrench(&mut self) -> [f64; 6] {
        let m = self.settings.pyramid_faces as f64;
        let bound: f64 = self
            .models
            .iter()
            .map(|cm| cm.fmax * (1.0 + (cm.mu_face / (std::f64::consts::PI / m).cos()).powi(2)).sqrt())
            .sum();
        let dir = self.rng.unit3();
        let t = self.rng.unit3();
        let s = self.magnitude * self.scale;
        [
            3.0 * bound * dir[0],
            3.0 * bound * dir[1],
            3.0 * bound * dir[2],
            s * t[0],
            s * t[1],
            s * t[2],
        ]
    }

    pub fn solver(&self, settings: &Settings) -> Solver {
        Solver::new(&self.contacts, settings).unwrap()
    }

    /// The same grasp with every contact moved by about `1e-3` of the object size and its normal
    /// tilted by about `1e-3` rad.
    pub fn moved(&mut self) -> Vec<Contact> {
        let (s, contacts) = (self.scale, self.contacts.clone());
        contacts
            .iter()
            .map(|c| {
                let dp = self.rng.unit3();
                let dn = self.rng.unit3();
                Contact {
                    position: std::array::from_fn(|k| c.position[k] + 1e-3 * s * dp[k]),
                    normal: std::array::from_fn(|k| c.normal[k] + 1e-3 * dn[k]),
                    ..*c
                }
            })
            .collect()
    }
}

/// 256 cases from a fixed seed.
pub fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        // Deterministic: the same grasps on every run and machine.
        rng_seed: RngSeed::Fixed(0x7072_6f70_6572_7479),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

pub fn solve(solver: &mut Solver, w: &[f64; 6]) -> SolveReport {
    solver.set_wrench(w).unwrap();
    solver.solve()
}
