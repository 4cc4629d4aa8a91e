//! The MuJoCo arm (`models/two_link_arm.xml`) and the Rust plant take their parameters from different
//! files; this test derives the plant's coefficients from the MJCF and compares them with
//! `fosmc::TwoLinkParameters::default()`, so neither can change without the other (SPEC §6).
//!
//! For a planar two-link arm with parallel hinge axes (link i: mass m_i, centre of mass at distance lc_i
//! from its hinge, moment of inertia I_i about the centre of mass around the hinge axis, l1 between the
//! hinges):
//!
//! ```text
//! ν = m1 lc1² + I1 + m2 l1²,  a = m2 lc2² + I2,  b = m2 l1 lc2,  g1 = m1 lc1 + m2 l1,  g2 = m2 lc2
//! ```
//!
//! and g is the magnitude of `<option gravity>`. The derivation is only valid for the shape of model the
//! file has (bodies without rotations, diagonal inertia in an unrotated inertial frame, parallel hinges,
//! centres of mass on the link lines, q = 0 horizontal, positive angles lifting the arm); the test checks
//! each of these assumptions and fails with a message naming the one that no longer holds rather than
//! deriving a wrong number.

use std::collections::HashMap;
use std::path::PathBuf;

use fosmc::TwoLinkParameters;
use roxmltree::{Document, Node};

type V3 = [f64; 3];
/// Every check names what no longer holds; the mutation test below relies on these being errors, not
/// panics.
type Check<T> = Result<T, String>;

/// `ensure!(cond, "message {x}")`: return the message as the error when `cond` is false.
macro_rules! ensure {
    ($cond:expr, $($msg:tt)+) => {
        let holds: bool = $cond;
        if !holds {
            return Err(format!($($msg)+));
        }
    };
}

/// Relative tolerance on each coefficient. The MJCF holds decimal literals and each coefficient is at
/// most four floating-point operations on numbers of order 1–15, so the round-off is ≲ 1e-15 relative;
/// 1e-12 is far above that and far below the smallest meaningful edit (the SPEC gives the coefficients
/// to 0.01, i.e. ≥ 1e-3 relative).
const REL_TOL: f64 = 1e-12;

fn model_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models").join("two_link_arm.xml")
}

fn parse_vec(s: &str, what: &str) -> Check<Vec<f64>> {
    s.split_whitespace().map(|t| t.parse::<f64>().map_err(|e| format!("{what}: `{t}` is not a number: {e}"))).collect()
}

fn parse_v3(s: &str, what: &str) -> Check<V3> {
    let v = parse_vec(s, what)?;
    ensure!(v.len() == 3, "{what} must have 3 numbers, has `{s}`");
    Ok([v[0], v[1], v[2]])
}

fn parse_scalar(s: &str, what: &str) -> Check<f64> {
    let v = parse_vec(s, what)?;
    ensure!(v.len() == 1, "{what} must be one number, is `{s}`");
    Ok(v[0])
}

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn scale(s: f64, a: V3) -> V3 {
    [s * a[0], s * a[1], s * a[2]]
}
fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}
fn unit(a: V3, what: &str) -> Check<V3> {
    let n = norm(a);
    ensure!(n > 0.0, "{what} is the zero vector");
    Ok(scale(1.0 / n, a))
}

/// The MJCF with its (single, root) default class resolved for the elements this test reads.
struct Mjcf<'a> {
    doc: &'a Document<'a>,
    /// Root-class defaults: element tag -> attribute -> value.
    defaults: HashMap<String, HashMap<String, String>>,
}

impl<'a> Mjcf<'a> {
    fn new(doc: &'a Document<'a>) -> Check<Self> {
        let root = doc.root_element();
        ensure!(root.tag_name().name() == "mujoco", "root element must be <mujoco>");
        let mut defaults: HashMap<String, HashMap<String, String>> = HashMap::new();
        for d in root.children().filter(|n| n.has_tag_name("default")) {
            for el in d.children().filter(Node::is_element) {
                ensure!(
                    !el.has_tag_name("default"),
                    "nested default classes are not handled by this test; keep one root <default>"
                );
                let map = defaults.entry(el.tag_name().name().to_string()).or_default();
                for a in el.attributes() {
                    map.insert(a.name().to_string(), a.value().to_string());
                }
            }
        }
        ensure!(
            doc.descendants().all(|n| n.attribute("class").is_none() && n.attribute("childclass").is_none()),
            "default classes (class/childclass) are not handled by this test"
        );
        Ok(Mjcf { doc, defaults })
    }

