//! The crate's only `unsafe`: an OpenGL context without a display (EGL's surfaceless platform, Mesa's
//! software rasteriser on a machine without a GPU), MuJoCo's rendering context on it, and the scene calls
//! mujoco-rs leaves unsafe (`mjv_addGeoms`, which draws the reference arm into the same scene; a geom of
//! our own, the backdrop; a rendering flag).
//!
//! libEGL is opened at run time (`libEGL.so.1`, Debian's `libegl1` with Mesa's `libegl-mesa0`), so the
//! binaries link no GL library and a run without a video never loads one.

use fosmc_mujoco::ffi::Data;
use khronos_egl as egl;
use mujoco_rs::mujoco_c::{mjtCatBit, mjtGeom, mjvGeom, mjv_addGeoms};
use mujoco_rs::prelude::MjtGeom;
use mujoco_rs::prelude::{MjModel, MjrContext, MjvOption, MjvPerturb, MjvScene};

/// `EGL_PLATFORM_SURFACELESS_MESA` (EGL_MESA_platform_surfaceless): a display that needs no window
/// system and no device; MuJoCo renders into its own framebuffer object.
const PLATFORM_SURFACELESS_MESA: egl::Enum = 0x31DD;

/// What Mesa would install, for the errors of a system without a usable EGL.
const HINT: &str = "install Debian's libegl1 and libegl-mesa0 (Mesa), e.g. `make video-deps`";

/// Why no OpenGL context could be made: the EGL call and EGL's own error.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GlError {
    #[error("could not load libEGL.so.1 ({reason}): {HINT}")]
    Load { reason: String },
    #[error("EGL has no surfaceless display ({error}): {HINT}")]
    NoDisplay { error: egl::Error },
    #[error("eglInitialize on the surfaceless display failed ({error}): {HINT}")]
    Initialize { error: egl::Error },
    #[error("EGL cannot bind desktop OpenGL ({error})")]
    BindApi { error: egl::Error },
    #[error("eglChooseConfig failed ({error})")]
    ChooseConfig { error: egl::Error },
    #[error("EGL offers no desktop OpenGL configuration on the surfaceless display")]
    NoConfig,
    #[error("eglCreateContext failed ({error})")]
    CreateContext { error: egl::Error },
    #[error("eglMakeCurrent (surfaceless) failed ({error})")]
    MakeCurrent { error: egl::Error },
}

/// An OpenGL (compatibility profile, as MuJoCo's renderer needs) context, current on the thread that
/// made it for its whole life. Not `Send`: a GL context belongs to one thread.
pub struct GlContext {
    egl: egl::DynamicInstance<egl::EGL1_5>,
    display: egl::Display,
    context: egl::Context,
    _not_send: std::marker::PhantomData<*const ()>,
}

impl GlContext {
    /// Open a surfaceless EGL display, create an OpenGL context on it and make it current.
    pub fn new() -> Result<GlContext, GlError> {
        // SAFETY: loading libEGL runs its initialisers, as linking it would; the library is the system's.
        let egl = unsafe { egl::DynamicInstance::<egl::EGL1_5>::load_required_from_filename("libEGL.so.1") }
            .map_err(|e| GlError::Load { reason: e.to_string() })?;
        // SAFETY: the surfaceless platform takes no native display (EGL_DEFAULT_DISPLAY) and an empty list.
        let display =
            unsafe { egl.get_platform_display(PLATFORM_SURFACELESS_MESA, egl::DEFAULT_DISPLAY, &[egl::ATTRIB_NONE]) }
                .map_err(|error| GlError::NoDisplay { error })?;
        egl.initialize(display).map_err(|error| GlError::Initialize { error })?;
        egl.bind_api(egl::OPENGL_API).map_err(|error| GlError::BindApi { error })?;
        // MuJoCo draws into a framebuffer object of its own, so the configuration needs no colour or depth
        // buffer: any OpenGL one does. The surface type must be named: its default, a window, is one the
        // surfaceless display has none of.
        let config = egl
            .choose_first_config(
                display,
                &[egl::SURFACE_TYPE, egl::PBUFFER_BIT, egl::RENDERABLE_TYPE, egl::OPENGL_BIT, egl::NONE],
            )
            .map_err(|error| GlError::ChooseConfig { error })?
            .ok_or(GlError::NoConfig)?;
        // No attributes: the default context is a compatibility profile, which MuJoCo's fixed-function
        // renderer needs.
        let context = egl
            .create_context(display, config, None, &[egl::NONE])
            .map_err(|error| GlError::CreateContext { error })?;
        egl.make_current(display, None, None, Some(context)).map_err(|error| GlError::MakeCurrent { error })?;
        Ok(GlContext { egl, display, context, _not_send: std::marker::PhantomData })
    }

    /// The GL renderer's name as EGL's vendor string reports it (for the log line).
    pub fn vendor(&self) -> String {
        self.egl
            .query_string(Some(self.display), egl::VENDOR)
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    }
}

