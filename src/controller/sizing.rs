//! Gains sized to the arm: every gain of every method set per joint, in the arm's own units, from the
//! nominal model (each joint's inertia and gravity torque along the configured reference), the torque
//! limit and the sample time — the paper's values on the paper's arm, bit for bit.
//!
//! # The rules
//!
//! Along one trial of the configured reference (sine or step; [`SIZING_POINTS`] evenly spaced times over
//! `trial_length`, 5 s for an endless trial) the nominal model gives, for each joint i, the largest
//! diagonal inertia `M̂_ii(q_d)` and the largest gravity torque `|b̂_i(q_d, 0)|` (gravity and, for a MuJoCo
//! model, springs). The arm's inertia is `m_i = max M̂_ii / ρ` (the nominal model is ρ times the arm).
//! The paper's arm is measured the same way along its own reference (`q_d = [sin 3t, cos 3t]`, 5 s):
//! `m_paper = [max M_11, max M_22] = [ν + a + 2b, a] = [39.81, 8.98]` kg·m².
//!
//! - **Inertia ratio** `σ_i = m_i / m_paper,j`, rounded to 2 significant digits, where j is the paper's
//!   joint 1 (the base, carrying the whole arm) for the arm's first joint and the paper's joint 2 (the
//!   distal one) for every other joint. The rounding makes the ratio exactly 1 on the paper's arm, whose
//!   inertia through the ρ-scaled coefficients differs from the paper's by a few ulps.
//! - **Torque-unit gains** scale with σ_i, so that they do to a joint's acceleration what the paper's do
//!   to its arm's: the robust term γ_i = σ_i γ [N·m], the adaptation gain Γ_i = σ_i Γ (the network's
//!   output f̂ = Wᵀh is a torque), and the disturbance pulse `F_i(t) = σ_i F(t)`
//!   ([`crate::plant::JointDisturbance`]).
//! - **Acceleration-unit gains** (c, λ, k, the learning gain L, whose a_ff is an acceleration) are
//!   arm-independent: the law's τ = M̂ a + b̂ turns them into the arm's torques. They only have to
//!   respect the sample rate: c_i and k_i are capped at `π / (10 dt)`, a twentieth of the sample rate
//!   2π/dt (314 rad/s at the paper's 1 ms, above its c = 40 and k = 50).
//! - **The uncovered model error raises k and c.** The model error a joint must reject is not
//!   proportional to its inertia: with the nominal model ρ times the arm, (1 − ρ)/ρ of the feedforward
//!   torque along the reference, `τ̂_ff = M̂(q_d) q̈_d + b̂(q_d, q̇_d)` (inertia, gravity, damping, springs,
//!   Coriolis, and for a MuJoCo model its joints' soft frictionloss), is missing, and the pulse whole.
//!   Through the arm's inertia this is the acceleration bound
//!   `r_i = ((1 − ρ)/ρ · max |τ̂_ff,i| + F_i) / M̂_ii` (ρ r_i at the arm) that the reaching law has to beat:
//!   from `ṡ = −ρ (λ sign(s) + k s) + d`, `|d| ≤ ρ r_i`, the error comes into the band
//!   `|e| ≤ (r_i − λ)/(k c)`. The paper's λ = 0.5 does not cover its own arm's r (3.3 and 6.4 rad/s²);
//!   its k c and its learning keep the band small. The rule keeps the band where the paper's gains put
//!   it on the paper's arm: where `r_i / r_paper,j` (2 digits, j as for σ) exceeds 1, the product k c is
//!   raised by that ratio, k first, then c, neither past the cap π/(10 dt); FISM and RFISM, whose k is
//!   the switching gain of k D^(1-β) sign(s) and has no k s beside it, get c raised by it, and their k
//!   by the next rule. Where the cap stops k c short,
//!   [`JointSizing::band_against_paper`] is above 1 and the table says so. On the paper's arm the ratio
//!   is 1 and nothing moves. Measured on the Franka kitchen's wrist (2.6e-3 kg·m², 10 N·m·s/rad, the
//!   damping dominating the inertia within the 2 ms sample): r_7 = 516 rad/s², 80 times the paper's; with
//!   k = c = 157 rad/s, the cap, ISMC's worst last-trial max|e| went 0.129 → 0.029 rad.
//! - **FISM's and RFISM's switching gain covers the model error while the sign holds.** Their reaching
//!   term k D^(1-β) sign(s) (eq. 32), unlike λ sign(s), fades while sign(s) holds: after T_h seconds a
//!   unit sign gives `Σ_{j ≤ T_h/dt} w_j(1 − β) / dt^(1−β) ≈ T_h^(β−1)/Γ(β)` (`held_switching`). Where
//!   r_i exceeds the paper's, `k_i = max(k, SWITCHING_COVER · r_i / held(T_h))`, T_h half a period π/ω
//!   of the joint's sine (a step's: the trial). k is an amplitude here, not a bandwidth, and is not
//!   capped where the joint has a torque limit: within the boundary layer below the gain is k/φ, which the
//!   layer sets, and the limit bounds the flip. Without a limit it stops at the cap π/(10 dt).
//! - **RBF centres and width** stay the paper's: the network's inputs (e, ė) are in the joint's own
//!   units (rad, rad/s for a hinge), whatever the arm's masses; only its output, a torque, scales (Γ_i).
//! - **Boundary layer.** The switching terms flip by `A_i = 2 (M̂_ii a_sw + γ_i)` [N·m] when s changes
//!   sign, with the switching acceleration a_sw = λ (ISMC, RISM), k dt^(β-1) (FISM, RFISM: the first
//!   weight of D^(1-β) of sign(s)) or λ dt^(β-1) (FISMSC, RFISMSC), and γ_i only for the RBF variants.
//!   The torque left for them is the headroom `H_i = limit_i - max |gravity_i|` (at least a tenth of the
//!   limit). When `A_i` exceeds [`SWITCHING_SHARE`] of the headroom, sign(s) becomes sat(s/φ_i) with
//!   `φ_i = a_sw dt · A_i / (SWITCHING_SHARE · H_i)`: sliding with a pure sign moves s by about a_sw dt
//!   per sample, and inside this layer such a step changes the switching torque by only
//!   SWITCHING_SHARE · H_i / 2, so the torque no longer bangs between the limits at the sample rate.
//!   FISM's and RFISM's layer is sized by the gain it leaves instead: within it their reaching term is
//!   (k/φ) D^(1-β) s, the loop of s crosses over at (k/φ)^(1/β), and `φ_i = k_i / (c_x π/(10 dt))^β` puts
//!   that crossover at [`FRACTIONAL_CROSSOVER`] (c_x = 2) times the cap. Sized by their flip, as the others
//!   are, their layer would widen as k² and its gain k/φ fall as 1/k: on the Franka kitchen (with
//!   continuous-time inverse dynamics as its nominal model) FISM's worst joint ended at 0.26 rad that way
//!   and at 0.032 rad this way (3 trials), on the Pusher at 7.0e-3 and 3.7e-4 rad.
//! - **The sample rate's gain.** Every method's linear gain on ė at ω = π/dt (`nyquist_gain`: D^α is
//!   (2/dt)^α there), times ρ dt, is the share g by which one sample changes a velocity error alternating at
//!   the sample rate; where g would exceed [`SAMPLE_GAIN`] = 1, c is cut to it. Only the fractional
//!   surface's c D^(1-β) ė comes near: the paper's FISMSC on its arm has g = 0.35, ISMC at the cap 0.50,
//!   FISM's layer 0.96, FISMSC with c at the cap on a 2 ms arm 2.5, where its torque bangs between the
//!   limits.
//!   Otherwise (the switching is small against the limit, or there is no limit, as on the paper's arm)
//!   φ_i is the configured `boundary_layer` (0: the paper's pure sign). A computed φ_i below the
//!   configured one is raised to it.
//! - **Learning and adaptation within the boundary layer.** Inside a layer φ_i > 0 the law is linear in
//!   s, and its reaching term can be far weaker than the pure sign's sliding mode: FISM's
//!   k D^(1-β) sat(s/φ) in a layer as wide as its flip asks of a ±2 N·m joint at 10 ms (φ ≈ 10³, a
//!   configured `boundary_layer` can make it so) leaves almost nothing. What is
//!   left must still beat the model error: with the nominal model ρ times the arm, a share (1 − ρ) of
//!   the commanded c ė is missing from the arm's acceleration, which feeds s back positively. Then the
//!   two memories that integrate s are no longer contracted: the learning (a_ff ← a_ff + L s, from
//!   trial to trial) and the RBF network (W ← W + dt Γ h s, within the trial). The rule evaluates the
//!   joint's loop linearised in the layer (`LinearJointLoop`: the arm's inertia M̂_ii/ρ, the method's
//!   surface and reaching law with sat(s/φ) = s/φ, D^α by its Grünwald–Letnikov frequency response) at
//!   the frequencies a trial holds, 2π/T to π/dt, with `G(jω)` the surface one unit of learned
//!   acceleration leaves:
//!   - the network's rate κ_i = Γ_i Σ_j h_j(0)² / M̂_ii closes the loop κ G(jω)/(jω), which can reach −1
//!     only where Re G ≤ 0; Γ_i is cut so that κ_i stays below half of min ω/|G| there
//!     ([`ADAPTATION_MARGIN`]; where Re G > 0 at every frequency the loop is passive and Γ_i stays);
//!   - the learning multiplies each frequency of the error by |1 − L G(jω)| from one trial to the
//!     next; L_i is cut to the largest value for which no frequency grows by more than
//!     [`LEARNING_GROWTH`] (1 %) per trial ([`JointSizing::learning_growth`]: the factor at the
//!     configured L).
//!
//!   With a pure sign (φ_i = 0; every joint of the paper's arm, which has no limit) the loop is a
//!   sliding mode the linear loop does not describe, and L and Γ stay as configured. Measured on
//!   gymnasium's Pusher (±2 N·m, 10 ms, 5 trials) with FISM's and RFISM's layers sized by their flip
//!   (φ = 50–1016; the layers their own rule sizes, φ = 1.7, keep L = 10 and Γ, and their error falls
//!   from trial to trial, 9.2e-4 → 3.4e-4 rad): FISM's L = 10 gave a factor 7.9 at ω = 2π/5 s and
//!   the worst max|e| went 1.9e-2 → 2.4 rad; cut to L = 0.20–1.2, 1.9e-2 → 1.1e-2 rad. RFISM's network
//!   was unstable within the first trial (0.17 rad); with Γ cut from 10 to 0.21 and L to 0.03–0.78, 7.2e-3 →
//!   5.3e-3 rad.
//!
//! The chosen values and what they came from are [`SizedGains::joints`]; [`SizedGains::table`] prints
//! them and [`SizedGains::to_toml`] writes the `[controller]` table a user can edit and pass back.

