//! The FMI overhead of `fmi3DoStep` beside `fmi2DoStep`'s: the same controller FMU (this crate's own
//! `fmi2*` and `fmi3*` functions, called directly: no importer, no shared library), the same inputs, the
//! same glue path. Each side takes one step per iteration, `doStep/*` with the inputs held and `cycle/*`
//! with the set of the measurement and the get of the outputs a master makes around it; `native/*` is the
//! controller's own sample, so the overhead of a call is its time minus native's. Iterations alternate
//! between the two standards within one benchmark (`interleaved/*`), so that a change of the machine's
//! load hits both alike: that pair is the one to compare.
//!
//! Run with `cargo bench -p fosmc-fmu --bench fmi3_step`.

use std::ffi::CString;
use std::hint::black_box;
use std::ptr::{null, null_mut};
use std::time::{Duration, Instant};

#[path = "../tests/common/mod.rs"]
mod common;

use common::measurements;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use fmu_glue::description::guid;
use fmu_glue::ffi::types::{Fmi2CallbackFunctions, Fmi2Component, Fmi2Status, FMI2_CO_SIMULATION, FMI2_TRUE};
use fmu_glue::fmi3::types::{Fmi3Instance, Fmi3Status};
use fmu_glue::Model;
use fosmc::{Method, TwoLinkController, TwoLinkControllerConfig, TwoLinkMeasurement};
use fosmc_fmu::ControllerModel;

fn vr(name: &str) -> u32 {
    ControllerModel::start().variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no {name}")).vr
}

/// An FMI 2.0 and an FMI 3.0 instance of the controller FMU, `method`, one endless trial, initialized.
fn instances(method: Method) -> (Fmi2Component, Fmi3Instance) {
    let token = CString::new(guid(&ControllerModel::start())).unwrap();
    let method_item = Method::ALL.iter().position(|m| *m == method).unwrap() as i32 + 1;
    let (int_vr, real_vr) = (vr("method"), vr("trial_length"));
    let callbacks = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    // SAFETY: the arguments as the standards specify them: NUL-terminated strings, a callbacks struct that
    // outlives the call (NULL loggers are accepted), arrays of the lengths passed.
    unsafe {
        let two = fosmc_fmu_cdylib::fmi2Instantiate(
            c"bench-fmi2".as_ptr(),
            FMI2_CO_SIMULATION,
            token.as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        );
        assert!(!two.is_null());
        assert_eq!(fosmc_fmu_cdylib::fmi2SetInteger(two, &int_vr, 1, &method_item), Fmi2Status::Ok);
        assert_eq!(fosmc_fmu_cdylib::fmi2SetReal(two, &real_vr, 1, &0.0), Fmi2Status::Ok);
        assert_eq!(fosmc_fmu_cdylib::fmi2EnterInitializationMode(two), Fmi2Status::Ok);
        assert_eq!(fosmc_fmu_cdylib::fmi2ExitInitializationMode(two), Fmi2Status::Ok);
        let three = fosmc_fmu_cdylib::fmi3InstantiateCoSimulation(
            c"bench-fmi3".as_ptr(),
            token.as_ptr(),
            null(),
            0,
            0,
            0,
            0,
            null(),
            0,
            null_mut(),
            None,
            None,
        );
        assert!(!three.is_null());
        assert_eq!(fosmc_fmu_cdylib::fmi3SetInt32(three, &int_vr, 1, &method_item, 1), Fmi3Status::Ok);
        assert_eq!(fosmc_fmu_cdylib::fmi3SetFloat64(three, &real_vr, 1, &0.0, 1), Fmi3Status::Ok);
        assert_eq!(fosmc_fmu_cdylib::fmi3EnterInitializationMode(three, 0, 0.0, 0.0, 0, 0.0), Fmi3Status::Ok);
        assert_eq!(fosmc_fmu_cdylib::fmi3ExitInitializationMode(three), Fmi3Status::Ok);
        (two, three)
    }
}

/// One `fmi2DoStep` of `two` at step `n`.
#[inline(always)]
fn step2(two: Fmi2Component, n: usize, dt: f64) {
    // SAFETY: a live instance.
    let s = unsafe { fosmc_fmu_cdylib::fmi2DoStep(two, n as f64 * dt, dt, FMI2_TRUE) };
    assert_eq!(s, Fmi2Status::Ok);
}

/// `fmi3DoStep`'s out-parameters, kept by the host across steps (as it keeps its arrays).
#[derive(Default)]
struct Outs {
    flags: [u8; 3],
    last: f64,
}

/// One `fmi3DoStep` of `three` at step `n`.
#[inline(always)]
fn step3(three: Fmi3Instance, n: usize, dt: f64, outs: &mut Outs) {
    let [event, terminate, early] = &mut outs.flags;
    // SAFETY: a live instance; out-parameters valid for writes.
    let s =
        unsafe { fosmc_fmu_cdylib::fmi3DoStep(three, n as f64 * dt, dt, 1, event, terminate, early, &mut outs.last) };
    assert_eq!(s, Fmi3Status::Ok);
}

