//! The cost of one n-joint controller sample (ArmController over a decoupled 6-joint nominal model, its
//! own sine reference), mid-trial: the fastest of many runs of 1000 samples from the same state.
//! `cargo run --release --example arm_sample_cost -- <method>`.

use std::hint::black_box;
use std::time::Instant;

use fosmc::nominal::NominalModel;
use fosmc::{ArmController, ArmControllerConfig, Method};

#[derive(Clone)]
struct Diagonal;
impl NominalModel for Diagonal {
    fn dof(&self) -> usize {
        6
    }
    // Out of line, as an arm's real nominal model (MuJoCo's mj_inverse through FFI) always is: inlined,
    // the count would measure whether the compiler chose to inline it into the sample's copies, not the law.
    #[inline(never)]
    fn inverse_dynamics(&mut self, q: &[f64], dq: &[f64], a: &[f64], tau: &mut [f64]) -> fosmc::Result<()> {
        for i in 0..6 {
            tau[i] = (2.0 - 0.3 * i as f64) * a[i] + 0.1 * dq[i] + (5.0 - 0.8 * i as f64) * q[i].cos();
        }
        Ok(())
    }
}

#[inline(never)]
fn timed(ctl: &mut ArmController<Diagonal>, feed: &[(Vec<f64>, Vec<f64>)]) -> f64 {
    let mut acc = 0.0;
    for (q, dq) in feed {
        acc += ctl.sample(black_box(q), black_box(dq), None).unwrap().tau[0];
    }
    acc
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let method = Method::from_name(&args[0]).unwrap();
    let mut cfg = ArmControllerConfig::for_joints(method, 6);
    cfg.reference.kind = fosmc::Reference::Sine;
    for (i, j) in cfg.reference.joints.iter_mut().enumerate() {
        (j.amplitude, j.omega, j.phase) = (0.3, 2.0 + i as f64, 0.1 * i as f64);
    }
    let mut ctl = ArmController::new(cfg.clone(), Diagonal).unwrap();
    // Open-loop measurements near the reference (a plant is not the point here).
    let feed: Vec<(Vec<f64>, Vec<f64>)> = (0..3500)
        .map(|n| {
            let t = n as f64 * 1e-3;
            (0..6)
                .map(|i| {
                    let p = cfg.reference.setpoint(i, t).unwrap();
                    (p.qd + 0.01 * (7.0 * t + i as f64).sin(), p.dqd + 0.05 * (5.0 * t).cos())
                })
                .unzip()
        })
        .collect();
    for m in &feed[..2500] {
        ctl.sample(&m.0, &m.1, None).unwrap();
    }
    let mut best = f64::INFINITY;
    let runs = if std::env::var_os("COUNT").is_some() { 1 } else { 2000 };
    for _ in 0..runs {
        let mut c = ctl.clone();
        let start = Instant::now();
        black_box(timed(&mut c, &feed[2500..]));
        best = best.min(start.elapsed().as_secs_f64() / 1000.0);
    }
    println!("6-joint {}: {:.1} ns per sample (fastest of 2000 runs of 1000)", method.name(), best * 1e9);
}
