//! The cost of one two-link controller sample, mid-trial: the fastest of many runs of 1000 samples from
//! the same state (a shared, noisy machine moves a median; the fastest run is what the code costs).
//!
//! `cargo run --release --example sample_cost -- <method> [fast] [peek]`: `fast` uses
//! `fast_grunwald_letnikov`, `peek` takes each sample as peek then commit (direct feedthrough's order).
//! Under `valgrind --tool=callgrind --toggle-collect='*timed_samples*'` with `COUNT=1` it runs the samples
//! once, so the instruction count divided by 1000 is the instructions per sample.

use std::hint::black_box;
use std::time::Instant;

use fosmc::controller::{Method, TwoLinkController, TwoLinkControllerConfig, TwoLinkMeasurement};
use fosmc::fractional::{FractionalConfig, FractionalMethod};
use fosmc::plant::TwoLinkArm;

/// Samples before the timed ones: half a trial of history.
const PREPARE: usize = 2500;
/// Timed samples per run.
const SAMPLES: usize = 1000;

#[inline(never)]
fn timed_samples(ctl: &mut TwoLinkController, feed: &[TwoLinkMeasurement], peek: bool) -> f64 {
    let mut acc = 0.0;
    for m in feed {
        if peek {
            let out = ctl.peek(black_box(m), None).expect("a finite sample");
            ctl.commit(&out).expect("the peeked sample");
            acc += out.tau[0];
        } else {
            acc += ctl.sample(black_box(m), None).expect("a finite sample").tau[0];
        }
    }
    acc
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(method) = args.first().and_then(|a| Method::ALL.into_iter().find(|m| m.name() == a)) else {
        eprintln!("usage: sample_cost <ismc|rism|fism|rfism|fismsc|rfismsc> [fast] [peek]");
        std::process::exit(2);
    };
    let mut config = TwoLinkControllerConfig::for_method(method);
    if args.iter().any(|a| a == "fast") {
        config.fractional =
            FractionalConfig { method: FractionalMethod::FastGrunwaldLetnikov, ..FractionalConfig::default() };
    }
    let peek = args.iter().any(|a| a == "peek");
    // The closed loop against the plant up to mid-trial, and the measurements of the samples after it.
    let mut ctl = TwoLinkController::new(config).expect("the SPEC defaults");
    let mut plant = TwoLinkArm::paper_default();
    let (mut feed, mut prepared) = (Vec::with_capacity(SAMPLES), None);
    for n in 0..PREPARE + SAMPLES {
        if n == PREPARE {
            prepared = Some(ctl.clone());
        }
        let x = plant.state();
        let m = TwoLinkMeasurement { q: x.q, dq: x.dq };
        if n >= PREPARE {
            feed.push(m);
        }
        plant.step(ctl.sample(&m, None).expect("a finite sample").tau).expect("a finite state");
    }
    let prepared = prepared.expect("prepared mid-trial");
    if std::env::var_os("COUNT").is_some() {
        black_box(timed_samples(&mut prepared.clone(), &feed, peek));
        return;
    }
    let mut best = f64::INFINITY;
    for _ in 0..3000 {
        let mut ctl = prepared.clone();
        let start = Instant::now();
        black_box(timed_samples(&mut ctl, &feed, peek));
        best = best.min(start.elapsed().as_secs_f64() / SAMPLES as f64);
    }
    let fast = if args.iter().any(|a| a == "fast") { " fast" } else { "" };
    let order = if peek { " peek+commit" } else { "" };
    println!("{}{fast}{order}: {:.1} ns per sample (fastest of 3000 runs of {SAMPLES})", method.name(), best * 1e9);
}