    /// An attribute of `node`, falling back to the root default for its tag.
    fn attr(&self, node: Node, name: &str) -> Option<String> {
        node.attribute(name)
            .map(str::to_string)
            .or_else(|| self.defaults.get(node.tag_name().name()).and_then(|m| m.get(name)).cloned())
    }

    fn unique(&self, tag: &str) -> Check<Node<'a, 'a>> {
        let mut it = self.doc.descendants().filter(|n| n.has_tag_name(tag));
        let first = it.next().ok_or_else(|| format!("no <{tag}> element"))?;
        ensure!(it.next().is_none(), "more than one <{tag}> element");
        Ok(first)
    }

    fn body(&self, name: &str) -> Check<Node<'a, 'a>> {
        self.doc
            .descendants()
            .find(|n| n.has_tag_name("body") && n.attribute("name") == Some(name))
            .ok_or_else(|| format!("no <body name=\"{name}\">"))
    }

    fn only_child(&self, body: Node<'a, 'a>, tag: &str) -> Check<Node<'a, 'a>> {
        let kids: Vec<_> = body.children().filter(|n| n.has_tag_name(tag)).collect();
        ensure!(kids.len() == 1, "body `{}` must have exactly one <{tag}>", body.attribute("name").unwrap_or("?"));
        Ok(kids[0])
    }
}

/// One link as the planar formulas need it, in its body frame.
struct Link {
    name: String,
    /// Body position in the parent frame.
    pos: V3,
    /// Hinge position and (unit) axis in the body frame.
    joint_pos: V3,
    axis: V3,
    mass: f64,
    com: V3,
    diag_inertia: V3,
}

const ROTATIONS: [&str; 5] = ["quat", "axisangle", "euler", "xyaxes", "zaxis"];

fn read_link(mjcf: &Mjcf, name: &str) -> Check<Link> {
    let body = mjcf.body(name)?;
    for rot in ROTATIONS {
        ensure!(body.attribute(rot).is_none(), "body `{name}` has `{rot}`: rotated bodies are not handled");
    }
    let pos = body.attribute("pos").map_or(Ok([0.0; 3]), |s| parse_v3(s, "body pos"))?;

    let joint = mjcf.only_child(body, "joint")?;
    let jtype = mjcf.attr(joint, "type").unwrap_or_else(|| "hinge".into());
    ensure!(jtype == "hinge", "joint of `{name}` must be a hinge, is `{jtype}`");
    let joint_pos = mjcf.attr(joint, "pos").map_or(Ok([0.0; 3]), |s| parse_v3(&s, "joint pos"))?;
    let axis =
        unit(mjcf.attr(joint, "axis").map_or(Ok([0.0, 0.0, 1.0]), |s| parse_v3(&s, "joint axis"))?, "joint axis")?;
    for (attr, what) in [
        ("damping", "damping"),
        ("armature", "armature"),
        ("frictionloss", "friction loss"),
        ("stiffness", "stiffness"),
    ] {
        let v = mjcf.attr(joint, attr).map_or(Ok(0.0), |s| parse_scalar(&s, attr))?;
        ensure!(v == 0.0, "joint of `{name}` has {what} {v}; the SPEC plant has none");
    }

    let inertial = mjcf.only_child(body, "inertial")?;
    for rot in ROTATIONS.iter().chain(&["fullinertia"]) {
        ensure!(
            inertial.attribute(*rot).is_none(),
            "inertial of `{name}` has `{rot}`: only diaginertia in an unrotated frame is handled"
        );
    }
    let get = |attr: &str| inertial.attribute(attr).ok_or_else(|| format!("inertial of `{name}` has no `{attr}`"));
    Ok(Link {
        name: name.into(),
        pos,
        joint_pos,
        axis,
        mass: parse_scalar(get("mass")?, "inertial mass")?,
        com: parse_v3(get("pos")?, "inertial pos")?,
        diag_inertia: parse_v3(get("diaginertia")?, "diaginertia")?,
    })
}

