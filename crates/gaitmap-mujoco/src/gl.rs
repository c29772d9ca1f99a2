//! An OpenGL context for MuJoCo's renderer, made without a window, a display or a GPU.
//!
//! Two platforms, tried in this order by [`GlPlatform::open`] (or forced with the
//! `GAITMAP_GL` environment variable: `egl`, `glx`, `auto`):
//!
//! 1. **EGL** (`libEGL.so.1`, Debian `libegl1` + `libegl-mesa0`): Mesa's surfaceless
//!    platform, which renders with its software rasteriser (llvmpipe) when there is no GPU;
//! 2. **GLX** (`libGL.so.1` + `libX11.so.6`) on the X server named by `DISPLAY`, or on an
//!    `Xvfb` we start ourselves (Debian `xvfb`) and stop when the platform is dropped.
//!
//! The libraries are opened with `dlopen` when rendering starts, never linked, so every
//! other command works on a machine without any GL stack. MuJoCo's own loader (glad, in
//! `mjr_makeContext`) finds the GL functions through the platform library we loaded.
//!
//! Thread rules are in the types: a [`GlPlatform`] (the library, the display, the X
//! server) is shared between threads, while a [`GlContext`] is current on the thread that
//! made it and can neither move to nor be used from another one (`!Send`, `!Sync`).
//! This module knows nothing about MuJoCo; [`super::offscreen`] draws into the context.

use std::ffi::{CStr, c_char, c_int, c_uint, c_ulong, c_void};
use std::marker::PhantomData;
use std::process::{Child, Command, Stdio};
use std::ptr;
use std::sync::OnceLock;

/// The Debian packages that provide what this module loads.
pub const GL_PACKAGES: &str = "libegl1 libegl-mesa0 libgl1-mesa-dri, or xvfb libgl1 libglx-mesa0";

/// Why no GL context could be had. Each message is one line and names what to install.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum GlError {
    #[error(
        "no OpenGL for rendering ({egl}; {glx}): install the Debian packages {GL_PACKAGES} (`bash scripts/setup.sh` installs them)"
    )]
    Unavailable { egl: String, glx: String },
    #[error("GAITMAP_GL={0:?} is not one of egl, glx, auto")]
    BadChoice(String),
    #[error("{api} failed: {message}")]
    Call { api: &'static str, message: String },
}

/// Which platform to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum GlChoice {
    Auto,
    Egl,
    Glx,
}

impl GlChoice {
    /// From `GAITMAP_GL` (unset: auto).
    pub(crate) fn from_env() -> Result<GlChoice, GlError> {
        match std::env::var("GAITMAP_GL") {
            Err(_) => Ok(GlChoice::Auto),
            Ok(v) => match v.as_str() {
                "" | "auto" => Ok(GlChoice::Auto),
                "egl" => Ok(GlChoice::Egl),
                "glx" => Ok(GlChoice::Glx),
                _ => Err(GlError::BadChoice(v)),
            },
        }
    }
}

// ---------------------------------------------------------------- EGL

type EglDisplay = *mut c_void;
type EglConfig = *mut c_void;
type EglContextHandle = *mut c_void;
type EglSurface = *mut c_void;
type EglInt = i32;

const EGL_SUCCESS: EglInt = 0x3000;
const EGL_ALPHA_SIZE: EglInt = 0x3021;
const EGL_BLUE_SIZE: EglInt = 0x3022;
const EGL_GREEN_SIZE: EglInt = 0x3023;
const EGL_RED_SIZE: EglInt = 0x3024;
const EGL_DEPTH_SIZE: EglInt = 0x3025;
const EGL_STENCIL_SIZE: EglInt = 0x3026;
const EGL_SURFACE_TYPE: EglInt = 0x3033;
const EGL_NONE: EglInt = 0x3038;
const EGL_RENDERABLE_TYPE: EglInt = 0x3040;
const EGL_VENDOR: EglInt = 0x3053;
const EGL_EXTENSIONS: EglInt = 0x3055;
const EGL_HEIGHT: EglInt = 0x3056;
const EGL_WIDTH: EglInt = 0x3057;
const EGL_OPENGL_API: c_uint = 0x30A2;
const EGL_PBUFFER_BIT: EglInt = 0x0001;
const EGL_OPENGL_BIT: EglInt = 0x0008;
const EGL_CONTEXT_MAJOR_VERSION: EglInt = 0x3098;
const EGL_CONTEXT_MINOR_VERSION: EglInt = 0x30FB;
const EGL_CONTEXT_OPENGL_PROFILE_MASK: EglInt = 0x30FD;
const EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT: EglInt = 0x0002;
const EGL_PLATFORM_SURFACELESS_MESA: c_uint = 0x31DD;

