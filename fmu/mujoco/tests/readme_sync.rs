//! The MuJoCo FMU section of docs/mujoco.md is generated from the project's arm; this fails when it is stale.
//! Fix: `cargo run --release -p fosmc-mujoco-fmu --bin package-mujoco-fmu -- --update-readme`.

use std::path::Path;

use fosmc_mujoco_fmu::package::{readme_section, README_END, README_START};

#[test]
fn readme_mujoco_fmu_section_is_in_sync() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(workspace.join("docs/mujoco.md")).expect("docs/mujoco.md");
    let section = fmu_glue::docs::current_section(&readme, README_START, README_END)
        .unwrap_or_else(|| panic!("docs/mujoco.md has the {README_START} / {README_END} markers"));
    assert!(
        section == readme_section(&workspace).expect("the arm packages"),
        "the MuJoCo FMU section of docs/mujoco.md is out of date: run \
         `cargo run --release -p fosmc-mujoco-fmu --bin package-mujoco-fmu -- --update-readme`"
    );
}