impl Link {
    /// Moment of inertia about the centre of mass around the hinge axis (diagonal, unrotated frame).
    fn inertia_about_axis(&self) -> f64 {
        (0..3).map(|k| self.axis[k] * self.axis[k] * self.diag_inertia[k]).sum()
    }
}

/// Component of `v` perpendicular to the unit vector `n`.
fn perp(v: V3, n: V3) -> V3 {
    sub(v, scale(dot(v, n), n))
}

/// TwoLinkParameters derived from the MJCF, after checking every assumption the derivation relies on.
fn derive(xml: &str) -> Check<TwoLinkParameters> {
    let doc = Document::parse(xml).map_err(|e| format!("models/two_link_arm.xml is not well-formed XML: {e}"))?;
    let mjcf = Mjcf::new(&doc)?;

    let compiler = mjcf.unique("compiler")?;
    ensure!(compiler.attribute("angle") == Some("radian"), "<compiler angle> must be pinned to radian");
    ensure!(compiler.attribute("inertiafromgeom") == Some("false"), "<compiler inertiafromgeom> must be false");

    let option = mjcf.unique("option")?;
    ensure!(option.attribute("integrator") == Some("RK4"), "integrator must be RK4 (SPEC §1)");
    let timestep = parse_scalar(option.attribute("timestep").ok_or("<option timestep> must be pinned")?, "timestep")?;
    ensure!(timestep == 1e-3, "timestep must be 1 ms, is {timestep}");
    let gravity = parse_v3(option.attribute("gravity").ok_or("<option gravity> must be pinned")?, "gravity")?;
    let flag = mjcf.unique("flag")?;
    ensure!(flag.attribute("contact") == Some("disable"), "contacts must be disabled");

    let l1 = read_link(&mjcf, "link1")?;
    let l2 = read_link(&mjcf, "link2")?;
    let parent = mjcf.body("link2")?.parent_element().and_then(|p| p.attribute("name"));
    ensure!(parent == Some("link1"), "link2 must be a child of link1");
    let bodies = doc.descendants().filter(|n| n.has_tag_name("body")).count();
    ensure!(bodies == 2, "exactly two bodies, found {bodies}");

    // Parallel hinges, both perpendicular to gravity (the arm moves in a vertical plane).
    let n = l1.axis;
    ensure!(norm(cross(n, l2.axis)) < 1e-15 && dot(n, l2.axis) > 0.0, "hinge axes must be parallel and equal");
    let g = norm(gravity);
    let up = scale(-1.0 / g, gravity);
    ensure!(dot(n, up).abs() < 1e-15, "hinge axes must be horizontal (perpendicular to gravity)");

    // Lever arms in the plane of motion (everything in body frames; the bodies are not rotated, so the
    // frames coincide at q = 0).
    let hinge2_in_1 = add(l2.pos, l2.joint_pos);
    let r_l1 = perp(sub(hinge2_in_1, l1.joint_pos), n);
    let r_c1 = perp(sub(l1.com, l1.joint_pos), n);
    let r_c2 = perp(sub(l2.com, l2.joint_pos), n);
    let (len1, lc1, lc2) = (norm(r_l1), norm(r_c1), norm(r_c2));
    let dir = unit(r_l1, "link 1 (hinge 1 to hinge 2)")?;
    for (what, r) in [("link1 centre of mass", r_c1), ("link2 centre of mass", r_c2)] {
        ensure!(
            norm(cross(dir, r)) < 1e-12 * norm(r).max(1.0) && dot(dir, r) > 0.0,
            "{what} must lie on the link line (else G gets a phase offset)"
        );
    }
    // q = 0 horizontal, positive angles lift the arm: d/dq of the link direction is n × dir, which must be up.
    ensure!(dot(dir, up).abs() < 1e-15, "at q = 0 the links must be horizontal");
    ensure!(dot(cross(n, dir), up) > 1.0 - 1e-15, "a positive hinge angle must lift the arm (hinge axis sign)");

    let (m1, m2) = (l1.mass, l2.mass);
    let (i1, i2) = (l1.inertia_about_axis(), l2.inertia_about_axis());
    eprintln!(
        "{}: m1 = {m1}, lc1 = {lc1}, I1 = {i1}; {}: m2 = {m2}, lc2 = {lc2}, I2 = {i2}; l1 = {len1}; g = {g}",
        l1.name, l2.name
    );
    Ok(TwoLinkParameters {
        nu: m1 * lc1 * lc1 + i1 + m2 * len1 * len1,
        a: m2 * lc2 * lc2 + i2,
        b: m2 * len1 * lc2,
        g1: m1 * lc1 + m2 * len1,
        g2: m2 * lc2,
        g,
    })
}

