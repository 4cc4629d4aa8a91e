//! The files an MJCF pulls in, and `resources/` staged from them: a synthetic model laid out as
//! gymnasium-robotics' Franka kitchen is (`scene/arm.xml` including `../parts/...`, meshes and textures in
//! sibling folders, the mesh folder set by a `<compiler>` after the include that names the meshes), staged
//! with the layout of the common folder and loaded from its place in it, for the plant and the controller
//! FMU; a model inside its folder keeps `model.xml` at the top; what cannot be staged (an absolute path, a
//! missing file) is refused, naming the element.

use std::path::{Path, PathBuf};

use fosmc_mujoco_fmu::assets::{model_files, referenced_files, AssetsError};
use fosmc_mujoco_fmu::controller_model::ArmControllerModel;
use fosmc_mujoco_fmu::model::MujocoModel;
use fosmc_mujoco_fmu::package::{stage_controller_resources, stage_resources, PackageError};

/// A tetrahedron (Wavefront OBJ, which MuJoCo reads as text).
const TETRAHEDRON: &str = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

/// A 2 × 2 grey PNG (MuJoCo reads textures from PNG only here).
fn png() -> Vec<u8> {
    // Signature, IHDR (2×2, 8-bit RGB), one IDAT (zlib, stored), IEND; CRCs computed below.
    fn chunk(kind: &[u8], data: &[u8]) -> Vec<u8> {
        let mut out = (data.len() as u32).to_be_bytes().to_vec();
        out.extend_from_slice(kind);
        out.extend_from_slice(data);
        let mut crc = 0xffff_ffffu32;
        for &b in kind.iter().chain(data) {
            crc ^= b as u32;
            for _ in 0..8 {
                crc = if crc & 1 != 0 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
            }
        }
        out.extend_from_slice(&(!crc).to_be_bytes());
        out
    }
    let raw: Vec<u8> = (0..2).flat_map(|_| [0u8, 128, 128, 128, 128, 128, 128]).collect();
    let (mut a, mut b) = (1u32, 0u32);
    for &x in &raw {
        a = (a + x as u32) % 65521;
        b = (b + a) % 65521;
    }
    let mut z = vec![0x78, 0x01, 0x01, raw.len() as u8, 0, !(raw.len() as u8), 0xff];
    z.extend_from_slice(&raw);
    z.extend_from_slice(&((b << 16) | a).to_be_bytes());
    let mut ihdr = 2u32.to_be_bytes().to_vec();
    ihdr.extend_from_slice(&2u32.to_be_bytes());
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);
    let mut out = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    out.extend(chunk(b"IHDR", &ihdr));
    out.extend(chunk(b"IDAT", &z));
    out.extend(chunk(b"IEND", &[]));
    out
}

fn write(path: &Path, bytes: impl AsRef<[u8]>) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, bytes).unwrap();
}

/// The kitchen's shape: `top/scene/arm.xml` includes `../parts/assets.xml` (which sets a meshdir that a
/// later `<compiler>` of the main file replaces, as the kitchen's does) and `../parts/chain.xml`; meshes
/// in `top/meshes/`, textures in `top/textures/`; one mesh named through `..` from the mesh folder back
/// into `scene/`. Returns the main MJCF.
fn kitchen_like(top: &Path) -> PathBuf {
    write(&top.join("meshes/link.obj"), TETRAHEDRON);
    write(&top.join("scene/local/knob.obj"), TETRAHEDRON);
    write(&top.join("textures/wood.png"), png());
    write(
        &top.join("parts/assets.xml"),
        r#"<mujocoinclude>
  <compiler meshdir="parts/meshes"/>
  <asset>
    <mesh name="link" file="link.obj"/>
    <mesh name="knob" file="../scene/local/knob.obj"/>
    <texture name="wood" type="2d" file="wood.png"/>
    <material name="wood" texture="wood"/>
  </asset>
</mujocoinclude>
"#,
    );
    write(
        &top.join("parts/chain.xml"),
        r#"<mujocoinclude>
  <body name="link" pos="0 0 0.5">
    <joint name="shoulder" type="hinge" axis="0 1 0" range="-1 1" damping="0.1"/>
    <geom type="mesh" mesh="link" material="wood" mass="1"/>
    <geom type="mesh" mesh="knob" mass="0.1"/>
  </body>
</mujocoinclude>
"#,
    );
    let main = top.join("scene/arm.xml");
    write(
        &main,
        r#"<mujoco model="kitchen-like">
  <include file="../parts/assets.xml"/>
  <compiler meshdir="../meshes" texturedir="../textures"/>
  <worldbody>
    <include file="../parts/chain.xml"/>
  </worldbody>
  <actuator><motor joint="shoulder" ctrlrange="-5 5" ctrllimited="true"/></actuator>
</mujoco>
"#,
    );
    main
}

