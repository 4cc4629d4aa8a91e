//! MuJoCo's own renderer offscreen: the arm at a recorded q, its reference as a translucent ghost at
//! q_d, a caption by MuJoCo's overlay font, read back as RGB rows from the top.

use std::path::{Path, PathBuf};

use fosmc_mujoco::arm::ControlledArm;
use fosmc_mujoco::ffi::{forward, Data, FatalError};
use fosmc_mujoco::plant::load_model;
use mujoco_rs::mujoco_c::mjvGLCamera;
use mujoco_rs::prelude::*;

use crate::ffi::{add_backdrop, add_ghost, make_context, GlContext, GlError};

/// Why an arm cannot be rendered: the option, file or call at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// `--width` / `--height` (`name`) out of range or odd.
    #[error("--{name} {value}: expected an even number of pixels in 16..=4096 (H.264 in yuv420p needs even sizes)")]
    Size { name: &'static str, value: u32 },
    /// The MJCF could not be loaded (MuJoCo's message).
    /// (Boxed, as `Arm`'s reason: MuJoCo's error is large and every `Result` of the renderer carries it.)
    #[error(transparent)]
    Model(Box<fosmc_mujoco::MujocoError>),
    #[error("{}: {reason}", path.display())]
    Arm { path: PathBuf, reason: Box<fosmc_mujoco::MujocoError> },
    /// `--camera` names no camera of the MJCF; `cameras` lists the ones it has.
    #[error("--camera `{name}`: {} has {}", path.display(), camera_choice(cameras))]
    NoCamera { name: String, path: PathBuf, cameras: Vec<String> },
    #[error("MuJoCo could not allocate mjData: {reason}")]
    Alloc { reason: String },
    #[error("{0}")]
    Forward(FatalError),
    #[error("a pose of {got} joints for an arm of {joints}")]
    Pose { got: usize, joints: usize },
    #[error("mjr_readPixels: {reason}")]
    ReadPixels { reason: String },
    #[error(transparent)]
    Gl(#[from] GlError),
}

/// What [`RenderError::NoCamera`] offers instead.
fn camera_choice(cameras: &[String]) -> String {
    if cameras.is_empty() {
        "no <camera>; leave --camera out for the free camera framing the arm".to_string()
    } else {
        format!("the cameras {}", cameras.join(", "))
    }
}

/// The ghost's colour: green, a quarter opaque, so the arm shows through it where they overlap.
pub const GHOST_RGBA: [f32; 4] = [0.20, 0.80, 0.30, 0.25];
/// The backdrop's colour: a light blue-grey, against which the blue and orange links and the caption's
/// dark box read.
pub const BACKDROP_RGBA: [f32; 4] = [0.72, 0.75, 0.80, 1.0];

/// How a frame is drawn.
#[derive(Debug, Clone)]
pub struct FrameOptions {
    /// Image size in pixels (even: H.264 in yuv420p halves both).
    pub width: u32,
    pub height: u32,
    /// One of the MJCF's `<camera>` names; `None`: a free camera framing the arm's reach.
    pub camera: Option<String>,
    /// Draw the reference arm (q_d) as a ghost.
    pub ghost: bool,
}

impl Default for FrameOptions {
    fn default() -> Self {
        FrameOptions { width: 640, height: 480, camera: None, ghost: true }
    }
}

/// A camera as OpenGL saw one frame: MuJoCo's `mjvGLCamera` (the average of its two eyes, which are one
/// eye without stereo), enough to project a world point to a pixel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlCamera {
    pub pos: [f64; 3],
    pub forward: [f64; 3],
    pub up: [f64; 3],
    pub frustum_center: f64,
    pub frustum_bottom: f64,
    pub frustum_top: f64,
    pub frustum_near: f64,
    pub orthographic: bool,
}

impl GlCamera {
    fn of(c: &mjvGLCamera) -> GlCamera {
        let v = |a: [f32; 3]| a.map(f64::from);
        GlCamera {
            pos: v(c.pos),
            forward: v(c.forward),
            up: v(c.up),
            frustum_center: c.frustum_center.into(),
            frustum_bottom: c.frustum_bottom.into(),
            frustum_top: c.frustum_top.into(),
            frustum_near: c.frustum_near.into(),
            orthographic: c.orthographic != 0,
        }
    }

