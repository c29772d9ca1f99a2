//! Reading files that may be damaged or hostile: whole small text files and streams of
//! text lines, each refused before it can exhaust memory or block (`/dev/zero`, a FIFO, a
//! sparse file of gigabytes, a line without end). Every reader of a table or a results
//! file goes through here.

/// The most a file of each kind that gaitmap reads whole may hold: far beyond what any
/// real one holds, far below what would exhaust memory. A larger file is refused.
use std::path::Path;

pub mod limits {
    /// A configuration, a study file, a sweep folder's `sweep.toml`, a robot
    /// description, a genome file.
    pub const SMALL_TEXT: u64 = 4 << 20;
    /// An own robot's MJCF file.
    pub const MJCF: u64 = 64 << 20;
    /// A run's `meta.json` or `done.json` (meta.json holds the robot's MJCF text).
    pub const RUN_RECORD: u64 = 128 << 20;
    /// A claim: one holder's JSON object.
    pub const CLAIM: u64 = 64 << 10;
}

/// Reads the whole text file `path` if it is a regular file of at most `max_bytes`, or,
/// with `pipe_allowed`, a pipe (`--genome <(…)`) that ends within `max_bytes`. Anything
/// else (`/dev/zero`, a device, a folder, a socket, a FIFO where no pipe is meant) is
/// refused before a byte is read, with an I/O error of kind `InvalidData` that says why:
/// a read never runs without end.
pub fn read_text_bounded(
    path: &Path,
    max_bytes: u64,
    pipe_allowed: bool,
) -> std::io::Result<String> {
    use std::io::Read;
    use std::os::unix::fs::FileTypeExt;
    let meta = std::fs::metadata(path)?;
    let refuse = |why: String| Err(std::io::Error::new(std::io::ErrorKind::InvalidData, why));
    let t = meta.file_type();
    let pipe = t.is_fifo() && pipe_allowed;
    if !(t.is_file() || pipe) {
        return refuse(format!("{}, not a regular file", file_kind(t)));
    }
    if meta.len() > max_bytes {
        return refuse(format!(
            "{} bytes, more than the {max_bytes} such a file may hold",
            meta.len()
        ));
    }
    // `take` guards a file that grows while it is read, and a pipe.
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(max_bytes + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return refuse(format!(
            "more than the {max_bytes} bytes such a file may hold"
        ));
    }
    String::from_utf8(bytes).or_else(|_| refuse("not UTF-8 text".into()))
}

/// Opens `path` for reading if it is a regular file of at most `max_bytes`: a damaged or
/// hostile results folder may hold a link to `/dev/zero` (read without end) or a sparse
/// file of gigabytes where a sweep writes kilobytes. Refused before a byte is read, with
/// an I/O error of kind `InvalidData` that says why. What it reads must be text in lines
/// of at most [`MAX_LINE_BYTES`] ([`TextReader`]), so a reader's memory stays bounded
/// whatever the file holds.
pub fn open_bounded(path: &Path, max_bytes: u64) -> std::io::Result<TextReader<std::fs::File>> {
    // Before opening: opening a named pipe would wait for a writer.
    let meta = std::fs::metadata(path)?;
    let refuse = |why: String| Err(std::io::Error::new(std::io::ErrorKind::InvalidData, why));
    if !meta.is_file() {
        return refuse("not a regular file".into());
    }
    if meta.len() > max_bytes {
        return refuse(format!(
            "{} bytes, more than the {max_bytes} any sweep writes",
            meta.len()
        ));
    }
    Ok(TextReader::new(std::fs::File::open(path)?))
}

/// The longest line any file gaitmap writes can have, with room to spare (an archive row
/// of a 38-gene robot is about 1 KB).
pub const MAX_LINE_BYTES: usize = 64 << 10;

/// A reader of text files: fails with `InvalidData` at a NUL byte (not a text file) or a
/// line longer than [`MAX_LINE_BYTES`], instead of handing a CSV parser one record of
/// gigabytes to hold.
pub struct TextReader<R> {
    inner: R,
    /// Bytes read so far, and the length of the line being read.
    offset: u64,
    line: usize,
}

impl<R> TextReader<R> {
    pub fn new(inner: R) -> TextReader<R> {
        TextReader {
            inner,
            offset: 0,
            line: 0,
        }
    }
}

impl<R: std::io::Read> std::io::Read for TextReader<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        for &byte in &buf[..n] {
            let refuse = |why: String| std::io::Error::new(std::io::ErrorKind::InvalidData, why);
            match byte {
                b'\n' => self.line = 0,
                0 => {
                    return Err(refuse(format!(
                        "a NUL byte at byte {}: not a text file",
                        self.offset
                    )));
                }
                _ => {
                    self.line += 1;
                    if self.line > MAX_LINE_BYTES {
                        return Err(refuse(format!(
                            "a line longer than {MAX_LINE_BYTES} bytes at byte {}: not a file gaitmap wrote",
                            self.offset
                        )));
                    }
                }
            }
            self.offset += 1;
        }
        Ok(n)
    }
}

/// What kind of file `t` is, as messages name it: "a folder", "a symbolic link", "a
/// FIFO", "a device", … (the one namer of every refusal of a file by its kind).
pub fn file_kind(t: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_symlink() {
        "a symbolic link"
    } else if t.is_dir() {
        "a folder"
    } else if t.is_file() {
        "a file"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_socket() {
        "a socket"
    } else if t.is_block_device() || t.is_char_device() {
        "a device"
    } else {
        "a special file"
    }
}
