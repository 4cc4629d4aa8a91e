use fosmc::*;
fn main() {
    let t0 = std::time::Instant::now();
    for m in Method::ALL {
        let ex = Experiment::run(&ExperimentConfig::paper_tracking(m)).unwrap();
        let v: Vec<String> = ex.trials.iter().map(|tr| {
            let a = fosmc::metrics::TrialMetrics::of(tr, 0, 5.0); let b = fosmc::metrics::TrialMetrics::of(tr, 1, 5.0);
            format!("{:.4}/{:.4}", a.max_abs_e, b.max_abs_e)}).collect();
        println!("{m}: {}", v.join(" "));
        let tr=&ex.trials[9]; let a = fosmc::metrics::TrialMetrics::of(tr, 0, 5.0);
        println!("   de {:.4} tv {:.1} hf {:.3}", a.max_abs_de, a.tv_u, a.hf_rms_u);
    }
    for m in Method::ALL {
        let ex = Experiment::run(&ExperimentConfig::paper_step(m)).unwrap();
        println!("step {m}: {:?} {:?}", fosmc::metrics::StepMetrics::of_trial(&ex.trials[0],0), fosmc::metrics::StepMetrics::of_trial(&ex.trials[0],1));
    }
    let c = Controller::new(ControllerConfig::default()).unwrap().sample(&Measurement{q:[0.0,1.0],dq:[3.0,0.0]}, None).unwrap();
    println!("{:?} {:?}", c.tau, t0.elapsed());
}