/// The EGL entry points we call, resolved once from `libEGL.so.1`.
struct EglApi {
    get_error: unsafe extern "C" fn() -> EglInt,
    get_display: unsafe extern "C" fn(*mut c_void) -> EglDisplay,
    initialize: unsafe extern "C" fn(EglDisplay, *mut EglInt, *mut EglInt) -> c_uint,
    terminate: unsafe extern "C" fn(EglDisplay) -> c_uint,
    query_string: unsafe extern "C" fn(EglDisplay, EglInt) -> *const c_char,
    get_proc_address: unsafe extern "C" fn(*const c_char) -> *mut c_void,
    choose_config: unsafe extern "C" fn(
        EglDisplay,
        *const EglInt,
        *mut EglConfig,
        EglInt,
        *mut EglInt,
    ) -> c_uint,
    bind_api: unsafe extern "C" fn(c_uint) -> c_uint,
    create_context: unsafe extern "C" fn(
        EglDisplay,
        EglConfig,
        EglContextHandle,
        *const EglInt,
    ) -> EglContextHandle,
    destroy_context: unsafe extern "C" fn(EglDisplay, EglContextHandle) -> c_uint,
    create_pbuffer_surface:
        unsafe extern "C" fn(EglDisplay, EglConfig, *const EglInt) -> EglSurface,
    destroy_surface: unsafe extern "C" fn(EglDisplay, EglSurface) -> c_uint,
    make_current:
        unsafe extern "C" fn(EglDisplay, EglSurface, EglSurface, EglContextHandle) -> c_uint,
    release_thread: unsafe extern "C" fn() -> c_uint,
}

/// Resolves `name` in `lib` as a function pointer of type `T`.
///
/// # Safety
/// `T` must be the C signature of the symbol.
unsafe fn symbol<T: Copy>(lib: &libloading::Library, name: &str) -> Result<T, String> {
    // SAFETY: the caller guarantees that T is the symbol's type.
    unsafe { lib.get::<T>(name.as_bytes()) }
        .map(|s| *s)
        .map_err(|e| format!("{name}: {e}"))
}

impl EglApi {
    fn load(lib: &libloading::Library) -> Result<EglApi, String> {
        // SAFETY: each type below is the signature of the EGL 1.5 function of that name.
        unsafe {
            Ok(EglApi {
                get_error: symbol(lib, "eglGetError")?,
                get_display: symbol(lib, "eglGetDisplay")?,
                initialize: symbol(lib, "eglInitialize")?,
                terminate: symbol(lib, "eglTerminate")?,
                query_string: symbol(lib, "eglQueryString")?,
                get_proc_address: symbol(lib, "eglGetProcAddress")?,
                choose_config: symbol(lib, "eglChooseConfig")?,
                bind_api: symbol(lib, "eglBindAPI")?,
                create_context: symbol(lib, "eglCreateContext")?,
                destroy_context: symbol(lib, "eglDestroyContext")?,
                create_pbuffer_surface: symbol(lib, "eglCreatePbufferSurface")?,
                destroy_surface: symbol(lib, "eglDestroySurface")?,
                make_current: symbol(lib, "eglMakeCurrent")?,
                release_thread: symbol(lib, "eglReleaseThread")?,
            })
        }
    }

    fn error(&self, what: &str) -> String {
        // SAFETY: eglGetError only reads this thread's last EGL error.
        let code = unsafe { (self.get_error)() };
        format!("{what} (EGL error 0x{code:04x})")
    }
}

/// An initialised EGL display (shared by every context of the process).
struct Egl {
    api: EglApi,
    display: EglDisplay,
    config: EglConfig,
    vendor: String,
    /// Kept last: the function pointers above point into it.
    _lib: libloading::Library,
}

