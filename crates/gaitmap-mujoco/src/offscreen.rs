//! MuJoCo's own renderer (`mjv_` scene, `mjr_` context), offscreen, into RGB pixels.
//!
//! A [`Renderer`] owns one GL context ([`super::gl`]), the `mjrContext` made in it and an
//! `mjvScene`; it draws a [`Simulation`]'s current state from a [`Camera`], adds
//! [`Decor`] geoms (markers that are not part of the model) and reads the picture back.
//! Like the GL context it is bound to the thread that made it. Fatal MuJoCo errors come
//! back as [`SimError`] through the C shim, as for the simulation. This module draws what
//! it is given; which camera and which markers make a gait legible is decided above it.

use std::ffi::{CString, c_char, c_int};
use std::mem::MaybeUninit;

use super::gl::{GlContext, GlError, GlPlatform};
use super::{ERR_LEN, Model, SimError, Simulation, ffi, init, message};

/// Failures of rendering: no GL, or MuJoCo's renderer failed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum RenderError {
    #[error(transparent)]
    Gl(#[from] GlError),
    #[error("MuJoCo's renderer: {0}")]
    Mujoco(String),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("picture size {width} × {height} is not between 16 and 4096 pixels a side")]
    Size { width: u32, height: u32 },
}

/// Where the camera is: it looks at `lookat_m` from `distance_m` away, turned by
/// `azimuth_deg` about the vertical (0: looking along +x) and raised by `elevation_deg`
/// (negative: looking down). Angles are MuJoCo's (`mjvCamera`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub lookat_m: [f64; 3],
    pub distance_m: f64,
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
}

/// A geom drawn into the scene only (MuJoCo's "decor" geoms), in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Decor {
    /// A flat vertical-axis cylinder (a disc on the floor).
    Disc {
        centre_m: [f64; 3],
        radius_m: f64,
        height_m: f64,
        rgba: [f32; 4],
    },
    Sphere {
        centre_m: [f64; 3],
        radius_m: f64,
        rgba: [f32; 4],
    },
    /// A capsule from one point to another.
    Segment {
        from_m: [f64; 3],
        to_m: [f64; 3],
        radius_m: f64,
        rgba: [f32; 4],
    },
    /// An arrow from one point to another.
    Arrow {
        from_m: [f64; 3],
        to_m: [f64; 3],
        radius_m: f64,
        rgba: [f32; 4],
    },
}

/// Rendering settings that are not the camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    /// Multisampling of the offscreen buffer (MuJoCo's `offsamples`; 0 for none).
    pub samples: u32,
    pub shadows: bool,
    /// Side of the shadow map in pixels (MuJoCo's default 4096 is slow in software).
    pub shadow_size: u32,
    pub reflections: bool,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            width: 640,
            height: 480,
            samples: 4,
            shadows: true,
            shadow_size: 1024,
            reflections: false,
        }
    }
}

/// One rendered picture: RGB, 3 bytes a pixel, top row first.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

impl Frame {
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

/// Geoms the scene holds beyond the model's own (decor markers).
const EXTRA_GEOMS: usize = 2000;

/// MuJoCo's renderer in one GL context, bound to the thread that made it.
pub struct Renderer<'p> {
    // Dropped by hand in Drop, while `gl` is still current: the mjrContext's GL objects.
    context: Box<ffi::mjrContext>,
    scene: Box<ffi::mjvScene>,
    option: Box<ffi::mjvOption>,
    settings: RenderSettings,
    /// Bottom-up pixels as MuJoCo reads them.
    buffer: Vec<u8>,
    // Declared last: dropped after the MuJoCo objects that live in it.
    gl: GlContext<'p>,
}

fn guarded(f: impl FnOnce(*mut c_char) -> c_int) -> Result<(), String> {
    let mut err = [0 as c_char; ERR_LEN];
    if f(err.as_mut_ptr()) == 0 {
        Ok(())
    } else {
        let m = message(&err);
        Err(if m.is_empty() {
            "unknown error".into()
        } else {
            m
        })
    }
}

