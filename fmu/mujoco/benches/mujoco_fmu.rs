//! Criterion benchmarks of the MuJoCo FMU (`cargo bench -p fosmc-mujoco-fmu`, or `make bench`):
//!
//! - one `fmi2DoStep(t, 1 ms)` of `fosmc_mujoco.fmu` (the project's arm) through the `fmi` crate, against
//!   one bare `mj_step` via mujoco-rs on the same model doing what the FMU does per step (ctrl and
//!   qfrc_applied = -F(t_n) written, one `mj_step`, restart every 5000 steps), both with the torques
//!   (10, 5) N·m held (the arm's states, hence MuJoCo's work, are then the same);
//! - one closed-loop sample of controller FMU + MuJoCo FMU through the `fmi` crate (outputs → inputs,
//!   both `fmi2DoStep`s), for ismc and rfismsc; samples per second = 1 / time.
//!
//! Both FMUs restart every trial (5 s), so a long benchmark run cycles through whole trials and measures
//! their average (the fractional histories of rfismsc restart with them).

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Instant;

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
    let mut plant = start(&pi, "bench-plant", &[]);
    fmi::fmi2::instance::Common::set_real(&mut plant, &vrs(&pi, &["tau1", "tau2"]), &[10.0, 5.0]).expect("torques");
    let mut n = 0u64;
    g.bench_function("fmi2DoStep (fosmc_mujoco.fmu, fmi crate)", |b| {
        b.iter(|| {
            plant.do_step(n as f64 * 1e-3, 1e-3, true).expect("step");
            n += 1;
        })
    });
    g.finish();
}

/// The overhead ratio measured pairwise, robust to a machine shared with other work: 30 rounds of 5000
/// bare steps then 5000 `fmi2DoStep`s; the fastest round of each kind and the means (printed, not a
/// criterion figure).
fn paired_overhead(_: &mut Criterion) {
    const ROUNDS: usize = 30;
    const STEPS: u32 = 5000;
    let pi = mujoco_import();
    let mut plant = start(&pi, "paired-plant", &[]);
    fmi::fmi2::instance::Common::set_real(&mut plant, &vrs(&pi, &["tau1", "tau2"]), &[10.0, 5.0]).expect("torques");
    let mut arm = Harness::new();
    let (mut bare, mut fmu, mut n) = (Vec::with_capacity(ROUNDS), Vec::with_capacity(ROUNDS), 0u64);
    for _ in 0..ROUNDS {
        let t0 = Instant::now();
        for _ in 0..STEPS {
            arm.step(black_box([10.0, 5.0]));
        }
        arm.reset();
        bare.push(t0.elapsed().as_secs_f64() * 1e6 / f64::from(STEPS));
        let t0 = Instant::now();
        for _ in 0..STEPS {
            plant.do_step(n as f64 * 1e-3, 1e-3, true).expect("step");
            n += 1;
        }
        fmu.push(t0.elapsed().as_secs_f64() * 1e6 / f64::from(STEPS));
    }
    let min = |v: &[f64]| v.iter().copied().fold(f64::MAX, f64::min);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    println!(
        "paired, {ROUNDS} alternating rounds of {STEPS} steps: fastest round bare mj_step {:.2} µs, fmi2DoStep {:.2} µs \
         (ratio {:.2}); means {:.2} µs, {:.2} µs (ratio {:.2})",
        min(&bare),
        min(&fmu),
        min(&fmu) / min(&bare),
        mean(&bare),
        mean(&fmu),
        mean(&fmu) / mean(&bare)
    );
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

criterion_group!(benches, paired_overhead, step, closed_loop);
criterion_main!(benches);
