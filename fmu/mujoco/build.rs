//! Run paths of what this crate links against libmujoco (see the Makefile's `mujoco-lib`):
//! - the FMU's model library (cdylib) gets `$ORIGIN`: it finds `libmujoco.so.3.17.0` beside itself in the
//!   FMU's `binaries/linux64/`, so the FMU needs no MuJoCo or Python on the machine that runs it;
//! - tests, benches and binaries get the link folder (`MUJOCO_DYNAMIC_LINK_DIR`, set by
//!   `.cargo/config.toml`), so `cargo test` runs them without `LD_LIBRARY_PATH`.

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    println!("cargo::rustc-link-arg-cdylib=-Wl,-rpath,$ORIGIN");
    let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") else {
        // mujoco-rs fails the build with its own message first.
        return;
    };
    for kind in ["tests", "bins", "benches"] {
        println!("cargo::rustc-link-arg-{kind}=-Wl,-rpath,{dir}");
    }
}
