//! One controller sample through the FMI 2.0 interface — `fmi2SetReal` (q, q̇), `fmi2DoStep`,
//! `fmi2GetReal` (τ, e, s) driven by the `fmi` crate importer — against the native `TwoLinkController::sample` on
//! the same configuration and inputs. Both run one endless trial (`trial_length = 0`), so that a sample
//! costs the same however many the benchmark takes; ismc and rism have no memory, and fismsc/rfismsc use
//! `fast_grunwald_letnikov`, whose cost does not grow with the history.
//!
//! `direct/*` runs the same cycle through this crate's own `fmi2*` functions, called directly (no importer,
//! no shared library): FMI minus direct is what the importer costs. `floor/*` are the calls that do
//! nothing: `fmi2GetTypesPlatform` through the importer (its own cost per call: a function pointer, a
//! status conversion; here a string conversion too) and `fmi2GetReal` of no values through the importer
//! and directly (the guard every call passes: instance check, state machine, panic catching, status).
//!
//! Run with `cargo bench -p fosmc-fmu --bench controller_step`.

#[path = "../tests/common/mod.rs"]
mod common;

use std::ffi::CString;
use std::hint::black_box;
use std::ptr::{null, null_mut};
use std::time::Duration;

use common::{controller_import, measurements, vr, vrs};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiInstance};
use fmu_glue::ffi::types::{Fmi2CallbackFunctions, Fmi2Component, Fmi2Status, FMI2_CO_SIMULATION, FMI2_TRUE};
use fosmc::controller::Surface;
use fosmc::{
    FractionalConfig, FractionalMethod, Method, TwoLinkArm, TwoLinkController, TwoLinkControllerConfig,
    TwoLinkMeasurement,
};

/// 1-based item of `value` in an FMU enumeration that lists `all` in order.
fn item<T: PartialEq>(all: &[T], value: &T) -> i32 {
    all.iter().position(|v| v == value).expect("listed") as i32 + 1
}

/// `fmi2OK`, or the benchmark stops naming the call.
fn ok(status: Fmi2Status, what: &str) {
    assert_eq!(status, Fmi2Status::Ok, "{what}");
}

/// An instance of the controller FMU of this crate's own `fmi2*` functions (the rlib linked into the
/// benchmark, not the FMU's shared library), initialized with `method` and `items` as the FMI one.
fn direct_instance(guid: &str, name: &str, import_vrs: (&[u32], &[u32]), items: &[i32]) -> Fmi2Component {
    let (guid, name) = (CString::new(guid).unwrap(), CString::new(name).unwrap());
    let callbacks = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    let (int_vrs, real_vrs) = import_vrs;
    // SAFETY: the arguments are as FMI 2.0 specifies them: NUL-terminated strings, a callbacks struct that
    // outlives the call (a NULL logger is accepted), arrays of the lengths passed.
    unsafe {
        let c = fosmc_fmu_cdylib::fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null(), "fmi2Instantiate");
        ok(fosmc_fmu_cdylib::fmi2SetInteger(c, int_vrs.as_ptr(), int_vrs.len(), items.as_ptr()), "fmi2SetInteger");
        ok(fosmc_fmu_cdylib::fmi2SetReal(c, real_vrs.as_ptr(), real_vrs.len(), [0.0].as_ptr()), "fmi2SetReal");
        ok(fosmc_fmu_cdylib::fmi2EnterInitializationMode(c), "fmi2EnterInitializationMode");
        ok(fosmc_fmu_cdylib::fmi2ExitInitializationMode(c), "fmi2ExitInitializationMode");
        c
    }
}

fn controller_step(c: &mut Criterion) {
    let import = controller_import();
    let mut group = c.benchmark_group("controller_step");
    group.warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2)).sample_size(30);
    let fast = FractionalConfig { method: FractionalMethod::FastGrunwaldLetnikov, ..FractionalConfig::default() };
    for method in [Method::Ismc, Method::Rism, Method::Fismsc, Method::Rfismsc] {
        let fractional = if method.surface() == Surface::Fractional { fast } else { FractionalConfig::default() };
        let config =
            TwoLinkControllerConfig { trial_length: 0.0, fractional, ..TwoLinkControllerConfig::for_method(method) };
        let feed = measurements(&config);
        let dt = config.sample_time;
        let name = if method.surface() == Surface::Fractional { format!("{method}_fast") } else { method.to_string() };

        let mut native = TwoLinkController::new(config.clone()).unwrap();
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

        let int_vrs = [vr(&import, "method"), vr(&import, "fractional_method")];
        let direct = direct_instance(
            &import.model_description().guid,
            &format!("direct-{name}"),
            (&int_vrs, &[vr(&import, "trial_length")]),
            &items,
        );
        let mut n = 0usize;
        group.bench_function(BenchmarkId::new("direct", &name), |b| {
            b.iter(|| {
                let m = &feed[n % feed.len()];
                let values = black_box([m.q[0], m.q[1], m.dq[0], m.dq[1]]);
                // SAFETY: a live instance of fosmc_fmu's; arrays of the lengths passed.
                unsafe {
                    ok(
                        fosmc_fmu_cdylib::fmi2SetReal(direct, inputs.as_ptr(), inputs.len(), values.as_ptr()),
                        "fmi2SetReal",
                    );
                    ok(fosmc_fmu_cdylib::fmi2DoStep(direct, n as f64 * dt, dt, FMI2_TRUE), "fmi2DoStep");
                    ok(
                        fosmc_fmu_cdylib::fmi2GetReal(direct, outputs.as_ptr(), outputs.len(), out.as_mut_ptr()),
                        "fmi2GetReal",
                    );
                }
                n += 1;
                black_box(out)
            })
        });
        if method == Method::Ismc {
            group
                .bench_function("floor/fmi2GetTypesPlatform", |b| b.iter(|| black_box(fmu.get_types_platform().len())));
            group.bench_function("floor/fmi2GetReal-0", |b| b.iter(|| fmu.get_real(&[], &mut []).unwrap()));
            group.bench_function("floor/direct-fmi2GetReal-0", |b| {
                // SAFETY: a live instance; no values (NULL arrays are allowed with 0 elements).
                b.iter(|| ok(unsafe { fosmc_fmu_cdylib::fmi2GetReal(direct, null(), 0, null_mut()) }, "fmi2GetReal"))
            });
        }
        // SAFETY: a live instance, freed once.
        unsafe { fosmc_fmu_cdylib::fmi2FreeInstance(direct) };
    }
    group.finish();
}

