//! File-system helpers shared by every writer of results: nothing is ever seen
//! half-written.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

pub use gaitmap_stats::bounded::{
    MAX_LINE_BYTES, TextReader, file_kind, limits, open_bounded, read_text_bounded,
};

/// What every temporary file's name has after the target's: `.NAME.tmp-HOST-PID`.
pub(crate) const TEMPORARY_MARK: &str = ".tmp-";

/// The temporary name of `path` for this process. Host and pid in the name: shards on
/// several nodes may write the same file of a shared sweep folder at once, and each must
/// rename only its own temporary file.
pub(crate) fn temporary_name(path: &Path) -> PathBuf {
    let file_name = path
        .file_name()
        .map_or_else(Default::default, std::ffi::OsStr::to_os_string);
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(&file_name);
    tmp_name.push(format!(
        "{TEMPORARY_MARK}{}-{}",
        crate::provenance::host_name(),
        std::process::id()
    ));
    path.with_file_name(tmp_name)
}

/// A file written as a stream under its temporary name and renamed over `path` by
/// [`AtomicFile::commit`]; dropped uncommitted, the temporary file is removed. For
/// outputs too large to hold in memory (a trace of many evaluations).
pub(crate) struct AtomicFile {
    writer: Option<BufWriter<std::fs::File>>,
    tmp: PathBuf,
    path: PathBuf,
    /// Removes the temporary file if the process is interrupted.
    _interrupt: crate::interrupt::Registered,
}

/// `path` may be replaced by a rename: it does not exist, or is a regular file or a
/// symbolic link (the rename replaces the link, never what it points to). A device, FIFO,
/// socket or folder is refused before anything is written: renaming a file over
/// `/dev/null` would break the machine, and a pipe or device is no result file.
pub(crate) fn check_replaceable(path: &Path) -> std::io::Result<()> {
    let Ok(meta) = std::fs::symlink_metadata(path) else {
        return Ok(());
    };
    let t = meta.file_type();
    if t.is_file() || t.is_symlink() {
        return Ok(());
    }
    let what = file_kind(t);
    Err(std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!(
            "{} is {what}: gaitmap writes its outputs only as regular files (through a \
             temporary file renamed into place), so it is left alone; name a file",
            path.display()
        ),
    ))
}

impl AtomicFile {
    pub fn create(path: &Path) -> std::io::Result<AtomicFile> {
        check_replaceable(path)?;
        let tmp = temporary_name(path);
        let (file, registered) =
            crate::interrupt::guard_file(&tmp, || std::fs::File::create(&tmp))?;
        Ok(AtomicFile {
            writer: Some(BufWriter::new(file)),
            tmp,
            path: path.to_path_buf(),
            _interrupt: registered,
        })
    }

