//! Our thin safe layer over MuJoCo (Debian's 2.2 by default, or >= 3: [`engine`]), bound
//! with bindgen in `build.rs`.
//!
//! [`Model`] owns one compiled `mjModel` (shared read-only between threads), and
//! [`Simulation`] owns one `mjData` stepped through `&mut self` on one thread at a time.
//! MuJoCo's fatal errors come back as [`SimError`] through the C shim in `shim.c`; its
//! warnings are counted per simulation. After a fatal error during a step the `mjData` is
//! not fit to step (MuJoCo's stack mark was not restored): the simulation is poisoned and
//! refuses to step or compute until [`Simulation::reset`]. [`offscreen`] draws a simulation
//! with MuJoCo's own renderer in an OpenGL context from [`gl`]. This module knows nothing
//! about robots or gaits.

// The modules' documentation is for the people who maintain them, and links the private
// items it is about.
#![allow(rustdoc::private_intra_doc_links)]

pub mod engine;
mod ffi;
pub mod gl;
mod limits;
pub mod offscreen;

use std::ffi::{CStr, CString, c_char, c_int};
use std::path::Path;
use std::ptr::NonNull;
use std::sync::{Arc, Once};

/// Errors from MuJoCo, each carrying MuJoCo's own message.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SimError {
    #[error("MuJoCo could not load model {name}: {message}")]
    Load { name: String, message: String },
    #[error("MuJoCo error: {0}")]
    Runtime(String),
    /// A step or computation asked of a simulation that a MuJoCo error left unfit.
    #[error("the simulation is unusable after an earlier MuJoCo error ({0}); reset it first")]
    Poisoned(String),
    #[error(
        "MuJoCo library version {library} does not match the headers gaitmap was built with ({header}); rebuild gaitmap"
    )]
    VersionMismatch { header: i32, library: i32 },
    #[error("no {kind} named {name:?} in the model")]
    UnknownName { kind: &'static str, name: String },
}

const ERR_LEN: usize = 1024;

/// MuJoCo's version as the headers state it, e.g. 222 (4002000 for 4.2.0).
pub const HEADER_VERSION: i32 = ffi::mjVERSION_HEADER as i32;

static INIT: Once = Once::new();

/// Installs the error handlers once per process and checks the linked library against the
/// headers. Every constructor calls it; it costs nothing after the first call.
fn init() -> Result<(), SimError> {
    // SAFETY: gm_install_handlers only assigns MuJoCo's two global handler pointers; the
    // Once makes the write happen before any other MuJoCo call of this process.
    INIT.call_once(|| unsafe { ffi::gm_install_handlers() });
    let library = library_version();
    if library != HEADER_VERSION {
        return Err(SimError::VersionMismatch {
            header: HEADER_VERSION,
            library,
        });
    }
    Ok(())
}

/// The linked library's version number, e.g. 222.
pub fn library_version() -> i32 {
    // SAFETY: mj_version reads a compile-time constant of the library.
    unsafe { ffi::mj_version() }
}

/// The linked library's version string, e.g. "2.2.2".
pub fn version_string() -> String {
    // SAFETY: mj_versionString returns a pointer to a static NUL-terminated string.
    unsafe { CStr::from_ptr(ffi::mj_versionString()) }
        .to_string_lossy()
        .into_owned()
}

/// MuJoCo's message in `buf`, on one line: its lines (the XML parser's "Error: …",
/// "Element …, line …") joined by "; ".
fn message(buf: &[c_char]) -> String {
    let bytes: Vec<u8> = buf
        .iter()
        .take_while(|&&c| c != 0)
        .map(|&c| c as u8)
        .collect();
    one_line(&String::from_utf8_lossy(&bytes))
}