fn egl_string(api: &EglApi, display: EglDisplay, name: EglInt) -> String {
    // SAFETY: eglQueryString returns NULL or a static NUL-terminated string owned by EGL.
    let p = unsafe { (api.query_string)(display, name) };
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: non-null, NUL-terminated, alive as long as the display.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

impl Egl {
    fn open() -> Result<Egl, String> {
        // SAFETY: loading the system's EGL dispatch library runs its initialisers, which
        // have no preconditions.
        let lib = unsafe { libloading::Library::new("libEGL.so.1") }
            .map_err(|e| format!("EGL: cannot load libEGL.so.1 ({e})"))?;
        let api = EglApi::load(&lib).map_err(|e| format!("EGL: {e}"))?;
        let display = egl_display(&api);
        if display.is_null() {
            return Err(api.error("EGL: no display"));
        }
        let (mut major, mut minor) = (0, 0);
        // SAFETY: display came from EGL; major/minor are writable.
        if unsafe { (api.initialize)(display, &raw mut major, &raw mut minor) } == 0 {
            return Err(api.error("EGL: eglInitialize failed"));
        }
        let fail = |api: &EglApi, what: &str| {
            let message = api.error(what);
            // SAFETY: the display was initialised above and nothing else uses it yet.
            unsafe { (api.terminate)(display) };
            message
        };
        // SAFETY: binding the desktop OpenGL API for this thread's later context calls.
        if unsafe { (api.bind_api)(EGL_OPENGL_API) } == 0 {
            return Err(fail(&api, "EGL: no desktop OpenGL (eglBindAPI)"));
        }
        let attributes = [
            EGL_SURFACE_TYPE,
            EGL_PBUFFER_BIT,
            EGL_RENDERABLE_TYPE,
            EGL_OPENGL_BIT,
            EGL_RED_SIZE,
            8,
            EGL_GREEN_SIZE,
            8,
            EGL_BLUE_SIZE,
            8,
            EGL_ALPHA_SIZE,
            8,
            EGL_DEPTH_SIZE,
            24,
            EGL_STENCIL_SIZE,
            8,
            EGL_NONE,
        ];
        let mut config: EglConfig = ptr::null_mut();
        let mut n: EglInt = 0;
        // SAFETY: the attribute list ends with EGL_NONE; config has room for one config.
        let ok = unsafe {
            (api.choose_config)(display, attributes.as_ptr(), &raw mut config, 1, &raw mut n)
        };
        if ok == 0 || n < 1 {
            return Err(fail(
                &api,
                "EGL: no RGBA8 pbuffer config with depth and stencil",
            ));
        }
        let vendor = egl_string(&api, display, EGL_VENDOR);
        Ok(Egl {
            api,
            display,
            config,
            vendor: format!("EGL {major}.{minor} ({vendor})"),
            _lib: lib,
        })
    }
}

/// Mesa's surfaceless display when the client offers it (no display server needed), else
/// the default display; NULL when neither opens.
fn egl_display(api: &EglApi) -> EglDisplay {
    let client = egl_string(api, ptr::null_mut(), EGL_EXTENSIONS);
    let mut display: EglDisplay = ptr::null_mut();
    if client.contains("EGL_MESA_platform_surfaceless") {
        // SAFETY: the name is NUL-terminated; the result is NULL or the function.
        let f = unsafe { (api.get_proc_address)(c"eglGetPlatformDisplayEXT".as_ptr()) };
        if !f.is_null() {
            // SAFETY: eglGetPlatformDisplayEXT has this signature (EGL_EXT_platform_base).
            let get_platform_display: unsafe extern "C" fn(
                c_uint,
                *mut c_void,
                *const EglInt,
            ) -> EglDisplay = unsafe { std::mem::transmute(f) };
            // SAFETY: surfaceless takes EGL_DEFAULT_DISPLAY and no attributes.
            display = unsafe {
                get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, ptr::null_mut(), ptr::null())
            };
        }
    }
    if display.is_null() {
        // SAFETY: EGL_DEFAULT_DISPLAY is the null native display.
        display = unsafe { (api.get_display)(ptr::null_mut()) };
    }
    display
}

// SAFETY: an EGL display and config are process-wide handles that EGL allows on any
// thread; the function table holds plain pointers into a library that is never unloaded.
unsafe impl Send for Egl {}
// SAFETY: as above; nothing in it is mutated after `open`.
unsafe impl Sync for Egl {}