/// A run of rfismsc with full memory (the default Grünwald–Letnikov), two trials of 5 s, through the
/// importer in both orders of a sample: `set, step, read` (a Gauss–Seidel master) and `read-ahead then
/// step` (set, read — the sample's outputs peeked before the step —, then fmi2DoStep, which commits it,
/// as fmpy's container does). One iteration is the whole run on a fresh instance (the cost of a sample
/// grows with the history, so both orders must cover the same samples); the two run alternately, and
/// their outputs are checked bit for bit once. Reported per run of 10 000 samples. Measured (load ≈ 2,
/// five runs): 5.4–7.8 ms against 7.9–11.5 ms, 1.14–1.6× (typically 1.4×): the peek and the commit cost
/// more than the fused sample (`controller_sample/peek_commit/rfismsc`: the RBF activations evaluated
/// twice, the operators called twice).
fn read_ahead(c: &mut Criterion) {
    let import = controller_import();
    let config = TwoLinkControllerConfig::for_method(Method::Rfismsc);
    let samples = 2 * config.samples_per_trial().expect("trials");
    let feed: Vec<TwoLinkMeasurement> = {
        let mut ctl = TwoLinkController::new(config.clone()).unwrap();
        let mut plant = TwoLinkArm::paper_default();
        (0..samples)
            .map(|n| {
                if n > 0 && n % config.samples_per_trial().unwrap() == 0 {
                    plant = TwoLinkArm::paper_default();
                }
                let x = plant.state();
                let m = TwoLinkMeasurement { q: x.q, dq: x.dq };
                plant.step(ctl.sample(&m, None).unwrap().tau).unwrap();
                m
            })
            .collect()
    };
    let dt = config.sample_time;
    let inputs = vrs(&import, &["q1", "q2", "dq1", "dq2"]);
    let outputs = vrs(&import, &["tau1", "tau2", "e1", "e2", "s1", "s2"]);
    let method = [vr(&import, "method")];
    let fresh = || {
        let mut fmu = import.instantiate_cs("read-ahead", false, false).unwrap();
        fmu.set_integer(&method, &[item(&Method::ALL, &Method::Rfismsc)]).unwrap();
        FmiInstance::enter_initialization_mode(&mut fmu, None, 0.0, None).unwrap();
        FmiInstance::exit_initialization_mode(&mut fmu).unwrap();
        fmu
    };
    let run = |fmu: &mut fmi::fmi2::instance::InstanceCS, ahead: bool, record: &mut Vec<[f64; 6]>| {
        let mut out = [0.0; 6];
        for (n, m) in feed.iter().enumerate() {
            fmu.set_real(&inputs, black_box(&[m.q[0], m.q[1], m.dq[0], m.dq[1]])).unwrap();
            if ahead {
                fmu.get_real(&outputs, &mut out).unwrap();
                fmu.do_step(n as f64 * dt, dt, true).unwrap();
            } else {
                fmu.do_step(n as f64 * dt, dt, true).unwrap();
                fmu.get_real(&outputs, &mut out).unwrap();
            }
            record.push(black_box(out));
        }
    };
    let (mut after, mut before) = (Vec::with_capacity(samples), Vec::with_capacity(samples));
    run(&mut fresh(), false, &mut after);
    run(&mut fresh(), true, &mut before);
    let bits = |v: &[[f64; 6]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert!(bits(&after) == bits(&before), "the two orders give the same outputs, bit for bit");
    let mut group = c.benchmark_group("read_ahead");
    group.sample_size(10).warm_up_time(Duration::from_millis(100)).measurement_time(Duration::from_secs(8));
    for (name, ahead) in [("set, step, read", false), ("read-ahead then step", true)] {
        group.bench_function(BenchmarkId::new(name, "rfismsc_full_2_trials"), |b| {
            b.iter_batched_ref(
                || (fresh(), Vec::with_capacity(samples)),
                |(fmu, record)| run(fmu, ahead, record),
                criterion::BatchSize::PerIteration,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, controller_step, read_ahead);
criterion_main!(benches);
