//! Resolving the IMPORTs of a file from disk, for every command that loads an experiment
//! or TUNE file (the libraries see only the [`SourceLoader`] trait and do no I/O), with
//! the limits of every input (regular files, at most 64 MiB).

use std::path::{Path, PathBuf};

use fcl_experiment::SourceLoader;

use super::files::read_limited;

/// Reads files relative to the directory of the main file.
pub struct FsLoader {
    dir: PathBuf,
}

impl FsLoader {
    /// A loader for files beside `main`.
    pub fn beside(main: &Path) -> Self {
        FsLoader {
            dir: main.parent().map(Path::to_path_buf).unwrap_or_default(),
        }
    }
}

impl SourceLoader for FsLoader {
    fn load(&self, path: &str) -> std::io::Result<String> {
        read_limited(&self.dir.join(path))
    }
}
