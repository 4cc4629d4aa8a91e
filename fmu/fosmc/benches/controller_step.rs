//! One controller sample through the FMI 2.0 interface — `fmi2SetReal` (q, q̇), `fmi2DoStep`,
//! `fmi2GetReal` (τ, e, s) driven by the `fmi` crate importer — against the native `Controller::sample` on
//! the same configuration and inputs. Both run one endless trial (`trial_length = 0`), so that a sample
//! costs the same however many the benchmark takes; ismc and rism have no memory, and fismsc/rfismsc use
//! `fast_grunwald_letnikov`, whose cost does not grow with the history.
//!
//! Run with `cargo bench -p fosmc-fmu --bench controller_step`.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Duration;

use common::{controller_import, vr, vrs};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiInstance;
use fosmc::controller::Surface;
use fosmc::{Controller, ControllerConfig, FractionalConfig, FractionalMethod, Measurement, Method, TwoLinkArm};

/// 1000 plant states of a native closed loop of `config` (fed cyclically to both sides).
fn measurements(config: &ControllerConfig) -> Vec<Measurement> {
    let mut ctl = Controller::new(config.clone()).unwrap();
    let mut plant = TwoLinkArm::paper_default();
    (0..1000)
        .map(|_| {
            let x = plant.state();
            let m = Measurement { q: x.q, dq: x.dq };
            plant.step(ctl.sample(&m, None).unwrap().tau).unwrap();
            m
        })
        .collect()
}

/// 1-based item of `value` in an FMU enumeration that lists `all` in order.
fn item<T: PartialEq>(all: &[T], value: &T) -> i32 {
    all.iter().position(|v| v == value).expect("listed") as i32 + 1
}

fn controller_step(c: &mut Criterion) {
    let import = controller_import();
    let mut group = c.benchmark_group("controller_step");
    group.warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2)).sample_size(30);
    let fast = FractionalConfig { method: FractionalMethod::FastGrunwaldLetnikov, ..FractionalConfig::default() };
    for method in [Method::Ismc, Method::Rism, Method::Fismsc, Method::Rfismsc] {
        let fractional = if method.surface() == Surface::Fractional { fast } else { FractionalConfig::default() };
        let config = ControllerConfig { trial_length: 0.0, fractional, ..ControllerConfig::for_method(method) };
        let feed = measurements(&config);
        let dt = config.sample_time;
        let name = if method.surface() == Surface::Fractional { format!("{method}_fast") } else { method.to_string() };

        let mut native = Controller::new(config.clone()).unwrap();
        let mut n = 0usize;
        group.bench_function(BenchmarkId::new("native", &name), |b| {
            b.iter(|| {
                let out = native.sample(black_box(&feed[n % feed.len()]), None).unwrap();
                n += 1;
                black_box((out.tau, out.e, out.s))
            })
        });

        let mut fmu = import.instantiate_cs(&format!("bench-{name}"), false, false).unwrap();
        let items = [item(&Method::ALL, &method), item(&FractionalMethod::ALL, &fractional.method)];
        fmu.set_integer(&[vr(&import, "method"), vr(&import, "fractional_method")], &items).unwrap();
        fmu.set_real(&[vr(&import, "trial_length")], &[0.0]).unwrap();
        FmiInstance::enter_initialization_mode(&mut fmu, None, 0.0, None).unwrap();
        FmiInstance::exit_initialization_mode(&mut fmu).unwrap();
        let inputs = vrs(&import, &["q1", "q2", "dq1", "dq2"]);
        let outputs = vrs(&import, &["tau1", "tau2", "e1", "e2", "s1", "s2"]);
        let mut out = [0.0; 6];
        let mut n = 0usize;
        group.bench_function(BenchmarkId::new("fmi2DoStep", &name), |b| {
            b.iter(|| {
                let m = &feed[n % feed.len()];
                fmu.set_real(&inputs, black_box(&[m.q[0], m.q[1], m.dq[0], m.dq[1]])).unwrap();
                fmu.do_step(n as f64 * dt, dt, true).unwrap();
                fmu.get_real(&outputs, &mut out).unwrap();
                n += 1;
                black_box(out)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, controller_step);
criterion_main!(benches);
