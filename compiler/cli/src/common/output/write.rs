//! Writing one resolved target: a new file with the umask, a replaced file atomically
//! with its mode kept, a hard-linked file in place (so that every link sees the new
//! content), and nothing at all to a file the user may not write.

use std::fs::{self, Metadata, OpenOptions, Permissions};
use std::io::{self, Write};
use std::os::unix::fs::{MetadataExt, PermissionsExt};

use tempfile::NamedTempFile;

use super::target::{Target, kind};

/// Writes `bytes` to `target` (see the module documentation of `output` for the rules).
pub fn write(target: &Target, bytes: &[u8]) -> io::Result<()> {
    match &target.existing {
        None => replace(target, bytes, None),
        Some(meta) => {
            refuse_unwritable(target, meta)?;
            if meta.nlink() > 1 {
                write_in_place(target, bytes)
            } else {
                replace(target, bytes, Some(meta.permissions()))
            }
        }
    }
}

/// Checks, before any work, that `target` can be written by the rules of [`write`].
pub fn check(target: &Target) -> io::Result<()> {
    match &target.existing {
        None => match fs::metadata(target.directory()) {
            Ok(meta) if meta.is_dir() => Ok(()),
            Ok(_) => Err(io::Error::new(
                io::ErrorKind::NotADirectory,
                format!("{} is not a directory", target.directory().display()),
            )),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Err(io::Error::new(
                e.kind(),
                format!("directory {} does not exist", target.directory().display()),
            )),
            Err(e) => Err(e),
        },
        Some(meta) => refuse_unwritable(target, meta),
    }
}

/// Refuses a non-regular file, a file without any write permission bit (even for root:
/// its owner marked it read-only), and a file this process may not open for writing
/// (rename would replace it anyway, since it needs only the directory's permission).
fn refuse_unwritable(target: &Target, meta: &Metadata) -> io::Result<()> {
    if !meta.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "it is {}, not a regular file; refusing to replace it",
                kind(meta)
            ),
        ));
    }
    if meta.permissions().mode() & 0o222 == 0 {
        return Err(io::Error::new(
            io::ErrorKind::PermissionDenied,
            "the file is read-only; refusing to replace it",
        ));
    }
    // Opening for writing without O_TRUNC changes nothing: it is the access(W_OK) check
    // done by the kernel with this process's credentials.
    OpenOptions::new()
        .write(true)
        .open(&target.path)
        .map(drop)
        .map_err(|e| io::Error::new(e.kind(), format!("you may not write the file ({e})")))
}

/// The whole content in a temporary file beside the target, flushed to disk.
fn staged(target: &Target, bytes: &[u8], mode: Option<Permissions>) -> io::Result<NamedTempFile> {
    let mut prefix = std::ffi::OsString::from(".");
    prefix.push(target.path.file_name().unwrap_or_default());
    prefix.push(".");
    // A new file gets 0666 less the umask, as `open(O_CREAT, 0666)` would.
    let mut tmp = tempfile::Builder::new()
        .prefix(&prefix)
        .suffix(".tmp")
        .permissions(Permissions::from_mode(0o666))
        .tempfile_in(target.directory())?;
    tmp.write_all(bytes)?;
    if let Some(mode) = mode {
        fs::set_permissions(tmp.path(), mode)?;
    }
    tmp.as_file().sync_all()?;
    Ok(tmp)
}

/// The atomic case: the staged file renamed over the target (or into place).
fn replace(target: &Target, bytes: &[u8], mode: Option<Permissions>) -> io::Result<()> {
    let tmp = staged(target, bytes, mode)?;
    tmp.persist(&target.path).map_err(|e| e.error)?;
    Ok(())
}

/// The hard-link case: a rename would split the links, so the content is staged beside
/// the target first, then copied into the target's own inode. The copy is not atomic; if
/// it fails, the staged file is kept and the error names it, so no content is lost.
fn write_in_place(target: &Target, bytes: &[u8]) -> io::Result<()> {
    let tmp = staged(target, bytes, None)?;
    let copy = || -> io::Result<()> {
        let mut file = OpenOptions::new().write(true).open(&target.path)?;
        file.set_len(0)?;
        file.write_all(bytes)?;
        file.sync_all()
    };
    match copy() {
        Ok(()) => Ok(()),
        Err(e) => {
            let (_, kept) = tmp.keep().map_err(|k| k.error)?;
            Err(io::Error::new(
                e.kind(),
                format!(
                    "{e}; writing the hard-linked file in place failed, its new content is in {}",
                    kept.display()
                ),
            ))
        }
    }
}
