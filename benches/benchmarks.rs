//! Criterion benchmarks: one controller sample per method (mid-trial; the fractional methods also with
//! `fast_grunwald_letnikov`, suffix `_fast`), one plant RK4 step, one fractional-operator sample at
//! history lengths 1e3, 1e4 and 1e5 for each operator kind (and 1e6 for `fast_grunwald_letnikov`). The whole
//! reproduce computation is benchmarked in the `fosmc-report` crate (`report/benches/reproduce.rs`).
//!
//! Operators with memory get more expensive as their history grows, so a benchmark that just called
//! `sample` over and over would measure an ever longer history. The stateful benchmarks therefore clone
//! a prepared state (untimed) and time a short chunk of samples from it, growing the history by at most
//! ~1–4 % per chunk.
//!
//! Run with `cargo bench --bench benchmarks`.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use fosmc::controller::{ArmController, Method, TwoLinkController, TwoLinkControllerConfig, TwoLinkMeasurement};
use fosmc::fractional::{FractionalConfig, FractionalDerivative, FractionalMethod};
use fosmc::plant::{rk4_step, Disturbance, TwoLinkArm, TwoLinkParameters, TwoLinkState};
use fosmc::reference::JointSetpoint;

/// Time `iters` calls of `step` on fresh clones of `prepared`, `chunk` calls per clone.
fn time_in_chunks<S: Clone>(iters: u64, chunk: u64, prepared: &S, mut step: impl FnMut(&mut S, u64)) -> Duration {
    let mut total = Duration::ZERO;
    let mut done = 0;
    while done < iters {
        let n = chunk.min(iters - done);
        let mut state = prepared.clone();
        let start = Instant::now();
        for j in 0..n {
            step(&mut state, j);
        }
        total += start.elapsed();
        drop(black_box(state));
        done += n;
    }
    total
}

const MID_TRIAL: usize = 2500;
const CONTROLLER_CHUNK: u64 = 100;

/// A controller after `MID_TRIAL` closed-loop samples of trial 1 against the plant, plus the plant
/// measurements of the next samples (recorded from the same closed loop), to be fed in order.
fn mid_trial_controller(config: TwoLinkControllerConfig) -> (TwoLinkController, Vec<TwoLinkMeasurement>) {
    let mut ctl = TwoLinkController::new(config).unwrap();
    let mut plant = TwoLinkArm::paper_default();
    let mut prepared = None;
    let mut next = Vec::new();
    for n in 0..MID_TRIAL + CONTROLLER_CHUNK as usize {
        if n == MID_TRIAL {
            prepared = Some(ctl.clone());
        }
        let x = plant.state();
        let m = TwoLinkMeasurement { q: x.q, dq: x.dq };
        if n >= MID_TRIAL {
            next.push(m);
        }
        let out = ctl.sample(&m, None).unwrap();
        plant.step(out.tau).unwrap();
    }
    (prepared.unwrap(), next)
}

