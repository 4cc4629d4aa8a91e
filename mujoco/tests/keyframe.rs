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

/// Hinges with anchors off their bodies' origins and turned bodies, a slide, a two-joint body whose
/// second joint the keyframe leaves alone, and a free box: every kind of joint the keyframe can move.
const POSED: &str = r#"<mujoco model="posed">
  <compiler angle="radian"/>
  <worldbody>
    <body name="base" pos="0.1 0.2 0.3" quat="0.9 0.1 0.3 0.2">
      <joint name="yaw" type="hinge" axis="0 0.6 0.8" pos="0.05 -0.02 0.1"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="1"/>
      <body name="carriage" pos="0.3 0 0" quat="0.7 0 0.7 0">
        <joint name="rail" type="slide" axis="1 1 0"/>
        <geom type="box" size="0.02 0.02 0.02" mass="0.5"/>
        <body name="wrist" pos="0 0.1 0">
          <joint name="pitch" type="hinge" axis="1 0 0" pos="0 0.01 0.02"/>
          <joint name="roll" type="hinge" axis="0 0 1"/>
          <geom type="capsule" fromto="0 0 0 0 0.2 0" size="0.01" mass="0.2"/>
        </body>
      </body>
    </body>
    <body name="box" pos="1 0 0"><freejoint name="box"/><geom type="box" size="0.05 0.05 0.05" mass="0.1"/></body>
  </worldbody>
  <keyframe>
    <key name="pose" qpos="0.7 0.15 -1.2 0 1.5 0.2 0.4 0.8 0.6 0 0"/>
    <key name="twisted" qpos="0.7 0.15 -1.2 0.3 1 0 0 1 0 0 0"/>
  </keyframe>
</mujoco>"#;

/// xpos and xquat of every body after `mj_forward` at `qpos`.
fn body_poses(model: &mujoco_rs::prelude::MjModel, qpos: &[f64]) -> Vec<f64> {
    let mut data = mujoco_rs::prelude::MjData::new(model);
    data.qpos_mut().copy_from_slice(qpos);
    data.forward();
    data.xpos().iter().flatten().chain(data.xquat().iter().flatten()).copied().collect()
}

#[test]
fn the_keyframe_rest_pose_keeps_the_mjcfs_geometry() {
    // MuJoCo turns a hinge by qpos − qpos0: the keyframe made qpos0 must not move any body. At the
    // keyframe (where every trial starts) and at another pose, every body's pose equals the one MuJoCo
    // computes for the MJCF as written at the same qpos. Tolerance 1e-12: the frame is turned once by
    // the keyframe's angle and once back by the joint, a few roundings of numbers below 10.
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), POSED);
    let written = fosmc_mujoco::plant::load_model_raw(&path).unwrap();
    let rested = load_model_at(&path, FIRST_KEYFRAME).unwrap();
    let key = fosmc_mujoco::ffi::keyframes(&written)[0].1.clone();
    assert_eq!(rested.qpos0(), key.as_slice());
    let mut other = key.clone();
    for (k, q) in other.iter_mut().take(4).enumerate() {
        *q += 0.3 * (k as f64 + 1.0);
    }
    for qpos in [&key, &other] {
        let (want, got) = (body_poses(&written, qpos), body_poses(&rested, qpos));
        let worst = want.iter().zip(&got).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-12, "bodies moved by {worst:e} at {qpos:?}");
    }
    // The check has teeth: qpos0 moved alone (the frames left as compiled) moves the bodies.
    let mut moved_alone = fosmc_mujoco::plant::load_model_raw(&path).unwrap();
    moved_alone.qpos0_mut().copy_from_slice(&key);
    let (want, got) = (body_poses(&written, &key), body_poses(&moved_alone, &key));
    assert!(want.iter().zip(&got).any(|(a, b)| (a - b).abs() > 0.1));
}

#[test]
fn a_keyframe_that_moves_a_later_joint_of_a_body_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), POSED);
    let err = load_model_at(&path, "twisted").unwrap_err().to_string();
    assert!(
        err.contains("keyframe `twisted` moves joint `roll` (0 -> 0.3), which is not the first joint of body `wrist`")
            && err.contains("--keyframe none"),
        "{err}"
    );
    // `none` keeps qpos0 and the frames as compiled.
    assert_eq!(load_model_at(&path, NO_KEYFRAME).unwrap().qpos0()[..4], [0.0; 4]);
}
