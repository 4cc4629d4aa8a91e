//! Criterion benchmarks of the MuJoCo FMU (`cargo bench -p fosmc-mujoco-fmu`, or `make bench`):
//!
//! - one `fmi2DoStep(t, 1 ms)` of `fosmc_mujoco.fmu` (the project's arm) through the `fmi` crate, against
//!   one bare `mj_step` via mujoco-rs on the same model doing what the FMU does per step (ctrl and
//!   qfrc_applied = -F(t_n) written, one `mj_step`, restart every 5000 steps);
//! - one closed-loop sample of controller FMU + MuJoCo FMU through the `fmi` crate (outputs → inputs,
//!   both `fmi2DoStep`s), for ismc and rfismsc; samples per second = 1 / time.
//!
//! Both FMUs restart every trial (5 s), so a long benchmark run cycles through whole trials and measures
//! their average (the fractional histories of rfismsc restart with them).

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use common::*;
use criterion::{criterion_group, criterion_main, Criterion};
use fmi::fmi2::instance::CoSimulation;

fn step(c: &mut Criterion) {
    let mut g = c.benchmark_group("mujoco_step");
    let mut arm = Harness::new();
    g.bench_function("bare mj_step (mujoco-rs)", |b| {
        b.iter(|| {
            arm.step(black_box([10.0, 5.0]));
            if arm.k == 5000 {
                arm.reset();
            }
        })
    });
    let pi = mujoco_import();
    let plant = start(&pi, "bench-plant", &[]);
    let mut n = 0u64;
    g.bench_function("fmi2DoStep (fosmc_mujoco.fmu, fmi crate)", |b| {
        b.iter(|| {
            plant.do_step(n as f64 * 1e-3, 1e-3, true).expect("step");
            n += 1;
        })
    });
    g.finish();
}

fn closed_loop(c: &mut Criterion) {
    let (ci, pi) = (controller_import(), mujoco_import());
    let mut g = c.benchmark_group("closed_loop_sample");
    for (name, method) in [("ismc", 1), ("rfismsc", 6)] {
        let mut l = Loop::new(&ci, &pi, &format!("bench-{name}"), method);
        g.bench_function(format!("controller FMU + MuJoCo FMU, {name}"), |b| b.iter(|| black_box(l.sample(1e-3))));
    }
    g.finish();
}

criterion_group!(benches, step, closed_loop);
criterion_main!(benches);
