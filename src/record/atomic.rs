//! Writing a file atomically: under a temporary name beside the target, renamed into place
//! when complete, so a reader never sees a half-written file; with the checks made before
//! a run that a target can be written, and the clean-up of what killed runs left.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file being written under a temporary name; [`AtomicFile::commit`] renames it into
/// place, dropping it uncommitted removes it.
///
/// A symlink target is followed: the file is written atomically beside the link's final
/// target, and the link is kept. A target that exists and is neither a regular file nor a
/// folder (a device such as `/dev/null`, a FIFO, a socket) is written to directly — there
/// is nothing to rename over, and renaming would replace the device node with a regular
/// file — so it gets no atomicity (docs/reliability.md).
pub struct AtomicFile {
    target: PathBuf,
    temporary: PathBuf,
    writer: Option<BufWriter<File>>,
    direct: bool,
}

/// Most symlinks followed when resolving a target (the kernel's own limit, `MAXSYMLINKS`).
const MAX_SYMLINKS: usize = 40;

/// The path `-` names standard output, as for most command-line tools: `/dev/stdout`.
pub fn stdout_alias(path: &Path) -> &Path {
    if path == Path::new("-") {
        Path::new("/dev/stdout")
    } else {
        path
    }
}

/// Whether `path` (`-` included) is this process's standard output.
pub fn is_stdout(path: &Path) -> bool {
    let path = stdout_alias(path);
    path == Path::new("/dev/stdout") || same_file(path, Path::new("/dev/stdout"))
}

/// The path a write to `target` lands on: `target` with its symlinks followed (a dangling
/// link gives the path it points to, which the write then creates). `-` is standard
/// output. A path that leads to a device, FIFO or socket is kept as given: `/dev/stdout`
/// on a pipe is a link to `/proc/self/fd/1`, itself a link to `pipe:[N]`, which is no
/// path, though opening `/dev/stdout` reaches the pipe.
pub fn resolve_target(target: &Path) -> io::Result<PathBuf> {
    let target = stdout_alias(target);
    if fs::metadata(target).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        return Ok(target.to_path_buf());
    }
    let mut path = target.to_path_buf();
    for _ in 0..MAX_SYMLINKS {
        match fs::symlink_metadata(&path) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = fs::read_link(&path)?;
                path = match path.parent() {
                    Some(parent) if link.is_relative() => parent.join(link),
                    _ => link,
                };
            }
            _ => return Ok(path),
        }
    }
    Err(io::Error::other(format!(
        "more than {MAX_SYMLINKS} symbolic links to follow"
    )))
}

/// Whether `path` (already resolved) exists and is neither a regular file nor a folder: a
/// device, FIFO or socket, written to directly rather than replaced.
pub fn is_special_file(path: &Path) -> bool {
    fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Longest file name most file systems take (Linux's `NAME_MAX`), bytes.
pub const NAME_MAX: usize = 255;

/// Longest target file name, bytes: its temporary name `.NAME.partial-PID` (a PID has at
/// most 10 digits) must fit in [`NAME_MAX`].
pub const MAX_TARGET_NAME: usize = NAME_MAX - ".".len() - ".partial-".len() - 10;

/// The temporary name beside `target` for this process.
fn temporary_name(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    target.with_file_name(format!(".{name}.partial-{}", std::process::id()))
}

/// Remove the temporary files `.NAME.partial-PID` beside `target` left by processes that
/// no longer run (a run killed by SIGKILL or a power cut cannot clean up after itself).
/// A PID that is alive — another run writing the same target — is left alone. Whether a
/// PID is alive is read from `/proc`; where there is no `/proc`, nothing is removed.
pub fn remove_stale_partials(target: &Path) {
    let Some(name) = target.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return;
    };
    if !Path::new("/proc/self").exists() {
        return;
    }
    let folder = match target.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(p) => p.to_path_buf(),
        None => PathBuf::from("."),
    };
    let prefix = format!(".{name}.partial-");
    let Ok(entries) = fs::read_dir(&folder) else {
        return;
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = file_name
            .strip_prefix(&prefix)
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if is_file && pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() {
            let _ = fs::remove_file(entry.path());
        }
    }
}

impl AtomicFile {
    /// Create the temporary file beside `target` (creating missing parent folders),
    /// following symlinks; open a special file directly (see the type's docs).
    pub fn create(target: &Path) -> io::Result<Self> {
        let target = resolve_target(target)?;
        if is_special_file(&target) {
            let file = fs::OpenOptions::new().write(true).open(&target)?;
            return Ok(Self {
                temporary: target.clone(),
                target,
                writer: Some(BufWriter::new(file)),
                direct: true,
            });
        }
        if let Some(parent) = target.parent().filter(|p| !p.as_os_str().is_empty()) {
            fs::create_dir_all(parent)?;
        }
        remove_stale_partials(&target);
        let temporary = temporary_name(&target);
        let file = File::create(&temporary)?;
        Ok(Self {
            target,
            temporary,
            writer: Some(BufWriter::new(file)),
            direct: false,
        })
    }

