//! The `render-trajectory` binary and the tests link libmujoco (through fosmc-mujoco): they get the run
//! path of its link folder, as report/arm's do, so they run without `LD_LIBRARY_PATH`.

include!("../mujoco/link_dir_rpath.rs");

fn main() {
    link_dir_rpath(&["tests", "bins"]);
}