    /// The pixel (x right, y down from the image's top-left corner; pixel centres at .5) where `point`
    /// appears in a `width` × `height` image, or `None` behind the camera. MuJoCo's `mjr_render` sets
    /// the frustum's half width from the viewport's aspect ratio, `(top − bottom)/2 · width/height`,
    /// about `frustum_center`.
    pub fn project(&self, point: [f64; 3], width: u32, height: u32) -> Option<[f64; 2]> {
        let d = [point[0] - self.pos[0], point[1] - self.pos[1], point[2] - self.pos[2]];
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let (f, u) = (self.forward, self.up);
        let right = [f[1] * u[2] - f[2] * u[1], f[2] * u[0] - f[0] * u[2], f[0] * u[1] - f[1] * u[0]];
        let depth = dot(d, f);
        if !self.orthographic && depth <= 0.0 {
            return None;
        }
        let scale = if self.orthographic { 1.0 } else { self.frustum_near / depth };
        let (x, y) = (dot(d, right) * scale, dot(d, u) * scale);
        let half_height = 0.5 * (self.frustum_top - self.frustum_bottom);
        let half_width = half_height * f64::from(width) / f64::from(height);
        let nx = (x - (self.frustum_center - half_width)) / (2.0 * half_width);
        let ny = (y - self.frustum_bottom) / (self.frustum_top - self.frustum_bottom);
        Some([nx * f64::from(width), (1.0 - ny) * f64::from(height)])
    }
}

/// An offscreen renderer of one MJCF arm. Not `Send` (its GL context is the thread's).
pub struct Renderer {
    // Dropped in this order: MuJoCo's GL objects while the context is still current, then the context.
    context: MjrContext,
    scene: MjvScene,
    gl: GlContext,
    data: Data,
    ghost: Data,
    arm: ControlledArm,
    /// The first joint's anchor and the arm's reach from it (see [`reach`]).
    anchor: [f64; 3],
    reach: f64,
    camera: MjvCamera,
    option: MjvOption,
    options: FrameOptions,
    viewport: MjrRectangle,
    pixels: Vec<u8>,
    flipped: Vec<u8>,
}

impl Renderer {
    /// A renderer of the MJCF at `mjcf`, `options.width` × `options.height`.
    pub fn new(mjcf: &Path, options: &FrameOptions) -> Result<Renderer, RenderError> {
        check_size("width", options.width)?;
        check_size("height", options.height)?;
        let model = load_model(mjcf).map_err(|e| RenderError::Model(Box::new(e)))?;
        let arm = ControlledArm::of(&model)
            .map_err(|reason| RenderError::Arm { path: mjcf.to_path_buf(), reason: Box::new(reason) })?;
        let mut camera = match &options.camera {
            Some(name) => {
                let id = model.name_to_id(MjtObjBase::mjOBJ_CAMERA, name).ok_or_else(|| RenderError::NoCamera {
                    name: name.clone(),
                    path: mjcf.to_path_buf(),
                    cameras: camera_names(&model),
                })?;
                MjvCamera::new_fixed(id)
            }
            None => MjvCamera::new_free(&model),
        };
        let ghost_model = load_model(mjcf).map_err(|e| RenderError::Model(Box::new(e)))?;
        let alloc = |e: &dyn std::fmt::Display| RenderError::Alloc { reason: e.to_string() };
        let mut data = MjData::try_new(Box::new(model)).map_err(|e| alloc(&e))?;
        let ghost = MjData::try_new(Box::new(ghost_model)).map_err(|e| alloc(&e))?;
        forward(&mut data).map_err(RenderError::Forward)?;
        let (anchor, reach) = reach(&data, &arm);
        if options.camera.is_none() && reach > 0.0 {
            // The first joint's anchor in the middle, the disc of the reach about it (in the plane through
            // the anchor facing the camera) filling the frame's height with 8 % to spare; the viewing
            // direction is the MJCF's `<visual><global azimuth elevation>`.
            let fovy = f64::from(data.model().vis().global.fovy).to_radians();
            camera.lookat = anchor;
            camera.distance = 1.08 * reach / (0.5 * fovy).tan();
        }
        let gl = GlContext::new()?;
        let mut context = make_context(&gl, data.model());
        let (w, h) = (options.width as i32, options.height as i32);
        let off = (context.ffi().offWidth, context.ffi().offHeight);
        if off.0 < w || off.1 < h {
            context.resize_offscreen(options.width.max(off.0 as u32), options.height.max(off.1 as u32));
        }
        context.offscreen();
        context.change_font(if options.width >= 960 {
            MjtFontScale::mjFONTSCALE_200
        } else {
            MjtFontScale::mjFONTSCALE_150
        });
        // Room for the arm twice (the ghost) and its decorations.
        let ngeom = data.model().ffi().ngeom as usize;
        let mut scene = MjvScene::new(data.model(), 2 * ngeom + 2 * data.model().ffi().nsite as usize + 100);
        let pixels = vec![0u8; 3 * (options.width * options.height) as usize];
        let flipped = pixels.clone();
        let viewport = MjrRectangle::new(0, 0, w, h);
        // No shadows: the arm's shadow on the backdrop reads as a second arm (and costs a depth pass).
        set_shadows(&mut scene, false);
        Ok(Renderer {
            context,
            scene,
            gl,
            data,
            ghost,
            arm,
            anchor,
            reach,
            camera,
            option: MjvOption::default(),
            options: options.clone(),
            viewport,
            pixels,
            flipped,
        })
    }

