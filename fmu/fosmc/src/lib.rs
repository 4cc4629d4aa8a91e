//! # fosmc-fmu — the controller and the plant of `fosmc` as FMI 2.0 Co-Simulation FMUs
//!
//! One shared library serves two FMUs (SPEC §5): `fosmc_controller` ([`controller_model`], wrapping
//! [`fosmc::TwoLinkController`]) and `fosmc_plant` ([`plant_model`], wrapping [`fosmc::TwoLinkArm`]). The binary
//! (the thin crate in `cdylib/`, fosmc-fmu-cdylib, which exports the C ABI of these two models) is copied
//! into each archive under its model identifier; `fmi2Instantiate` picks the model by the GUID the host
//! passes.
//!
//! This crate holds only the two models' equations and variable tables ([`fmu_glue::Model`]); the FMI
//! state machine, guards, logging, XML, documentation and packaging are the shared `fmu-glue` crate's.
//! [`controller_parameters`] holds what both controller FMUs (this two-link one and the MJCF arm's in
//! `fmu/mujoco`) share; [`docs`] writes the README section and the archives' documentation text,
//! [`package`] the archives.

pub mod controller_model;
pub mod controller_parameters;
pub mod docs;
pub mod package;
pub mod plant_model;

pub use controller_model::ControllerModel;
pub use plant_model::PlantModel;

use fmu_glue::{Access, Variable, VrBlock};
use fosmc::{Disturbance, TwoLinkParameters};

pub use controller_parameters::rename_fields;

/// The six arm parameters `nu, a, b, g1, g2, g` (eq. 35) as FMU parameters with value references
/// the next six of the block `vrs`, each description prefixed by `prefix`: the plant FMU's arm and the
/// controller FMU's nominal arm share their names, units and descriptions. `arm` reads the model's
/// parameters, `arm_mut` writes them.
pub fn arm_parameters<M: 'static>(
    vrs: &mut VrBlock,
    prefix: &str,
    arm: fn(&M) -> TwoLinkParameters,
    arm_mut: fn(&mut M) -> &mut TwoLinkParameters,
) -> Vec<Variable<M>> {
    type Field = fn(&mut TwoLinkParameters) -> &mut f64;
    let rows: [(&str, &str, &'static str, Field); 6] = [
        ("nu", "nu of M(q) (eq. 35)", "kg.m2", |a| &mut a.nu),
        ("a", "a = q01 of M(q)", "kg.m2", |a| &mut a.a),
        ("b", "b = q02 of M(q) and C(q, dq)", "kg.m2", |a| &mut a.b),
        ("g1", "First gravity coefficient (15)", "kg.m", |a| &mut a.g1),
        ("g2", "Second gravity coefficient (8.75)", "kg.m", |a| &mut a.g2),
        ("g", "Gravitational acceleration", "m/s2", |a| &mut a.g),
    ];
    rows.iter()
        .map(|&(name, description, unit, field)| {
            let access =
                Access::real(Some(unit), move |m: &M| *field(&mut arm(m)), move |m: &mut M, v| *field(arm_mut(m)) = v);
            Variable::parameter(vrs.next_vr(), name, format!("{prefix}{description}"), access)
        })
        .collect()
}

/// The plant FMU's four parameters of the disturbance pulse F(t) = amplitude · exp(-(t - centre)² /
/// (2 width²)) on both joints (SPEC §2: `disturbance_enabled`, `disturbance_amplitude`,
/// `disturbance_centre`, `disturbance_width`), value references the next four of the block `vrs`: the
/// two-link plant FMU's and the MuJoCo plant FMU's `--plant-compat` drop-in share their names, units and
/// meaning. `how` ends the switch's description (how the model applies the pulse); `pulse` reads the
/// model's pulse, `pulse_mut` writes it.
pub fn disturbance_parameters<M: 'static>(
    vrs: &mut VrBlock,
    how: &str,
    pulse: fn(&M) -> Disturbance,
    pulse_mut: fn(&mut M) -> &mut Disturbance,
) -> Vec<Variable<M>> {
    type Field = fn(&mut Disturbance) -> &mut f64;
    let enabled = Variable::parameter(
        vrs.next_vr(),
        "disturbance_enabled",
        format!("Apply the disturbance pulse F(t) on both joints{how}"),
        Access::boolean(move |m: &M| pulse(m).enabled, move |m: &mut M, v| pulse_mut(m).enabled = v),
    );
    let rows: [(&str, &str, &'static str, Field); 3] = [
        ("disturbance_amplitude", "Peak of F(t)", "N.m", |d| &mut d.amplitude),
        ("disturbance_centre", "Time of the peak within a trial", "s", |d| &mut d.centre),
        ("disturbance_width", "Standard deviation of the pulse", "s", |d| &mut d.width),
    ];
    let reals = rows.iter().map(|&(name, description, unit, field)| {
        let access =
            Access::real(Some(unit), move |m: &M| *field(&mut pulse(m)), move |m: &mut M, v| *field(pulse_mut(m)) = v);
        Variable::parameter(vrs.next_vr(), name, description, access)
    });
    std::iter::once(enabled).chain(reals).collect()
}