/// The process's EGL display, initialised once and never terminated: EGL hands every
/// caller the same display, so terminating it for one platform value would pull it from
/// under the contexts of another (two reports rendering at once, as tests do).
static EGL: OnceLock<Result<Egl, String>> = OnceLock::new();

fn egl() -> Result<&'static Egl, String> {
    EGL.get_or_init(Egl::open).as_ref().map_err(Clone::clone)
}

// ---------------------------------------------------------------- GLX

type XDisplay = c_void;
type GlxFbConfig = *mut c_void;
type GlxContextHandle = *mut c_void;
type GlxPbuffer = c_ulong;

const GLX_RGBA_TYPE: c_int = 0x8014;
const GLX_DRAWABLE_TYPE: c_int = 0x8010;
const GLX_RENDER_TYPE: c_int = 0x8011;
const GLX_PBUFFER_BIT: c_int = 0x0004;
const GLX_RGBA_BIT: c_int = 0x0001;
const GLX_RED_SIZE: c_int = 8;
const GLX_GREEN_SIZE: c_int = 9;
const GLX_BLUE_SIZE: c_int = 10;
const GLX_ALPHA_SIZE: c_int = 11;
const GLX_DEPTH_SIZE: c_int = 12;
const GLX_STENCIL_SIZE: c_int = 13;
const GLX_PBUFFER_WIDTH: c_int = 0x8041;
const GLX_PBUFFER_HEIGHT: c_int = 0x8040;

struct GlxApi {
    open_display: unsafe extern "C" fn(*const c_char) -> *mut XDisplay,
    close_display: unsafe extern "C" fn(*mut XDisplay) -> c_int,
    free: unsafe extern "C" fn(*mut c_void) -> c_int,
    default_screen: unsafe extern "C" fn(*mut XDisplay) -> c_int,
    choose_fb_config:
        unsafe extern "C" fn(*mut XDisplay, c_int, *const c_int, *mut c_int) -> *mut GlxFbConfig,
    create_new_context: unsafe extern "C" fn(
        *mut XDisplay,
        GlxFbConfig,
        c_int,
        GlxContextHandle,
        c_int,
    ) -> GlxContextHandle,
    destroy_context: unsafe extern "C" fn(*mut XDisplay, GlxContextHandle),
    create_pbuffer: unsafe extern "C" fn(*mut XDisplay, GlxFbConfig, *const c_int) -> GlxPbuffer,
    destroy_pbuffer: unsafe extern "C" fn(*mut XDisplay, GlxPbuffer),
    make_context_current:
        unsafe extern "C" fn(*mut XDisplay, GlxPbuffer, GlxPbuffer, GlxContextHandle) -> c_int,
}

/// GLX on an X server: its libraries, the display name, and the Xvfb we started (if any).
struct Glx {
    api: GlxApi,
    display_name: std::ffi::CString,
    xvfb: Option<Child>,
    vendor: String,
    _x11: libloading::Library,
    _gl: libloading::Library,
}

impl Glx {
    fn open() -> Result<Glx, String> {
        // SAFETY: loading system libraries; their initialisers have no preconditions.
        let x11 = unsafe { libloading::Library::new("libX11.so.6") }
            .map_err(|e| format!("GLX: cannot load libX11.so.6 ({e})"))?;
        // SAFETY: as above.
        let gl = unsafe { libloading::Library::new("libGL.so.1") }
            .map_err(|e| format!("GLX: cannot load libGL.so.1 ({e})"))?;
        // SAFETY: each type is the Xlib / GLX 1.3 signature of the symbol of that name.
        let api = (|| unsafe {
            Ok::<_, String>(GlxApi {
                open_display: symbol(&x11, "XOpenDisplay")?,
                close_display: symbol(&x11, "XCloseDisplay")?,
                free: symbol(&x11, "XFree")?,
                default_screen: symbol(&x11, "XDefaultScreen")?,
                choose_fb_config: symbol(&gl, "glXChooseFBConfig")?,
                create_new_context: symbol(&gl, "glXCreateNewContext")?,
                destroy_context: symbol(&gl, "glXDestroyContext")?,
                create_pbuffer: symbol(&gl, "glXCreatePbuffer")?,
                destroy_pbuffer: symbol(&gl, "glXDestroyPbuffer")?,
                make_context_current: symbol(&gl, "glXMakeContextCurrent")?,
            })
        })()
        .map_err(|e| format!("GLX: {e}"))?;
        let (display_name, xvfb) = match std::env::var("DISPLAY") {
            Ok(d) if !d.is_empty() => (d, None),
            _ => {
                let (name, child) = start_xvfb()?;
                (name, Some(child))
            }
        };
        let mut glx = Glx {
            api,
            display_name: std::ffi::CString::new(display_name.clone())
                .map_err(|_| "GLX: DISPLAY contains NUL".to_string())?,
            xvfb,
            vendor: format!("GLX on X display {display_name}"),
            _x11: x11,
            _gl: gl,
        };
        // Check now that a context can be made, so that `auto` falls through cleanly.
        let probe = GlxThreadContext::new(&glx)?;
        probe.release(&glx);
        if glx.xvfb.is_some() {
            glx.vendor.push_str(" (Xvfb started by gaitmap)");
        }
        Ok(glx)
    }
}