fn staged_names(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_string_lossy().replace('\\', "/"));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn files_outside_the_folder_are_found_as_mujoco_resolves_them() {
    let top = tempfile::tempdir().unwrap();
    let main = kitchen_like(top.path());
    let files = model_files(&main).unwrap();
    let rel = |s: &str| PathBuf::from(s);
    // The meshes under the last meshdir (`../meshes`), not the one in effect where they are named.
    assert_eq!(
        files.named,
        vec![
            rel("../meshes/link.obj"),
            rel("../parts/assets.xml"),
            rel("../parts/chain.xml"),
            // Named through the mesh folder and back: relative to the main MJCF's folder, without resolving
            // that folder's own name.
            rel("../scene/local/knob.obj"),
            rel("../textures/wood.png"),
        ]
    );
    assert_eq!(referenced_files(&main).unwrap(), files.named);
    assert_eq!(files.up, 1);
    assert_eq!(files.main, rel("scene/arm.xml"));
    let layout: Vec<_> = files.files.iter().map(|(r, _)| r.clone()).collect();
    assert_eq!(
        layout,
        vec![
            rel("meshes/link.obj"),
            rel("parts/assets.xml"),
            rel("parts/chain.xml"),
            rel("scene/local/knob.obj"),
            rel("textures/wood.png")
        ]
    );
    for (r, from) in &files.files {
        assert_eq!(std::fs::read(from).unwrap(), std::fs::read(top.path().join(r)).unwrap(), "{}", r.display());
    }
}

#[test]
fn the_plant_fmu_stages_the_common_folder_and_loads_the_mjcf_from_its_place() {
    let top = tempfile::tempdir().unwrap();
    let main = kitchen_like(&top.path().join("tree"));
    let resources = top.path().join("resources");
    let entries = stage_resources(&main, false, &resources).unwrap();
    let names = staged_names(&resources);
    assert_eq!(
        names,
        [
            "fosmc_mujoco.json",
            "model/meshes/link.obj",
            "model/parts/assets.xml",
            "model/parts/chain.xml",
            "model/scene/arm.xml",
            "model/scene/local/knob.obj",
            "model/textures/wood.png"
        ]
    );
    let mut archived: Vec<_> = entries.iter().map(|e| e.path.trim_start_matches("resources/").to_string()).collect();
    archived.sort();
    assert_eq!(archived, names);
    let options: serde_json::Value =
        serde_json::from_slice(&std::fs::read(resources.join("fosmc_mujoco.json")).unwrap()).unwrap();
    assert_eq!(options["model"], "model/scene/arm.xml");
    // MuJoCo compiles the staged copy (every mesh and texture found), and it is the original model.
    let staged = MujocoModel::from_resources(&resources).unwrap();
    let original = MujocoModel::from_mjcf(&main, false).unwrap();
    assert_eq!(staged.layout().joints.len(), 1);
    assert_eq!(staged.layout().joints[0].element, "shoulder");
    assert_eq!(format!("{:?}", staged.layout()), format!("{:?}", original.layout()));
}

#[test]
fn the_controller_fmu_stages_its_arm_and_nominal_model_the_same_way() {
    let top = tempfile::tempdir().unwrap();
    let main = kitchen_like(&top.path().join("arm"));
    let nominal = kitchen_like(&top.path().join("nominal-tree"));
    let resources = top.path().join("resources");
    stage_controller_resources(&main, Some(&nominal), &resources).unwrap();
    let names = staged_names(&resources);
    for name in ["fosmc_arm_controller.json", "model/scene/arm.xml", "model/meshes/link.obj", "nominal/scene/arm.xml"] {
        assert!(names.contains(&name.to_string()), "{name} not in {names:?}");
    }
    let options: serde_json::Value =
        serde_json::from_slice(&std::fs::read(resources.join("fosmc_arm_controller.json")).unwrap()).unwrap();
    assert_eq!(
        (&options["model"], &options["nominal"]),
        (&"model/scene/arm.xml".into(), &"nominal/scene/arm.xml".into())
    );
    ArmControllerModel::from_resources(&resources).unwrap();
}