fn controller_sample(c: &mut Criterion) {
    let mut group = c.benchmark_group("controller_sample");
    group.warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2)).sample_size(50);
    let fast = FractionalConfig { method: FractionalMethod::FastGrunwaldLetnikov, ..FractionalConfig::default() };
    let configs = Method::ALL
        .into_iter()
        .map(|m| (m.name().to_string(), TwoLinkControllerConfig::for_method(m)))
        .chain([Method::Fism, Method::Rfism, Method::Fismsc, Method::Rfismsc].into_iter().map(|m| {
            (
                format!("{}_fast", m.name()),
                TwoLinkControllerConfig { fractional: fast, ..TwoLinkControllerConfig::for_method(m) },
            )
        }));
    for (name, config) in configs {
        let (prepared, next) = mid_trial_controller(config.clone());
        group.bench_function(BenchmarkId::from_parameter(&name), |b| {
            b.iter_custom(|iters| {
                time_in_chunks(iters, CONTROLLER_CHUNK, &prepared, |ctl, j| {
                    black_box(ctl.sample(black_box(&next[j as usize]), None).unwrap());
                })
            })
        });
        // The n-joint core over the analytic arm, handed the paper's reference.
        let mut core = ArmController::new(config.arm_config(), config.arm.scaled(config.model_scale).unwrap()).unwrap();
        let mut plant = TwoLinkArm::paper_default();
        for n in 0..MID_TRIAL {
            let x = plant.state();
            let r = config.reference.at(n as f64 * 1e-3).unwrap();
            let sp = [0, 1].map(|i| JointSetpoint { qd: r.qd[i], dqd: r.dqd[i], ddqd: r.ddqd[i] });
            let tau = core.sample(&x.q, &x.dq, Some(&sp)).unwrap().tau.clone();
            plant.step([tau[0], tau[1]]).unwrap();
        }
        let sps: Vec<_> = (0..CONTROLLER_CHUNK as usize)
            .map(|j| {
                let r = config.reference.at((MID_TRIAL + j) as f64 * 1e-3).unwrap();
                [0, 1].map(|i| JointSetpoint { qd: r.qd[i], dqd: r.dqd[i], ddqd: r.ddqd[i] })
            })
            .collect();
        group.bench_function(BenchmarkId::new("core", &name), |b| {
            b.iter_custom(|iters| {
                time_in_chunks(iters, CONTROLLER_CHUNK, &core, |ctl, j| {
                    let m = &next[j as usize];
                    black_box(ctl.sample(black_box(&m.q), black_box(&m.dq), Some(&sps[j as usize])).unwrap());
                })
            })
        });
        // The same sample peeked, then committed (direct feedthrough's order in the FMU).
        group.bench_function(BenchmarkId::new("peek_commit", &name), |b| {
            b.iter_custom(|iters| {
                time_in_chunks(iters, CONTROLLER_CHUNK, &prepared, |ctl, j| {
                    let out = ctl.peek(black_box(&next[j as usize]), None).unwrap();
                    ctl.commit(black_box(&out)).unwrap();
                })
            })
        });
    }
    group.finish();
}

fn plant_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("plant");
    group.warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    // Free motion (u = 0, no disturbance) conserves energy, so the state stays bounded however many
    // steps criterion runs.
    let mut arm =
        TwoLinkArm::new(TwoLinkParameters::default(), Disturbance::none(), TwoLinkState::tracking_start(), 1e-3)
            .unwrap();
    group.bench_function("two_link_arm_step", |b| b.iter(|| black_box(arm.step(black_box([0.0, 0.0])).unwrap())));
    let p = TwoLinkParameters::default();
    let x = TwoLinkState::tracking_start().to_array();
    group.bench_function("rk4_step", |b| {
        b.iter(|| black_box(rk4_step(&p, 0.0, black_box(&x), black_box(&[55.97, 25.42]), 1e-3)))
    });
    group.finish();
}

fn fractional_sample(c: &mut Criterion) {
    let mut group = c.benchmark_group("fractional_sample");
    group.warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2)).sample_size(30);
    let signal = |j: usize| (3.0 * j as f64 * 1e-3).sin() + 0.1;
    for method in FractionalMethod::ALL {
        // 1e6 samples of history only where a sample does not cost O(history) (1e6 direct: ≈ 0.3 ms).
        let long = if method == FractionalMethod::FastGrunwaldLetnikov { &[1_000_000usize][..] } else { &[] };
        for &history in [1_000usize, 10_000, 100_000].iter().chain(long) {
            let cfg = FractionalConfig { method, ..FractionalConfig::default() };
            let mut op = FractionalDerivative::new(0.3, 1e-3, &cfg).unwrap();
            for j in 0..history {
                op.push(signal(j));
            }
            // Grow the history by ≤ 1 % per timed chunk.
            let chunk = (history / 100).min(10_000) as u64;
            group.bench_with_input(BenchmarkId::new(method.name(), history), &op, |b, op| {
                b.iter_custom(|iters| {
                    time_in_chunks(iters, chunk, op, |op, j| {
                        black_box(op.push(black_box(signal(history + j as usize))));
                    })
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, controller_sample, plant_step, fractional_sample);
criterion_main!(benches);
