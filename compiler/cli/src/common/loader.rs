//! Resolving the IMPORTs of a file from disk, for every command that loads an experiment
//! or TUNE file (the libraries see only the [`SourceLoader`] trait and do no I/O).

use std::path::{Path, PathBuf};

use fcl_experiment::SourceLoader;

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
        std::fs::read_to_string(self.dir.join(path))
    }
}
