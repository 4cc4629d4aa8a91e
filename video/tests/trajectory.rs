//! The trajectory reader on the three kinds of file the project writes, and its refusals. (The
//! rendering itself is tested end to end by tests/test_video.py, which decodes the videos.)

use fosmc_video::trajectory::{parse_csv, TrajectoryError};

fn joints() -> Vec<String> {
    vec!["shoulder".to_string(), "elbow".to_string()]
}

#[test]
fn reproduce_file_splits_into_trials_timed_from_each_start() {
    let text = "trial,t,q1,q2,dq1,dq2,qd1,qd2,e1,e2\n\
                1,0.0,0.0,1.0,0,0,0.0,1.0,0.0,0.0\n\
                1,0.001,0.1,1.1,0,0,0.2,1.0,0.1,-0.1\n\
                2,0.0,0.0,1.0,0,0,0.0,1.0,0.0,0.0\n\
                2,0.001,0.3,0.9,0,0,0.2,1.0,-0.1,0.1\n";
    let t = parse_csv(text, &joints()).unwrap();
    assert_eq!(t.segments.len(), 2);
    let s = &t.segments[1];
    assert_eq!(s.trial, Some(2));
    assert_eq!(s.rows, vec![2, 3]);
    assert_eq!(s.q[1], vec![0.3, 0.9]);
    assert_eq!(s.qd.as_ref().unwrap()[1], vec![0.2, 1.0]);
    assert_eq!(s.e.as_ref().unwrap()[1], vec![-0.1, 0.1]);
    // Two samples 1 ms apart: the trial lasts 2 ms (N·dt). Exact: 0.001 + 0.001 in binary is 0.002.
    assert_eq!(s.duration(), 0.002);
}

#[test]
fn arm_experiment_names_and_missing_reference_from_the_error() {
    // q_<joint> columns; no qd columns: q_d = q + e.
    let text = "trial,t,q_shoulder,q_elbow,e_shoulder,e_elbow\n1,0.0,0.5,0.25,0.25,-0.125\n";
    let t = parse_csv(text, &joints()).unwrap();
    // Exact in binary (dyadic fractions): 0.5 + 0.25, 0.25 − 0.125.
    assert_eq!(t.segments[0].qd.as_ref().unwrap()[0], vec![0.75, 0.125]);
}

#[test]
fn fmpy_result_with_quoted_names_and_global_time() {
    // fmpy's write_csv quotes the names; `time` runs on over the trials, each is timed from its start.
    let text = "\"time\",\"q1\",\"q2\",\"trial\"\n0.0,0,1,1\n0.5,0,1,1\n1.0,0,1,2\n1.5,0.25,1,2\n";
    let t = parse_csv(text, &joints()).unwrap();
    assert_eq!(t.segments.len(), 2);
    assert_eq!(t.segments[1].t, vec![0.0, 0.5]);
    assert!(t.segments[1].qd.is_none());
    // The frame at 0.4 s of the second trial shows its first sample (a hold), at 0.5 s its second.
    assert_eq!(t.segments[1].sample_at(0.4), 0);
    assert_eq!(t.segments[1].sample_at(0.5), 1);
}

#[test]
fn refusals_name_the_column_and_what_was_expected() {
    let refused = |text: &str| parse_csv(text, &joints()).unwrap_err();
    let missing = refused("t,q1\n0,0\n");
    assert!(matches!(&missing, TrajectoryError::NoPosition { joint: 2, name, .. } if name == "elbow"), "{missing:?}");
    let missing = missing.to_string();
    assert!(missing.contains("joint 2 `elbow`") && missing.contains("`q_elbow` or `q2`"), "{missing}");
    let text = refused("t,q1,q2\n0,0,abc\n");
    assert!(matches!(&text, TrajectoryError::NotANumber { line: 2, column, cell } if column == "q2" && cell == "abc"));
    let text = text.to_string();
    assert!(text.contains("line 2") && text.contains("`q2`") && text.contains("expected a number"), "{text}");
    let nan = refused("t,q1,q2\n0,0,NaN\n");
    assert!(matches!(&nan, TrajectoryError::NotFinite { line: 2, value, .. } if value.is_nan()), "{nan:?}");
    assert!(nan.to_string().contains("expected a finite number"), "{nan}");
    let back = refused("t,q1,q2\n1,0,0\n0.5,0,0\n");
    assert!(matches!(back, TrajectoryError::TimeGoesBack { line: 3, t: 0.5, previous: 1.0 }), "{back:?}");
    assert!(back.to_string().contains("goes back"), "{back}");
    let no_time = refused("q1,q2\n0,0\n").to_string();
    assert!(no_time.contains("`t` or `time`"), "{no_time}");
    assert!(matches!(refused(""), TrajectoryError::Empty));
    assert!(refused("").to_string().contains("empty"));
}