use std::fmt::Write as _;

use super::{ArmControllerConfig, JointGains, Method, ReachingLaw, Surface};
use crate::error::{Error, Result};
use crate::nominal::NominalModel;
use crate::plant::{Disturbance, JointDisturbance, TwoLinkParameters};
use crate::reference::{ArmReference, Reference};

/// Times along one trial of the reference at which the nominal model is evaluated.
pub const SIZING_POINTS: usize = 500;

/// Share of a joint's torque headroom the switching terms may flip by before a boundary layer is used.
pub const SWITCHING_SHARE: f64 = 0.1;

/// The trial over which an endless trial's reference is measured, and the paper's [s].
const PAPER_TRIAL: f64 = 5.0;

/// The highest surface gain c and reaching gain k at sample time `dt`: π / (10 dt), a twentieth of the
/// sample rate 2π/dt.
pub fn bandwidth_cap(dt: f64) -> f64 {
    std::f64::consts::PI / (10.0 * dt)
}

/// The most any frequency of a trial may grow from one trial to the next under the learning update: the
/// learning gain is cut until the trial-to-trial factor `|1 − L G(jω)|` of the joint's loop stays at or
/// below it ([`ArmControllerConfig::sized`], "Learning and adaptation within the boundary layer").
pub const LEARNING_GROWTH: f64 = 1.01;

/// The gain margin the RBF network's adaptation keeps: its gain is at most half the one at which the
/// joint's loop within its boundary layer would lose its stability.
pub const ADAPTATION_MARGIN: f64 = 2.0;

/// Frequencies, log-spaced from the trial's 2π/T to the sample rate's π/dt, at which a joint's loop is
/// evaluated.
const LOOP_FREQUENCIES: usize = 2000;

/// A complex number, for the joint loop's frequency response (nothing more is needed than these).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Complex {
    re: f64,
    im: f64,
}

impl Complex {
    const fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }
    fn real(re: f64) -> Self {
        Complex { re, im: 0.0 }
    }
    fn norm_sqr(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
    fn powf(self, x: f64) -> Self {
        let (r, theta) = (self.abs().powf(x), x * self.im.atan2(self.re));
        Complex::new(r * theta.cos(), r * theta.sin())
    }
}

impl std::ops::Add for Complex {
    type Output = Complex;
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}

impl std::ops::Mul for Complex {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        Complex::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
}

impl std::ops::Mul<Complex> for f64 {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        Complex::new(self * o.re, self * o.im)
    }
}

impl std::ops::Div for Complex {
    type Output = Complex;
    fn div(self, o: Complex) -> Complex {
        let d = o.norm_sqr();
        Complex::new((self.re * o.re + self.im * o.im) / d, (self.im * o.re - self.re * o.im) / d)
    }
}

/// One joint's loop linearised within its boundary layer φ > 0, where sat(s/φ) = s/φ: the error e of a
/// joint of inertia M̂/ρ (the nominal model is ρ times the arm) under the method's law, each operator by
/// its frequency response at p = jω (D^α by the Grünwald–Letnikov symbol ((1 − e^(−p dt))/dt)^α of the
/// discrete operator, the rest continuous). The law's commanded acceleration reaches the arm scaled by ρ:
/// `p² e = −ρ (a_law(p) e + a_ff)`; `s(p)` is the surface per unit e.
struct LinearJointLoop {
    method: Method,
    c: f64,
    lambda: f64,
    k: f64,
    beta: f64,
    gamma: f64,
    boundary_layer: f64,
    nominal_inertia: f64,
    model_scale: f64,
    dt: f64,
}

impl LinearJointLoop {
    /// The trial's frequencies [rad/s].
    fn frequencies(trial: f64, dt: f64) -> impl Iterator<Item = f64> {
        let (low, high) = ((2.0 * std::f64::consts::PI / trial).ln(), (std::f64::consts::PI / dt).ln());
        (0..LOOP_FREQUENCIES).map(move |j| (low + (high - low) * j as f64 / (LOOP_FREQUENCIES - 1) as f64).exp())
    }

    /// D^α at p = jω.
    fn fractional(&self, alpha: f64, w: f64) -> Complex {
        let x = w * self.dt;
        Complex::new((1.0 - x.cos()) / self.dt, x.sin() / self.dt).powf(alpha)
    }

    /// s(p) and the law's acceleration per unit e without the network, at ω: the reaching term with
    /// sat(s/φ) = s/φ (eqs. 13, 28, 32), and for the RBF variants the robust torque γ s/φ through M̂.
    fn surface_and_law(&self, w: f64) -> (Complex, Complex) {
        let p = Complex::new(0.0, w);
        let g = 1.0 / self.boundary_layer;
        let s = match self.method.surface() {
            Surface::Classic => Complex::real(self.c) + p,
            Surface::Fractional => Complex::real(self.c) + p * self.fractional(self.beta - 1.0, w),
        };
        let law = match (self.method.surface(), self.method.reaching_law()) {
            (Surface::Classic, ReachingLaw::Exponential) => self.c * p + (self.lambda * g + self.k) * s,
            (Surface::Classic, ReachingLaw::Fractional) => {
                self.c * p + (self.k * g) * (self.fractional(1.0 - self.beta, w) * s)
            }
            (Surface::Fractional, _) => {
                self.fractional(1.0 - self.beta, w) * (self.c * p + (self.lambda * g + self.k) * s)
            }
        };
        let robust =
            if self.method.uses_rbf() { (self.gamma * g / self.nominal_inertia) * s } else { Complex::real(0.0) };
        (s, law + robust)
    }

    /// G(jω) = s / a_ff: the surface one unit of learned acceleration leaves, with the network's
    /// adaptation as an integral of s at rate `kappa` [1/s² per unit s] (Γ Σ_j h_j² / M̂ at e = ė = 0).
    fn learning_response(&self, w: f64, kappa: f64) -> Complex {
        let p = Complex::new(0.0, w);
        let (s, law) = self.surface_and_law(w);
        let law = law + (kappa * s) / p;
        (self.model_scale * s) / (p * p + self.model_scale * law)
    }

    /// The largest network rate κ that keeps the loop stable with a gain margin of [`ADAPTATION_MARGIN`]:
    /// the integral closes the loop `κ G(jω) / (jω)`, which can reach −1 only where Re G ≤ 0, so κ stays
    /// below ω / |G| there (`inf` where Re G > 0 at every frequency: the loop is passive and any rate is
    /// stable).
    fn stable_adaptation_rate(&self, trial: f64) -> f64 {
        LinearJointLoop::frequencies(trial, self.dt)
            .filter_map(|w| {
                let g = self.learning_response(w, 0.0);
                (g.re <= 0.0).then(|| w / g.abs())
            })
            .fold(f64::INFINITY, f64::min)
            / ADAPTATION_MARGIN
    }

    /// The worst trial-to-trial factor |1 − L G(jω)| at learning gain `l`, and the largest gain ≤ `l`
    /// at which no frequency grows by more than [`LEARNING_GROWTH`] per trial: per frequency,
    /// |1 − L G|² ≤ r² holds for L ≤ (Re G + √(Re G² + (r² − 1)|G|²)) / |G|².
    fn learning_gain(&self, trial: f64, kappa: f64, l: f64) -> (f64, f64) {
        let r2 = LEARNING_GROWTH * LEARNING_GROWTH - 1.0;
        let (mut growth, mut allowed) = (0.0f64, l);
        for w in LinearJointLoop::frequencies(trial, self.dt) {
            let g = self.learning_response(w, kappa);
            let m2 = g.norm_sqr();
            growth = growth.max((Complex::real(1.0) + (-l) * g).abs());
            allowed = allowed.min((g.re + (g.re * g.re + r2 * m2).sqrt()) / m2);
        }
        (growth, allowed)
    }
}

