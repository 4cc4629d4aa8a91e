// Shared by the build scripts of every crate whose binaries or tests link libmujoco (mujoco/, fmu/mujoco,
// report/arm), through `include!`: a build script can depend on no workspace crate.

/// Give the cargo target kinds `kinds` (`tests`, `bins`, `benches`) the run path of libmujoco's link folder
/// (`MUJOCO_DYNAMIC_LINK_DIR`, set by `.cargo/config.toml`), so that they run without `LD_LIBRARY_PATH`.
fn link_dir_rpath(kinds: &[&str]) {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") else {
        // mujoco-rs fails the build with its own message first.
        return;
    };
    for kind in kinds {
        println!("cargo::rustc-link-arg-{kind}=-Wl,-rpath,{dir}");
    }
}
