//! The controller's nominal model of an MJCF arm: MuJoCo's inverse dynamics, `τ = M(q) a + b(q, q̇)`
//! evaluated by `mj_inverse` at `qpos = q`, `qvel = q̇`, `qacc = a`.
//!
//! `b` is everything of `qfrc_inverse` that does not multiply `a`: Coriolis, centrifugal and gravity
//! forces (`qfrc_bias`) minus the passive forces (joint damping and springs), so a damped arm's nominal
//! model knows its damping. The model's own copy has its **contacts, joint limits and equality
//! constraints disabled**: inverse dynamics of the free rigid-body system, which is what the control
//! law's `M̂ a + Ĉ q̇ + Ĝ` stands for; a limit the plant runs into is a disturbance to the controller, not
//! something its model cancels. Sensors are skipped.
//!
//! **Each dof's `frictionloss` is kept**: MuJoCo's dry friction is a soft constraint, which its inverse
//! dynamics inverts, so τ includes the friction force MuJoCo's step will apply at (q, q̇, a). On joints as
//! light as robosuite's xArm7 wrist (1.1e-4 kg·m², 1 N·m of frictionloss) that force is far below its bound
//! at the speeds a reference runs (driven by 0.2 N·m it settles at 1.4 rad/s against 0.19 N·m), so neither
//! ignoring it nor feeding the bound forward as F sign(q̇_d) models it: measured, 3 trials, worst joint,
//! the xArm7's six methods end at 0.045–0.12 rad without it (after sizing as if the whole bound were
//! missing), at 0.4–6 rad with 0.8 F tanh(q̇_d/0.01) fed forward, and at 5.6e-3–0.023 rad with it kept
//! (the computed-torque PD 0.357 → 0.028); gym-aloha's ViperX (30–60 N·m on joints of 6e-4–0.1 kg·m²):
//! rfism 0.70 → 0.015 rad.
//!
//! **Actuation is off** in the model's copy: the law's torque is the whole input (the plant switches
//! servos off for torque control), so no actuator force or velocity gain enters the model.
//!
//! **Discrete-time inverse dynamics** where the MJCF's integrator treats damping implicitly (Euler, the
//! default, implicit and implicitfast): `τ` is the force that, held over one of the arm's steps, changes
//! q̇ by `h a` as that step solves it (`(M + h D) a + b`), not the continuous-time `M a + b`, which on a
//! joint whose damping dominates its inertia within a step delivers a fraction `1 / (1 + h D/M)` of the
//! commanded acceleration. Measured on the Franka kitchen (wrists of 2.6e-3 kg·m² with 10 N·m·s/rad at 2 ms,
//! `arm-experiment --trials 3`): the worst joint's last-trial max|e| of the six methods is 0.015–0.039 rad
//! with continuous-time inverse dynamics at the 0.8 model and 2.4e-3–4.8e-3 rad with discrete-time (the
//! computed-torque PD 0.129 and 0.024); with the model exact, 2.1e-3–3.7e-3 and 5.5e-5–1.9e-4 rad. An RK4
//! arm keeps continuous-time inverse dynamics (RK4 integrates damping explicitly, and MuJoCo has no
//! discrete inverse for it).
//!
//! The uncertainty model `ρ · mj_inverse` is [`fosmc::nominal::Scaled`] around this (scaling every mass
//! and inertia by ρ scales M, C and G by ρ; it scales damping and armature by ρ too). A separate nominal
//! MJCF (the user's own model of their arm) is simply another [`MujocoNominal`].
//!
//! **The scene's dofs** (free and ball joints of objects, joints the controller leaves alone) are held
//! at the model's `qpos0` at rest with zero acceleration in every call (the controller does not measure
//! them, and with constraints disabled they exert nothing on the arm but through the rigid-body
//! coupling of a shared chain): `τ` is read at the controlled dofs only.
//!
//! `mj_inverse` runs through the fatal-error guard of `crate::ffi`: a fatal MuJoCo error (an arena too
//! small) is an error of the sample, and the model's own data is reset at once (it is scratch: every call
//! writes the whole state it is evaluated at).

use mujoco_rs::mujoco_c::{mjtDisableBit, mjtEnableBit, mjtIntegrator};
use mujoco_rs::prelude::*;

use fosmc::nominal::{check_len, NominalModel};

use crate::arm::ControlledArm;
use crate::error::MujocoError;
use crate::ffi::Data;

/// MuJoCo's inverse dynamics of an MJCF arm (one hinge or slide joint per controlled joint).
pub struct MujocoNominal {
    data: Data,
    /// `(qpos address, dof address)` of each joint, in the arm's joint order.
    addresses: Vec<(usize, usize)>,
}

impl std::fmt::Debug for MujocoNominal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MujocoNominal").field("addresses", &self.addresses).finish_non_exhaustive()
    }
}

