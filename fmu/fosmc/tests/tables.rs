//! The variable tables and what they generate: invariants of the tables, the XML as the `fmi` crate's
//! schema reads it, the GUID, and every setter writing its own field only.

use fmu_glue::description::{guid, model_description, table_fingerprint};
use fmu_glue::logging::Logger;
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
    let xml = model_description(&model);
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
    assert_eq!(md.model_structure.outputs.unknowns.len(), vars.iter().filter(|v| v.causality == Causality::Output).count());
}

#[test]
fn tables_are_consistent_and_the_xml_parses() {
    check::<ControllerModel>();
    check::<PlantModel>();
    assert_ne!(guid(&fresh::<ControllerModel>()), guid(&fresh::<PlantModel>()));
    assert_eq!(guid(&fresh::<ControllerModel>()), guid(&fresh::<ControllerModel>()), "the GUID is a pure function of the table");
    assert!(table_fingerprint(&fresh::<ControllerModel>()).contains("7|beta|Real|parameter|fixed|exact||0.7|"));
}

#[test]
fn item_numbers_follow_the_library_order() {
    // `method` and `fractional_method` are Integers whose descriptions number the items.
    let xml = model_description(&fresh::<ControllerModel>());
    assert!(!xml.contains("<Enumeration"), "no Enumeration variables: every master can set the parameters");
    let legend = |names: Vec<&str>| names.iter().enumerate().map(|(i, n)| format!("{} = {n}", i + 1)).collect::<Vec<_>>().join(", ");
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
            Access::Integer { get, .. } | Access::Enumeration { get, .. } => inst.set_integer(&[target.vr], &[get(inst.model()) + 1]),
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
            assert_eq!(changed, v.vr == target.vr, "{id}: setting `{}` changed `{}` ({old} -> {now})", target.name, v.name);
        }
    }
}

#[test]
fn every_setter_writes_its_own_variable() {
    setters_are_independent::<ControllerModel>();
    setters_are_independent::<PlantModel>();
}