fn one_line(text: &str) -> String {
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// A compiled model. Read-only after loading, so it is shared between threads.
#[derive(Debug)]
pub struct Model {
    ptr: NonNull<ffi::mjModel>,
    name: String,
    compiler_warning: Option<String>,
}

// SAFETY: the mjModel is never written after mj_loadXML returns (all our accessors take
// &self and MuJoCo's simulation functions take `const mjModel*`), so moving it to or
// sharing it between threads is sound.
unsafe impl Send for Model {}
// SAFETY: as above: concurrent reads of an immutable C struct.
unsafe impl Sync for Model {}

impl Model {
    /// Compiles an MJCF document held in memory; `name` labels it in messages.
    pub fn from_xml(name: &str, xml: &str) -> Result<Model, SimError> {
        let file_name = if name.ends_with(".xml") {
            name.to_string()
        } else {
            format!("{name}.xml")
        };
        let load_error = |message: String| SimError::Load {
            name: name.to_string(),
            message,
        };
        let c_name = CString::new(file_name).map_err(|_| load_error("name contains NUL".into()))?;
        if xml.trim().is_empty() {
            return Err(load_error("the document is empty".into()));
        }
        if let Some(excess) = limits::excess(xml) {
            return Err(load_error(excess));
        }
        let len =
            c_int::try_from(xml.len()).map_err(|_| load_error("document too large".into()))?;
        Self::load(name, &c_name, Some(xml.as_bytes()), len)
    }

    /// Compiles an MJCF file (relative includes and assets resolve against its folder).
    pub fn from_file(path: &Path) -> Result<Model, SimError> {
        let name = path.display().to_string();
        let load_error = |message: String| SimError::Load {
            name: name.clone(),
            message,
        };
        let c_path = CString::new(path.as_os_str().as_encoded_bytes())
            .map_err(|_| load_error("path contains NUL".into()))?;
        // The same limits as a document in memory; a file that cannot be read here is
        // left to MuJoCo, which says so.
        if let Some(excess) = std::fs::read_to_string(path)
            .ok()
            .and_then(|xml| limits::excess(&xml))
        {
            return Err(load_error(excess));
        }
        Self::load(&name, &c_path, None, 0)
    }

    fn load(name: &str, c_name: &CStr, xml: Option<&[u8]>, len: c_int) -> Result<Model, SimError> {
        init()?;
        let mut err = [0 as c_char; ERR_LEN];
        let mut out: *mut ffi::mjModel = std::ptr::null_mut();
        let xml_ptr = xml.map_or(std::ptr::null(), |x| x.as_ptr() as *const c_char);
        // SAFETY: c_name is NUL-terminated; xml_ptr is either null or points at `len`
        // readable bytes that outlive the call (the shim copies them); err and out are
        // valid for writes of the sizes given.
        let rc = unsafe {
            ffi::gm_load_xml(
                c_name.as_ptr(),
                xml_ptr,
                len,
                &raw mut out,
                err.as_mut_ptr(),
                ERR_LEN as c_int,
            )
        };
        let text = message(&err);
        match NonNull::new(out) {
            Some(ptr) if rc == 0 => Ok(Model {
                ptr,
                name: name.to_string(),
                compiler_warning: (!text.is_empty()).then_some(text),
            }),
            _ => Err(SimError::Load {
                name: name.to_string(),
                message: if text.is_empty() {
                    "unknown error".into()
                } else {
                    text
                },
            }),
        }
    }

    fn raw(&self) -> &ffi::mjModel {
        // SAFETY: ptr came from a successful mj_loadXML and stays valid until Drop.
        unsafe { self.ptr.as_ref() }
    }

    /// The name the model was loaded under.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The compiler's warning, if MuJoCo gave one while loading.
    pub fn compiler_warning(&self) -> Option<&str> {
        self.compiler_warning.as_deref()
    }

    pub fn timestep_s(&self) -> f64 {
        self.raw().opt.timestep
    }
    pub fn gravity(&self) -> [f64; 3] {
        self.raw().opt.gravity
    }
    pub fn nq(&self) -> usize {
        self.raw().nq as usize
    }
    pub fn nv(&self) -> usize {
        self.raw().nv as usize
    }
    /// Number of actuators (= length of `ctrl`).
    pub fn nu(&self) -> usize {
        self.raw().nu as usize
    }
    /// Number of activation states (0 for gaitmap's position servos).
    pub fn na(&self) -> usize {
        self.raw().na as usize
    }
    /// Number of joints, including the free joint of a floating base.
    pub fn njnt(&self) -> usize {
        self.raw().njnt as usize
    }
    pub fn nbody(&self) -> usize {
        self.raw().nbody as usize
    }
    pub fn ngeom(&self) -> usize {
        self.raw().ngeom as usize
    }

    fn slice<T>(&self, ptr: *const T, len: usize) -> &[T] {
        if len == 0 {
            return &[];
        }
        // SAFETY: MuJoCo allocates every per-element model array with the length given by
        // the matching size field, and the model is immutable while borrowed.
        unsafe { std::slice::from_raw_parts(ptr, len) }
    }

    fn id(&self, kind: &'static str, obj: ffi::mjtObj, name: &str) -> Result<usize, SimError> {
        let unknown = || SimError::UnknownName {
            kind,
            name: name.to_string(),
        };
        let c = CString::new(name).map_err(|_| unknown())?;
        // SAFETY: the model is valid and c is NUL-terminated.
        let id = unsafe { ffi::mj_name2id(self.ptr.as_ptr(), obj as c_int, c.as_ptr()) };
        usize::try_from(id).map_err(|_| unknown())
    }

    fn name_of(&self, adr: c_int) -> String {
        let names = self.slice(self.raw().names, self.raw().nnames as usize);
        let start = adr as usize;
        let end = names[start..]
            .iter()
            .position(|&c| c == 0)
            .map_or(names.len(), |p| start + p);
        names[start..end].iter().map(|&c| c as u8 as char).collect()
    }

    pub fn body_id(&self, name: &str) -> Result<usize, SimError> {
        self.id("body", ffi::mjOBJ_BODY, name)
    }
    pub fn joint_id(&self, name: &str) -> Result<usize, SimError> {
        self.id("joint", ffi::mjOBJ_JOINT, name)
    }
    pub fn actuator_id(&self, name: &str) -> Result<usize, SimError> {
        self.id("actuator", ffi::mjOBJ_ACTUATOR, name)
    }

    pub fn joint_name(&self, id: usize) -> String {
        self.name_of(self.slice(self.raw().name_jntadr, self.njnt())[id])
    }
    pub fn actuator_name(&self, id: usize) -> String {
        self.name_of(self.slice(self.raw().name_actuatoradr, self.nu())[id])
    }
    pub fn body_name(&self, id: usize) -> String {
        self.name_of(self.slice(self.raw().name_bodyadr, self.nbody())[id])
    }

    /// Joint types as MuJoCo numbers them (0 free, 1 ball, 2 slide, 3 hinge).
    pub fn joint_type(&self, id: usize) -> i32 {
        self.slice(self.raw().jnt_type, self.njnt())[id]
    }
    /// Joint limits `[lo, hi]` (radians for hinges).
    pub fn joint_range(&self, id: usize) -> [f64; 2] {
        let r = self.slice(self.raw().jnt_range, 2 * self.njnt());
        [r[2 * id], r[2 * id + 1]]
    }
    /// A joint's axis in its body's frame (hinge and slide joints).
    pub fn joint_axis(&self, id: usize) -> [f64; 3] {
        let a = self.slice(self.raw().jnt_axis, 3 * self.njnt());
        [a[3 * id], a[3 * id + 1], a[3 * id + 2]]
    }
    /// A body's position in its parent's frame, as compiled.
    pub fn body_pos(&self, id: usize) -> [f64; 3] {
        let p = self.slice(self.raw().body_pos, 3 * self.nbody());
        [p[3 * id], p[3 * id + 1], p[3 * id + 2]]
    }
    /// Address of the joint's first coordinate in `qpos`.
    pub fn joint_qpos_adr(&self, id: usize) -> usize {
        self.slice(self.raw().jnt_qposadr, self.njnt())[id] as usize
    }
    /// Joint id driven by the actuator (every gaitmap actuator drives one joint).
    pub fn actuator_joint(&self, id: usize) -> usize {
        self.slice(self.raw().actuator_trnid, 2 * self.nu())[2 * id] as usize
    }
    pub fn actuator_ctrl_range(&self, id: usize) -> [f64; 2] {
        let r = self.slice(self.raw().actuator_ctrlrange, 2 * self.nu());
        [r[2 * id], r[2 * id + 1]]
    }
    pub fn actuator_force_range(&self, id: usize) -> [f64; 2] {
        let r = self.slice(self.raw().actuator_forcerange, 2 * self.nu());
        [r[2 * id], r[2 * id + 1]]
    }
    /// Proportional gain of a position actuator (first gain parameter).
    pub fn actuator_gain(&self, id: usize) -> f64 {
        let g = self.slice(
            self.raw().actuator_gainprm,
            ffi::mjNGAIN as usize * self.nu(),
        );
        g[ffi::mjNGAIN as usize * id]
    }
    /// The gain kp when the actuator is a position servo on one joint (MJCF
    /// `<position>`: no activation dynamics, fixed gain kp, affine bias −kp·q − kv·q̇),
    /// None for any other kind.
    pub fn actuator_position_gain(&self, id: usize) -> Option<f64> {
        let r = self.raw();
        let nu = self.nu();
        let trn = self.slice(r.actuator_trntype, nu)[id];
        let dyn_ = self.slice(r.actuator_dyntype, nu)[id];
        let gain = self.slice(r.actuator_gaintype, nu)[id];
        let bias = self.slice(r.actuator_biastype, nu)[id];
        let nbias = ffi::mjNBIAS as usize;
        let b = &self.slice(r.actuator_biasprm, nbias * nu)[nbias * id..nbias * (id + 1)];
        let kp = self.actuator_gain(id);
        let position = trn == ffi::mjTRN_JOINT as i32
            && dyn_ == ffi::mjDYN_NONE as i32
            && gain == ffi::mjGAIN_FIXED as i32
            && bias == ffi::mjBIAS_AFFINE as i32
            && b[0] == 0.0
            && kp > 0.0
            && b[1] == -kp;
        position.then_some(kp)
    }
    /// Whether the actuator's control is clamped to its `ctrlrange`.
    pub fn actuator_ctrl_limited(&self, id: usize) -> bool {
        engine::is_set(self.slice(self.raw().actuator_ctrllimited, self.nu())[id])
    }
    /// Whether the joint's motion is limited to its `range`.
    pub fn joint_limited(&self, id: usize) -> bool {
        engine::is_set(self.slice(self.raw().jnt_limited, self.njnt())[id])
    }
    /// The body a joint moves.
    pub fn joint_body(&self, id: usize) -> usize {
        self.slice(self.raw().jnt_bodyid, self.njnt())[id] as usize
    }
    /// A body's parent (0: the world).
    pub fn body_parent(&self, id: usize) -> usize {
        self.slice(self.raw().body_parentid, self.nbody())[id] as usize
    }
    pub fn body_mass_kg(&self, id: usize) -> f64 {
        self.slice(self.raw().body_mass, self.nbody())[id]
    }
    /// Total mass of all bodies (the world body has none).
    pub fn total_mass_kg(&self) -> f64 {
        self.slice(self.raw().body_mass, self.nbody()).iter().sum()
    }
    /// Sliding friction coefficient of every geom.
    pub fn geom_sliding_friction(&self) -> Vec<f64> {
        let f = self.slice(self.raw().geom_friction, 3 * self.ngeom());
        f.chunks(3).map(|c| c[0]).collect()
    }
    /// Initial generalized coordinates as compiled.
    pub fn qpos0(&self) -> &[f64] {
        self.slice(self.raw().qpos0, self.nq())
    }

    /// The first of the model's real-valued parameters (options, initial pose, bodies,
    /// joints, geoms, actuators) that is NaN or infinite, as (MuJoCo's field name, index);
    /// None when all are finite. MuJoCo 2.2's compiler takes `pos="0 0 nan"` or an
    /// infinite size without a word.
    pub fn first_non_finite(&self) -> Option<(&'static str, usize)> {
        let r = self.raw();
        let (nq, nv, nbody, njnt, ngeom, nu) = (
            self.nq(),
            self.nv(),
            self.nbody(),
            self.njnt(),
            self.ngeom(),
            self.nu(),
        );
        let options = [
            r.opt.timestep,
            r.opt.gravity[0],
            r.opt.gravity[1],
            r.opt.gravity[2],
            r.opt.density,
            r.opt.viscosity,
        ];
        let fields: [(&'static str, &[f64]); 21] = [
            ("opt (timestep, gravity, density, viscosity)", &options),
            ("qpos0", self.slice(r.qpos0, nq)),
            ("qpos_spring", self.slice(r.qpos_spring, nq)),
            ("body_pos", self.slice(r.body_pos, 3 * nbody)),
            ("body_quat", self.slice(r.body_quat, 4 * nbody)),
            ("body_ipos", self.slice(r.body_ipos, 3 * nbody)),
            ("body_mass", self.slice(r.body_mass, nbody)),
            ("body_inertia", self.slice(r.body_inertia, 3 * nbody)),
            ("jnt_pos", self.slice(r.jnt_pos, 3 * njnt)),
            ("jnt_axis", self.slice(r.jnt_axis, 3 * njnt)),
            ("jnt_range", self.slice(r.jnt_range, 2 * njnt)),
            ("dof_damping", self.slice(r.dof_damping, nv)),
            ("dof_armature", self.slice(r.dof_armature, nv)),
            ("geom_size", self.slice(r.geom_size, 3 * ngeom)),
            ("geom_pos", self.slice(r.geom_pos, 3 * ngeom)),
            ("geom_quat", self.slice(r.geom_quat, 4 * ngeom)),
            ("geom_friction", self.slice(r.geom_friction, 3 * ngeom)),
            (
                "actuator_gainprm",
                self.slice(r.actuator_gainprm, ffi::mjNGAIN as usize * nu),
            ),
            (
                "actuator_biasprm",
                self.slice(r.actuator_biasprm, ffi::mjNBIAS as usize * nu),
            ),
            (
                "actuator_ctrlrange",
                self.slice(r.actuator_ctrlrange, 2 * nu),
            ),
            (
                "actuator_forcerange",
                self.slice(r.actuator_forcerange, 2 * nu),
            ),
        ];
        fields.iter().find_map(|(name, values)| {
            values
                .iter()
                .position(|v| !v.is_finite())
                .map(|i| (*name, i))
        })
    }

    /// Whether geom `id` is a plane (MuJoCo's `mjGEOM_PLANE`).
    pub fn geom_is_plane(&self, id: usize) -> bool {
        self.slice(self.raw().geom_type, self.ngeom())[id] == ffi::mjGEOM_PLANE as i32
    }
    /// The body a geom belongs to (0: the world).
    pub fn geom_body(&self, id: usize) -> usize {
        self.slice(self.raw().geom_bodyid, self.ngeom())[id] as usize
    }
    /// A geom's position in its body's frame.
    pub fn geom_pos(&self, id: usize) -> [f64; 3] {
        let p = self.slice(self.raw().geom_pos, 3 * self.ngeom());
        [p[3 * id], p[3 * id + 1], p[3 * id + 2]]
    }
    /// A geom's orientation in its body's frame (w, x, y, z).
    pub fn geom_quat(&self, id: usize) -> [f64; 4] {
        let q = self.slice(self.raw().geom_quat, 4 * self.ngeom());
        [q[4 * id], q[4 * id + 1], q[4 * id + 2], q[4 * id + 3]]
    }
    /// Whether MuJoCo's collision filter lets geoms `a` and `b` touch (contype of one
    /// and conaffinity of the other share a bit).
    pub fn geoms_can_collide(&self, a: usize, b: usize) -> bool {
        let t = self.slice(self.raw().geom_contype, self.ngeom());
        let c = self.slice(self.raw().geom_conaffinity, self.ngeom());
        (t[a] & c[b]) != 0 || (t[b] & c[a]) != 0
    }
}

impl Drop for Model {
    fn drop(&mut self) {
        // SAFETY: ptr came from mj_loadXML and is freed exactly once, here. Every
        // Simulation holds an Arc<Model>, so no mjData outlives its model.
        unsafe { ffi::mj_deleteModel(self.ptr.as_ptr()) }
    }
}

/// Warnings MuJoCo counts per simulation (a subset of `mjtWarning`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Warning {
    /// Bad number in the accelerations: MuJoCo reset the state to `qpos0`.
    BadQacc,
    BadQpos,
    BadQvel,
    ContactFull,
    ConstraintFull,
    /// A control was not finite: MuJoCo set it to 0 (the joint holds still).
    BadCtrl,
}

impl Warning {
    fn index(self) -> usize {
        (match self {
            Warning::BadQacc => ffi::mjWARN_BADQACC,
            Warning::BadQpos => ffi::mjWARN_BADQPOS,
            Warning::BadQvel => ffi::mjWARN_BADQVEL,
            Warning::ContactFull => ffi::mjWARN_CONTACTFULL,
            Warning::ConstraintFull => ffi::mjWARN_CNSTRFULL,
            Warning::BadCtrl => ffi::mjWARN_BADCTRL,
        }) as usize
    }
}

/// Whether a simulation's `mjData` may be stepped.
#[derive(Debug, Clone, PartialEq)]
enum Health {
    Ready,
    /// A MuJoCo error (its message) left the data unfit until a reset.
    Poisoned(String),
}

/// A simulation's state as [`Simulation::state`] takes it (serialisable, for a run's
/// checkpoint).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct SimState {
    pub time: f64,
    /// [`Simulation::steps`].
    pub steps: u64,
    pub qpos: Vec<f64>,
    pub qvel: Vec<f64>,
    pub act: Vec<f64>,
    pub ctrl: Vec<f64>,
    pub qacc_warmstart: Vec<f64>,
    pub xpos: Vec<f64>,
    pub xquat: Vec<f64>,
}

