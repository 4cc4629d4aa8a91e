//! Criterion benchmark of the whole reproduce computation (`fosmc_report::Comparison::run`: six methods ×
//! tracking + step test) against the same twelve experiments on one thread.
//!
//! Run with `cargo bench -p fosmc-report --bench reproduce`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use fosmc::experiment::{Experiment, ExperimentConfig};
use fosmc::Method;
use fosmc_report::{Comparison, ReproduceConfig};

fn reproduce(c: &mut Criterion) {
    let mut group = c.benchmark_group("reproduce");
    // Flat sampling: every sample is the same few iterations of a ~0.4–0.7 s routine.
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10));
    // What `fosmc reproduce` computes before writing files: six methods × (10 tracking trials + the
    // step test), on the machine's threads.
    let config = ReproduceConfig::default();
    group.bench_function("comparison_run", |b| b.iter(|| black_box(Comparison::run(&config, &|| {}).unwrap())));
    // The same twelve experiments one after the other on one thread.
    group.bench_function("experiments_sequential", |b| {
        b.iter(|| {
            for method in Method::ALL {
                black_box(Experiment::run(&ExperimentConfig::paper_tracking(method)).unwrap());
                black_box(Experiment::run(&ExperimentConfig::paper_step(method)).unwrap());
            }
        })
    });
    group.finish();
}

criterion_group!(benches, reproduce);
criterion_main!(benches);
