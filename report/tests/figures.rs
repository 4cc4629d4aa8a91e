#![cfg(feature = "figures")]
//! The figures of a real run stay readable: every pixel of a method's colour lies inside a plot area (issue
//! 10: the FISM/RFISM torques, which reverse almost every sample, covered titles, axes and the next panel).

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
            assert_eq!(outside, 0, "{name}: {outside} pixels of {m}'s colour outside the plot areas {:?}", fig.plot_rects);
        }
        // Something of the methods is drawn inside (beyond the legend's 18 px samples).
        let drawn: usize = methods.iter().map(|m| fig.pixels_of(method_color(*m))).sum();
        assert!(drawn > 500, "{name}: only {drawn} pixels of the methods' colours");
    }
}