/// One running simulation of a model: owns its `mjData`.
#[derive(Debug)]
pub struct Simulation {
    model: Arc<Model>,
    data: NonNull<ffi::mjData>,
    /// Steps completed since creation (MuJoCo's own `time` goes back to 0 on a reset).
    steps: u64,
    health: Health,
}

// SAFETY: an mjData is plain heap memory owned by this value alone; it may move to another
// thread. It is not Sync: every mutation goes through &mut self.
unsafe impl Send for Simulation {}

impl Simulation {
    /// A fresh simulation at the model's initial state, with `mj_forward` applied.
    pub fn new(model: Arc<Model>) -> Result<Simulation, SimError> {
        init()?;
        let mut err = [0 as c_char; ERR_LEN];
        let mut out: *mut ffi::mjData = std::ptr::null_mut();
        // SAFETY: the model is valid for the lifetime of the Arc; err/out are writable.
        let rc = unsafe {
            ffi::gm_make_data(
                model.ptr.as_ptr(),
                &raw mut out,
                err.as_mut_ptr(),
                ERR_LEN as c_int,
            )
        };
        let data = match NonNull::new(out) {
            Some(d) if rc == 0 => d,
            _ => return Err(SimError::Runtime(message(&err))),
        };
        let mut sim = Simulation {
            model,
            data,
            steps: 0,
            health: Health::Ready,
        };
        sim.forward()?;
        Ok(sim)
    }

    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// Runs a guarded shim call on this simulation's model and data; a MuJoCo error
    /// poisons the simulation.
    fn guarded(
        &mut self,
        f: impl FnOnce(*const ffi::mjModel, *mut ffi::mjData, *mut c_char) -> c_int,
    ) -> Result<(), SimError> {
        if let Health::Poisoned(cause) = &self.health {
            return Err(SimError::Poisoned(cause.clone()));
        }
        let mut err = [0 as c_char; ERR_LEN];
        let rc = f(
            self.model.ptr.as_ptr(),
            self.data.as_ptr(),
            err.as_mut_ptr(),
        );
        if rc == 0 {
            Ok(())
        } else {
            let text = message(&err);
            self.health = Health::Poisoned(text.clone());
            Err(SimError::Runtime(text))
        }
    }

