//! No allocation per sample: once the first trial has grown the buffers it keeps (the full-memory
//! fractional operators' histories keep their capacity across trial restarts), a sample of the n-joint
//! [`ArmController`] or of the two-link [`TwoLinkController`] allocates nothing, for every method. Counted with
//! a global allocator that counts this thread's allocations while a flag is set.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use fosmc::nominal::NominalModel;
use fosmc::{
    ArmController, ArmControllerConfig, Method, TwoLinkController, TwoLinkControllerConfig, TwoLinkMeasurement,
};

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.with(|a| a.set(a.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.with(|a| a.set(a.get() + 1));
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    ALLOCATIONS.with(|a| a.set(0));
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCATIONS.with(Cell::get)
}

/// A decoupled six-joint arm, `τ_i = m_i a_i + g_i cos q_i`.
struct Diagonal;

impl NominalModel for Diagonal {
    fn dof(&self) -> usize {
        6
    }
    fn inverse_dynamics(&mut self, q: &[f64], _dq: &[f64], a: &[f64], tau: &mut [f64]) -> fosmc::Result<()> {
        for i in 0..6 {
            tau[i] = (1.0 + i as f64) * a[i] + 9.8 * q[i].cos();
        }
        Ok(())
    }
}

const SAMPLES: usize = 200;

fn measured(n: usize, joints: usize) -> (Vec<f64>, Vec<f64>) {
    let t = (n % SAMPLES) as f64 * 1e-3;
    (0..joints)
        .map(|i| (0.5 * (3.0 * t).sin() + 0.01 * (17.0 * t + i as f64).sin(), 1.5 * (3.0 * t).cos() + 0.1 * i as f64))
        .unzip()
}

#[test]
fn n_joint_samples_do_not_allocate() {
    for method in Method::ALL {
        let cfg =
            ArmControllerConfig { trial_length: SAMPLES as f64 * 1e-3, ..ArmControllerConfig::for_joints(method, 6) };
        let mut ctl = ArmController::new(cfg, Diagonal).unwrap();
        let inputs: Vec<_> = (0..3 * SAMPLES).map(|n| measured(n, 6)).collect();
        let first = allocations(|| {
            for (q, dq) in &inputs[..SAMPLES] {
                ctl.sample(q, dq, None).unwrap();
            }
        });
        // The counter works: the full-memory operators grow their histories in the first trial.
        if method.surface() == fosmc::controller::Surface::Fractional
            || method.reaching_law() == fosmc::controller::ReachingLaw::Fractional
        {
            assert!(first > 0, "{method}: the first trial grows the fractional histories");
        }
        let count = allocations(|| {
            for (q, dq) in &inputs[SAMPLES..] {
                ctl.sample(q, dq, None).unwrap();
            }
        });
        assert_eq!(count, 0, "{method}: allocations in trials 2 and 3");
        assert_eq!(ctl.trial(), 4);
    }
}

#[test]
fn two_link_samples_do_not_allocate() {
    for method in Method::ALL {
        let mut ctl = TwoLinkController::new(TwoLinkControllerConfig {
            trial_length: SAMPLES as f64 * 1e-3,
            ..TwoLinkControllerConfig::for_method(method)
        })
        .unwrap();
        let inputs: Vec<TwoLinkMeasurement> = (0..3 * SAMPLES)
            .map(|n| {
                let (q, dq) = measured(n, 2);
                TwoLinkMeasurement { q: [q[0], q[1]], dq: [dq[0], dq[1]] }
            })
            .collect();
        for m in &inputs[..SAMPLES] {
            ctl.sample(m, None).unwrap();
        }
        let count = allocations(|| {
            for m in &inputs[SAMPLES..] {
                ctl.sample(m, None).unwrap();
            }
        });
        assert_eq!(count, 0, "{method}: allocations in trials 2 and 3");
    }
}
