//! How a long command ends on SIGINT or SIGTERM: a line break (so a progress line is
//! terminated), one line saying what is kept and the command that resumes, and the
//! conventional status 128 + signal. What is kept needs no work here: every result file
//! is complete or absent, and claims of a dead process are taken over on the next start.

use std::sync::OnceLock;

/// The message, formatted before any signal can arrive: a handler may only write bytes.
static MESSAGE: OnceLock<Vec<u8>> = OnceLock::new();

extern "C" fn on_signal(signal: libc::c_int) {
    if let Some(message) = MESSAGE.get() {
        // SAFETY: write(2) is async-signal-safe; the buffer is immutable once set.
        unsafe {
            libc::write(libc::STDERR_FILENO, message.as_ptr().cast(), message.len());
        }
    }
    // SAFETY: _exit(2) is async-signal-safe and ends the process without running
    // destructors that the interrupted code might be in the middle of.
    unsafe { libc::_exit(128 + signal) }
}

/// Installs the handler for SIGINT and SIGTERM; `resume` is the command to run again.
/// Only the first call sets the message.
pub fn end_with_resume_hint(what: &str, resume: &str) {
    let text = format!("\ngaitmap: interrupted; {what}; resume with: {resume}\n");
    if MESSAGE.set(text.into_bytes()).is_err() {
        return;
    }
    for signal in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: installing a handler that only calls async-signal-safe functions.
        unsafe {
            libc::signal(signal, on_signal as *const () as libc::sighandler_t);
        }
    }
}

/// The command line of this process, quoted where a shell would need it.
pub fn this_command() -> String {
    std::env::args()
        .enumerate()
        .map(|(i, a)| {
            let a = if i == 0 { "gaitmap".to_string() } else { a };
            if !a.is_empty()
                && a.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c))
            {
                a
            } else {
                format!("'{}'", a.replace('\'', r"'\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}
