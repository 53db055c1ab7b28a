//! Bad input through the C ABI for the batch functions of contact models,
//! `gf_batch_solve_with_models` and `gf_batch_force_offsets`: every pointer NULL (in argument
//! order), the counts, an unknown kind, the lengths, the offsets' values, one mistake or several
//! at once, the first in the documented order deciding the status and the message; a failed
//! call writes nothing. A refused torsion fails its grasp only.

mod common;
use common::*;
use graspforce::ffi::*;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

const OK: GfStatus = GfStatus::GfOk;
const INVALID: GfStatus = GfStatus::GfInvalidArgument;
const NULL: GfStatus = GfStatus::GfNullPointer;
const SHORT: GfStatus = GfStatus::GfBufferTooSmall;

/// Two grasps of the report's three contacts: soft, frictionless, hard, then hard, soft, soft
/// (8 and 11 components: force offsets 0, 8, 19).
fn models() -> Vec<GfContactModel> {
    let (hard, soft, palm) = (
        GfContactModel { kind: 0, torsion: 0.0 },
        GfContactModel { kind: 1, torsion: 0.1 },
        GfContactModel { kind: 2, torsion: 0.0 },
    );
    vec![soft, palm, hard, hard, soft, soft]
}

/// One mistaken call: pointers named in `nulls` NULL, models and offsets as given, and the
/// lengths of forces, reports and statuses.
struct Call {
    nulls: &'static [&'static str],
    models: Vec<GfContactModel>,
    num_contacts: usize,
    offsets: Vec<usize>,
    num_grasps: usize,
    lengths: [usize; 3],
}

impl Call {
    fn good() -> Self {
        Call {
            nulls: &[],
            models: models(),
            num_contacts: 6,
            offsets: vec![0, 3, 6],
            num_grasps: 2,
            lengths: [19, 2, 2],
        }
    }

    fn pick<T>(&self, name: &str, p: *const T) -> *const T {
        if self.nulls.contains(&name) { null() } else { p }
    }

    fn pick_mut<T>(&self, name: &str, p: *mut T) -> *mut T {
        if self.nulls.contains(&name) { null_mut() } else { p }
    }

    /// `gf_batch_solve_with_models` on `batch` with sentinel-filled outputs, which a call that
    /// does not return `GF_OK` must leave untouched.
    fn solve(&self, batch: *mut GfBatch) -> (GfStatus, Vec<f64>, Vec<u32>) {
        let contacts: Vec<GfContact> = report_contacts().iter().cycle().take(6).map(GfContact::from).collect();
        let wrenches = [EX1, EX2];
        let (mut f, mut r, mut s) = (vec![7.0; 19], vec![GfReport::default(); 2], vec![99u32; 2]);
        let models = self.pick("models", self.models.as_ptr());
        // SAFETY: every pointer is NULL or a buffer at least as long as its count or length (6
        // contacts and models, 19 forces, 2 reports and statuses; the cases never pass more).
        let status = unsafe {
            gf_batch_solve_with_models(
                batch,
                self.pick("contacts", contacts.as_ptr()),
                models,
                self.num_contacts,
                self.pick("offsets", self.offsets.as_ptr()),
                self.num_grasps,
                self.pick("wrenches", wrenches.as_ptr().cast()),
                self.pick_mut("out_forces", f.as_mut_ptr()),
                self.lengths[0],
                self.pick_mut("out_reports", r.as_mut_ptr()),
                self.lengths[1],
                self.pick_mut("out_statuses", s.as_mut_ptr()),
                self.lengths[2],
            )
        };
        if status != OK {
            assert!(f.iter().all(|&x| x == 7.0), "forces written on failure");
            assert!(
                r.iter().all(|x| *x == GfReport::default()),
                "reports written on failure"
            );
            assert!(s.iter().all(|&x| x == 99), "statuses written on failure");
        }
        (status, f, s)
    }

