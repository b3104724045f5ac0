//! Where an output path leads: symbolic links followed to the file they name, and that
//! file's identity (device and inode), so that two spellings of one file compare equal.

use std::ffi::OsString;
use std::fs::{self, Metadata};
use std::io;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

/// More links than this in a chain is a loop (Linux's own limit is 40).
const MAX_LINKS: usize = 40;

/// A path after following its symbolic links: the file a write must replace.
#[derive(Debug)]
pub struct Target {
    /// The last path of the link chain: not a symbolic link.
    pub path: PathBuf,
    /// What is there now, if anything.
    pub existing: Option<Metadata>,
}

/// Which file a path names, whatever its spelling.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Identity {
    /// An existing file: its device and inode.
    File {
        /// `st_dev`.
        dev: u64,
        /// `st_ino`.
        ino: u64,
    },
    /// A file to be created: its directory's device and inode, and its name there.
    New {
        /// The directory's `st_dev`.
        dev: u64,
        /// The directory's `st_ino`.
        ino: u64,
        /// The file's name in that directory.
        name: OsString,
    },
}

impl Target {
    /// Follows the symbolic links of `path` (a dangling link leads to the file it would
    /// create, as `open(O_CREAT)` does).
    pub fn resolve(path: &Path) -> io::Result<Self> {
        let mut current = path.to_path_buf();
        for _ in 0..MAX_LINKS {
            match fs::symlink_metadata(&current) {
                Ok(meta) if meta.file_type().is_symlink() => {
                    let link = fs::read_link(&current)?;
                    // A relative link is relative to the link's directory; an absolute
                    // one replaces the whole path (`join` does both).
                    current = current.parent().unwrap_or(Path::new("")).join(link);
                }
                Ok(meta) => {
                    return Ok(Target {
                        path: current,
                        existing: Some(meta),
                    });
                }
                Err(e) if e.kind() == io::ErrorKind::NotFound => {
                    return Ok(Target {
                        path: current,
                        existing: None,
                    });
                }
                Err(e) => return Err(e),
            }
        }
        Err(io::Error::other("too many levels of symbolic links"))
    }

    /// The identity of the file this target is, or will be once written.
    pub fn identity(&self) -> io::Result<Identity> {
        if let Some(meta) = &self.existing {
            return Ok(Identity::File {
                dev: meta.dev(),
                ino: meta.ino(),
            });
        }
        let name = self.path.file_name().ok_or_else(|| {
            io::Error::new(io::ErrorKind::InvalidInput, "the path does not name a file")
        })?;
        let dir = fs::metadata(self.directory())?;
        Ok(Identity::New {
            dev: dir.dev(),
            ino: dir.ino(),
            name: name.to_os_string(),
        })
    }

    /// The directory the target is (or will be) in: where its temporary file goes.
    pub fn directory(&self) -> &Path {
        match self.path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        }
    }
}

/// The identity of an input file, following links; `None` when it cannot be read (its
/// reading will say why).
pub fn input_identity(path: &Path) -> Option<Identity> {
    let meta = fs::metadata(path).ok()?;
    Some(Identity::File {
        dev: meta.dev(),
        ino: meta.ino(),
    })
}

/// What kind of non-regular file `meta` describes, for messages.
pub fn kind(meta: &Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_dir() {
        "a directory"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}