impl Drop for GlContext {
    fn drop(&mut self) {
        // Errors on the way out change nothing for the caller: the process keeps no GL state.
        let _ = self.egl.make_current(self.display, None, None, None);
        let _ = self.egl.destroy_context(self.display, self.context);
        let _ = self.egl.terminate(self.display);
    }
}

/// Append the moving geoms (and sites) of `data` to `scene`, each recoloured `rgba` and thickened (a
/// translucent sleeve around where the arm should be: the arm shows inside it when it tracks, beside it
/// when it does not; at the arm's own size the two surfaces would fight for the same depth). The geoms
/// that do not fit the scene's buffer are left out, as `mjv_updateScene` does with its own.
pub fn add_ghost(scene: &mut MjvScene, data: &mut Data, option: &MjvOption, rgba: [f32; 4]) {
    let model: &MjModel = data.model();
    let m = model.ffi() as *const _;
    let perturb = MjvPerturb::default();
    // SAFETY: `data` belongs to `m`, and `scene` was made for a model of the same layout (the caller's:
    // the renderer's one model, loaded twice from the same file); mjv_addGeoms writes at most
    // `maxgeom - ngeom` geoms and keeps `ngeom` within `maxgeom`.
    unsafe {
        let d = data.ffi_mut() as *mut _;
        let s = scene.ffi_mut();
        let before = s.ngeom.max(0) as usize;
        mjv_addGeoms(m, d, option, &perturb, mjtCatBit::mjCAT_DYNAMIC as i32, s);
        let after = s.ngeom.max(0) as usize;
        let geoms = std::slice::from_raw_parts_mut(s.geoms, after);
        for g in &mut geoms[before..] {
            g.rgba = rgba;
            thicken(g);
            // No texture or material shading: one flat colour reads as "the reference", not a second arm.
            g.matid = -1;
            g.texid = -1;
            g.emission = 0.0;
            g.specular = 0.0;
            g.reflectance = 0.0;
            g.transparent = 1;
        }
    }
}

/// A sleeve's size: capsules and cylinders twice as thick (size = radius, radius, half length),
/// spheres, ellipsoids and boxes a quarter larger; meshes and the rest as they are.
fn thicken(g: &mut mjvGeom) {
    let t = g.type_;
    if t == mjtGeom::mjGEOM_CAPSULE as i32 || t == mjtGeom::mjGEOM_CYLINDER as i32 {
        g.size[0] *= 2.0;
        g.size[1] *= 2.0;
    } else if t == mjtGeom::mjGEOM_SPHERE as i32
        || t == mjtGeom::mjGEOM_ELLIPSOID as i32
        || t == mjtGeom::mjGEOM_BOX as i32
    {
        for s in &mut g.size {
            *s *= 1.25;
        }
    }
}

/// Add a backdrop to `scene`: a flat box of colour `rgba` facing the camera `forward`/`up`, centred at
/// `center`, `half_size` wide and high (MuJoCo clears to black, on which neither the arm's dark parts nor
/// the caption's shaded box read).
pub fn add_backdrop(
    scene: &mut MjvScene,
    center: [f64; 3],
    forward: [f64; 3],
    up: [f64; 3],
    half_size: f64,
    rgba: [f32; 4],
) {
    let right = [
        forward[1] * up[2] - forward[2] * up[1],
        forward[2] * up[0] - forward[0] * up[2],
        forward[0] * up[1] - forward[1] * up[0],
    ];
    // Columns: the box's x (right), y (up), z (towards the camera) in world coordinates, row-major.
    let mat = [right[0], up[0], -forward[0], right[1], up[1], -forward[1], right[2], up[2], -forward[2]];
    // SAFETY: the geom has no material, texture or model element (matid = texid = objid = -1, as
    // mjv_initGeom leaves them), which is the index contract of `try_create_geom`.
    if let Ok(g) = unsafe {
        scene.try_create_geom(
            MjtGeom::mjGEOM_BOX,
            Some([half_size, half_size, 0.01 * half_size]),
            Some(center),
            Some(mat),
            Some(rgba),
        )
    } {
        // Matte: a highlight of the model's light on it would read as something in the scene.
        g.specular = 0.0;
        g.shininess = 0.0;
        g.reflectance = 0.0;
    }
}

/// Set one of the scene's rendering flags (`mjvScene.flags`, indexed by `mjtRndFlag`).
pub fn set_scene_flag(scene: &mut MjvScene, flag: usize, on: bool) {
    // SAFETY: `flags` is a plain byte array inside the scene; writing a byte keeps every invariant.
    let flags = unsafe { &mut scene.ffi_mut().flags };
    if let Some(f) = flags.get_mut(flag) {
        *f = u8::from(on);
    }
}

/// `mjr_makeContext` for `model` on `gl`, which is current on this thread (made so by [`GlContext::new`],
/// and never released before it is dropped). The caller must drop the `MjrContext` before `gl`, on this
/// thread (the renderer's field order; neither is `Send`).
pub fn make_context(_gl: &GlContext, model: &MjModel) -> MjrContext {
    // SAFETY: a GL context is current on this thread (`gl`, as above); the caller keeps the MjrContext on
    // this thread and drops it while `gl` is still alive and current.
    unsafe { MjrContext::new(model) }
}