/// What one joint's gains were sized from, and the switching they give.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSizing {
    /// max M̂_ii along the reference: the controller's inertia [kg·m²].
    pub nominal_inertia: f64,
    /// max |b̂_i(q_d, 0)| along the reference: the gravity torque to hold [N·m].
    pub gravity: f64,
    /// The torque limit (`inf`: none) [N·m].
    pub torque_limit: f64,
    /// The paper's inertia this joint is compared to [kg·m²].
    pub paper_inertia: f64,
    /// σ_i = (M̂_ii / ρ) / m_paper, 2 significant digits.
    pub sigma: f64,
    /// The switching acceleration a_sw [rad/s²].
    pub switching_acceleration: f64,
    /// A_i: the torque the switching terms flip by [N·m].
    pub switching_amplitude: f64,
    /// H_i: the torque left beside gravity [N·m] (`inf` without a limit).
    pub headroom: f64,
    /// Within a boundary layer (φ_i > 0): the worst trial-to-trial factor |1 − L G(jω)| of the joint's
    /// linearised loop at the configured learning gain (above [`LEARNING_GROWTH`], the gain was cut);
    /// `None` for the pure sign, a sliding mode the linear loop does not describe.
    pub learning_growth: Option<f64>,
    /// r_i: the bound of the acceleration the nominal model leaves uncovered along the reference
    /// [rad/s²], `((1 − ρ)/ρ · max |τ̂_ff,i| + F_i) / M̂_ii` ("The uncovered model error").
    pub uncovered_acceleration: f64,
    /// r_i against the paper's arm's r of the joint it is compared to, 2 significant digits (0 where
    /// nothing is uncovered).
    pub uncovered_ratio: f64,
    /// The error band the model error leaves, `(r − λ)/(k c)` with λ neglected, against the paper's on its
    /// arm at the paper's gains: `ratio · k_paper c_paper / (k c)` (FISM, RFISM: `ratio · c_paper / c`).
    /// Above 1 the bandwidth cap π/(10 dt) (or [`SAMPLE_GAIN`]) stopped k and c short of covering the
    /// error as the paper does.
    pub band_against_paper: f64,
    /// g = ρ dt × the law's linear gain on ė at ω = π/dt (`nyquist_gain`): a velocity error alternating
    /// at the sample rate is multiplied by 1 − g per sample. At most [`SAMPLE_GAIN`] (c is cut to it).
    pub sample_gain: f64,
}

/// A configuration sized to an arm ([`ArmControllerConfig::sized`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SizedGains {
    /// The configuration with every per-joint list filled.
    pub config: ArmControllerConfig,
    /// The disturbance pulse sized to each joint.
    pub disturbance: JointDisturbance,
    /// What each joint's gains came from.
    pub joints: Vec<JointSizing>,
}

/// `x` rounded to 2 significant digits (decimal, as printed).
fn two_digits(x: f64) -> f64 {
    format!("{x:.1e}").parse().expect("a finite number prints as a number")
}

/// `x` to 4 significant digits for a table (the TOML keeps every digit).
fn four_digits(x: f64) -> String {
    // Below a millionth (a gravity torque of 1e-16 N·m: rounding), the plain decimal would run to 20 places.
    if x.is_finite() && x != 0.0 && x.abs() < 1e-6 {
        format!("{x:.3e}")
    } else if x.is_finite() {
        format!("{}", format!("{x:.3e}").parse::<f64>().expect("a finite number prints as a number"))
    } else {
        format!("{x}")
    }
}