#[test]
fn a_model_inside_its_folder_keeps_model_xml_at_the_top() {
    let top = tempfile::tempdir().unwrap();
    write(&top.path().join("arm/meshes/link.obj"), TETRAHEDRON);
    let main = top.path().join("arm/arm.xml");
    write(
        &main,
        r#"<mujoco><compiler meshdir="meshes"/><asset><mesh name="link" file="link.obj"/></asset>
  <worldbody><body><joint name="j" axis="0 1 0"/><geom type="mesh" mesh="link" mass="1"/></body></worldbody>
  <actuator><motor joint="j"/></actuator></mujoco>"#,
    );
    let resources = top.path().join("resources");
    stage_resources(&main, false, &resources).unwrap();
    assert_eq!(staged_names(&resources), ["fosmc_mujoco.json", "meshes/link.obj", "model.xml"]);
    // The options as before this layout existed: no `model` key (the top's model.xml is its default).
    let options: serde_json::Value =
        serde_json::from_slice(&std::fs::read(resources.join("fosmc_mujoco.json")).unwrap()).unwrap();
    assert!(options.get("model").is_none(), "{options}");
    MujocoModel::from_resources(&resources).unwrap();
}

fn refused(mjcf: &str, setup: impl FnOnce(&Path)) -> String {
    let top = tempfile::tempdir().unwrap();
    setup(top.path());
    let main = top.path().join("scene/bad.xml");
    write(&main, mjcf);
    let err = stage_resources(&main, false, &top.path().join("resources")).unwrap_err();
    assert!(matches!(err, PackageError::Assets(_)), "{err:?}");
    err.to_string()
}

const BODY: &str =
    r#"<worldbody><body><joint name="j"/><geom size=".1"/></body></worldbody><actuator><motor joint="j"/></actuator>"#;

#[test]
fn what_cannot_be_staged_is_refused_naming_the_element() {
    // An absolute path: MuJoCo would open that path, not the FMU's copy.
    let absolute = tempfile::tempdir().unwrap();
    let stl = absolute.path().join("abs.obj");
    write(&stl, TETRAHEDRON);
    let e = refused(&format!(r#"<mujoco><asset><mesh file="{}"/></asset>{BODY}</mujoco>"#, stl.display()), |_| {});
    assert!(e.contains(&format!("<mesh file=\"{}\">", stl.display())) && e.contains("is an absolute path"), "{e}");
    assert!(e.contains("line 1"), "{e}");
    let e = refused(
        &format!(
            "<mujoco>\n<compiler meshdir=\"{}\"/><asset><mesh file=\"abs.obj\"/></asset>{BODY}</mujoco>",
            absolute.path().display()
        ),
        |_| {},
    );
    assert!(e.contains("<compiler meshdir=") && e.contains("is an absolute path") && e.contains("line 2"), "{e}");
    // A missing mesh, named with the path MuJoCo would open.
    let e = refused(
        &format!(r#"<mujoco><compiler meshdir="../meshes"/><asset><mesh file="gone.obj"/></asset>{BODY}</mujoco>"#),
        |top| {
            std::fs::create_dir_all(top.join("meshes")).unwrap();
        },
    );
    assert!(e.contains("<mesh file=\"gone.obj\">") && e.contains("gone.obj, which does not exist"), "{e}");
    assert!(e.contains("meshdir"), "{e}");
    // A missing include.
    let e = refused(&format!(r#"<mujoco><include file="../parts/none.xml"/>{BODY}</mujoco>"#), |_| {});
    assert!(e.contains("<include file=\"../parts/none.xml\">") && e.contains("does not exist"), "{e}");
    // An include of itself: a cycle.
    let top = tempfile::tempdir().unwrap();
    let main = top.path().join("loop.xml");
    write(&main, format!(r#"<mujoco><include file="loop.xml"/>{BODY}</mujoco>"#));
    assert!(matches!(model_files(&main), Err(AssetsError::TooDeep { .. })));
}