    /// `gf_batch_force_offsets` with the call's models and offsets, `len` entries of output.
    fn force_offsets(&self, len: usize) -> (GfStatus, Vec<usize>) {
        let mut out = vec![99usize; 3];
        // SAFETY: as in `solve`; `out` holds 3 values, the cases never pass more.
        let status = unsafe {
            gf_batch_force_offsets(
                self.pick("models", self.models.as_ptr()),
                self.num_contacts,
                self.pick("offsets", self.offsets.as_ptr()),
                self.num_grasps,
                self.pick_mut("out_force_offsets", out.as_mut_ptr()),
                len,
            )
        };
        if status != OK {
            assert!(out.iter().all(|&x| x == 99), "offsets written on failure");
        }
        (status, out)
    }
}

fn message(b: *const GfBatch) -> String {
    // SAFETY: `b` is NULL or live; the message is a NUL-terminated string the library owns.
    unsafe { CStr::from_ptr(gf_batch_last_error(b)) }
        .to_string_lossy()
        .into_owned()
}

fn with(edit: impl FnOnce(&mut Call)) -> Call {
    let mut c = Call::good();
    edit(&mut c);
    c
}

/// (name, call, status, words of the message)
fn cases() -> Vec<(&'static str, Call, GfStatus, &'static str)> {
    let unknown = |c: &mut Call| c.models[4].kind = 3;
    vec![
        (
            "NULL contacts before NULL models",
            with(|c| c.nulls = &["contacts", "models"]),
            NULL,
            "`contacts`",
        ),
        (
            "NULL models before NULL offsets",
            with(|c| c.nulls = &["models", "offsets"]),
            NULL,
            "`models`",
        ),
        ("NULL offsets", with(|c| c.nulls = &["offsets"]), NULL, "`offsets`"),
        ("NULL wrenches", with(|c| c.nulls = &["wrenches"]), NULL, "`wrenches`"),
        (
            "NULL out_forces",
            with(|c| c.nulls = &["out_forces"]),
            NULL,
            "`out_forces`",
        ),
        (
            "NULL out_reports",
            with(|c| c.nulls = &["out_reports"]),
            NULL,
            "`out_reports`",
        ),
        (
            "NULL out_statuses before a count",
            with(|c| {
                c.nulls = &["out_statuses"];
                c.num_grasps = GF_MAX_BATCH_SIZE + 1;
            }),
            NULL,
            "`out_statuses`",
        ),
        (
            "num_grasps before num_contacts",
            with(|c| {
                c.num_grasps = GF_MAX_BATCH_SIZE + 1;
                c.num_contacts = usize::MAX;
            }),
            INVALID,
            "num_grasps = 4294967296",
        ),
        (
            "num_contacts before a kind",
            with(|c| {
                c.num_grasps = 0;
                unknown(c);
            }),
            INVALID,
            "num_contacts = 6: 0 grasps hold at most 0 contacts",
        ),
        (
            "a kind before the lengths",
            with(|c| {
                unknown(c);
                c.lengths = [0, 0, 0];
            }),
            INVALID,
            "contact 4: contact model kind 3",
        ),
        (
            "forces length (the components) before reports length",
            with(|c| c.lengths = [18, 1, 1]),
            SHORT,
            "19 values needed, 18 given",
        ),
        (
            "reports length",
            with(|c| c.lengths = [19, 1, 2]),
            SHORT,
            "2 values needed, 1 given",
        ),
        (
            "statuses length",
            with(|c| c.lengths = [19, 2, 1]),
            SHORT,
            "2 values needed, 1 given",
        ),
        (
            "lengths before offsets",
            with(|c| {
                c.offsets = vec![1, 3, 6];
                c.lengths = [19, 2, 1];
            }),
            SHORT,
            "2 values needed, 1 given",
        ),
        (
            "offsets[0]",
            with(|c| c.offsets = vec![1, 3, 6]),
            INVALID,
            "offsets[0] = 1",
        ),
        (
            "an empty grasp",
            with(|c| c.offsets = vec![0, 0, 6]),
            INVALID,
            "grasp 0 must have",
        ),
        (
            "offsets' end",
            with(|c| c.offsets = vec![0, 3, 5]),
            INVALID,
            "offsets[2] = 5",
        ),
    ]
}