/// Call `at(q_d, q̇_d, q̈_d)` at each of the [`SIZING_POINTS`] evenly spaced times of one trial of
/// `reference` over `trial` seconds, for `n` joints (an external reference has no setpoints: refused).
fn walk_reference(
    reference: &ArmReference,
    n: usize,
    trial: f64,
    mut at: impl FnMut(&[f64], &[f64], &[f64]) -> Result<()>,
) -> Result<()> {
    let (mut q, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for p in 0..SIZING_POINTS {
        let t = p as f64 * trial / SIZING_POINTS as f64;
        for i in 0..n {
            let s = reference.setpoint(i, t).ok_or_else(|| {
                Error::invalid("reference", "external", "a sine or step reference to size the gains along")
            })?;
            (q[i], dq[i], ddq[i]) = (s.qd, s.dqd, s.ddqd);
        }
        at(&q, &dq, &ddq)?;
    }
    Ok(())
}

/// Per joint, the largest M̂_ii and |b̂_i(q, 0)| at the setpoints of `reference` over `trial` seconds.
fn along_reference(
    nominal: &mut impl NominalModel,
    reference: &ArmReference,
    trial: f64,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = nominal.dof();
    let (mut inertia, mut gravity) = (vec![0.0f64; n], vec![0.0f64; n]);
    let zero = vec![0.0; n];
    walk_reference(reference, n, trial, |q, _, _| {
        let m = nominal.inertia_matrix(q)?;
        let b = nominal.bias_forces(q, &zero)?;
        for i in 0..n {
            inertia[i] = inertia[i].max(m[(i, i)]);
            gravity[i] = gravity[i].max(b[i].abs());
        }
        Ok(())
    })?;
    Ok((inertia, gravity))
}

/// The paper's arm along its reference: [max M_11, max M_22].
fn paper_inertia() -> Result<[f64; 2]> {
    let reference = ArmReference::paper_sine();
    let (m, _) = along_reference(&mut TwoLinkParameters::default(), &reference, PAPER_TRIAL)?;
    Ok([m[0], m[1]])
}

/// The bound of the acceleration a nominal model ρ times the arm leaves uncovered along the reference at
/// a joint whose nominal inertia is `inertia` and whose feedforward torque peaks at `peak_torque`
/// (`max_t |τ̂_ff,i|`, [`reference_torque`]: inertia, gravity, damping, springs, Coriolis) under a pulse
/// of amplitude `pulse`: `r_i = ((1 − ρ)/ρ · max_t |τ̂_ff,i| + pulse_i) / M̂_ii` [rad/s²]. The arm needs
/// τ̂_ff / ρ, the model supplies τ̂_ff, so (1 − ρ)/ρ of it is missing; the pulse is missing whole. Through
/// the arm's inertia M̂_ii / ρ both are an acceleration ρ r_i that the reaching law's ρ-scaled
/// acceleration has to beat.
fn uncovered_acceleration(peak_torque: f64, pulse: f64, inertia: f64, model_scale: f64) -> f64 {
    ((1.0 - model_scale) / model_scale * peak_torque + pulse) / inertia
}

/// The paper's arm's [`uncovered_acceleration`] per joint along its own reference, at the same ρ and
/// pulse: the model error the paper's gains were chosen against.
fn paper_uncovered_acceleration(model_scale: f64, pulse: f64) -> Result<[f64; 2]> {
    let reference = ArmReference::paper_sine();
    let mut nominal = TwoLinkParameters::default().scaled(model_scale)?;
    let (m, _) = along_reference(&mut nominal, &reference, PAPER_TRIAL)?;
    let peak = reference_torque(&mut nominal, &reference, PAPER_TRIAL)?;
    Ok([0, 1].map(|i| uncovered_acceleration(peak[i], pulse, m[i], model_scale)))
}

/// FISM and RFISM: k is the gain of the switching term k D^(1-β) sign(s) (eq. 32), there is no k s.
fn switches_with_k(method: Method) -> bool {
    method.surface() == Surface::Classic && method.reaching_law() == ReachingLaw::Fractional
}

/// The reaching gain k and the surface gain c of a joint whose uncovered model error is `ratio` times the
/// paper's (r_i / r_paper, [`uncovered_acceleration`]), from the paper's `k` and `c` already capped at
/// `cap` = π/(10 dt): both unchanged where the ratio is at most 1; else their product raised by the ratio,
/// k first, then c, neither past the cap. The sliding variable's dynamics with the model error d,
/// `ṡ = −ρ (λ sign(s) + k s) + d`, `|d| ≤ ρ r`, bring s into `|s| ≤ (r − λ)/k` and the error into
/// `|e| ≤ (r − λ)/(k c)`: raising k c by r / r_paper keeps this band where the paper's gains put it on
/// the paper's arm. FISM and RFISM have no k s: their k is the switching gain of a fractional reaching
/// law, an amplitude rather than a bandwidth, which `held_switching` sizes; here only their c is raised.
fn raised_for_uncovered_error(method: Method, k: f64, c: f64, ratio: f64, cap: f64) -> (f64, f64) {
    if ratio <= 1.0 {
        return (k, c);
    }
    let raised_k = if switches_with_k(method) { k } else { (k * ratio).min(cap) };
    let left = if raised_k > 0.0 && k > 0.0 { ratio * k / raised_k } else { ratio };
    (raised_k, (c * left).min(cap))
}

/// The switching acceleration of `method`: what one sign(s) of the reaching law adds to a [rad/s²].
fn switching_acceleration(method: Method, lambda: f64, k: f64, beta: f64, dt: f64) -> f64 {
    match (method.surface(), method.reaching_law()) {
        (Surface::Classic, ReachingLaw::Exponential) => lambda,
        (Surface::Classic, ReachingLaw::Fractional) => k * dt.powf(beta - 1.0),
        (Surface::Fractional, _) => lambda * dt.powf(beta - 1.0),
    }
}

/// The margin by which FISM's and RFISM's switching gain k covers a joint's uncovered model error r
/// (`held_switching`). r counts the joint's own missing torque only; what the other joints' reaching
/// terms couple in through the inertia is not in it. k matters only while s is outside the layer (within
/// it the gain is k/φ, which [`FRACTIONAL_CROSSOVER`] fixes). Chosen on the Franka kitchen with
/// continuous-time inverse dynamics as its nominal model (what an RK4 arm's nominal model is; it leaves
/// most of the damped wrists' commanded acceleration undelivered, so s leaves the layer): its forearm roll
/// (joint 5) takes the upper arm roll's (joint 3) through the inertia, and at a margin of 2 its last trial
/// ended at 1.8 rad, at 4 at 0.020 rad. With the discrete-time inverse dynamics the Franka's Euler steps get,
/// s stays in the layer and 2 and 4 give the same errors.
pub const SWITCHING_COVER: f64 = 4.0;

/// Where FISM's and RFISM's boundary layer puts the crossover of s's own loop within it, in units of the
/// bandwidth cap π/(10 dt): φ = k / (FRACTIONAL_CROSSOVER · π/(10 dt))^β. That loop's open loop
/// (k/φ) (jω)^(-β) lags by β · 90° (63° at the paper's β = 0.7) where ISMC's k s lags by the integrator's
/// 90°; the phase it keeps pays for the sample-and-hold delay at twice the frequency. Its sample gain
/// ([`SAMPLE_GAIN`]) is then 0.96, at any dt. Measured on the Franka kitchen, 3 trials: FISM's worst joint
/// 5.9e-3 rad with the crossover at the cap, 4.4e-3 at twice it (with continuous-time inverse dynamics as
/// the nominal model, 0.044 and 0.032); at about eight times it the loop oscillates against the limits
/// (joints 2, 4, 6 saturated 30–60 % of the samples).
pub const FRACTIONAL_CROSSOVER: f64 = 2.0;

/// The most a joint's law may change its velocity error within one sample at the highest frequency the
/// sample rate holds ([`JointSizing::sample_gain`]): with g ≤ 1 the factor 1 − g on an error alternating
/// at the sample rate is not negative, so the loop does not flip it from sample to sample (the torque
/// banging between its limits), and g = 2, where it would grow, is twice away. ISMC at the bandwidth cap
/// has g = 2 ρ π/10 = 0.50 (ρ = 0.8), FISM's layer at FRACTIONAL_CROSSOVER 0.96, and the paper's FISMSC on
/// its arm 0.35; FISMSC at the cap on a 2 ms arm would have 2.5 (D^(1-β) amplifies c ė by (2/dt)^(1-β) ≈ 7.9
/// there), and c gives way. Measured on the Franka kitchen (3 trials): FISMSC's torque on joint 1 banged
/// between ±87 N·m on 53 % of the samples (c = 127, g = 1.9; total variation 6.1e4 N·m/s); with c cut to
/// g = 1, none.
pub const SAMPLE_GAIN: f64 = 1.0;

/// The law's linear gain on ė at ω = π/dt, as `(c_share, rest)` with the gain `c_share · c + rest`
/// [1/s]: D^α is (2/dt)^α there (its Grünwald–Letnikov symbol at z = −1), e's own terms are a factor
/// dt smaller. ISMC, RISM: c ė + k s → c + k. FISM, RFISM: c ė + k D^(1-β) s/φ → c + (k/φ) (2/dt)^(1-β)
/// within a layer (the pure sign's k is a switching amplitude, not a linear gain). FISMSC, RFISMSC:
/// D^(1-β) (c ė + k s) with s = c e + D^(β-1) ė → c (2/dt)^(1-β) + k. The switching terms λ sat(s/φ), γ sat(s/φ)
/// are not in it: the boundary layer rule bounds what they flip by.
fn nyquist_gain(method: Method, k: f64, beta: f64, boundary_layer: f64, dt: f64) -> (f64, f64) {
    let amplified = (2.0 / dt).powf(1.0 - beta);
    match (method.surface(), method.reaching_law()) {
        (Surface::Classic, ReachingLaw::Exponential) => (1.0, k),
        (Surface::Classic, ReachingLaw::Fractional) if boundary_layer > 0.0 => (1.0, k / boundary_layer * amplified),
        (Surface::Classic, ReachingLaw::Fractional) => (1.0, 0.0),
        (Surface::Fractional, _) => (amplified, k),
    }
}

/// What the fractional reaching term D^(1-β) sign(s) of FISM and RFISM (eq. 32) still gives, per unit of
/// k, once sign(s) has held for `hold` seconds: the Grünwald–Letnikov sum of a unit step,
/// `Σ_{j ≤ hold/dt} w_j(1 − β) / dt^(1−β)` ≈ hold^(β−1) / Γ(β). Unlike λ sign(s), the term fades while the sign holds,
/// so a k that beats the model error r only at the flip does not hold it: k is sized against this value.
fn held_switching(beta: f64, dt: f64, hold: f64) -> f64 {
    let samples = (hold / dt).round().max(1.0) as usize + 1;
    crate::fractional::grunwald_letnikov_weights(1.0 - beta, samples).iter().sum::<f64>() * dt.powf(beta - 1.0)
}

/// Share of a joint's torque limit the default reference's own torque may take: the rest is left for
/// the feedback, the learning and the disturbance.
pub const REFERENCE_SHARE: f64 = 0.5;

/// Passes of [`fit_reference_to_limits`]: the torque along a sine is about linear in its amplitude
/// (inertia, damping, Coriolis at small amplitudes), so a few rescalings settle it.
const REFERENCE_PASSES: usize = 4;

/// The peak torque `max_t |τ_ff,i|` the nominal model needs to follow `reference` over `trial` seconds,
/// `τ_ff = M̂(q_d) q̈_d + b̂(q_d, q̇_d)` (gravity, damping and Coriolis in b̂), per joint.
pub fn reference_torque(nominal: &mut impl NominalModel, reference: &ArmReference, trial: f64) -> Result<Vec<f64>> {
    let n = nominal.dof();
    let (mut peak, mut tau) = (vec![0.0f64; n], vec![0.0; n]);
    walk_reference(reference, n, trial, |q, dq, ddq| {
        nominal.inverse_dynamics(q, dq, ddq, &mut tau)?;
        for i in 0..n {
            peak[i] = peak[i].max(tau[i].abs());
        }
        Ok(())
    })?;
    Ok(peak)
}

/// `reference` with each joint's sine amplitude shrunk until the torque the nominal model needs to follow
/// it stays within [`REFERENCE_SHARE`] of the joint's limit ([`reference_torque`]); joints without a
/// limit, and joints already within it, keep their amplitude. A joint whose limit its gravity torque
/// alone exceeds cannot be helped by a smaller swing: it keeps the smallest amplitude tried, and the run
/// will show it saturate. Only for a sine (a step is returned as it is). `model_scale` ρ: the nominal model
/// is ρ times the arm, so the arm's own torque is the nominal one divided by ρ.
pub fn fit_reference_to_limits(
    reference: &ArmReference,
    nominal: &mut impl NominalModel,
    model_scale: f64,
    torque_limit: &[f64],
    trial: f64,
) -> Result<ArmReference> {
    let mut fitted = reference.clone();
    if reference.kind != Reference::Sine || torque_limit.is_empty() {
        return Ok(fitted);
    }
    crate::error::check::positive("model_scale", model_scale)?;
    let trial = if trial > 0.0 { trial } else { PAPER_TRIAL };
    for _ in 0..REFERENCE_PASSES {
        let peak = reference_torque(nominal, &fitted, trial)?;
        let mut changed = false;
        for (i, joint) in fitted.joints.iter_mut().enumerate() {
            let allowed = REFERENCE_SHARE * torque_limit.get(i).copied().unwrap_or(f64::INFINITY);
            let needed = peak[i] / model_scale;
            if needed > allowed && joint.amplitude > 0.0 {
                joint.amplitude *= allowed / needed;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    Ok(fitted)
}

impl ArmControllerConfig {
    /// This configuration sized to the arm whose nominal model is `nominal` (ρ = `model_scale` times the
    /// arm), by the rules of [`crate::controller::sizing`]: every per-joint list filled, c and k capped
    /// for the sample rate, and `pulse` (the paper's shape and amplitude) sized to each joint. The
    /// configured scalars are the paper's values the rules start from; `torque_limit` the arm's limits.
    /// Refused, naming the field: a configuration invalid for the arm, an external reference, a
    /// nominal model whose inertia along the reference is not positive and finite.
    pub fn sized(self, nominal: &mut impl NominalModel, model_scale: f64, pulse: Disturbance) -> Result<SizedGains> {
        let n = nominal.dof();
        let mut cfg = self.resized(n);
        cfg.validate(n)?;
        crate::error::check::positive("model_scale", model_scale)?;
        pulse.validate()?;
        if cfg.reference.kind == Reference::External {
            return Err(Error::invalid("reference", "external", "a sine or step reference to size the gains along"));
        }
        let trial = if cfg.trial_length > 0.0 { cfg.trial_length } else { PAPER_TRIAL };
        let (inertia, gravity) = along_reference(nominal, &cfg.reference, trial)?;
        let paper = paper_inertia()?;
        let peak_torque = reference_torque(nominal, &cfg.reference, trial)?;
        let paper_uncovered = paper_uncovered_acceleration(model_scale, pulse.amplitude)?;
        let dt = cfg.sample_time;
        let cap = bandwidth_cap(dt);
        let gains = cfg.joint_gains(n);
        let mut per_joint = JointGains::default();
        let mut joints = Vec::with_capacity(n);
        let mut c = Vec::with_capacity(n);
        for i in 0..n {
            let m = inertia[i];
            if !(m > 0.0 && m.is_finite()) {
                return Err(Error::invalid(
                    format!("nominal inertia M[{i}][{i}]"),
                    m,
                    "a positive, finite inertia along the reference",
                ));
            }
            let paper_inertia = paper[i.min(1)];
            let sigma = two_digits(m / model_scale / paper_inertia);
            let g = gains[i];
            let uncovered = uncovered_acceleration(peak_torque[i], sigma * pulse.amplitude, m, model_scale);
            // The paper's r is positive whenever this joint's is: both come from the same ρ and pulse, and
            // the paper's arm has inertia and gravity along its reference.
            let uncovered_ratio = if uncovered > 0.0 { two_digits(uncovered / paper_uncovered[i.min(1)]) } else { 0.0 };
            let (mut k, c_i) =
                raised_for_uncovered_error(cfg.method, g.k.min(cap), cfg.c[i].min(cap), uncovered_ratio, cap);
            if switches_with_k(cfg.method) && uncovered_ratio > 1.0 {
                // The error keeps its sign for about half a period of the joint's sine (a step's: the trial).
                let hold = match cfg.reference.joints.get(i) {
                    Some(j) if cfg.reference.kind == Reference::Sine && j.omega > 0.0 => std::f64::consts::PI / j.omega,
                    _ => trial,
                };
                // Only a torque limit bounds what so large a k asks at a flip (2 M̂ k dt^(β-1)), and makes the
                // boundary layer that turns it into a gain; without one it stops at the bandwidth cap.
                let covering = SWITCHING_COVER * uncovered / held_switching(cfg.beta, dt, hold);
                let limited = cfg.torque_limit.get(i).is_some_and(|l| l.is_finite());
                k = k.max(if limited { covering } else { covering.min(cap) });
            }
            let lambda = g.lambda;
            let gamma = sigma * g.gamma;
            let adaptation_gain = sigma * g.adaptation_gain;
            let a_sw = switching_acceleration(cfg.method, lambda, k, cfg.beta, dt);
            let robust = if cfg.method.uses_rbf() { gamma } else { 0.0 };
            let amplitude = 2.0 * (m * a_sw + robust);
            let limit = cfg.torque_limit.get(i).copied().unwrap_or(f64::INFINITY);
            let headroom = (limit - gravity[i]).max(0.1 * limit);
            let boundary_layer = if limit.is_finite() && amplitude > SWITCHING_SHARE * headroom {
                if switches_with_k(cfg.method) {
                    // Within the layer s obeys ṡ ≈ −(k/φ) D^(1-β) s, which crosses over at (k/φ)^(1/β).
                    (k / (FRACTIONAL_CROSSOVER * cap).powf(cfg.beta)).max(g.boundary_layer)
                } else {
                    (a_sw * dt * amplitude / (SWITCHING_SHARE * headroom)).max(g.boundary_layer)
                }
            } else {
                g.boundary_layer
            };
            // The sample rate's own limit on the linear gains: at ω = π/dt one sample changes ė by the factor
            // 1 − g; c gives way (it is the gain the fractional surface's D^(1-β) amplifies most).
            let (c_share, rest) = nyquist_gain(cfg.method, k, cfg.beta, boundary_layer, dt);
            let allowed = SAMPLE_GAIN / (model_scale * dt);
            let c_i = if c_share * c_i + rest > allowed && rest < allowed { (allowed - rest) / c_share } else { c_i };
            let sample_gain = model_scale * dt * (c_share * c_i + rest);
            let band_against_paper = if switches_with_k(cfg.method) {
                uncovered_ratio * cfg.c[i] / c_i
            } else {
                uncovered_ratio * g.k * cfg.c[i] / (k * c_i)
            };
            let (centres, width) = cfg.joint_rbf(i);
            let (mut learning_gain, mut adaptation_gain, mut learning_growth) =
                (cfg.joint_learning_gain(i), adaptation_gain, None);
            if boundary_layer > 0.0 {
                let joint_loop = LinearJointLoop {
                    method: cfg.method,
                    c: c_i,
                    lambda,
                    k,
                    beta: cfg.beta,
                    gamma,
                    boundary_layer,
                    nominal_inertia: m,
                    model_scale,
                    dt,
                };
                // The network's adaptation integrates s at κ = Γ Σ_j h_j² / M̂ (the Gaussians at e = ė = 0).
                let h2: f64 = centres.iter().map(|c| (-2.0 * c * c / (width * width)).exp()).sum();
                let mut kappa = if cfg.method.uses_rbf() { adaptation_gain * h2 / m } else { 0.0 };
                let stable = joint_loop.stable_adaptation_rate(trial);
                if kappa > stable {
                    (kappa, adaptation_gain) = (stable, stable * m / h2);
                }
                let (growth, allowed) = joint_loop.learning_gain(trial, kappa, learning_gain);
                learning_gain = learning_gain.min(allowed.max(0.0));
                learning_growth = Some(growth);
            }
            c.push(c_i);
            per_joint.lambda.push(lambda);
            per_joint.k.push(k);
            per_joint.gamma.push(gamma);
            per_joint.adaptation_gain.push(adaptation_gain);
            per_joint.rbf_width.push(width);
            per_joint.rbf_centres.push(centres.to_vec());
            per_joint.learning_gain.push(learning_gain);
            per_joint.boundary_layer.push(boundary_layer);
            joints.push(JointSizing {
                nominal_inertia: m,
                gravity: gravity[i],
                torque_limit: limit,
                paper_inertia,
                sigma,
                switching_acceleration: a_sw,
                switching_amplitude: amplitude,
                headroom,
                learning_growth,
                uncovered_acceleration: uncovered,
                uncovered_ratio,
                band_against_paper,
                sample_gain,
            });
        }
        let disturbance =
            JointDisturbance { pulse, amplitude: joints.iter().map(|j| j.sigma * pulse.amplitude).collect() };
        cfg.c = c;
        cfg.per_joint = per_joint;
        cfg.validate(n)?;
        Ok(SizedGains { config: cfg, disturbance, joints })
    }
}

impl SizedGains {
    /// The chosen values as a Markdown table, one row per joint (`names`: the joints' names, else
    /// 1-based numbers).
    pub fn table(&self, names: &[impl AsRef<str>]) -> String {
        let cfg = &self.config;
        let p = &cfg.per_joint;
        let mut s = format!(
            "Gains sized to the arm ({}, dt = {} s; rules: σ = inertia / the paper's, 2 digits; γ, Γ and the pulse × σ; \
             where the model error r = ((1 − ρ)/ρ max|τ̂_ff| + pulse) / M̂_ii exceeds the paper's, k c × r / the paper's r, k first, \
             c, k ≤ π/(10 dt) (FISM, RFISM: c alone; their switching k covers {} r while the sign holds half a period); \
             φ > 0 where the switching torque A exceeds {} of the headroom H = limit − gravity (FISM, RFISM: φ = k / ({} π/(10 dt))^β); \
             within φ > 0, Γ and L cut so that the linearised loop keeps its stability and no frequency grows by more than {} per trial)\n\n",
            cfg.method,
            cfg.sample_time,
            SWITCHING_COVER,
            SWITCHING_SHARE,
            FRACTIONAL_CROSSOVER,
            LEARNING_GROWTH
        );
        s.push_str("| joint | M̂_ii [kg·m²] | gravity [N·m] | limit [N·m] | σ | c | λ | k | γ [N·m] | Γ | L | φ | A [N·m] | H [N·m] | pulse [N·m] | r [rad/s²] | r / paper's | band / paper's |\n");
        s.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
        for (i, j) in self.joints.iter().enumerate() {
            let name = names.get(i).map_or_else(|| (i + 1).to_string(), |n| n.as_ref().to_string());
            let _ = writeln!(
                s,
                "| {name} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                four_digits(j.nominal_inertia),
                four_digits(j.gravity),
                four_digits(j.torque_limit),
                j.sigma,
                four_digits(cfg.c[i]),
                four_digits(p.lambda[i]),
                four_digits(p.k[i]),
                four_digits(p.gamma[i]),
                four_digits(p.adaptation_gain[i]),
                four_digits(p.learning_gain[i]),
                four_digits(p.boundary_layer[i]),
                four_digits(j.switching_amplitude),
                four_digits(j.headroom),
                four_digits(self.disturbance.amplitude[i]),
                four_digits(j.uncovered_acceleration),
                j.uncovered_ratio,
                four_digits(j.band_against_paper)
            );
        }
        // Where nothing was capped the band is 1 up to the rounding of k c's products: a relative 1e-9 above
        // it is a cap, not rounding.
        for (i, j) in self.joints.iter().enumerate().filter(|(_, j)| j.band_against_paper > 1.0 + 1e-9) {
            let name = names.get(i).map_or_else(|| (i + 1).to_string(), |n| n.as_ref().to_string());
            let _ = writeln!(
                s,
                "\nCapped: {name}'s model error is {} times the paper's; k and c stop at π/(10 dt) = {}, so its error band \
                 (r − λ)/(k c) is {} times the paper's.",
                j.uncovered_ratio,
                four_digits(bandwidth_cap(cfg.sample_time)),
                four_digits(j.band_against_paper)
            );
        }
        // A cut c leaves g at SAMPLE_GAIN exactly, up to the rounding of (allowed − rest)/c_share.
        for (i, _) in self.joints.iter().enumerate().filter(|(_, j)| j.sample_gain > SAMPLE_GAIN - 1e-9) {
            let name = names.get(i).map_or_else(|| (i + 1).to_string(), |n| n.as_ref().to_string());
            let _ = writeln!(
                s,
                "\nSample rate: {name}'s c is cut to {} so that one sample changes a velocity error alternating at the \
                 sample rate by at most {SAMPLE_GAIN} of itself (ρ dt × the law's gain on ė at π/dt).",
                four_digits(cfg.c[i])
            );
        }
        s
    }

    /// The whole `[controller]` table of the sized configuration (the per-joint lists in
    /// `[controller.per_joint]`), for a configuration file a user can edit and pass back: it reads back
    /// as this configuration, bit for bit. The per-joint pulse amplitudes are a comment: the pulse is the
    /// plant's, not the controller's.
    pub fn to_toml(&self) -> Result<String> {
        #[derive(serde::Serialize)]
        struct File<'a> {
            controller: &'a ArmControllerConfig,
        }
        let table = toml::to_string(&File { controller: &self.config })
            .map_err(|e| Error::Config(format!("the sized configuration as TOML: {e}")))?;
        let amplitudes: Vec<String> = self.disturbance.amplitude.iter().map(|a| format!("{a:?}")).collect();
        Ok(format!(
            "# Gains sized to the arm by fosmc (ArmControllerConfig::sized; the rules: docs/library.md, \"Gains sized to the arm\").\n\
             # Edit and pass back: every per-joint list has one entry per joint.\n\
             # The disturbance pulse sized to each joint [N·m]: [{}]\n\n{table}",
            amplitudes.join(", ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::tests_arm::Diagonal;
    use crate::controller::{ArmController, TwoLinkControllerConfig};
    use crate::plant::TwoLinkArm;
    use crate::reference::JointReference;

    /// The paper's setting as an n-joint configuration: its gains, its reference as two sines.
    fn paper_config(method: Method) -> ArmControllerConfig {
        ArmControllerConfig {
            reference: ArmReference::paper_sine(),
            ..TwoLinkControllerConfig::for_method(method).arm_config()
        }
    }

    fn paper_nominal() -> TwoLinkParameters {
        TwoLinkParameters::default().scaled(0.8).unwrap()
    }

    /// On the paper's arm (the analytic model scaled by ρ = 0.8, its reference, no torque limit) the
    /// sized gains are the paper's, bit for bit, for every method: σ = 1, c, λ, k, γ, Γ, L, the centres and
    /// width as configured, φ = 0, the pulse the configured one; and a trial of the sized controller is
    /// the unsized one's, bit for bit.
    #[test]
    fn the_papers_arm_gets_the_papers_gains() {
        for method in Method::ALL {
            let cfg = paper_config(method);
            let sized = cfg.clone().sized(&mut paper_nominal(), 0.8, Disturbance::default()).unwrap();
            assert_eq!(sized.joints.iter().map(|j| j.sigma).collect::<Vec<_>>(), [1.0, 1.0], "{method}");
            // Its model error is the paper's (the ratio rounds to 1), so k and c stay the paper's.
            assert_eq!(sized.joints.iter().map(|j| j.uncovered_ratio).collect::<Vec<_>>(), [1.0, 1.0], "{method}");
            let s = &sized.config;
            assert_eq!(s.c, cfg.c);
            let p = &s.per_joint;
            for (got, want) in [
                (&p.lambda, cfg.lambda),
                (&p.k, cfg.k),
                (&p.gamma, cfg.gamma),
                (&p.adaptation_gain, cfg.adaptation_gain),
                (&p.learning_gain, cfg.learning_gain),
                (&p.rbf_width, cfg.rbf_width),
                (&p.boundary_layer, 0.0),
            ] {
                assert_eq!(got.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), [want.to_bits(); 2], "{method}");
            }
            assert_eq!(p.rbf_centres, [cfg.rbf_centres.clone(), cfg.rbf_centres.clone()]);
            assert_eq!(sized.disturbance.amplitude, [Disturbance::default().amplitude; 2]);
            let run = |c: ArmControllerConfig| {
                let mut ctl =
                    ArmController::new(ArmControllerConfig { trial_length: 0.5, ..c }, paper_nominal()).unwrap();
                let mut plant = TwoLinkArm::paper_default();
                let mut bits = Vec::new();
                for _ in 0..500 {
                    let x = plant.state();
                    let tau = ctl.sample(&x.q, &x.dq, None).unwrap().tau.clone();
                    bits.extend(tau.iter().map(|t| t.to_bits()));
                    plant.step([tau[0], tau[1]]).unwrap();
                }
                (bits, ctl.learning().profile().to_vec())
            };
            assert_eq!(run(sized.config.clone()), run(cfg), "{method}");
            // Every list filled, every joint the paper's values: the uniform copy of the sample.
            assert!(ArmController::new(sized.config.clone(), paper_nominal()).unwrap().has_uniform_gains(), "{method}");
        }
    }

    /// A light wrist (a hundredth of the paper's distal inertia) gets a hundredth of the torque-unit
    /// gains and of the pulse; the base joint at the paper's base inertia keeps the paper's; the
    /// acceleration-unit gains do not change. (σ is exact here: 0.01 · 8.98 / 8.98 rounds to 0.01.)
    #[test]
    fn a_light_wrist_gets_proportionally_smaller_torque_gains() {
        let paper = paper_inertia().unwrap();
        let mut arm = Diagonal { m: vec![0.8 * paper[0], 0.8 * 0.01 * paper[1]], d: vec![0.0; 2], g: vec![100.0, 0.1] };
        let cfg = ArmControllerConfig { method: Method::Rfismsc, ..paper_config(Method::Rfismsc) };
        let sized = cfg.clone().sized(&mut arm, 0.8, Disturbance { amplitude: 5.0, ..Disturbance::default() }).unwrap();
        assert_eq!(sized.joints.iter().map(|j| j.sigma).collect::<Vec<_>>(), [1.0, 0.01]);
        let p = &sized.config.per_joint;
        assert_eq!(p.gamma, [0.5, 0.01 * 0.5]);
        assert_eq!(p.adaptation_gain, [500.0, 0.01 * 500.0]);
        assert_eq!(sized.disturbance.amplitude, [5.0, 0.01 * 5.0]);
        assert_eq!(
            (p.lambda.clone(), p.k.clone(), p.learning_gain.clone()),
            (vec![0.5; 2], vec![50.0; 2], vec![10.0; 2])
        );
        // max |0.1 cos q2| along q2 = cos 3t is 0.1 at q2 = 0, which the 500-point grid (steps of 0.01 s,
        // at most 0.015 rad from q2 = 0) misses by at most 0.1 (1 - cos 0.015) ≈ 1.1e-5.
        assert!((sized.joints[1].gravity - 0.1).abs() <= 1.2e-5, "{:?}", sized.joints[1]);
        // The table names every joint and the TOML reads back as the sized configuration, bit for bit.
        let table = sized.table(&["shoulder", "wrist"]);
        assert!(table.contains("| shoulder |") && table.contains("| wrist |") && table.contains("| 0.01 |"), "{table}");
        #[derive(serde::Deserialize)]
        struct File {
            controller: ArmControllerConfig,
        }
        let text = sized.to_toml().unwrap();
        let back: File = toml::from_str(&text).unwrap();
        assert_eq!(back.controller, sized.config, "{text}");
        assert!(text.contains("[controller.per_joint]"), "{text}");
    }

    /// With a torque limit the switching terms get a boundary layer where their flip A exceeds a tenth
    /// of the headroom H = limit − gravity: ISMC's φ = a_sw dt A / (0.1 H) (a_sw = λ), FISM's
    /// φ = k / (2 π/(10 dt))^β (at the paper's gains on a 20 N·m joint, whose flip uses a_sw = k dt^(β-1));
    /// a limit far above the switching keeps the pure sign; the sample rate caps c and k at π/(10 dt).
    #[test]
    fn limits_and_the_sample_rate_shape_the_switching() {
        let mut arm = Diagonal { m: vec![2.0], d: vec![0.0], g: vec![5.0] };
        let one = |method, limit: f64, dt: f64| ArmControllerConfig {
            torque_limit: vec![limit],
            sample_time: dt,
            reference: ArmReference {
                kind: Reference::Sine,
                joints: vec![JointReference { amplitude: 0.5, omega: 2.0, ..JointReference::default() }],
            },
            ..ArmControllerConfig::for_joints(method, 1)
        };
        let sized = one(Method::Fism, 20.0, 1e-3).sized(&mut arm, 0.8, Disturbance::default()).unwrap();
        let j = sized.joints[0];
        let a_sw = 50.0 * 1e-3f64.powf(0.7 - 1.0);
        assert_eq!(j.switching_acceleration, a_sw);
        assert_eq!(j.switching_amplitude, 2.0 * (2.0 * a_sw));
        assert_eq!(j.headroom, 20.0 - 5.0);
        assert_eq!(sized.config.per_joint.k, [50.0]);
        assert_eq!(
            sized.config.per_joint.boundary_layer,
            [50.0 / (FRACTIONAL_CROSSOVER * bandwidth_cap(1e-3)).powf(0.7)]
        );
        // ISMC's switching flips by 2 · 2 · 0.5 = 2 N·m, above a tenth of the 15 − 5 N·m headroom.
        let tight = one(Method::Ismc, 15.0, 1e-3).sized(&mut arm, 0.8, Disturbance::default()).unwrap();
        let want = 0.5 * 1e-3 * 2.0 / (SWITCHING_SHARE * 10.0);
        assert_eq!(
            (tight.joints[0].switching_amplitude, tight.config.per_joint.boundary_layer.clone()),
            (2.0, vec![want])
        );
        // ISMC's switching flips by 2 · 2 · 0.5 = 2 N·m, below a tenth of 1000 − 5: the pure sign.
        let roomy = one(Method::Ismc, 1000.0, 1e-3).sized(&mut arm, 0.8, Disturbance::default()).unwrap();
        assert_eq!(roomy.config.per_joint.boundary_layer, [0.0]);
        // No limit: no layer, however large the switching.
        let free = ArmControllerConfig { torque_limit: Vec::new(), ..one(Method::Fism, 1.0, 1e-3) }
            .sized(&mut arm, 0.8, Disturbance::default())
            .unwrap();
        assert_eq!((free.config.per_joint.boundary_layer.clone(), free.joints[0].headroom), (vec![0.0], f64::INFINITY));
        // At dt = 20 ms the cap π/(10 dt) ≈ 15.7 rad/s binds c and k.
        let slow = one(Method::Ismc, 1000.0, 0.02).sized(&mut arm, 0.8, Disturbance::default()).unwrap();
        assert_eq!((slow.config.c[0], slow.config.per_joint.k[0]), (bandwidth_cap(0.02), bandwidth_cap(0.02)));
    }

    /// One joint of inertia `m` and viscous damping `d` (no gravity) driven by `cfg`'s controller, whose
    /// nominal model is 0.8 times it, through its torque limit where it has one: the worst max|e| of each of
    /// `trials` trials, the arm restarting on the reference. Semi-implicit Euler with the damping implicit, as
    /// MuJoCo's default integrator does (where M/D is below the step, as on a Franka's wrist, an explicit step
    /// would diverge by itself).
    fn joint_trials(cfg: ArmControllerConfig, m: f64, d: f64, trials: usize) -> Vec<f64> {
        let dt = cfg.sample_time;
        let limit = cfg.torque_limit.first().copied().unwrap_or(f64::INFINITY);
        let n = cfg.samples_per_trial().unwrap();
        let r = cfg.reference.joints[0];
        let mut ctl = ArmController::new(cfg, joint(0.8 * m, 0.8 * d)).unwrap();
        (0..trials)
            .map(|_| {
                let (mut q, mut dq, mut worst) = (r.offset, r.amplitude * r.omega, 0.0f64);
                for _ in 0..n {
                    let out = ctl.sample(&[q], &[dq], None).unwrap();
                    worst = worst.max(out.joints[0].e.abs());
                    dq = (dq + dt * out.tau[0].clamp(-limit, limit) / m) / (1.0 + dt * d / m);
                    q += dt * dq;
                }
                worst
            })
            .collect()
    }

    /// One joint of inertia `m` and damping `d`, no gravity.
    fn joint(m: f64, d: f64) -> Diagonal {
        Diagonal { m: vec![m], d: vec![d], g: vec![0.0] }
    }

    /// The Pusher's shoulder in miniature: a 0.81 kg·m² joint limited to ±2 N·m at 10 ms, with a wide
    /// boundary layer φ = 10³ configured (the rule sizes a far narrower one; a user may set any). FISM's
    /// switching (a_sw = k dt^(β-1) ≈ 125 rad/s², flipping 162 N·m) within it leaves a reaching term
    /// k D^(1-β) s/φ that all but vanishes: the surface's own c ė, with the model 0.8 times the arm,
    /// leaves the loop with a negative real part at the trial's low frequencies, and the learning at the
    /// paper's L = 10 multiplies them by |1 − L G| ≈ 8 per trial. Measured here with that L kept: the
    /// error grows more than tenfold by the fifth trial. With the learning gain cut to where no frequency
    /// grows by more than LEARNING_GROWTH per trial, no trial is worse than the first by more than 1 %.
    /// RFISM's network, cut too, likewise. ISMC on the same joint, in the layer its rule sizes, contracts
    /// at L = 10 and keeps it.
    #[test]
    fn the_learning_gain_is_cut_where_the_boundary_layer_leaves_it_no_contraction() {
        let (m, dt) = (0.81, 0.01);
        let one = |method, layer| ArmControllerConfig {
            torque_limit: vec![2.0],
            sample_time: dt,
            trial_length: 5.0,
            c: vec![bandwidth_cap(dt)],
            boundary_layer: layer,
            reference: ArmReference {
                kind: Reference::Sine,
                joints: vec![JointReference { amplitude: 0.15, omega: 3.0, ..JointReference::default() }],
            },
            ..ArmControllerConfig::for_joints(method, 1)
        };
        let sized = one(Method::Fism, 1e3).sized(&mut joint(0.8 * m, 0.0), 0.8, Disturbance::default()).unwrap();
        let (j, p) = (sized.joints[0], &sized.config.per_joint);
        assert!(p.boundary_layer[0] > 100.0, "{j:?}");
        let growth = j.learning_growth.expect("a boundary layer: the linear loop applies");
        assert!(growth > 5.0, "{growth}");
        assert!(p.learning_gain[0] < 1.0, "{:?}", p.learning_gain);
        let old = ArmControllerConfig {
            per_joint: JointGains { learning_gain: vec![10.0], ..p.clone() },
            ..sized.config.clone()
        };
        let ran_away = joint_trials(old, m, 0.0, 5);
        assert!(ran_away[4] > 10.0 * ran_away[0], "{ran_away:?}");
        let cut = joint_trials(sized.config.clone(), m, 0.0, 5);
        // 1 %: the goal for a method that tracks, the same share LEARNING_GROWTH allows per frequency.
        assert!(cut.iter().all(|&e| e <= 1.01 * cut[0]), "{cut:?}");
        // RFISM's network integrates s inside the same layer. With σ Γ and L = 10 the error grows from trial
        // to trial (measured: 1.3e-3 → 0.34 rad). With Γ cut for a gain margin of 2 and L cut, no trial is
        // worse than the first (3.5e-3 → 3.3e-3 rad): the first trial pays for the margin here.
        let rfism = one(Method::Rfism, 1e3).sized(&mut joint(0.8 * m, 0.0), 0.8, Disturbance::default()).unwrap();
        let p = &rfism.config.per_joint;
        let sigma_gamma = rfism.joints[0].sigma * 500.0;
        assert!(p.adaptation_gain[0] < 0.1 * sigma_gamma, "{:?} against {sigma_gamma}", p.adaptation_gain);
        let old = ArmControllerConfig {
            per_joint: JointGains { learning_gain: vec![10.0], adaptation_gain: vec![sigma_gamma], ..p.clone() },
            ..rfism.config.clone()
        };
        let ran_away = joint_trials(old, m, 0.0, 5);
        let cut = joint_trials(rfism.config.clone(), m, 0.0, 5);
        assert!(ran_away[4] > 10.0 * ran_away[0], "{ran_away:?}");
        assert!(cut.iter().all(|&e| e <= 1.01 * cut[0]), "{cut:?}");
        let ismc = one(Method::Ismc, 0.0).sized(&mut joint(0.8 * m, 0.0), 0.8, Disturbance::default()).unwrap();
        assert!(ismc.config.per_joint.boundary_layer[0] > 0.0);
        assert!(ismc.joints[0].learning_growth.unwrap() <= 1.0, "{:?}", ismc.joints[0]);
        assert_eq!(ismc.config.per_joint.learning_gain, [10.0]);
    }

    /// The damping the inertia-only sizing does not cover: on a 2.6e-3 kg·m² joint with 10 N·m·s/rad at
    /// 2 ms, following 0.3 sin 3t, the model leaves 0.2 of the damping torque (up to 2.7 N·m) uncovered,
    /// r ≈ 9e2 rad/s², 26 times the paper's base joint's (the first joint is compared to it). Kept at the
    /// paper's k = 50 and c = 40 (the inertia-only sizing), the error band (r − λ)/(k c) is 26 times the paper's; the
    /// rule raises k c to the cap π/(10 dt) (k = c = 157) and says the band is still wider than the paper's.
    /// Measured, 3 trials: the last trial's max|e| 0.21 rad at the paper's k, c and 0.031 rad sized; the
    /// test asks for a fourfold improvement (the band's ratio, (157/50)(157/40) ≈ 12, is a bound, not a
    /// prediction) and the sized error below the 0.05 rad the arms are asked to track within.
    #[test]
    fn the_reaching_and_surface_gains_cover_the_damping_the_model_misses() {
        let (m, d) = (2.6e-3, 10.0);
        let cfg = ArmControllerConfig {
            sample_time: 2e-3,
            trial_length: 5.0,
            reference: ArmReference {
                kind: Reference::Sine,
                joints: vec![JointReference { amplitude: 0.3, omega: 3.0, ..JointReference::default() }],
            },
            ..ArmControllerConfig::for_joints(Method::Ismc, 1)
        };
        let sized = cfg.clone().sized(&mut joint(0.8 * m, 0.8 * d), 0.8, Disturbance::default()).unwrap();
        let j = sized.joints[0];
        assert!(j.uncovered_ratio > 20.0, "{j:?}");
        let cap = bandwidth_cap(2e-3);
        assert_eq!((sized.config.per_joint.k[0], sized.config.c[0]), (cap, cap), "{j:?}");
        assert!(j.band_against_paper > 1.0, "{j:?}");
        assert!(sized.table(&["wrist"]).contains("Capped: wrist's model error is"), "{}", sized.table(&["wrist"]));
        let inertia_only = ArmControllerConfig {
            c: vec![40.0],
            per_joint: JointGains { k: vec![50.0], ..sized.config.per_joint.clone() },
            ..sized.config.clone()
        };
        let soft = joint_trials(inertia_only, m, d, 3);
        let raised = joint_trials(sized.config.clone(), m, d, 3);
        assert!(raised[2] < 0.25 * soft[2] && raised[2] < 0.05, "{raised:?} against {soft:?}");
    }

    /// FISM on the same wrist, limited to ±12 N·m as the Franka's is: its reaching term k D^(1-β) sign(s)
    /// fades while the sign holds (about hold^(β-1)/Γ(β) per unit of k), so the rule sizes k to cover
    /// SWITCHING_COVER times the model error r after half a period of the sine, π/3 s, and the boundary
    /// layer to k / (π/(10 dt))^β. Measured, 3 trials: at the paper's k = 50 in that layer the last trial's
    /// max|e| is 0.17 rad; sized (k ≈ 4.8e3), 6.9e-3 rad, with the applied torque within the limit. The test
    /// asks for a tenfold improvement and the 0.05 rad the arms are asked to track within.
    #[test]
    fn fisms_switching_gain_covers_the_model_error_while_the_sign_holds() {
        let (m, d, dt) = (2.6e-3, 10.0, 2e-3);
        let cfg = ArmControllerConfig {
            sample_time: dt,
            trial_length: 5.0,
            torque_limit: vec![12.0],
            reference: ArmReference {
                kind: Reference::Sine,
                joints: vec![JointReference { amplitude: 0.3, omega: 3.0, ..JointReference::default() }],
            },
            ..ArmControllerConfig::for_joints(Method::Fism, 1)
        };
        let sized = cfg.sized(&mut joint(0.8 * m, 0.8 * d), 0.8, Disturbance::default()).unwrap();
        let (j, p) = (sized.joints[0], &sized.config.per_joint);
        let held = held_switching(0.7, dt, std::f64::consts::PI / 3.0);
        // hold^(β-1)/Γ(β) = (π/3)^(-0.3) / 1.2981: the sum and the power law agree within 1 % after 500 samples.
        assert!((held / ((std::f64::consts::PI / 3.0).powf(-0.3) / 1.298_055_3) - 1.0).abs() < 0.01, "{held}");
        assert_eq!(p.k, [SWITCHING_COVER * j.uncovered_acceleration / held]);
        assert_eq!(p.boundary_layer, [p.k[0] / (FRACTIONAL_CROSSOVER * bandwidth_cap(dt)).powf(0.7)]);
        let paper_k = ArmControllerConfig {
            per_joint: JointGains {
                k: vec![50.0],
                boundary_layer: vec![50.0 / (FRACTIONAL_CROSSOVER * bandwidth_cap(dt)).powf(0.7)],
                ..p.clone()
            },
            ..sized.config.clone()
        };
        let weak = joint_trials(paper_k, m, d, 3);
        let covered = joint_trials(sized.config.clone(), m, d, 3);
        assert!(covered[2] < 0.2 * weak[2], "{covered:?} against {weak:?}");
    }

    /// FISMSC's fractional surface amplifies c ė by (2/dt)^(1-β) at the sample rate's highest frequency: on
    /// the damped wrist above at 2 ms, where the model error raises k and c to the cap, c is cut so that
    /// g = ρ dt (c (2/dt)^(1-β) + k) is SAMPLE_GAIN, and the table says so; ISMC on the same joint keeps c at
    /// the cap (g = 0.5), and the paper's FISMSC on its arm has g = 0.35.
    #[test]
    fn the_sample_rate_cuts_the_fractional_surfaces_c() {
        let (m, d, dt) = (2.6e-3, 10.0, 2e-3);
        let cfg = |method| ArmControllerConfig {
            sample_time: dt,
            trial_length: 5.0,
            reference: ArmReference {
                kind: Reference::Sine,
                joints: vec![JointReference { amplitude: 0.3, omega: 3.0, ..JointReference::default() }],
            },
            ..ArmControllerConfig::for_joints(method, 1)
        };
        let fismsc = cfg(Method::Fismsc).sized(&mut joint(0.8 * m, 0.8 * d), 0.8, Disturbance::default()).unwrap();
        let (cap, k) = (bandwidth_cap(dt), fismsc.config.per_joint.k[0]);
        assert_eq!(k, cap);
        let want = (SAMPLE_GAIN / (0.8 * dt) - k) / (2.0 / dt).powf(0.3);
        assert!((fismsc.config.c[0] / want - 1.0).abs() < 1e-12 && want < cap, "{} against {want}", fismsc.config.c[0]);
        assert!((fismsc.joints[0].sample_gain - SAMPLE_GAIN).abs() < 1e-12, "{:?}", fismsc.joints[0]);
        assert!(fismsc.table(&["wrist"]).contains("Sample rate: wrist's c is cut to"));
        let ismc = cfg(Method::Ismc).sized(&mut joint(0.8 * m, 0.8 * d), 0.8, Disturbance::default()).unwrap();
        assert_eq!(ismc.config.c[0], cap);
        assert!((ismc.joints[0].sample_gain - 0.8 * dt * 2.0 * cap).abs() < 1e-12);
        let paper = paper_config(Method::Fismsc).sized(&mut paper_nominal(), 0.8, Disturbance::default()).unwrap();
        assert!(paper
            .joints
            .iter()
            .all(|j| (j.sample_gain - 0.8 * 1e-3 * (40.0 * 2000f64.powf(0.3) + 50.0)).abs() < 1e-12));
    }

    /// The rule by itself: no change at or below the paper's model error; above it k first, then c, each
    /// to the cap; FISM's and RFISM's k (their switching gain) never.
    #[test]
    fn the_gains_are_raised_by_the_model_errors_ratio_k_first() {
        let cap = 100.0;
        assert_eq!(raised_for_uncovered_error(Method::Ismc, 50.0, 40.0, 1.0, cap), (50.0, 40.0));
        assert_eq!(raised_for_uncovered_error(Method::Ismc, 50.0, 40.0, 0.3, cap), (50.0, 40.0));
        // ×1.5: k alone reaches 75.
        assert_eq!(raised_for_uncovered_error(Method::Fismsc, 50.0, 40.0, 1.5, cap), (75.0, 40.0));
        // ×4: k stops at 100 (×2), c takes the other ×2.
        assert_eq!(raised_for_uncovered_error(Method::Rism, 50.0, 40.0, 4.0, cap), (100.0, 80.0));
        // ×80: both at the cap.
        assert_eq!(raised_for_uncovered_error(Method::Rfismsc, 50.0, 40.0, 80.0, cap), (cap, cap));
        assert_eq!(raised_for_uncovered_error(Method::Fism, 50.0, 40.0, 2.0, cap), (50.0, 80.0));
        assert_eq!(raised_for_uncovered_error(Method::Rfism, 50.0, 40.0, 80.0, cap), (50.0, cap));
    }

    /// What cannot be sized is refused by name: an external reference, a model without inertia, an
    /// invalid configuration.
    #[test]
    fn what_cannot_be_sized_is_refused_by_name() {
        let field = |r: Result<SizedGains>| match r {
            Err(Error::InvalidParameter { field, .. }) => field,
            other => panic!("expected InvalidParameter, got {:?}", other.map(|_| ())),
        };
        let external = TwoLinkControllerConfig::default().arm_config();
        assert_eq!(field(external.sized(&mut paper_nominal(), 0.8, Disturbance::default())), "reference");
        let mut massless = Diagonal { m: vec![1.0, 0.0], d: vec![0.0; 2], g: vec![0.0, 0.0] };
        assert_eq!(
            field(paper_config(Method::Ismc).sized(&mut massless, 0.8, Disturbance::default())),
            "nominal inertia M[1][1]"
        );
        let negative = ArmControllerConfig { gamma: -1.0, ..paper_config(Method::Rism) };
        assert_eq!(field(negative.sized(&mut paper_nominal(), 0.8, Disturbance::default())), "gamma");
        assert_eq!(
            field(paper_config(Method::Ismc).sized(&mut paper_nominal(), 0.0, Disturbance::default())),
            "model_scale"
        );
    }
}
