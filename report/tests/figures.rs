#![cfg(feature = "figures")]
//! The figures of a real run stay readable: every pixel of a method's colour lies inside a plot area
//! (the FISM/RFISM torques, which reverse almost every sample, covered titles, axes and the next panel).

use fosmc::Method;
use fosmc_report::figures::{figures, method_color};
use fosmc_report::{Comparison, ReproduceConfig};

#[test]
fn every_figure_keeps_its_series_inside_the_plot_areas() {
    let methods = vec![Method::Ismc, Method::Fism, Method::Rfism, Method::Rfismsc];
    let config = ReproduceConfig { trials: 2, methods: methods.clone(), ..ReproduceConfig::default() };
    let cmp = Comparison::run(&config, &|| {}).unwrap();
    let all = figures(&cmp);
    // Fig. 2, 3, the three torque pairs (each has a method here), Fig. 7–12.
    assert_eq!(all.len(), 11);
    for (name, draw) in &all {
        let fig = draw().unwrap();
        for &m in &methods {
            let c = method_color(m);
            let outside = fig.pixels_outside_plots(c);
            assert_eq!(
                outside, 0,
                "{name}: {outside} pixels of {m}'s colour outside the plot areas {:?}",
                fig.plot_rects
            );
        }
        // Something of the methods is drawn inside (beyond the legend's 18 px samples).
        let drawn: usize = methods.iter().map(|m| fig.pixels_of(method_color(*m))).sum();
        assert!(drawn > 500, "{name}: only {drawn} pixels of the methods' colours");
    }
}

mod arm {
    //! The n-joint arm figures on synthetic trials of 3 and 6 joints with hostile values (a
    //! torque that reverses every sample at 1e4 N·m, 1e300, NaN, a zero metric for the log axis): every
    //! pixel of a series colour inside a plot area, one plot area per joint, no two overlapping.

    use fosmc::experiment::Trial;
    use fosmc::metrics::TrialMetrics;
    use fosmc::Method;
    use fosmc_report::arm::{ArmMethodRun, ArmRuns};
    use fosmc_report::arm_figures::{figures, grid, size, FIRST_TRIAL_COLOR};
    use fosmc_report::figures::method_color;

    const SAMPLES: usize = 2000;

    fn trial(k: usize, n: usize, scale: f64) -> Trial {
        let t: Vec<f64> = (0..SAMPLES).map(|i| i as f64 * 2.5e-3).collect();
        let per_joint = |f: &dyn Fn(usize, usize, f64) -> f64| -> Vec<Vec<f64>> {
            (0..n).map(|j| t.iter().enumerate().map(|(i, &t)| f(j, i, t)).collect()).collect()
        };
        let e = per_joint(&|j, i, t| match (j, i) {
            (1, 700) => f64::NAN,
            (1, 701) => 1e300,
            _ => scale * 10f64.powi(-(j as i32)) * (3.0 * t + j as f64).sin() / k as f64,
        });
        Trial {
            trial: k,
            q: per_joint(&|j, _, t| (2.0 * t + j as f64).sin()),
            dq: per_joint(&|j, _, t| 2.0 * (2.0 * t + j as f64).cos()),
            qd: per_joint(&|j, _, t| (2.0 * t + j as f64).sin() + 0.01),
            de: e.clone(),
            e,
            s: per_joint(&|_, _, _| 0.0),
            u: per_joint(&|j, i, _| if i % 2 == 0 { 1e4 } else { -1e4 } * (j + 1) as f64 * scale),
            f_hat: per_joint(&|_, _, _| 0.0),
            u_demanded: per_joint(&|j, i, _| if i % 2 == 0 { 1e4 } else { -1e4 } * (j + 1) as f64 * scale),
            torque_limit: Vec::new(),
            t,
        }
    }

