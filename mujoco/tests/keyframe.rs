//! The rest pose from the MJCF's keyframe, the default reference about it, and the kinematic pass that
//! keeps the default swing out of the scene (`fosmc_mujoco::keyframe`).

use std::path::Path;

use fosmc_mujoco::arm::ControlledArm;
use fosmc_mujoco::keyframe::{about_keyframe, load_model_at, KeyframeError, FIRST_KEYFRAME, NO_KEYFRAME};

/// Two hinges on a base; the second carries a long link. `wall` adds a box the long link's full default
/// swing about the keyframe (0.5 rad each way) reaches, but half of it does not.
fn mjcf(wall: bool) -> String {
    let wall = if wall { r#"<geom name="wall" type="box" pos="0.563 0.206 0" size="0.03 0.03 0.03"/>"# } else { "" };
    format!(
        r#"<mujoco model="keyed">
          <compiler angle="radian"/>
          <worldbody>{wall}
            <body name="upper">
              <joint name="a" type="hinge" axis="0 0 1" range="-1 1"/>
              <geom type="sphere" size="0.02" contype="0" conaffinity="0" mass="1"/>
              <body name="lower">
                <joint name="b" type="hinge" axis="0 0 1" range="-0.2 2"/>
                <geom name="link" type="capsule" fromto="0 0 0 0.7 0 0" size="0.02" mass="1"/>
              </body>
            </body>
          </worldbody>
          <actuator><motor joint="a"/><motor joint="b"/></actuator>
          <keyframe><key name="home" qpos="0.1 -0.15"/><key name="other" qpos="0 0.5"/></keyframe>
        </mujoco>"#
    )
}

fn write(dir: &Path, text: &str) -> std::path::PathBuf {
    let path = dir.join("model.xml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_first_keyframe_is_the_rest_pose_by_default() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), &mjcf(false));
    let first = load_model_at(&path, FIRST_KEYFRAME).unwrap();
    assert_eq!(first.qpos0(), &[0.1, -0.15]);
    let arm = ControlledArm::of(&first).unwrap();
    assert_eq!(arm.rest_keyframe.as_deref(), Some("home"));
    // By name and by index the same keyframe; `none` keeps qpos0 as compiled.
    assert_eq!(load_model_at(&path, "other").unwrap().qpos0(), &[0.0, 0.5]);
    assert_eq!(load_model_at(&path, "1").unwrap().qpos0(), &[0.0, 0.5]);
    let none = load_model_at(&path, NO_KEYFRAME).unwrap();
    assert_eq!(none.qpos0(), &[0.0, 0.0]);
    assert_eq!(ControlledArm::of(&none).unwrap().rest_keyframe, None);
    // The default loader takes the first keyframe too.
    assert_eq!(fosmc_mujoco::plant::load_model(&path).unwrap().qpos0(), &[0.1, -0.15]);
}

#[test]
fn an_unknown_keyframe_is_refused_naming_the_ones_there_are() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), &mjcf(false));
    let mut model = fosmc_mujoco::plant::load_model_raw(&path).unwrap();
    let err = fosmc_mujoco::keyframe::apply_keyframe(&mut model, "away").unwrap_err();
    assert_eq!(err, KeyframeError::Unknown { given: "away".into(), available: "home, other".into() });
    let text = load_model_at(&path, "7").unwrap_err().to_string();
    assert!(text.contains("invalid value for `keyframe`: `7`") && text.contains("home, other"), "{text}");
}

#[test]
fn the_reference_swings_about_the_keyframe_inside_the_range() {
    // Room on both sides: the default amplitude, centred on the keyframe.
    let r = about_keyframe(Some((-3.0, 3.0)), 0.4);
    assert_eq!((r.offset, r.amplitude, r.step), (0.4, 0.5, 1.4));
    // 0.05 from the lower limit: half that distance (to the rounding of -0.15 + 0.2); the step up.
    let r = about_keyframe(Some((-0.2, 2.0)), -0.15);
    assert_eq!(r.offset, -0.15);
    assert!((r.amplitude - 0.025).abs() < 1e-15, "{r:?}");
    assert!((r.step - 0.4).abs() < 1e-15, "{r:?}");
    // No room for the step up: down. At a limit: no swing; outside the range: clamped to the limit.
    assert_eq!(about_keyframe(Some((-3.0, 3.0)), 2.5).step, 1.5);
    let r = about_keyframe(Some((0.0, 0.04)), 0.0);
    assert_eq!((r.offset, r.amplitude, r.step), (0.0, 0.0, 0.01));
    assert_eq!(about_keyframe(Some((-1.0, -0.5)), 0.0).offset, -0.5);
    // Unlimited: the defaults about the keyframe.
    let r = about_keyframe(None, 2.0);
    assert_eq!((r.offset, r.amplitude, r.step), (2.0, 0.5, 3.0));
}

#[test]
fn a_swing_into_the_scene_is_halved_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let free = ControlledArm::of(&load_model_at(&write(dir.path(), &mjcf(false)), FIRST_KEYFRAME).unwrap()).unwrap();
    assert_eq!(free.reference_fit.scale, 1.0);
    assert_eq!(free.reference_fit.describe(), None);
    let walled = ControlledArm::of(&load_model_at(&write(dir.path(), &mjcf(true)), FIRST_KEYFRAME).unwrap()).unwrap();
    let fit = &walled.reference_fit;
    assert!(fit.scale < 1.0 && fit.remaining.is_none(), "{fit:?}");
    assert_eq!(fit.met, Some(("world".to_string(), "lower".to_string())));
    let full = free.default_reference();
    let cut = walled.default_reference();
    for (a, b) in full.joints.iter().zip(&cut.joints) {
        assert_eq!(b.amplitude, a.amplitude * fit.scale);
        assert_eq!(b.offset, a.offset);
    }
    assert!(fit.describe().unwrap().contains("`world` against `lower`"), "{:?}", fit.describe());
}
