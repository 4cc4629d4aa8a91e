//! Compiles `src/guard.c`, the setjmp/longjmp guard around MuJoCo's calls that turns a fatal MuJoCo
//! error into an error the caller (an FMU, the native experiment) returns (see the file); every crate
//! that links this one links the guard with it.
//!
//! The tests get the run path of libmujoco's link folder (`MUJOCO_DYNAMIC_LINK_DIR`, set by
//! `.cargo/config.toml`; see the Makefile's `mujoco-lib`), so `cargo test` runs them without
//! `LD_LIBRARY_PATH`.

include!("link_dir_rpath.rs");

fn main() {
    link_dir_rpath(&["tests"]);
    println!("cargo::rerun-if-changed=src/guard.c");
    cc::Build::new()
        .file("src/guard.c")
        .std("c11")
        .warnings(true)
        .extra_warnings(true)
        .warnings_into_errors(true)
        .compile("fosmc_mujoco_guard");
}