    /// Whether this writes straight to a device or FIFO (see the type's docs): no
    /// temporary file, and perhaps no seeking (a pipe).
    pub fn is_direct(&self) -> bool {
        self.direct
    }

    /// The writer for the content.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer
            .as_mut()
            .expect("writer is present until commit")
    }

    /// Flush, sync and rename into place. On any error the temporary file is removed. A
    /// special file is only flushed (devices such as /dev/null refuse fsync).
    pub fn commit(mut self) -> io::Result<()> {
        let writer = self.writer.take().expect("writer is present until commit");
        if self.direct {
            return writer.into_inner().map(drop).map_err(|e| e.into_error());
        }
        let result = writer
            .into_inner()
            .map_err(|e| e.into_error())
            .and_then(|file| file.sync_all())
            .and_then(|()| fs::rename(&self.temporary, &self.target));
        if result.is_err() {
            let _ = fs::remove_file(&self.temporary);
        }
        result
    }
}

/// Writes go to [`AtomicFile::writer`], so a library's encoder can own the file and hand
/// it back for [`AtomicFile::commit`] (the .rrd's encoder in [`super::rerun`]).
impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer().write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.writer().write_all(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer().flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.is_some() && !self.direct {
            let _ = fs::remove_file(&self.temporary);
        }
    }
}

/// Check before a run that `target` can be written, creating nothing (a refused run
/// leaves no folder behind): the name does not end in a path separator, it is not a
/// folder, the nearest existing folder on its path is a folder, and a file can be created
/// there (probed with a file that is removed at once). A special file (device, FIFO) is
/// accepted without opening it — opening a FIFO blocks until it has a reader.
pub fn check_writable(target: &Path) -> io::Result<()> {
    let text = target.as_os_str().to_string_lossy();
    if text.ends_with('/') || text.ends_with(std::path::MAIN_SEPARATOR) {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "it ends with a path separator; give a file name",
        ));
    }
    let resolved = resolve_target(target)?;
    if resolved.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::IsADirectory,
            "it is a folder; give a file name",
        ));
    }
    if is_special_file(&resolved) {
        return Ok(());
    }
    let Some(name) = resolved.file_name() else {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "it has no file name",
        ));
    };
    if name.len() > MAX_TARGET_NAME {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "its name is {} bytes; at most {MAX_TARGET_NAME} are allowed (it is written as \
                 .NAME.partial-PID first, and a file name holds at most {NAME_MAX} bytes)",
                name.len()
            ),
        ));
    }
    // The nearest folder on the path that exists: the run would create the rest.
    let mut folder = match resolved.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(p) => p.to_path_buf(),
        None => PathBuf::from("."),
    };
    while fs::symlink_metadata(&folder).is_err() {
        folder = match folder.parent().filter(|p| !p.as_os_str().is_empty()) {
            Some(p) => p.to_path_buf(),
            None => PathBuf::from("."),
        };
    }
    if !folder.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::NotADirectory,
            format!("{} is not a folder", folder.display()),
        ));
    }
    // Unique per call, not only per process: two threads checking one folder at once (two
    // reports into one parent folder) must not meet on one probe (`create_new` would fail).
    static PROBES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = PROBES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let probe = folder.join(format!(".webdyn-probe-{}-{n}", std::process::id()));
    fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)?;
    fs::remove_file(&probe)
}

/// Write `text` to `target` atomically.
pub fn write_atomic(target: &Path, text: &[u8]) -> io::Result<()> {
    let mut file = AtomicFile::create(target)?;
    file.writer().write_all(text)?;
    file.commit()
}

/// Whether `a` and `b` name the same existing file: the same inode on the same device,
/// after following symlinks, so hard links and symlinks to a file count as that file. A
/// path that does not exist is no file.
pub fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (fs::metadata(a), fs::metadata(b)) {
            (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        match (fs::canonicalize(a), fs::canonicalize(b)) {
            (Ok(x), Ok(y)) => x == y,
            _ => false,
        }
    }
}

/// Whether the open `file` is the file at `path` now (the same inode): a file renamed
/// over `path` since it was opened is not.
pub fn same_file_handle(file: &File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), fs::metadata(path)) {
            (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (file, path);
        true
    }
}

/// Refuse an output that is one of the run's inputs (`inputs`: each with what names it,
/// a flag or "the spec's scene"): writing it would replace the input. Special files
/// (`/dev/null`, a FIFO) are not replaced and may be both.
pub fn check_not_input(flag: &str, output: &Path, inputs: &[(&str, &Path)]) -> Result<(), String> {
    for (what, input) in inputs {
        if same_file(output, input) && !is_special_file(output) {
            return Err(format!(
                "{flag} {}: is the same file as {what} {}; writing it would replace that input — give the output its own path",
                output.display(),
                input.display()
            ));
        }
    }
    Ok(())
}
