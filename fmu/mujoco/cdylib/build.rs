//! The FMUs' shared library gets the run path `$ORIGIN`: it finds `libmujoco.so.3.17.0` beside itself in
//! the FMU's `binaries/linux64/`, so the FMU needs no MuJoCo or Python on the machine that runs it.

fn main() {
    println!("cargo::rustc-link-arg-cdylib=-Wl,-rpath,$ORIGIN");
}