impl Drop for Glx {
    fn drop(&mut self) {
        if let Some(child) = &mut self.xvfb {
            // SIGTERM, not kill()'s SIGKILL: the server then removes its socket and lock
            // file, which a killed one leaves behind for the next to trip over.
            // SAFETY: kill(2) on our own child's pid, which wait() below has not reaped yet.
            let pid = child.id() as libc::pid_t;
            if unsafe { libc::kill(pid, libc::SIGTERM) } != 0 {
                let _ = child.kill();
            }
            let _ = child.wait();
        }
    }
}

/// Starts `Xvfb -displayfd` and reads the display number it chose.
fn start_xvfb() -> Result<(String, Child), String> {
    use std::io::Read;
    use std::os::unix::process::CommandExt;
    let mut command = Command::new("Xvfb");
    command
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1280x1024x24",
            "-nolisten",
            "tcp",
            // An X server resets when its last client leaves; a connection made during the
            // reset fails. The probe context below closes before the render's opens.
            "-noreset",
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    // SAFETY: prctl is async-signal-safe; it only asks the kernel to stop the server when
    // the thread that started it ends, so a killed gaitmap leaves no Xvfb behind.
    unsafe {
        command.pre_exec(|| {
            libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM);
            Ok(())
        });
    }
    let mut child = command
        .spawn()
        .map_err(|e| format!("GLX: no DISPLAY and cannot start Xvfb ({e})"))?;
    let mut out = child.stdout.take().expect("stdout is piped");
    let mut number = Vec::new();
    let mut byte = [0u8; 1];
    // Xvfb writes the display number and a newline once it accepts connections.
    while out.read(&mut byte).map_err(|e| e.to_string())? == 1 && byte[0] != b'\n' {
        number.push(byte[0]);
    }
    let number = String::from_utf8_lossy(&number).trim().to_string();
    if number.is_empty() || !number.bytes().all(|b| b.is_ascii_digit()) {
        let _ = child.kill();
        let _ = child.wait();
        return Err("GLX: Xvfb did not start".into());
    }
    // Keep the pipe open for the server's life: with its read end closed, a later write
    // of the server's to stdout would end it with SIGPIPE.
    child.stdout = Some(out);
    Ok((format!(":{number}"), child))
}

/// One thread's GLX connection, pbuffer and context.
struct GlxThreadContext {
    display: *mut XDisplay,
    pbuffer: GlxPbuffer,
    context: GlxContextHandle,
}

