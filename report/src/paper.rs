//! The paper's published numbers (Tables 1–3), transcribed as printed, to set beside ours.
//!
//! Typos kept as printed and flagged in the report (SPEC §4): Table 1 RFISMSC joint 1 maximum "0.1000"
//! (larger than every other entry and than its own trend; probably 0.0100); Table 2's unit is printed
//! "rad" but the quantity is a rate, rad/s; Table 3 repeats labels (FISMASC ×2, RFISMASC ×2), read in
//! order as ISMC, RISM, FISM, RFISM, FISMSC, RFISMSC.

use fosmc::controller::Method;

/// One row of Table 1 or 2: (maximum, minimum) over the 10 trials of max_t |·|, for joints 1 and 2.
#[derive(Debug, Clone, Copy)]
pub struct ExtremaRow {
    /// Method.
    pub method: Method,
    /// Joint 1 (max, min).
    pub joint1: (f64, f64),
    /// Joint 2 (max, min).
    pub joint2: (f64, f64),
}

/// Table 1: position error max_t |e| \[rad\], maximum and minimum over the iterations.
pub const TABLE1_POSITION: [ExtremaRow; 6] = [
    ExtremaRow { method: Method::Ismc, joint1: (0.0248, 0.0150), joint2: (0.0629, 0.0171) },
    ExtremaRow { method: Method::Rism, joint1: (0.0219, 0.0076), joint2: (0.0703, 0.0157) },
    ExtremaRow { method: Method::Fism, joint1: (0.0164, 0.0106), joint2: (0.0421, 0.0119) },
    ExtremaRow { method: Method::Rfism, joint1: (0.0071, 0.0067), joint2: (0.0181, 0.0111) },
    ExtremaRow { method: Method::Fismsc, joint1: (0.0175, 0.0104), joint2: (0.0444, 0.0119) },
    ExtremaRow { method: Method::Rfismsc, joint1: (0.1000, 0.0082), joint2: (0.0163, 0.0114) },
];

/// Table 2: velocity error max_t |ė| [rad/s] (printed as rad), maximum and minimum over the iterations.
pub const TABLE2_VELOCITY: [ExtremaRow; 6] = [
    ExtremaRow { method: Method::Ismc, joint1: (0.3452, 0.1761), joint2: (0.1070, 0.0939) },
    ExtremaRow { method: Method::Rism, joint1: (0.2342, 0.0494), joint2: (0.6482, 0.0718) },
    ExtremaRow { method: Method::Fism, joint1: (0.2645, 0.0757), joint2: (0.0667, 0.0407) },
    ExtremaRow { method: Method::Rfism, joint1: (0.0303, 0.0218), joint2: (0.0584, 0.0398) },
    ExtremaRow { method: Method::Fismsc, joint1: (0.3451, 0.1104), joint2: (0.0847, 0.0501) },
    ExtremaRow { method: Method::Rfismsc, joint1: (0.0812, 0.0492), joint2: (0.1418, 0.0309) },
];

/// One joint of Table 3: overshoot [%], rise time \[s\], settling ("adjustment") time \[s\], RMSE \[rad\].
#[derive(Debug, Clone, Copy)]
pub struct StepRow {
    /// Method (labels read in order, see the module docs).
    pub method: Method,
    /// Joint, 1-based.
    pub joint: usize,
    /// Overshoot σ [%].
    pub overshoot_pct: f64,
    /// Rise time Tr \[s\].
    pub rise_time: f64,
    /// Settling time Ts \[s\].
    pub settling_time: f64,
    /// RMSE \[rad\].
    pub rmse: f64,
}

const fn row(
    method: Method,
    joint: usize,
    overshoot_pct: f64,
    rise_time: f64,
    settling_time: f64,
    rmse: f64,
) -> StepRow {
    StepRow { method, joint, overshoot_pct, rise_time, settling_time, rmse }
}

/// Table 3: unit-step response indices.
pub const TABLE3_STEP: [StepRow; 12] = [
    row(Method::Ismc, 1, 0.54, 0.27, 0.27, 0.01671),
    row(Method::Ismc, 2, 5.61, 0.048, 0.03, 0.02395),
    row(Method::Rism, 1, 0.0, 0.2, 0.24, 0.01593),
    row(Method::Rism, 2, 8.23, 0.03, 0.03, 0.02026),
    row(Method::Fism, 1, 0.0, 0.5, 0.5, 0.00206),
    row(Method::Fism, 2, 0.0, 0.25, 0.25, 0.00416),
    row(Method::Rfism, 1, 0.0, 0.3, 0.28, 0.00189),
    row(Method::Rfism, 2, 0.0, 0.16, 0.17, 0.00391),
    row(Method::Fismsc, 1, 5.33, 0.165, 0.5, 0.00371),
    row(Method::Fismsc, 2, 14.6, 0.06, 0.4, 0.00557),
    row(Method::Rfismsc, 1, 8.22, 0.1, 0.36, 0.00300),
    row(Method::Rfismsc, 2, 19.1, 0.05, 0.31, 0.00433),
];

/// Paper Table 1/2 row of `method`.
pub fn extrema(table: &[ExtremaRow; 6], method: Method) -> &ExtremaRow {
    table.iter().find(|r| r.method == method).expect("every method has a row")
}

/// Paper Table 3 row of `method`, `joint` (1-based).
pub fn step(method: Method, joint: usize) -> &'static StepRow {
    TABLE3_STEP.iter().find(|r| r.method == method && r.joint == joint).expect("every method has two rows")
}
