//! What a process stopped by SIGINT or SIGTERM leaves behind: none of its own temporary
//! files and none of its claims, one line saying what is kept, and the conventional
//! status 128 + signal.
//!
//! Writers register what an interruption must undo ([`guard`]): a temporary file while it
//! exists, a claim while it is held. The signal handler only writes the signal's number to
//! a pipe (the one thing a handler may safely do); a watcher thread reads it, runs every
//! registered undo while it holds the registry's lock, prints the message and ends the
//! process with `_exit`. Because [`guard`] creates a file under that same lock, nothing
//! is created between the undo and the exit. A process killed by SIGKILL leaves its files
//! to the next start, which clears a run folder it claims and takes over dead claims.

use std::collections::BTreeMap;
use std::sync::{Mutex, MutexGuard, OnceLock};

type Undo = Box<dyn FnOnce() + Send>;

/// What to undo on an interruption, by registration number.
static UNDO: Mutex<BTreeMap<u64, Undo>> = Mutex::new(BTreeMap::new());
static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
/// The line printed on an interruption.
static MESSAGE: Mutex<String> = Mutex::new(String::new());
/// The pipe's write end, for the handler; set once by [`install`].
static PIPE: OnceLock<libc::c_int> = OnceLock::new();

fn undo_list() -> MutexGuard<'static, BTreeMap<u64, Undo>> {
    UNDO.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// A registered undo; dropping it unregisters it (the thing is gone or no longer this
/// process's to remove).
#[must_use = "dropping the registration unregisters it at once"]
pub(crate) struct Registered(u64);

impl Drop for Registered {
    fn drop(&mut self) {
        undo_list().remove(&self.0);
    }
}

/// Runs `make` (which creates something) and, if it succeeds, registers `undo` for it,
/// both under the registry's lock: an interruption either comes before `make` (nothing
/// made) or after the registration (undone).
pub(crate) fn guard<T, E>(
    make: impl FnOnce() -> Result<T, E>,
    undo: impl FnOnce() + Send + 'static,
) -> Result<(T, Registered), E> {
    let mut list = undo_list();
    let made = make()?;
    let id = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    list.insert(id, Box::new(undo));
    Ok((made, Registered(id)))
}

/// Registers `undo` for something about to be made whose undo can tell whether it was
/// made (and is still this process's): for what [`guard`] cannot make under its lock.
pub(crate) fn register(undo: impl FnOnce() + Send + 'static) -> Registered {
    let id = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    undo_list().insert(id, Box::new(undo));
    Registered(id)
}

/// Runs `make` under the registry's lock without registering anything: for a thing whose
/// undo was registered beforehand ([`register`]), so that an interruption comes either
/// before `make` (nothing made) or after it (undone), never between its undo and the exit.
pub(crate) fn unseen<T>(make: impl FnOnce() -> T) -> T {
    let _list = undo_list();
    make()
}

/// [`guard`] for a file that `make` creates at `path`: removed on an interruption.
pub(crate) fn guard_file<T, E>(
    path: &std::path::Path,
    make: impl FnOnce() -> Result<T, E>,
) -> Result<(T, Registered), E> {
    let path = path.to_path_buf();
    guard(make, move || {
        let _ = std::fs::remove_file(path);
    })
}

/// Sets the line printed when this process is interrupted (the last call wins).
pub(crate) fn say_on_interrupt(message: &str) {
    *MESSAGE
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner) = message.to_string();
}

extern "C" fn on_signal(signal: libc::c_int) {
    if let Some(&fd) = PIPE.get() {
        let byte = signal as u8;
        // SAFETY: write(2) is async-signal-safe; the byte lives on this stack frame.
        unsafe {
            libc::write(fd, (&raw const byte).cast(), 1);
        }
    }
}

/// Installs the handler of SIGINT and SIGTERM and starts the watcher thread. Once per
/// process; later calls do nothing. Without a pipe or a thread (resources exhausted) the
/// signals keep their default action, which ends the process as before.
pub fn install() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let mut fds = [0 as libc::c_int; 2];
        // SAFETY: pipe(2) writes two descriptors into the array it is given.
        if unsafe { libc::pipe(fds.as_mut_ptr()) } != 0 {
            return;
        }
        let [read_end, write_end] = fds;
        let watcher = std::thread::Builder::new()
            .name("gaitmap-interrupt".into())
            .spawn(move || watch(read_end));
        if watcher.is_err() || PIPE.set(write_end).is_err() {
            return;
        }
        for signal in [libc::SIGINT, libc::SIGTERM] {
            // SAFETY: the handler only calls write(2), which is async-signal-safe.
            unsafe {
                libc::signal(signal, on_signal as *const () as libc::sighandler_t);
            }
        }
    });
}

/// The watcher: waits for a signal's byte, undoes what is registered, says so and exits.
fn watch(read_end: libc::c_int) {
    let mut byte = 0u8;
    loop {
        // SAFETY: reads at most one byte into a live local.
        let n = unsafe { libc::read(read_end, (&raw mut byte).cast(), 1) };
        if n == 1 {
            break;
        }
        if n == 0 {
            return;
        }
    }
    // Held to the end: no guarded file can be made after the undo.
    let mut list = undo_list();
    for (_, undo) in std::mem::take(&mut *list) {
        undo();
    }
    let message = MESSAGE
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .clone();
    let text = if message.is_empty() {
        "\ngaitmap: interrupted\n".to_string()
    } else {
        format!("\ngaitmap: interrupted; {message}\n")
    };
    let _ = std::io::Write::write_all(&mut std::io::stderr(), text.as_bytes());
    // SAFETY: _exit(2) ends the process without running destructors that other threads
    // may be in the middle of; stderr is unbuffered.
    unsafe { libc::_exit(128 + i32::from(byte)) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicBool, Ordering};

    #[test]
    fn unseen_waits_while_the_watcher_would_hold_the_registry() {
        // The watcher holds the registry's lock from the undo to the exit; what `unseen`
        // makes must not appear in that window.
        let made = std::sync::Arc::new(AtomicBool::new(false));
        let list = undo_list();
        let maker = {
            let made = made.clone();
            std::thread::spawn(move || unseen(|| made.store(true, Ordering::SeqCst)))
        };
        std::thread::sleep(std::time::Duration::from_millis(100));
        assert!(
            !made.load(Ordering::SeqCst),
            "made while the registry was held"
        );
        drop(list);
        maker.join().unwrap();
        assert!(made.load(Ordering::SeqCst));
    }
}