    /// Advances the simulation by `n` time steps. Only completed steps are counted.
    pub fn step(&mut self, n: u32) -> Result<(), SimError> {
        let n_c = c_int::try_from(n).unwrap_or(c_int::MAX);
        let mut done: c_int = 0;
        let done_ptr: *mut c_int = &raw mut done;
        // SAFETY: model and data are valid and belong together (data was made from this
        // model); &mut self guarantees no other access to data during the call; done_ptr
        // points at a live local.
        let r = self
            .guarded(|m, d, e| unsafe { ffi::gm_step(m, d, n_c, done_ptr, e, ERR_LEN as c_int) });
        self.steps += u64::try_from(done).unwrap_or(0);
        r
    }

    /// Recomputes derived quantities (positions, contacts) without advancing time.
    pub fn forward(&mut self) -> Result<(), SimError> {
        // SAFETY: as in `step`.
        self.guarded(|m, d, e| unsafe { ffi::gm_forward(m, d, e, ERR_LEN as c_int) })
    }

    /// Whether a MuJoCo error left this simulation unfit to step until a reset.
    pub fn is_poisoned(&self) -> bool {
        matches!(self.health, Health::Poisoned(_))
    }

    /// Resets the state to the model's initial state (MuJoCo's `mj_resetData`, which
    /// also rewinds MuJoCo's stack), and so heals a poisoned simulation.
    pub fn reset(&mut self) -> Result<(), SimError> {
        self.health = Health::Ready;
        // SAFETY: as in `step`; mj_resetData rewrites every field it relies on, so it is
        // sound on data a MuJoCo error interrupted.
        self.guarded(|m, d, e| unsafe { ffi::gm_reset(m, d, e, ERR_LEN as c_int) })?;
        self.forward()
    }