impl<'p> Renderer<'p> {
    /// Makes a GL context on this thread and MuJoCo's render context for `model` in it.
    pub fn new(
        platform: &'p GlPlatform,
        model: &Model,
        settings: RenderSettings,
    ) -> Result<Renderer<'p>, RenderError> {
        init()?;
        let RenderSettings { width, height, .. } = settings;
        if !(16..=4096).contains(&width) || !(16..=4096).contains(&height) {
            return Err(RenderError::Size { width, height });
        }
        let gl = GlContext::new(platform)?;
        // SAFETY: the mjv/mjr default functions fully initialise the structs they are
        // given (they are plain C structs of numbers and pointers).
        let (mut context, mut scene, option) = unsafe {
            let mut c = Box::new(MaybeUninit::<ffi::mjrContext>::uninit());
            ffi::mjr_defaultContext(c.as_mut_ptr());
            let mut s = Box::new(MaybeUninit::<ffi::mjvScene>::uninit());
            ffi::mjv_defaultScene(s.as_mut_ptr());
            let mut o = Box::new(MaybeUninit::<ffi::mjvOption>::uninit());
            ffi::mjv_defaultOption(o.as_mut_ptr());
            (c.assume_init(), s.assume_init(), o.assume_init())
        };
        let maxgeom = c_int::try_from(model.ngeom() + EXTRA_GEOMS).unwrap_or(c_int::MAX);
        // SAFETY: the model is valid; scene was default-initialised; err is ERR_LEN long.
        guarded(|e| unsafe {
            ffi::gm_make_scene(
                model.ptr.as_ptr(),
                scene.as_mut(),
                maxgeom,
                e,
                ERR_LEN as c_int,
            )
        })
        .map_err(RenderError::Mujoco)?;
        // SAFETY: a GL context is current on this thread (gl above); the shim makes the
        // context on a copy of the model with the requested offscreen size.
        let made = guarded(|e| unsafe {
            ffi::gm_make_render_context(
                model.ptr.as_ptr(),
                context.as_mut(),
                width as c_int,
                height as c_int,
                settings.samples.min(16) as c_int,
                settings.shadow_size.clamp(64, 8192) as c_int,
                // Text about as high a share of the picture at any size.
                if width < 600 { 100 } else { 150 },
                e,
                ERR_LEN as c_int,
            )
        });
        if let Err(m) = made {
            // SAFETY: both were default-initialised and then (partly) made: freeing
            // releases whatever was allocated, in the GL context still current here.
            unsafe {
                let mut err = [0 as c_char; ERR_LEN];
                ffi::gm_free_render_context(context.as_mut(), err.as_mut_ptr(), ERR_LEN as c_int);
                ffi::mjv_freeScene(scene.as_mut());
            }
            return Err(RenderError::Mujoco(m));
        }
        scene.flags[ffi::mjRND_SHADOW as usize] = u8::from(settings.shadows);
        scene.flags[ffi::mjRND_REFLECTION as usize] = u8::from(settings.reflections);
        Ok(Renderer {
            context,
            scene,
            option,
            settings,
            buffer: vec![0; 3 * width as usize * height as usize],
            gl,
        })
    }

    pub fn settings(&self) -> RenderSettings {
        self.settings
    }

    /// Which GL platform draws (for messages and logs).
    pub fn platform_description(&self) -> String {
        self.gl.platform().description()
    }

    /// Draws the simulation's current state (as of its last step or forward) with `decor`
    /// added, and `overlay` text in the top-left corner.
    pub fn render(
        &mut self,
        sim: &Simulation,
        camera: &Camera,
        decor: &[Decor],
        overlay: &str,
    ) -> Result<Frame, RenderError> {
        // From MuJoCo's defaults, so fields a later version adds (3.x: `orthographic`) get
        // theirs.
        let mut cam = std::mem::MaybeUninit::<ffi::mjvCamera>::uninit();
        // SAFETY: mjv_defaultCamera writes every field of the camera.
        unsafe { ffi::mjv_defaultCamera(cam.as_mut_ptr()) };
        // SAFETY: initialised just above.
        let mut cam = unsafe { cam.assume_init() };
        cam.type_ = ffi::mjCAMERA_FREE as c_int;
        cam.fixedcamid = -1;
        cam.trackbodyid = -1;
        cam.lookat = camera.lookat_m;
        cam.distance = camera.distance_m;
        cam.azimuth = camera.azimuth_deg;
        cam.elevation = camera.elevation_deg;
        let model = sim.model().ptr.as_ptr();
        // SAFETY: model and data belong together; mjv_updateScene only reads the data
        // (its pointer is not const for historical reasons), and &Simulation keeps it
        // alive and unchanged during the call. Scene and option were made for this model.
        guarded(|e| unsafe {
            ffi::gm_update_scene(
                model,
                sim.data.as_ptr(),
                self.option.as_ref(),
                &raw mut cam,
                self.scene.as_mut(),
                e,
                ERR_LEN as c_int,
            )
        })
        .map_err(RenderError::Mujoco)?;
        for d in decor {
            self.add_decor(d);
        }
        let overlay = CString::new(overlay.replace('\0', " ")).unwrap_or_default();
        let (w, h) = (self.settings.width, self.settings.height);
        // SAFETY: our GL context is current on this thread (the type is !Send); buffer
        // holds w·h RGB pixels, the size of the viewport read back.
        guarded(|e| unsafe {
            ffi::gm_render_offscreen(
                self.scene.as_mut(),
                self.context.as_ref(),
                w as c_int,
                h as c_int,
                overlay.as_ptr(),
                self.buffer.as_mut_ptr(),
                e,
                ERR_LEN as c_int,
            )
        })
        .map_err(RenderError::Mujoco)?;
        // OpenGL reads bottom row first.
        let stride = 3 * w as usize;
        let mut rgb = Vec::with_capacity(self.buffer.len());
        for row in self.buffer.chunks_exact(stride).rev() {
            rgb.extend_from_slice(row);
        }
        Ok(Frame {
            width: w,
            height: h,
            rgb,
        })
    }

    fn add_decor(&mut self, decor: &Decor) {
        let scene = self.scene.as_mut();
        if scene.ngeom >= scene.maxgeom {
            return;
        }
        // SAFETY: ngeom < maxgeom, so the slot is inside the scene's geom buffer.
        let geom = unsafe { &mut *scene.geoms.add(scene.ngeom as usize) };
        let init = init_geom;
        match *decor {
            Decor::Disc {
                centre_m,
                radius_m,
                height_m,
                rgba,
            } => init(
                geom,
                ffi::mjGEOM_CYLINDER,
                [radius_m, radius_m, height_m / 2.0],
                centre_m,
                rgba,
            ),
            Decor::Sphere {
                centre_m,
                radius_m,
                rgba,
            } => init(geom, ffi::mjGEOM_SPHERE, [radius_m; 3], centre_m, rgba),
            Decor::Segment {
                from_m,
                to_m,
                radius_m,
                rgba,
            }
            | Decor::Arrow {
                from_m,
                to_m,
                radius_m,
                rgba,
            } => {
                let kind = if matches!(decor, Decor::Arrow { .. }) {
                    ffi::mjGEOM_ARROW
                } else {
                    ffi::mjGEOM_CAPSULE
                };
                init(geom, kind, [radius_m; 3], from_m, rgba);
                super::engine::connector(geom, kind, radius_m, from_m, to_m);
            }
        }
        geom.category = ffi::mjCAT_DECOR as c_int;
        scene.ngeom += 1;
    }
}

/// Initialises `geom` as a geom of `kind`, `size` and `rgba` at `pos`, unrotated.
fn init_geom(geom: &mut ffi::mjvGeom, kind: u32, size: [f64; 3], pos: [f64; 3], rgba: [f32; 4]) {
    let identity: [f64; 9] = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    // SAFETY: mjv_initGeom writes every field of the geom from the arrays given, which
    // have the lengths it reads (3, 3, 9, 4).
    unsafe {
        ffi::mjv_initGeom(
            geom,
            kind as c_int,
            size.as_ptr(),
            pos.as_ptr(),
            identity.as_ptr(),
            rgba.as_ptr(),
        );
    };
}

impl Drop for Renderer<'_> {
    fn drop(&mut self) {
        let mut err = [0 as c_char; ERR_LEN];
        // SAFETY: the GL context (`self.gl`) is still alive and current on this thread,
        // as the field is dropped only after this; context and scene are freed once.
        unsafe {
            ffi::gm_free_render_context(self.context.as_mut(), err.as_mut_ptr(), ERR_LEN as c_int);
            ffi::mjv_freeScene(self.scene.as_mut());
        }
    }
}
