//! Resolving the IMPORTs of a file from disk, for every command that loads an experiment
//! or TUNE file (the libraries see only the [`SourceLoader`] trait and do no I/O), with
//! the limits of every input (regular files, at most 64 MiB), and a record of every file
//! read, so that no output may replace one of them (see [`FsLoader::read`]).

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use fcl_experiment::SourceLoader;

use super::files::read_limited;

/// Reads files relative to the directory of the main file, and remembers which.
pub struct FsLoader {
    dir: PathBuf,
    read: RefCell<Vec<PathBuf>>,
}

impl FsLoader {
    /// A loader for files beside `main`.
    pub fn beside(main: &Path) -> Self {
        FsLoader {
            dir: main.parent().map(Path::to_path_buf).unwrap_or_default(),
            read: RefCell::new(Vec::new()),
        }
    }

    /// Every file read so far (imports, CSV profiles, data files), each once, in the order
    /// first read. A file that could not be read is not listed (its error stops the
    /// command).
    pub fn paths(&self) -> Vec<PathBuf> {
        self.read.borrow().clone()
    }
}

impl SourceLoader for FsLoader {
    fn load(&self, path: &str) -> std::io::Result<String> {
        let full = self.dir.join(path);
        let text = read_limited(&full)?;
        let mut read = self.read.borrow_mut();
        if !read.contains(&full) {
            read.push(full);
        }
        Ok(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_read_is_listed_once_and_unread_ones_not() {
        let dir = std::env::temp_dir().join(format!("fcl-loader-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("sub/b.fcl"), "").unwrap();
        std::fs::write(dir.join("road.csv"), "t,z\n").unwrap();
        let loader = FsLoader::beside(&dir.join("main.fcl"));
        assert_eq!(loader.load("sub/b.fcl").unwrap(), "");
        assert!(loader.load("road.csv").is_ok());
        assert!(loader.load("sub/b.fcl").is_ok());
        assert!(loader.load("missing.fcl").is_err());
        assert_eq!(
            loader.paths(),
            [dir.join("sub/b.fcl"), dir.join("road.csv")]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
