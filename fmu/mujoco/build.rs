//! The tests, benches and the packager link libmujoco (through fosmc-mujoco): they get the run path of its
//! link folder (`MUJOCO_DYNAMIC_LINK_DIR`, set by `.cargo/config.toml`; see the Makefile's `mujoco-lib`),
//! so that `cargo test` runs them without `LD_LIBRARY_PATH`.

include!("../../mujoco/link_dir_rpath.rs");

fn main() {
    link_dir_rpath(&["tests", "bins", "benches"]);
}
