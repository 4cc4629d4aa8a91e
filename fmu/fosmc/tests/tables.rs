//! The variable tables and what they generate: invariants of the tables, the XML as the `fmi` crate's
//! schema reads it, the GUID, and every setter writing its own field only.

use fmu_glue::description::{guid, model_description, table_fingerprint};
use fmu_glue::logging::Logger;
use fmu_glue::package::Standard;
use fmu_glue::variables::check_table;
use fmu_glue::{Access, Causality, Instance, Model};
use fosmc_fmu::{ControllerModel, PlantModel};

fn fresh<M: Model>() -> M {
    M::instantiate(None).expect("the models need no resources")
}

fn check<M: Model>() {
    let model = fresh::<M>();
    let id = model.info().identifier;
    let vars = model.variables();
    check_table(&vars).unwrap_or_else(|e| panic!("{id}: {e}"));
    let xml = model_description(&model, Standard::Fmi2).unwrap();
    let md: fmi::fmi2::schema::Fmi2ModelDescription = xml.parse().expect("the fmi crate's schema parses the XML");
    assert_eq!(md.guid, guid(&model));
    assert_eq!(md.model_variables.variables.len(), vars.len());
    let cs = md.co_simulation.as_ref().expect("CoSimulation element");
    assert_eq!(cs.model_identifier, id);
    assert_eq!(cs.can_handle_variable_communication_step_size, Some(true), "any master step (the glue's clock)");
    assert_eq!((cs.can_get_and_set_fmu_state, cs.can_serialize_fmu_state), (Some(true), Some(true)));
    assert_eq!(cs.can_not_use_memory_management_functions, Some(true));
    // Every unit used is defined.
    for v in vars.iter() {
        if let Some(u) = v.unit() {
            assert!(xml.contains(&format!("<Unit name=\"{u}\">")), "{id}: unit {u} of `{}` is not defined", v.name);
        }
    }
    assert_eq!(
        md.model_structure.outputs.unknowns.len(),
        vars.iter().filter(|v| v.causality == Causality::Output).count()
    );
}

#[test]
fn tables_are_consistent_and_the_xml_parses() {
    check::<ControllerModel>();
    check::<PlantModel>();
    assert_ne!(guid(&fresh::<ControllerModel>()), guid(&fresh::<PlantModel>()));
    assert_eq!(
        guid(&fresh::<ControllerModel>()),
        guid(&fresh::<ControllerModel>()),
        "the GUID is a pure function of the table"
    );
    assert!(table_fingerprint(&fresh::<ControllerModel>()).contains("7|beta|Real|parameter|fixed|exact||0.7|"));
}

#[test]
fn item_numbers_follow_the_library_order() {
    // `method` and `fractional_method` are Integers whose descriptions number the items.
    let xml = model_description(&fresh::<ControllerModel>(), Standard::Fmi2).unwrap();
    assert!(!xml.contains("<Enumeration"), "no Enumeration variables: every master can set the parameters");
    let legend = |names: Vec<&str>| {
        names.iter().enumerate().map(|(i, n)| format!("{} = {n}", i + 1)).collect::<Vec<_>>().join(", ")
    };
    assert!(xml.contains(&legend(fosmc::Method::ALL.iter().map(|m| m.name()).collect())));
    assert!(xml.contains(&legend(fosmc::FractionalMethod::ALL.iter().map(|f| f.name()).collect())));
}

/// Setting one variable changes that variable only (no two table rows share a field by mistake).
fn setters_are_independent<M: Model>() {
    let model = fresh::<M>();
    let (id, g, table) = (model.info().identifier, guid(&model), model.variables());
    for target in table.iter().filter(|v| v.access.is_settable()) {
        let mut inst = Instance::<M>::new(&g, Logger::new(None, std::ptr::null_mut(), "t", false), None, fresh::<M>());
        inst.enter_initialization_mode().unwrap();
        let before: Vec<String> = table.iter().map(|v| v.access.format_value(inst.model())).collect();
        let result = match &target.access {
            Access::Real { get, .. } => inst.set_real(&[target.vr], &[get(inst.model()) + 0.25]),
            Access::Integer { get, .. } | Access::Enumeration { get, .. } => {
                inst.set_integer(&[target.vr], &[get(inst.model()) + 1])
            }
            Access::Boolean { get, .. } => inst.set_boolean(&[target.vr], &[!get(inst.model())]),
            Access::String { .. } => unreachable!("no settable strings"),
        };
        result.unwrap_or_else(|e| panic!("setting `{}`: {}", target.name, e.message));
        for (v, old) in table.iter().zip(&before) {
            let now = v.access.format_value(inst.model());
            let changed = &now != old;
            // A calculated parameter may follow the parameters it depends on.
            if v.depends_on.contains(&target.name) {
                continue;
            }
            assert_eq!(
                changed,
                v.vr == target.vr,
                "{id}: setting `{}` changed `{}` ({old} -> {now})",
                target.name,
                v.name
            );
        }
    }
}

#[test]
fn every_setter_writes_its_own_variable() {
    setters_are_independent::<ControllerModel>();
    setters_are_independent::<PlantModel>();
}

/// `name=vr` of every variable of a model, in table order.
fn value_references<M: Model>() -> String {
    fresh::<M>().variables().iter().map(|v| format!("{}={}", v.name, v.vr)).collect::<Vec<_>>().join(" ")
}

/// The value references users have today (their SSP files, scripts and master configurations name
/// them): pinned, so that a change of a table that renumbers a variable fails here rather than at a user's.
#[test]
fn the_value_references_users_have_stay() {
    let controller = "method=1 sample_time=2 c1=3 c2=4 lambda=5 k=6 beta=7 gamma=8 Gamma=9 rbf_width=10 \
        learning_gain=11 trial_length=12 model_scale=13 reference=14 fractional_method=15 \
        memory_length=16 oustaloup_low=17 oustaloup_high=18 oustaloup_order=19 boundary_layer=20 \
        keep_weights=21 disturbance_feedforward=22 q1=100 q2=101 dq1=102 dq2=103 qd1=110 qd2=111 \
        dqd1=112 dqd2=113 ddqd1=114 ddqd2=115 tau1=200 tau2=201 e1=202 e2=203 de1=204 de2=205 s1=206 \
        s2=207 f_hat1=208 f_hat2=209 trial=210 samples_per_trial=300 library_version=400 nu=23 a=24 b=25 \
        g1=26 g2=27 g=28";
    let plant = "nu=1 a=2 b=3 g1=4 g2=5 g=6 disturbance_enabled=7 disturbance_amplitude=8 disturbance_centre=9 \
        disturbance_width=10 q1_0=11 q2_0=12 dq1_0=13 dq2_0=14 step_size=15 trial_length=16 tau1=100 \
        tau2=101 q1=200 q2=201 dq1=202 dq2=203 steps_per_trial=300 library_version=400";
    assert_eq!(value_references::<ControllerModel>(), controller);
    assert_eq!(value_references::<PlantModel>(), plant);
}
