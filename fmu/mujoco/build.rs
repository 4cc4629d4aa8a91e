//! Run paths of what this crate links against libmujoco (see the Makefile's `mujoco-lib`):
//! - the FMU's model library (cdylib) gets `$ORIGIN`: it finds `libmujoco.so.3.17.0` beside itself in the
//!   FMU's `binaries/linux64/`, so the FMU needs no MuJoCo or Python on the machine that runs it;
//! - tests, benches and binaries get the link folder (`MUJOCO_DYNAMIC_LINK_DIR`, set by
//!   `.cargo/config.toml`), so `cargo test` runs them without `LD_LIBRARY_PATH`.
//!
//! It also compiles `src/guard.c`, the setjmp/longjmp guard around MuJoCo's calls that turns a fatal
//! MuJoCo error into an error the FMU returns (see the file).

include!("link_dir_rpath.rs");

fn main() {
    println!("cargo::rustc-link-arg-cdylib=-Wl,-rpath,$ORIGIN");
    link_dir_rpath(&["tests", "bins", "benches"]);
    println!("cargo::rerun-if-changed=src/guard.c");
    cc::Build::new().file("src/guard.c").std("c11").warnings(true).extra_warnings(true).warnings_into_errors(true).compile("fosmc_mujoco_guard");
}