    fn data(&self) -> &ffi::mjData {
        // SAFETY: data is valid until Drop and only mutated through &mut self.
        unsafe { self.data.as_ref() }
    }

    fn slice<T>(&self, ptr: *const T, len: usize) -> &[T] {
        if len == 0 {
            return &[];
        }
        // SAFETY: MuJoCo allocates each mjData array with the model's matching size, and
        // the borrow of self keeps data alive and unmodified.
        unsafe { std::slice::from_raw_parts(ptr, len) }
    }

    fn slice_mut<T>(&mut self, ptr: *mut T, len: usize) -> &mut [T] {
        if len == 0 {
            return &mut [];
        }
        // SAFETY: as in `slice`, and &mut self makes the borrow exclusive.
        unsafe { std::slice::from_raw_parts_mut(ptr, len) }
    }

    /// What the next steps depend on, to continue this simulation elsewhere exactly as it
    /// would have gone on here ([`Simulation::set_state`]).
    pub fn state(&self) -> SimState {
        let (m, d) = (&*self.model, self.data());
        SimState {
            time: d.time,
            steps: self.steps,
            qpos: self.slice(d.qpos, m.nq()).to_vec(),
            qvel: self.slice(d.qvel, m.nv()).to_vec(),
            act: self.slice(d.act, m.na()).to_vec(),
            ctrl: self.slice(d.ctrl, m.nu()).to_vec(),
            qacc_warmstart: self.slice(d.qacc_warmstart, m.nv()).to_vec(),
            xpos: self.slice(d.xpos, 3 * m.nbody()).to_vec(),
            xquat: self.slice(d.xquat, 4 * m.nbody()).to_vec(),
        }
    }

