//! `fosmc simulate --decimate N`: every N-th sample of each trial, and N = 0 refused naming the flag.

/// `simulate --decimate 7` writes samples 0, 7, 14, ... of every trial: the rows of the undecimated
/// file with those indices, byte for byte.
#[test]
fn simulate_decimate_writes_every_nth_sample() {
    let dir = std::env::temp_dir().join(format!("fosmc-decimate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = |n: &str, file: &str| {
        let path = dir.join(file);
        let args = ["simulate", "--method", "ismc", "--trials", "2", "--trial-length", "0.1", "--decimate", n, "--out"];
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_fosmc")).args(args).arg(&path).status().unwrap();
        assert!(status.success());
        std::fs::read_to_string(path).unwrap()
    };
    let (all, every7) = (run("1", "all.csv"), run("7", "every7.csv"));
    let all: Vec<&str> = all.lines().collect();
    let (header, rows) = all.split_first().unwrap();
    let expected: Vec<&str> =
        std::iter::once(*header).chain(rows.chunks(100).flat_map(|trial| trial.iter().step_by(7).copied())).collect();
    assert_eq!(rows.len(), 200);
    assert_eq!(every7.lines().collect::<Vec<_>>(), expected);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn decimate_zero_is_refused_naming_the_flag() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_fosmc"))
        .args(["simulate", "--decimate", "0", "--out", "/dev/null"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("`--decimate`: 0") && err.contains(">= 1"), "{err}");
}