impl GlxThreadContext {
    fn new(glx: &Glx) -> Result<GlxThreadContext, String> {
        let api = &glx.api;
        // SAFETY: the name is NUL-terminated; a connection per thread needs no XInitThreads.
        let display = unsafe { (api.open_display)(glx.display_name.as_ptr()) };
        if display.is_null() {
            return Err(format!(
                "GLX: cannot open X display {}",
                glx.display_name.to_string_lossy()
            ));
        }
        let close = |why: String| {
            // SAFETY: display was opened above and nothing else refers to it.
            unsafe { (api.close_display)(display) };
            why
        };
        let attributes = [
            GLX_DRAWABLE_TYPE,
            GLX_PBUFFER_BIT,
            GLX_RENDER_TYPE,
            GLX_RGBA_BIT,
            GLX_RED_SIZE,
            8,
            GLX_GREEN_SIZE,
            8,
            GLX_BLUE_SIZE,
            8,
            GLX_ALPHA_SIZE,
            8,
            GLX_DEPTH_SIZE,
            24,
            GLX_STENCIL_SIZE,
            8,
            0,
        ];
        let mut n: c_int = 0;
        // SAFETY: display is open; the attribute list ends with None (0).
        let configs = unsafe {
            (api.choose_fb_config)(
                display,
                (api.default_screen)(display),
                attributes.as_ptr(),
                &raw mut n,
            )
        };
        if configs.is_null() || n < 1 {
            return Err(close("GLX: no RGBA8 pbuffer config".into()));
        }
        // SAFETY: configs holds n ≥ 1 entries; XFree releases the array, not the configs.
        let config = unsafe { *configs };
        // SAFETY: as above.
        unsafe { (api.free)(configs.cast()) };
        let pbuffer_attributes = [GLX_PBUFFER_WIDTH, 1, GLX_PBUFFER_HEIGHT, 1, 0];
        // SAFETY: config came from this display; the list ends with None.
        let pbuffer = unsafe { (api.create_pbuffer)(display, config, pbuffer_attributes.as_ptr()) };
        // SAFETY: a direct, unshared RGBA context for this config (legacy profile).
        let context =
            unsafe { (api.create_new_context)(display, config, GLX_RGBA_TYPE, ptr::null_mut(), 1) };
        if pbuffer == 0 || context.is_null() {
            return Err(close("GLX: cannot create a pbuffer context".into()));
        }
        // SAFETY: pbuffer and context belong to this display and this thread.
        if unsafe { (api.make_context_current)(display, pbuffer, pbuffer, context) } == 0 {
            // SAFETY: both were created above and are not current anywhere.
            unsafe {
                (api.destroy_context)(display, context);
                (api.destroy_pbuffer)(display, pbuffer);
            }
            return Err(close("GLX: glXMakeContextCurrent failed".into()));
        }
        Ok(GlxThreadContext {
            display,
            pbuffer,
            context,
        })
    }

    fn release(self, glx: &Glx) {
        let api = &glx.api;
        // SAFETY: the context is current on this thread (made so in `new`); after
        // releasing it, it and its pbuffer are destroyed and the connection closed.
        unsafe {
            (api.make_context_current)(self.display, 0, 0, ptr::null_mut());
            (api.destroy_context)(self.display, self.context);
            (api.destroy_pbuffer)(self.display, self.pbuffer);
            (api.close_display)(self.display);
        }
    }
}

// ---------------------------------------------------------------- platform and context

enum Backend {
    Egl(&'static Egl),
    Glx(Glx),
}

/// The process's GL platform: a loaded library and a display, shared between threads.
pub struct GlPlatform {
    backend: Backend,
}

// SAFETY: the EGL side is the process-wide display (Send + Sync above); the GLX side holds
// only the libraries, the display name and the Xvfb child, and every thread opens its own
// X connection. The function tables are plain pointers.
unsafe impl Send for GlPlatform {}
// SAFETY: as above; nothing in the platform is mutated after `open`.
unsafe impl Sync for GlPlatform {}

impl std::fmt::Debug for GlPlatform {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GlPlatform")
            .field("description", &self.description())
            .finish()
    }
}

impl GlPlatform {
    /// Opens the platform `GAITMAP_GL` asks for (EGL, then GLX/Xvfb by default).
    pub fn open() -> Result<GlPlatform, GlError> {
        Self::open_with(GlChoice::from_env()?)
    }

    pub(crate) fn open_with(choice: GlChoice) -> Result<GlPlatform, GlError> {
        let skipped = |what: &str| format!("{what}: not tried (GAITMAP_GL)");
        let egl = match choice {
            GlChoice::Glx => Err(skipped("EGL")),
            _ => egl(),
        };
        let egl = match egl {
            Ok(e) => {
                return Ok(GlPlatform {
                    backend: Backend::Egl(e),
                });
            }
            Err(why) => why,
        };
        let glx = match choice {
            GlChoice::Egl => Err(skipped("GLX")),
            _ => Glx::open(),
        };
        match glx {
            Ok(g) => Ok(GlPlatform {
                backend: Backend::Glx(g),
            }),
            Err(glx) => Err(GlError::Unavailable { egl, glx }),
        }
    }

    /// e.g. "EGL 1.5 (Mesa Project)".
    pub fn description(&self) -> String {
        match &self.backend {
            Backend::Egl(e) => e.vendor.clone(),
            Backend::Glx(g) => g.vendor.clone(),
        }
    }
}