    /// Puts this simulation (of the same model) into `state`: the time, positions,
    /// velocities, activations and controls, then `mj_forward` for the derived quantities,
    /// then the constraint solver's warm start and the bodies' poses as they were (a step
    /// leaves the poses of its start, which the caller may read before the next step).
    pub fn set_state(&mut self, state: &SimState) -> Result<(), SimError> {
        let m = Arc::clone(&self.model);
        let fits = [
            (state.qpos.len(), m.nq()),
            (state.qvel.len(), m.nv()),
            (state.act.len(), m.na()),
            (state.ctrl.len(), m.nu()),
            (state.qacc_warmstart.len(), m.nv()),
            (state.xpos.len(), 3 * m.nbody()),
            (state.xquat.len(), 4 * m.nbody()),
        ];
        if fits.iter().any(|(got, want)| got != want) {
            return Err(SimError::Runtime(format!(
                "a simulation state of other sizes than model {}'s",
                m.name()
            )));
        }
        self.health = Health::Ready;
        // SAFETY: `data` is valid and exclusively borrowed through &mut self.
        unsafe { self.data.as_mut() }.time = state.time;
        let copy = |sim: &mut Simulation, ptr: *mut f64, from: &[f64]| {
            sim.slice_mut(ptr, from.len()).copy_from_slice(from);
        };
        let d = *self.data();
        copy(self, d.qpos, &state.qpos);
        copy(self, d.qvel, &state.qvel);
        copy(self, d.act, &state.act);
        copy(self, d.ctrl, &state.ctrl);
        self.forward()?;
        copy(self, d.qacc_warmstart, &state.qacc_warmstart);
        copy(self, d.xpos, &state.xpos);
        copy(self, d.xquat, &state.xquat);
        self.steps = state.steps;
        Ok(())
    }