fn compare(derived: &TwoLinkParameters, expected: &TwoLinkParameters) -> Check<()> {
    let pairs = [
        ("nu", derived.nu, expected.nu),
        ("a", derived.a, expected.a),
        ("b", derived.b, expected.b),
        ("g1", derived.g1, expected.g1),
        ("g2", derived.g2, expected.g2),
        ("g", derived.g, expected.g),
    ];
    let bad: Vec<String> = pairs
        .iter()
        .filter(|(_, d, e)| {
            let within = (d - e).abs() <= REL_TOL * e.abs(); // false for NaN too
            !within
        })
        .map(|(n, d, e)| format!("{n}: MJCF gives {d}, TwoLinkParameters::default() has {e}"))
        .collect();
    ensure!(
        bad.is_empty(),
        "models/two_link_arm.xml and TwoLinkParameters::default() disagree:\n  {}",
        bad.join("\n  ")
    );
    Ok(())
}

fn check(xml: &str) -> Check<()> {
    compare(&derive(xml)?, &TwoLinkParameters::default())
}

#[test]
fn mjcf_matches_arm_parameters_default() {
    let xml = std::fs::read_to_string(model_path()).expect("models/two_link_arm.xml is readable");
    let derived = derive(&xml).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("derived from the MJCF: {derived:?}");
    if let Err(e) = compare(&derived, &TwoLinkParameters::default()) {
        panic!("{e}");
    }
}

/// The comparison must be able to fail: one-digit edits of the link parameters, a flipped hinge axis
/// (positive angles would lower the arm), a centre of mass off the link line and a damped joint are
/// each rejected, each for its own reason.
#[test]
fn an_edited_mjcf_is_rejected() {
    let xml = std::fs::read_to_string(model_path()).unwrap();
    let mutations = [
        ("mass=\"8.75\"", "mass=\"8.76\"", "disagree"),
        ("mass=\"12.5\"", "mass=\"12.4\"", "disagree"),
        ("diaginertia=\"0.01 1.455 1.455\"", "diaginertia=\"0.01 1.456 1.455\"", "nu: MJCF gives"),
        ("<body name=\"link2\" pos=\"1 0 0\">", "<body name=\"link2\" pos=\"1.01 0 0\">", "b: MJCF gives"),
        ("gravity=\"0 0 -9.8\"", "gravity=\"0 0 -9.81\"", "g: MJCF gives"),
        ("axis=\"0 -1 0\"", "axis=\"0 1 0\"", "lift the arm"),
        ("<inertial pos=\"1 0 0\"", "<inertial pos=\"1 0 0.1\"", "link line"),
        ("damping=\"0\"", "damping=\"0.1\"", "damping"),
        ("integrator=\"RK4\"", "integrator=\"Euler\"", "RK4"),
    ];
    for (from, to, reason) in mutations {
        let edited = xml.replacen(from, to, 1);
        assert_ne!(edited, xml, "the literal `{from}` the mutation targets is in the file");
        match check(&edited) {
            Ok(()) => panic!("`{from}` → `{to}` was not detected"),
            Err(e) => assert!(e.contains(reason), "`{from}` → `{to}` rejected for another reason: {e}"),
        }
    }
}