enum ContextHandle {
    Egl {
        context: EglContextHandle,
        surface: EglSurface,
    },
    Glx(Option<GlxThreadContext>),
}

/// An OpenGL context (compatibility profile: MuJoCo 2.2 draws with fixed-function GL),
/// current on the thread that made it for as long as it lives.
pub(crate) struct GlContext<'p> {
    platform: &'p GlPlatform,
    handle: ContextHandle,
    /// `!Send + !Sync`: a GL context is bound to its thread.
    _thread: PhantomData<*const ()>,
}

impl<'p> GlContext<'p> {
    /// Makes a context and makes it current on this thread.
    pub fn new(platform: &'p GlPlatform) -> Result<GlContext<'p>, GlError> {
        let handle = match &platform.backend {
            Backend::Egl(egl) => {
                let api = &egl.api;
                let call = |api_name: &'static str, what: &str| GlError::Call {
                    api: api_name,
                    message: api.error(what),
                };
                // SAFETY: eglBindAPI is per thread; this thread's contexts are desktop GL.
                if unsafe { (api.bind_api)(EGL_OPENGL_API) } == 0 {
                    return Err(call("eglBindAPI", "desktop OpenGL is not available"));
                }
                let attributes = [
                    EGL_CONTEXT_MAJOR_VERSION,
                    2,
                    EGL_CONTEXT_MINOR_VERSION,
                    1,
                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                    EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                    EGL_NONE,
                ];
                // SAFETY: display and config come from Egl::open; the list ends with EGL_NONE.
                let context = unsafe {
                    (api.create_context)(
                        egl.display,
                        egl.config,
                        ptr::null_mut(),
                        attributes.as_ptr(),
                    )
                };
                if context.is_null() {
                    return Err(call("eglCreateContext", "no compatibility-profile context"));
                }
                let pbuffer = [EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE];
                // SAFETY: as above; a 1 × 1 pbuffer (MuJoCo draws into its own framebuffer).
                let surface = unsafe {
                    (api.create_pbuffer_surface)(egl.display, egl.config, pbuffer.as_ptr())
                };
                // SAFETY: surface (or no surface) and context belong to this display.
                let current = unsafe { (api.make_current)(egl.display, surface, surface, context) };
                if surface.is_null() || current == 0 {
                    let message = api.error("cannot make the context current");
                    // SAFETY: created above and not current on any thread.
                    unsafe {
                        (api.destroy_context)(egl.display, context);
                        if !surface.is_null() {
                            (api.destroy_surface)(egl.display, surface);
                        }
                    }
                    return Err(GlError::Call {
                        api: "eglMakeCurrent",
                        message,
                    });
                }
                // SAFETY: reads this thread's EGL error (clears any stale one).
                let _ = unsafe { (api.get_error)() } == EGL_SUCCESS;
                ContextHandle::Egl { context, surface }
            }
            Backend::Glx(glx) => {
                ContextHandle::Glx(Some(GlxThreadContext::new(glx).map_err(|message| {
                    GlError::Call {
                        api: "glXMakeContextCurrent",
                        message,
                    }
                })?))
            }
        };
        Ok(GlContext {
            platform,
            handle,
            _thread: PhantomData,
        })
    }

    pub fn platform(&self) -> &GlPlatform {
        self.platform
    }
}

impl Drop for GlContext<'_> {
    fn drop(&mut self) {
        match (&mut self.handle, &self.platform.backend) {
            (ContextHandle::Egl { context, surface }, Backend::Egl(egl)) => {
                let api = &egl.api;
                // SAFETY: the context is current on this thread (the type cannot move);
                // release it, then destroy it and its surface.
                unsafe {
                    (api.make_current)(
                        egl.display,
                        ptr::null_mut(),
                        ptr::null_mut(),
                        ptr::null_mut(),
                    );
                    (api.destroy_context)(egl.display, *context);
                    (api.destroy_surface)(egl.display, *surface);
                    (api.release_thread)();
                }
            }
            (ContextHandle::Glx(thread), Backend::Glx(glx)) => {
                if let Some(t) = thread.take() {
                    t.release(glx);
                }
            }
            _ => unreachable!("a context is made by its own platform"),
        }
    }
}