    /// MuJoCo's simulation time (goes back to 0 when MuJoCo resets an unstable state).
    pub fn time_s(&self) -> f64 {
        self.data().time
    }
    /// Steps taken through [`Simulation::step`] since this simulation was created.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    pub fn qpos(&self) -> &[f64] {
        self.slice(self.data().qpos, self.model.nq())
    }
    pub fn qpos_mut(&mut self) -> &mut [f64] {
        let (p, n) = (self.data().qpos, self.model.nq());
        self.slice_mut(p, n)
    }
    pub fn qvel(&self) -> &[f64] {
        self.slice(self.data().qvel, self.model.nv())
    }
    pub fn qvel_mut(&mut self) -> &mut [f64] {
        let (p, n) = (self.data().qvel, self.model.nv());
        self.slice_mut(p, n)
    }
    pub fn ctrl(&self) -> &[f64] {
        self.slice(self.data().ctrl, self.model.nu())
    }
    /// Actuator inputs; for gaitmap's position servos these are the joint set points.
    pub fn ctrl_mut(&mut self) -> &mut [f64] {
        let (p, n) = (self.data().ctrl, self.model.nu());
        self.slice_mut(p, n)
    }
    /// Actuator forces (torques, N·m) of the last step.
    pub fn actuator_force(&self) -> &[f64] {
        self.slice(self.data().actuator_force, self.model.nu())
    }
    /// World position of a body's frame (after the last step or forward).
    pub fn body_position(&self, body: usize) -> [f64; 3] {
        let x = self.slice(self.data().xpos, 3 * self.model.nbody());
        [x[3 * body], x[3 * body + 1], x[3 * body + 2]]
    }
    /// World orientation of a body's frame as a unit quaternion (w, x, y, z).
    pub fn body_quaternion(&self, body: usize) -> [f64; 4] {
        let q = self.slice(self.data().xquat, 4 * self.model.nbody());
        [
            q[4 * body],
            q[4 * body + 1],
            q[4 * body + 2],
            q[4 * body + 3],
        ]
    }
    /// Number of active contacts.
    pub fn contact_count(&self) -> usize {
        self.data().ncon as usize
    }

    /// How often MuJoCo raised `w` since the last [`Simulation::clear_warnings`] (MuJoCo's
    /// own reset after BADQACC clears the counters and then counts that warning once).
    pub fn warning_count(&self, w: Warning) -> u32 {
        self.data().warning[w.index()].number.max(0) as u32
    }

    /// Whether MuJoCo raised, since the last [`Simulation::clear_warnings`], a warning
    /// that makes the physics untrustworthy (docs/experiment.md, "Evaluation"): a bad
    /// acceleration, position or velocity (MuJoCo then reset the state) or a full contact
    /// or constraint buffer (MuJoCo then dropped contacts or constraints).
    pub fn unstable(&self) -> bool {
        let w = &self.data().warning;
        [
            Warning::BadQacc,
            Warning::BadQpos,
            Warning::BadQvel,
            Warning::ContactFull,
            Warning::ConstraintFull,
            Warning::BadCtrl,
        ]
        .iter()
        .any(|k| w[k.index()].number > 0)
    }

    /// Whether positions and velocities are all finite.
    pub fn state_is_finite(&self) -> bool {
        self.qpos().iter().chain(self.qvel()).all(|v| v.is_finite())
    }

    pub fn clear_warnings(&mut self) {
        // SAFETY: exclusive access through &mut self; warning is a plain array in mjData.
        let d = unsafe { self.data.as_mut() };
        for w in &mut d.warning {
            w.number = 0;
            w.lastinfo = 0;
        }
    }
}

impl Drop for Simulation {
    fn drop(&mut self) {
        // SAFETY: data came from mj_makeData and is freed exactly once, here; the Arc keeps
        // its model alive until after this.
        unsafe { ffi::mj_deleteData(self.data.as_ptr()) }
    }
}
