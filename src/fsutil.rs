//! File-system helpers shared by every writer of results: nothing is ever seen
//! half-written.

use std::io::Write;
use std::path::Path;

/// Writes `path` through a temporary file in the same folder, synced, then renamed over
/// the target, so a reader (or a resumed sweep) sees either the old file or the whole new
/// one. The temporary file is removed when anything fails.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let file_name = path
        .file_name()
        .map_or_else(Default::default, |n| n.to_os_string());
    // Host and pid in the name: shards on several nodes may write the same file of a shared
    // sweep folder at once, and each must rename only its own temporary file.
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(&file_name);
    tmp_name.push(format!(
        ".tmp-{}-{}",
        crate::provenance::host_name(),
        std::process::id()
    ));
    let tmp = path.with_file_name(tmp_name);
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