impl MujocoNominal {
    /// The nominal model of `model`, whose joints must be `arm`'s (names, kinds and order): a nominal
    /// MJCF that describes another arm is refused, naming the difference.
    pub fn new(mut model: MjModel, arm: &ControlledArm) -> Result<MujocoNominal, MujocoError> {
        // The arm's joints by name: the nominal MJCF may rank its joints as controlled or not otherwise.
        let names: Vec<String> = arm.names().iter().map(|n| n.to_string()).collect();
        let own = match ControlledArm::of_joints(&model, Some(&names)) {
            Ok(own) => own,
            // Missing joints: say how the two models differ.
            Err(e) => {
                return Err(ControlledArm::of(&model)
                    .and_then(|other| arm.check_same_joints(&other))
                    .err()
                    .unwrap_or(e))
            }
        };
        arm.check_same_joints(&own)?;
        // Contacts, limits and equalities off; each dof's frictionloss, a soft constraint MuJoCo's inverse
        // dynamics inverts, kept. An arm whose joints have none keeps the constraint stage off altogether,
        // which saves its pass through the constraint set (4 % of a six-joint arm's mj_inverse); the scene's
        // dofs are held at rest, where their friction is nothing.
        let has_friction = own.joints.iter().any(|j| model.dof_frictionloss()[j.dof] > 0.0);
        let opt = model.opt_mut();
        if has_friction {
            opt.disableflags |= mjtDisableBit::mjDSBL_CONTACT as i32
                | mjtDisableBit::mjDSBL_LIMIT as i32
                | mjtDisableBit::mjDSBL_EQUALITY as i32;
        } else {
            opt.disableflags |= mjtDisableBit::mjDSBL_CONSTRAINT as i32;
        }
        // Actuation off: the law's torque is the whole input (the plant switches servos off for torque
        // control), so a servo's velocity gain must not enter the step's M + h D below either.
        model.opt_mut().disableflags |= mjtDisableBit::mjDSBL_ACTUATION as i32;
        // The acceleration the law commands is held for a sample and stepped by the arm's integrator: where
        // that integrator treats damping implicitly (Euler, implicit, implicitfast), a joint whose damping
        // dominates its inertia within a step (a Franka's wrist: D h / M ≈ 7) gains only a / (1 + D h / M) of
        // it from continuous-time inverse dynamics. Discrete-time inverse dynamics (M + h D, as the step
        // solves it) gives the torque that steps it by h a. RK4 integrates damping explicitly, as the
        // continuous-time law assumes (MuJoCo refuses the discrete inverse for it).
        if model.opt().integrator != mjtIntegrator::mjINT_RK4 as i32 {
            model.opt_mut().enableflags |= mjtEnableBit::mjENBL_INVDISCRETE as i32;
        }
        let addresses = own.joints.iter().map(|j| (j.qpos, j.dof)).collect();
        let data = MjData::try_new(Box::new(model)).map_err(|e| MujocoError::Allocation(e.to_string()))?;
        Ok(MujocoNominal { data, addresses })
    }
}

impl NominalModel for MujocoNominal {
    fn dof(&self) -> usize {
        self.addresses.len()
    }

    /// `qfrc_inverse` of `mj_inverse` (sensors skipped) at the joints' addresses.
    fn inverse_dynamics(&mut self, q: &[f64], dq: &[f64], a: &[f64], tau: &mut [f64]) -> fosmc::Result<()> {
        let n = self.addresses.len();
        for (name, s) in [("q", q), ("dq", dq), ("a", a)] {
            check_len(name, s, n)?;
        }
        check_len("tau", tau, n)?;
        for (i, &(p, _)) in self.addresses.iter().enumerate() {
            self.data.qpos_mut()[p] = q[i];
        }
        {
            let qvel = self.data.qvel_mut();
            for (i, &(_, d)) in self.addresses.iter().enumerate() {
                qvel[d] = dq[i];
            }
        }
        {
            let qacc = self.data.qacc_mut();
            for (i, &(_, d)) in self.addresses.iter().enumerate() {
                qacc[d] = a[i];
            }
        }
        if let Err(e) = crate::ffi::inverse_skip(&mut self.data, MjtStage::mjSTAGE_NONE, true) {
            // The data was cut off half-way (its arena stack still marked): reset it for the next call.
            let reset = crate::ffi::reset_data(&mut self.data)
                .err()
                .map_or(String::new(), |r| format!("; resetting its data failed too: {r}"));
            return Err(fosmc::Error::Config(format!("the nominal model's inverse dynamics failed: {e}{reset}")));
        }
        let f = self.data.qfrc_inverse();
        for (i, &(_, d)) in self.addresses.iter().enumerate() {
            tau[i] = f[d];
        }
        Ok(())
    }
}
