//! The FMU section of docs/fmus.md is generated from the variable tables; this fails when it is stale.
//! Fix: `cargo run --release -p fosmc-fmu --bin package-fmus -- --update-readme`.

use fosmc_fmu::docs::{current_section, readme_section};

#[test]
fn readme_fmu_section_is_in_sync_with_the_tables() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/fmus.md");
    let readme = std::fs::read_to_string(path).expect("docs/fmus.md");
    let section = current_section(&readme).expect("docs/fmus.md has the <!-- fmu:start --> / <!-- fmu:end --> markers");
    assert!(
        section == readme_section(),
        "the FMU section of docs/fmus.md is out of date: run `cargo run --release -p fosmc-fmu --bin package-fmus -- --update-readme`"
    );
}