#[test]
fn every_mistake_of_a_mixed_batch_is_reported_in_the_documented_order() {
    let mut b = std::ptr::null_mut();
    // SAFETY: a valid out-pointer; the handle is destroyed at the end.
    assert_eq!(unsafe { gf_batch_create(1, null(), &mut b) }, OK);
    for (name, call, status, says) in cases() {
        let (got, _, _) = call.solve(b);
        assert_eq!(got, status, "{name}: {}", message(b));
        assert!(message(b).contains(says), "{name}: {}", message(b));
    }
    // The handle first of all.
    let (got, _, _) = with(|c| c.nulls = &["contacts"]).solve(std::ptr::null_mut());
    assert_eq!(got, NULL);
    assert!(message(null()).contains("`batch`"), "{}", message(null()));
    // A good call, then a refused torsion: its grasp fails, the other solves.
    let (got, f, s) = Call::good().solve(b);
    assert_eq!(got, OK, "{}", message(b));
    assert!(f.iter().all(|x| x.is_finite()) && s == [OK as u32, OK as u32], "{s:?}");
    for torsion in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e101] {
        let (got, f, s) = with(|c| c.models[5].torsion = torsion).solve(b);
        assert_eq!((got, s[0], s[1]), (OK, OK as u32, INVALID as u32), "torsion {torsion}");
        assert!(f[8..].iter().all(|x| x.is_nan()) && f[..8].iter().all(|x| x.is_finite()));
        assert!(
            message(b).starts_with("grasp 1: invalid argument: contact 2: soft contact torsion"),
            "{}",
            message(b)
        );
    }
    // SAFETY: the live handle of the test, destroyed once.
    unsafe { gf_batch_destroy(b) };
}

#[test]
fn force_offsets_check_their_arguments_in_the_same_order() {
    let (got, out) = Call::good().force_offsets(3);
    assert_eq!((got, out), (OK, vec![0, 8, 19]));
    // The torsion is not read.
    let (got, out) = with(|c| c.models[1].torsion = f64::NAN).force_offsets(3);
    assert_eq!((got, out), (OK, vec![0, 8, 19]));
    let cases: [(&str, Call, usize, GfStatus, &str); 8] = [
        (
            "NULL models before NULL offsets",
            with(|c| c.nulls = &["models", "offsets"]),
            3,
            NULL,
            "`models`",
        ),
        ("NULL offsets", with(|c| c.nulls = &["offsets"]), 3, NULL, "`offsets`"),
        (
            "NULL output before a count",
            with(|c| {
                c.nulls = &["out_force_offsets"];
                c.num_grasps = GF_MAX_BATCH_SIZE + 1;
            }),
            3,
            NULL,
            "`out_force_offsets`",
        ),
        (
            "num_grasps",
            with(|c| c.num_grasps = GF_MAX_BATCH_SIZE + 1),
            3,
            INVALID,
            "num_grasps = 4294967296",
        ),
        (
            "num_contacts",
            with(|c| c.num_grasps = 0),
            1,
            INVALID,
            "num_contacts = 6",
        ),
        (
            "a kind before the length",
            with(|c| c.models[0].kind = 9),
            2,
            INVALID,
            "contact 0: contact model kind 9",
        ),
        (
            "the length before the offsets",
            with(|c| c.offsets = vec![0, 4, 6]),
            2,
            SHORT,
            "3 values needed, 2 given",
        ),
        (
            "the offsets",
            with(|c| c.offsets = vec![0, 4, 4]),
            3,
            INVALID,
            "grasp 1 must have",
        ),
    ];
    for (name, call, len, status, says) in cases {
        let (got, _) = call.force_offsets(len);
        assert_eq!(got, status, "{name}: {}", message(null()));
        assert!(message(null()).contains(says), "{name}: {}", message(null()));
    }
}
