//! The grasp analyses allocate nothing after their first call on a solver (which allocates the
//! analysis workspace; the first epsilon call, the polytope's): force closure, `max_wrench`
//! (with limits), `min_friction` and the epsilon quality, for both
//! pyramids and the exact cone, on the report's grasp and on a 20-contact grasp with 64 faces,
//! through the Rust API and the C ABI.
//!
//! A counting global allocator (this file is its own test binary) counts the allocations of the
//! measuring thread only.

mod common;
use common::*;
use graspforce::ffi::*;
use graspforce::{FrictionModel, Settings, Solver};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static MEASURING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn record() {
    let _ = MEASURING.try_with(|m| {
        if m.get() {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        }
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        record();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        record();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        record();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        record();
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Heap operations this thread performs inside `f`.
fn heap_operations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    COUNT.with(|c| c.set(0));
    MEASURING.with(|m| m.set(true));
    let r = f();
    MEASURING.with(|m| m.set(false));
    (COUNT.with(|c| c.get()), r)
}

/// Every analysis once, with and without limits, along a few directions.
fn analyse(s: &mut Solver, n: usize) -> usize {
    let mut done = 0;
    for (lo, hi) in [(0.0, f64::INFINITY), (0.1, 2.0)] {
        let (lo, hi) = ([lo; graspforce::MAX_CONTACTS], [hi; graspforce::MAX_CONTACTS]);
        s.set_normal_force_limits(&lo[..n], &hi[..n]).unwrap();
        done += usize::from(s.force_closure().is_ok());
        done += usize::from(s.min_friction().is_ok());
        done += usize::from(s.epsilon_quality(graspforce::QualityNorm::L1, 0.5).is_ok());
        for d in [EX1, EX2, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]] {
            // Infeasible (an error that allocates nothing) or a value: both count.
            done += usize::from(matches!(
                s.max_wrench(&d),
                Ok(_) | Err(graspforce::Error::Infeasible(_))
            ));
        }
    }
    done
}

fn models() -> Vec<Settings> {
    [
        (FrictionModel::OuterPyramid, 8),
        (FrictionModel::InnerPyramid, 64),
        (FrictionModel::ExactCone, 12),
    ]
    .into_iter()
    .map(|(friction_model, pyramid_faces)| Settings {
        friction_model,
        pyramid_faces,
        ..Settings::default()
    })
    .collect()
}

#[test]
fn analyses_allocate_only_their_workspace_on_the_first_call() {
    let mut rng = SplitMix::new(0x616c_6c6f);
    let object = Object::random(&mut rng);
    let twenty = random_contacts(&mut rng, &object, 20, (0.2, 1.0));
    for settings in models() {
        for contacts in [report_contacts().to_vec(), twenty.clone()] {
            let mut s = Solver::new(&contacts, &settings).unwrap();
            let n = contacts.len();
            let (first, _) = heap_operations(|| s.force_closure());
            assert!(first >= 1, "the first call allocates the workspace");
            let (first, _) = heap_operations(|| s.epsilon_quality(graspforce::QualityNorm::LInfinity, 0.5));
            assert!(first >= 1, "the first epsilon call allocates the polytope");
            let (later, done) = heap_operations(|| analyse(&mut s, n));
            assert_eq!(
                later, 0,
                "{:?} {n} contacts: {later} heap operations",
                settings.friction_model
            );
            assert_eq!(done, 12);
            // Through the C ABI, on a handle of its own.
            let c: Vec<GfContact> = contacts
                .iter()
                .map(|c| GfContact {
                    position: c.position,
                    normal: c.normal,
                    tangent: c.tangent,
                    friction: c.friction,
                })
                .collect();
            let options = GfOptions {
                friction_model: settings.friction_model as u32,
                pyramid_faces: settings.pyramid_faces,
                ..gf_options_default()
            };
            // SAFETY: live handle, buffers of the lengths passed.
            unsafe {
                let mut h = std::ptr::null_mut();
                assert_eq!(gf_solver_create(c.as_ptr(), n, &options, &mut h), GfStatus::GfOk);
                let (mut closed, mut w, mut k) = (0u32, [0.0; 6], 0.0);
                gf_solver_force_closure(h, &mut closed, w.as_mut_ptr(), 6);
                let (mut lo, mut hi) = (0.0, 0.0);
                gf_solver_epsilon_quality(h, 0, 0.5, &mut lo, &mut hi);
                let (ops, _) = heap_operations(|| {
                    gf_solver_force_closure(h, &mut closed, w.as_mut_ptr(), 6);
                    gf_solver_min_friction(h, &mut k);
                    let (mut lo, mut hi) = (0.0, 0.0);
                    gf_solver_epsilon_quality(h, 0, 0.5, &mut lo, &mut hi);
                    gf_solver_max_wrench(h, EX2.as_ptr(), &mut k)
                });
                assert_eq!(ops, 0, "C ABI: {ops} heap operations");
                gf_solver_destroy(h);
            }
        }
    }
}