    /// The arm's joints (the columns of a trajectory are read in this order).
    pub fn arm(&self) -> &ControlledArm {
        &self.arm
    }

    /// The model (site and body names for projections).
    pub fn model(&self) -> &MjModel {
        self.data.model()
    }

    /// The data at the pose last drawn (`site_xpos`, `xpos`).
    pub fn data(&self) -> &Data {
        &self.data
    }

    /// The GL vendor (for the log line).
    pub fn gl_vendor(&self) -> String {
        self.gl.vendor()
    }

    /// The camera of the frame last drawn.
    pub fn gl_camera(&self) -> GlCamera {
        let c = &self.scene.ffi().camera;
        let mut avg = GlCamera::of(&c[0]);
        let other = GlCamera::of(&c[1]);
        for i in 0..3 {
            avg.pos[i] = 0.5 * (avg.pos[i] + other.pos[i]);
            avg.forward[i] = 0.5 * (avg.forward[i] + other.forward[i]);
            avg.up[i] = 0.5 * (avg.up[i] + other.up[i]);
        }
        avg
    }

    /// A backdrop behind the arm's reach, facing this frame's camera and covering its view.
    fn backdrop(&mut self) {
        let c = self.gl_camera();
        let to_anchor: f64 = (0..3).map(|i| (self.anchor[i] - c.pos[i]) * c.forward[i]).sum();
        let depth = to_anchor.max(0.0) + 1.5 * self.reach.max(0.1);
        let center =
            [c.pos[0] + depth * c.forward[0], c.pos[1] + depth * c.forward[1], c.pos[2] + depth * c.forward[2]];
        // Half the frustum's height at that depth, times the widest aspect ratio we allow, and then some.
        let half = if c.orthographic {
            0.5 * (c.frustum_top - c.frustum_bottom)
        } else {
            depth * 0.5 * (c.frustum_top - c.frustum_bottom) / c.frustum_near
        };
        add_backdrop(&mut self.scene, center, c.forward, c.up, 4.0 * half.abs().max(1e-3), BACKDROP_RGBA);
    }