    /// Flushes, syncs and renames the file to its name.
    pub(crate) fn commit(mut self) -> std::io::Result<()> {
        let writer = self.writer.take().expect("committed once");
        let file = writer
            .into_inner()
            .map_err(std::io::IntoInnerError::into_error)?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&self.tmp, &self.path)
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer.as_mut().expect("not committed").write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.writer.as_mut().expect("not committed").flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Writes `path` through a temporary file in the same folder, synced, then renamed over
/// the target, so a reader (or a resumed sweep) sees either the old file or the whole new
/// one. The temporary file is removed when anything fails.
pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    check_replaceable(path)?;
    let tmp = temporary_name(path);
    let result = (|| {
        let (mut file, _interrupt) =
            crate::interrupt::guard_file(&tmp, || std::fs::File::create(&tmp))?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Creates `path` with `bytes` only if it does not exist yet, and so that a reader never
/// sees it partial: the whole file is written under a temporary name, then hard-linked to
/// `path` (a link fails with `AlreadyExists` when `path` exists, on local disks and on NFS
/// alike, where `O_EXCL` and `flock` may not reach across nodes). File systems without
/// hard links get an exclusive create instead. Of several creators exactly one succeeds;
/// the others get `AlreadyExists`.
pub(crate) fn create_new_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::sync::atomic::{AtomicU64, Ordering};
    // Unique among this process's threads too; the suffix after the pid keeps it a
    // temporary name that [`remove_stale_temporaries`] recognises.
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let mut tmp = temporary_name(path).into_os_string();
    tmp.push(format!(".{}", COUNTER.fetch_add(1, Ordering::Relaxed)));
    let tmp = PathBuf::from(tmp);
    let (written, interrupt) =
        match crate::interrupt::guard_file(&tmp, || std::fs::File::create(&tmp)) {
            Ok((mut file, registered)) => (
                file.write_all(bytes).and_then(|()| file.sync_all()),
                Some(registered),
            ),
            Err(e) => (Err(e), None),
        };
    // `path` appears under the interruption registry's lock: a claim's undo, registered
    // before this call, then either runs before the file exists (and the process ends
    // before it is made) or finds it.
    let linked = written.and_then(|()| crate::interrupt::unseen(|| std::fs::hard_link(&tmp, path)));
    let _ = std::fs::remove_file(&tmp);
    drop(interrupt);
    match linked {
        Err(e)
            if e.kind() != std::io::ErrorKind::AlreadyExists
                && e.kind() != std::io::ErrorKind::NotFound =>
        {
            crate::interrupt::unseen(|| {
                let mut file = std::fs::OpenOptions::new()
                    .write(true)
                    .create_new(true)
                    .open(path)?;
                file.write_all(bytes)?;
                file.sync_all()
            })
        }
        other => other,
    }
}

/// The host and pid in a temporary file's name (see [`temporary_name`]; a suffix after
/// the pid, as a video's `.webm`, is allowed), or `None` for any other name.
pub(crate) fn temporary_owner(name: &str) -> Option<(&str, u32)> {
    let rest = name.strip_prefix('.')?;
    let (_, owner) = rest.rsplit_once(TEMPORARY_MARK)?;
    let (host, pid) = owner.rsplit_once('-')?;
    let digits = pid.find(|c: char| !c.is_ascii_digit()).unwrap_or(pid.len());
    let pid = pid[..digits].parse().ok()?;
    (!host.is_empty()).then_some((host, pid))
}

/// Removes the temporary files in `dir` (not below it) that a process of this host left
/// when it was killed: those whose pid no longer exists. Another host's, or a live
/// process's, are left alone. Returns how many were removed; a missing folder is none.
pub(crate) fn remove_stale_temporaries(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let host = crate::provenance::host_name();
    let mut removed = 0;
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some((owner, pid)) = name.to_str().and_then(temporary_owner) else {
            continue;
        };
        if owner == host
            && !crate::provenance::process_alive(pid)
            && entry.file_type().is_ok_and(|t| t.is_file())
            && std::fs::remove_file(entry.path()).is_ok()
        {
            removed += 1;
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_carry_their_owner() {
        let tmp = temporary_name(Path::new("/x/summary.csv"));
        let name = tmp.file_name().unwrap().to_str().unwrap();
        let host = crate::provenance::host_name();
        assert_eq!(
            temporary_owner(name),
            Some((host.as_str(), std::process::id()))
        );
        assert_eq!(
            temporary_owner(".best.webm.tmp-node-7-a-123.webm"),
            Some(("node-7-a", 123))
        );
        assert_eq!(temporary_owner("summary.csv"), None);
        assert_eq!(temporary_owner(".x.tmp-host-abc"), None);
    }

    #[test]
    fn stale_temporaries_of_dead_processes_are_removed_and_others_kept() {
        let dir = tempfile::tempdir().unwrap();
        let host = crate::provenance::host_name();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let names = [
            format!(".summary.csv.tmp-{host}-{dead}"),
            format!(".index.html.tmp-{host}-{}", std::process::id()),
            format!(".summary.csv.tmp-another-node-{dead}"),
            "summary.csv".to_string(),
        ];
        for n in &names {
            std::fs::write(dir.path().join(n), "x").unwrap();
        }
        assert_eq!(remove_stale_temporaries(dir.path()), 1);
        for n in &names[1..] {
            assert!(dir.path().join(n).exists(), "{n}");
        }
        assert!(!dir.path().join(&names[0]).exists());
    }

    #[test]
    fn create_new_atomically_creates_once_and_leaves_nothing_beside() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sweep.toml");
        create_new_atomically(&path, b"first").unwrap();
        let again = create_new_atomically(&path, b"second").unwrap_err();
        assert_eq!(again.kind(), std::io::ErrorKind::AlreadyExists);
        assert_eq!(std::fs::read(&path).unwrap(), b"first");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().collect();
        assert_eq!(names.len(), 1, "{names:?}");
        // Its temporary name is one that a later start recognises as this process's.
        let mut tmp = temporary_name(&path).into_os_string();
        tmp.push(".7");
        let name = PathBuf::from(tmp);
        let name = name.file_name().unwrap().to_str().unwrap();
        assert_eq!(
            temporary_owner(name).map(|(_, pid)| pid),
            Some(std::process::id())
        );
    }

    #[test]
    fn an_atomic_file_appears_only_when_committed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("trace.csv");
        let mut f = AtomicFile::create(&path).unwrap();
        f.write_all(b"a,b\n").unwrap();
        assert!(!path.exists());
        f.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b\n");
        let mut f = AtomicFile::create(&dir.path().join("dropped")).unwrap();
        f.write_all(b"x").unwrap();
        drop(f);
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }
}