    fn check(n: usize) {
        let methods = Method::ALL;
        let trials: Vec<Vec<Trial>> =
            methods.iter().enumerate().map(|(m, _)| (1..=3).map(|k| trial(k, n, (m + 1) as f64)).collect()).collect();
        let metrics: Vec<Vec<Vec<TrialMetrics>>> = trials
            .iter()
            .map(|ts| {
                ts.iter()
                    .map(|t| {
                        (0..n)
                            .map(|j| TrialMetrics {
                                max_abs_e: if j == 0 { 0.0 } else { t.metrics(j, 5.0).max_abs_e },
                                ..t.metrics(j, 5.0)
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let joints: Vec<String> = (0..n).map(|j| format!("joint_{j}")).collect();
        let runs = ArmRuns::new(
            "synthetic",
            joints.iter().map(String::as_str).collect(),
            5.0,
            methods
                .iter()
                .enumerate()
                .map(|(i, &method)| ArmMethodRun { method, trials: &trials[i], metrics: &metrics[i] })
                .collect(),
        )
        .unwrap();
        let all = figures(&runs);
        // position, error, six error_<method>, three torque pairs, max|e|, max|ė|.
        assert_eq!(all.len(), 13, "{:?}", all.iter().map(|f| f.0).collect::<Vec<_>>());
        let (rows, cols) = grid(n);
        assert!(rows * cols >= n && rows <= 3, "{n} joints: grid {rows} × {cols}");
        for (name, draw) in &all {
            let fig = draw().unwrap();
            assert_eq!((fig.width, fig.height), size(n), "{name}");
            assert_eq!(fig.plot_rects.len(), n, "{name}: one plot area per joint");
            let strip = fig.legend_rect.unwrap_or_else(|| panic!("{name}: no legend strip"));
            assert!(
                fig.plot_rects.iter().all(|r| r.y0 >= strip.y1),
                "{name}: a plot area reaches into the legend strip"
            );
            for (a, ra) in fig.plot_rects.iter().enumerate() {
                assert!(ra.x1 - ra.x0 > 300 && ra.y1 - ra.y0 > 150, "{name}: plot area {a} too small: {ra:?}");
                for rb in &fig.plot_rects[a + 1..] {
                    assert!(
                        ra.x1 <= rb.x0 || rb.x1 <= ra.x0 || ra.y1 <= rb.y0 || rb.y1 <= ra.y0,
                        "{name}: {ra:?} overlaps {rb:?}"
                    );
                }
            }
            let mut drawn = 0;
            for c in methods.iter().map(|m| method_color(*m)).chain([FIRST_TRIAL_COLOR]) {
                let outside = fig.pixels_outside_plots(c);
                assert_eq!(outside, 0, "{name}: {outside} pixels of {c:?} outside the plot areas {:?}", fig.plot_rects);
                drawn += fig.pixels_of(c);
            }
            assert!(drawn > 500 * n, "{name}: only {drawn} pixels of the series colours");
        }
    }

    #[test]
    fn three_and_six_joint_figures_keep_their_series_inside_one_plot_area_per_joint() {
        check(3);
        check(6);
    }

    #[test]
    fn runs_that_do_not_fit_together_are_refused_naming_the_field() {
        let trials = vec![trial(1, 3, 1.0)];
        let metrics = vec![(0..3).map(|j| trials[0].metrics(j, 5.0)).collect::<Vec<_>>()];
        let run = |trials, metrics| vec![ArmMethodRun { method: Method::Ismc, trials, metrics }];
        let err = |r: fosmc::Result<ArmRuns>| r.unwrap_err().to_string();
        assert!(err(ArmRuns::new("a", vec!["x", "y"], 5.0, run(&trials, &metrics))).contains("runs[ismc].metrics[0]"));
        assert!(err(ArmRuns::new("a", vec![], 5.0, run(&trials, &metrics))).contains("joints"));
        assert!(err(ArmRuns::new("a", vec!["x", "y", "z"], f64::NAN, run(&trials, &metrics))).contains("trial_length"));
        assert!(err(ArmRuns::new("a", vec!["x", "y", "z"], 5.0, run(&[], &[]))).contains("runs[ismc].trials"));
        let mut short = trials.clone();
        short[0].u[2].pop();
        assert!(
            err(ArmRuns::new("a", vec!["x", "y", "z"], 5.0, run(&short, &metrics))).contains("runs[ismc].trials[0].u")
        );
        assert!(ArmRuns::new("a", vec!["x", "y", "z"], 5.0, run(&trials, &metrics)).is_ok());
        // A joint name that would break the trajectory file's header is refused before anything is written.
        let runs = ArmRuns::new("a", vec!["x", "y,z", "w"], 5.0, run(&trials, &metrics)).unwrap();
        let out = std::env::temp_dir().join(format!("fosmc-arm-refused-{}", std::process::id()));
        let options = fosmc_report::OutputOptions { figures: false, trajectories: true };
        let e = fosmc_report::write_arm_files(&out, &runs, options).unwrap_err().to_string();
        assert!(e.contains("joints[1]") && e.contains("y,z"), "{e}");
        assert!(!out.exists());
    }
}
