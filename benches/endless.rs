//! Throughput over one long trial: FISMSC with `fast_grunwald_letnikov` against the plant for 1000 s of
//! simulated time (1e6 samples), timing the first and the last 10 % of the run. With full memory the
//! cost per sample grows with the history (O(n)); with the fast operator it must not: the bench prints
//! both rates and their ratio and fails (exit code 1) when they differ by more than 20 %. Each 10 % is
//! timed in blocks of 1 % of it, and the rate of the fastest block is reported (other processes on a
//! shared machine can only slow a block down, so the fastest is the least disturbed; a median still moved
//! by 30 % between the two halves of a run when the load changed).
//!
//! Run with `cargo bench -p fosmc --bench endless` (add `-- 200` for a 200 s run).

use std::hint::black_box;
use std::time::Instant;

use fosmc::controller::{Method, TwoLinkController, TwoLinkControllerConfig, TwoLinkMeasurement};
use fosmc::fractional::{FractionalConfig, FractionalMethod};
use fosmc::plant::TwoLinkArm;

fn main() {
    // `cargo bench` passes `--bench`; a number among the arguments is the run length in seconds.
    let seconds: f64 = std::env::args().skip(1).find_map(|a| a.parse().ok()).unwrap_or(1000.0);
    let fractional = FractionalConfig { method: FractionalMethod::FastGrunwaldLetnikov, ..FractionalConfig::default() };
    let config = TwoLinkControllerConfig {
        trial_length: seconds,
        fractional,
        ..TwoLinkControllerConfig::for_method(Method::Fismsc)
    };
    let n = config.samples_per_trial().expect("a finite trial");
    let mut controller = TwoLinkController::new(config).expect("valid configuration");
    let mut plant = TwoLinkArm::paper_default();
    let tenth = n / 10;
    let block = (tenth / 100).max(1);
    let (mut first, mut last) = (Vec::new(), Vec::new());
    let mut start = Instant::now();
    let whole = Instant::now();
    for k in 0..n {
        let x = plant.state();
        let out = controller.sample(&TwoLinkMeasurement { q: x.q, dq: x.dq }, None).expect("finite loop");
        plant.step(black_box(out.tau)).expect("finite plant");
        if (k + 1) % block == 0 {
            let rate = block as f64 / start.elapsed().as_secs_f64();
            if k < tenth {
                first.push(rate);
            } else if k >= n - tenth {
                last.push(rate);
            }
            start = Instant::now();
        }
    }
    let total = whole.elapsed().as_secs_f64();
    let fastest = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    let rates = [fastest(&first), fastest(&last)];
    let ratio = rates[1] / rates[0];
    println!(
        "fismsc + fast_grunwald_letnikov, {seconds} s ({n} samples) in {total:.2} s: first 10 % {:.3e} samples/s, last 10 % {:.3e} samples/s, last/first = {ratio:.3}",
        rates[0], rates[1]
    );
    if !(0.8..=1.25).contains(&ratio) {
        eprintln!("throughput not flat: last/first = {ratio:.3} (allowed 0.8 .. 1.25)");
        std::process::exit(1);
    }
}