fn fmi3_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("fmi3_vs_fmi2");
    group.warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3)).sample_size(40);
    let method = Method::Ismc;
    let config = TwoLinkControllerConfig { trial_length: 0.0, ..TwoLinkControllerConfig::for_method(method) };
    let feed = measurements(&config);
    let dt = config.sample_time;
    let inputs = [vr("q1"), vr("q2"), vr("dq1"), vr("dq2")];
    let outputs = [vr("tau1"), vr("tau2"), vr("e1"), vr("e2"), vr("s1"), vr("s2")];

    let mut native = TwoLinkController::new(config.clone()).unwrap();
    let held = feed[0];
    group.bench_function(BenchmarkId::new("native", "ismc"), |b| {
        b.iter(|| black_box(native.sample(black_box(&held), None).unwrap().tau))
    });

    let (two, three) = instances(method);
    let mut outs = Outs::default();
    // Held inputs: the controller steps on the start values (zeros) throughout.
    let mut n2 = 0usize;
    group.bench_function(BenchmarkId::new("doStep/fmi2DoStep", "ismc"), |b| {
        b.iter(|| {
            step2(two, n2, dt);
            n2 += 1;
        })
    });
    let mut n3 = 0usize;
    group.bench_function(BenchmarkId::new("doStep/fmi3DoStep", "ismc"), |b| {
        b.iter(|| {
            step3(three, n3, dt, &mut outs);
            n3 += 1;
        })
    });
    // Alternating blocks of BLOCK calls of each (native sample, fmi2DoStep, fmi3DoStep; the two standards in
    // turns first), each block timed on its own, so that the three see the same load; the overhead of a
    // standard is its time minus native's.
    const BLOCK: usize = 64;
    let zeros = TwoLinkMeasurement::default();
    let mut alone = TwoLinkController::new(config.clone()).unwrap();
    let mut rounds: Vec<[Duration; 3]> = Vec::new();
    group.bench_function(BenchmarkId::new("interleaved/native+fmi2DoStep+fmi3DoStep", "ismc"), |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            for k in 0..iters.div_ceil(BLOCK as u64) {
                let t0 = Instant::now();
                for _ in 0..BLOCK {
                    black_box(alone.sample(black_box(&zeros), None).unwrap().tau);
                }
                // Every other block the other standard first (no advantage of going second).
                let mut fmi2 = || {
                    let t = Instant::now();
                    for _ in 0..BLOCK {
                        step2(two, n2, dt);
                        n2 += 1;
                    }
                    t.elapsed()
                };
                let mut fmi3 = || {
                    let t = Instant::now();
                    for _ in 0..BLOCK {
                        step3(three, n3, dt, &mut outs);
                        n3 += 1;
                    }
                    t.elapsed()
                };
                let native = t0.elapsed();
                let (d2, d3) = if k % 2 == 0 {
                    let d2 = fmi2();
                    (d2, fmi3())
                } else {
                    let d3 = fmi3();
                    (fmi2(), d3)
                };
                rounds.push([native, d2, d3]);
            }
            start.elapsed()
        })
    });
    // Medians over the rounds: a round the scheduler interrupted does not count (the machine is shared).
    let median = |i: usize| {
        let mut d: Vec<f64> = rounds.iter().map(|r| r[i].as_secs_f64() / BLOCK as f64 * 1e9).collect();
        d.sort_by(f64::total_cmp);
        d[d.len() / 2]
    };
    let (native_ns, two_ns, three_ns) = (median(0), median(1), median(2));
    eprintln!(
        "interleaved, median of {} rounds of {BLOCK} calls: native sample {native_ns:.1} ns, fmi2DoStep {two_ns:.1} ns, \
         fmi3DoStep {three_ns:.1} ns; fmi3DoStep / fmi2DoStep = {:.3}; FMI overhead (minus the native sample) fmi3 / fmi2 = {:.3}",
        rounds.len(),
        three_ns / two_ns,
        (three_ns - native_ns) / (two_ns - native_ns)
    );

    let mut out = [0.0; 6];
    let mut n = 0usize;
    group.bench_function(BenchmarkId::new("cycle/fmi2", "ismc"), |b| {
        b.iter(|| {
            let m = &feed[n % feed.len()];
            let values = black_box([m.q[0], m.q[1], m.dq[0], m.dq[1]]);
            // SAFETY: a live instance; arrays of the lengths passed.
            unsafe {
                assert_eq!(fosmc_fmu_cdylib::fmi2SetReal(two, inputs.as_ptr(), 4, values.as_ptr()), Fmi2Status::Ok);
                step2(two, n2, dt);
                assert_eq!(fosmc_fmu_cdylib::fmi2GetReal(two, outputs.as_ptr(), 6, out.as_mut_ptr()), Fmi2Status::Ok);
            }
            n += 1;
            n2 += 1;
            black_box(out)
        })
    });
    group.bench_function(BenchmarkId::new("cycle/fmi3", "ismc"), |b| {
        b.iter(|| {
            let m = &feed[n % feed.len()];
            let values = black_box([m.q[0], m.q[1], m.dq[0], m.dq[1]]);
            // SAFETY: a live instance; arrays of the lengths passed.
            unsafe {
                assert_eq!(
                    fosmc_fmu_cdylib::fmi3SetFloat64(three, inputs.as_ptr(), 4, values.as_ptr(), 4),
                    Fmi3Status::Ok
                );
                step3(three, n3, dt, &mut outs);
                assert_eq!(
                    fosmc_fmu_cdylib::fmi3GetFloat64(three, outputs.as_ptr(), 6, out.as_mut_ptr(), 6),
                    Fmi3Status::Ok
                );
            }
            n += 1;
            n3 += 1;
            black_box(out)
        })
    });
    // SAFETY: live instances, freed once.
    unsafe {
        fosmc_fmu_cdylib::fmi2FreeInstance(two);
        fosmc_fmu_cdylib::fmi3FreeInstance(three);
    }
    group.finish();
}

criterion_group!(benches, fmi3_step);
criterion_main!(benches);