    /// Draw the arm at `q` (the arm's joint order), the ghost at `qd`, and the caption's two columns
    /// (names left, values right; lines split at `\n`); the RGB rows of the image from the top.
    pub fn draw(&mut self, q: &[f64], qd: Option<&[f64]>, caption: Option<(&str, &str)>) -> Result<&[u8], RenderError> {
        set_pose(&mut self.data, &self.arm, q)?;
        let perturb = MjvPerturb::default();
        self.scene.update(&mut self.data, &self.option, &perturb, &mut self.camera);
        self.backdrop();
        if let (true, Some(qd)) = (self.options.ghost, qd) {
            set_pose(&mut self.ghost, &self.arm, qd)?;
            add_ghost(&mut self.scene, &mut self.ghost, &self.option, GHOST_RGBA);
        }
        self.scene.render(&self.viewport, &self.context);
        if let Some((names, values)) = caption {
            self.context.overlay(
                MjtFont::mjFONT_NORMAL,
                MjtGridPos::mjGRID_TOPLEFT,
                self.viewport,
                &ascii(names),
                Some(&ascii(values)),
            );
        }
        self.context
            .read_pixels(Some(&mut self.pixels), None, &self.viewport)
            .map_err(|e| RenderError::ReadPixels { reason: e.to_string() })?;
        // OpenGL's rows go up from the bottom; a video's go down from the top.
        let row = 3 * self.options.width as usize;
        for (dst, src) in self.flipped.chunks_exact_mut(row).zip(self.pixels.chunks_exact(row).rev()) {
            dst.copy_from_slice(src);
        }
        Ok(&self.flipped)
    }
}

/// MuJoCo's overlay font has the printable ASCII characters only: anything else becomes `?`.
fn ascii(s: &str) -> String {
    s.chars().map(|c| if c == '\n' || (' '..='~').contains(&c) { c } else { '?' }).collect()
}

fn check_size(name: &'static str, v: u32) -> Result<(), RenderError> {
    if !(16..=4096).contains(&v) || !v.is_multiple_of(2) {
        return Err(RenderError::Size { name, value: v });
    }
    Ok(())
}

fn camera_names(model: &MjModel) -> Vec<String> {
    (0..model.ffi().ncam as usize)
        .map(|i| {
            model
                .id_to_name(MjtObjBase::mjOBJ_CAMERA, i)
                .map(|s| format!("`{s}`"))
                .unwrap_or_else(|| format!("#{i} (unnamed)"))
        })
        .collect()
}

/// Turn the scene's shadow rendering on or off.
fn set_shadows(scene: &mut MjvScene, on: bool) {
    crate::ffi::set_scene_flag(scene, mujoco_rs::mujoco_c::mjtRndFlag::mjRND_SHADOW as usize, on);
}

/// Set the arm's joints to `q` and compute the kinematics (`mj_forward`, guarded).
fn set_pose(data: &mut Data, arm: &ControlledArm, q: &[f64]) -> Result<(), RenderError> {
    if q.len() != arm.joints.len() {
        return Err(RenderError::Pose { got: q.len(), joints: arm.joints.len() });
    }
    let qpos = data.qpos_mut();
    for (j, &v) in arm.joints.iter().zip(q) {
        qpos[j.qpos] = v;
    }
    forward(data).map_err(RenderError::Forward)
}

/// The first joint's anchor and the arm's reach from it, whatever the pose: the longest chain of body
/// offsets from that joint's body down to a geom or site, plus the geom's bounding radius (the site's
/// size). Zero for an arm with nothing to draw below its first joint.
fn reach(data: &Data, arm: &ControlledArm) -> ([f64; 3], f64) {
    let model = data.model();
    let Some(first) = arm.joints.first() else { return ([0.0; 3], 0.0) };
    let joint = first.id;
    let root = model.jnt_bodyid()[joint] as usize;
    let anchor = data.xanchor()[joint];
    let parent = model.body_parentid();
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    // From the root body's frame to body b's along the chain, at most Σ |body_pos|; None off the chain.
    let chain = |mut b: usize| {
        let mut length = 0.0;
        while b != root && b != 0 {
            length += norm(model.body_pos()[b]);
            b = parent[b] as usize;
        }
        (b == root).then_some(length)
    };
    let mut reach: f64 = 0.0;
    for g in 0..model.ffi().ngeom as usize {
        if let Some(l) = chain(model.geom_bodyid()[g] as usize) {
            reach = reach.max(l + norm(model.geom_pos()[g]) + model.geom_rbound()[g]);
        }
    }
    for s in 0..model.ffi().nsite as usize {
        if let Some(l) = chain(model.site_bodyid()[s] as usize) {
            reach = reach.max(l + norm(model.site_pos()[s]) + model.site_size()[s][0]);
        }
    }
    if reach > 0.0 {
        reach += norm(model.jnt_pos()[joint]);
    }
    (anchor, reach)
}
