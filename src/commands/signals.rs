//! How a long command ends on SIGINT or SIGTERM: a line break (so a progress line is
//! terminated), one line saying what is kept and the command that resumes, and the
//! conventional status 128 + signal. Its own claims and temporary files are removed
//! first ([`crate::interrupt`]); every result file is complete or absent.

/// Sets what an interruption of this command says: what is kept and the command that
/// resumes. The handler itself is installed for every command by `main`
/// ([`crate::interrupt::install`]).
pub(crate) fn end_with_resume_hint(what: &str, resume: &str) {
    crate::interrupt::say_on_interrupt(&format!("{what}; resume with: {resume}"));
}

/// The command line of this process, quoted where a shell would need it.
pub(crate) fn this_command() -> String {
    std::env::args()
        .enumerate()
        .map(|(i, a)| {
            if i == 0 {
                "gaitmap".to_string()
            } else {
                shell_quote(&a)
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// `word` as a shell reads it back: as it is when plain, else in single quotes.
pub(crate) fn shell_quote(word: &str) -> String {
    if !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c))
    {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', r"'\''"))
    }
}
