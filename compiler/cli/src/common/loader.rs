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
    read: RefCell<Vec<Read>>,
}

/// One file a model read besides itself.
#[derive(Clone, Debug, PartialEq)]
pub struct Read {
    /// The path as the model names it, relative to the main file's folder (an IMPORT's
    /// path, a `CSV (...)` profile; nested imports already composed with their importer's).
    pub written: String,
    /// Where it was found.
    pub path: PathBuf,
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
        self.read.borrow().iter().map(|r| r.path.clone()).collect()
    }
}

/// What becomes of a model's file references if the model is written into another folder.
#[derive(Debug, Default, PartialEq)]
pub struct Moved {
    /// Paths (as written) that name no file from the new folder.
    pub missing: Vec<String>,
    /// Paths (as written) that name a different file from the new folder.
    pub different: Vec<String>,
}

impl FsLoader {
    /// Which of the files read would not be the same file when the main file's text is
    /// written into `dir` instead (its relative paths then resolve from there): compared by
    /// device and inode after following links, so `dir` may be spelled any way.
    pub fn moved_to(&self, dir: &Path) -> Moved {
        use std::os::unix::fs::MetadataExt;
        let id = |p: &Path| std::fs::metadata(p).ok().map(|m| (m.dev(), m.ino()));
        let mut moved = Moved::default();
        for r in self.read.borrow().iter() {
            match (id(&dir.join(&r.written)), id(&r.path)) {
                (None, _) => moved.missing.push(r.written.clone()),
                (a, b) if a != b => moved.different.push(r.written.clone()),
                _ => {}
            }
        }
        moved
    }
}

impl SourceLoader for FsLoader {
    fn load(&self, path: &str) -> std::io::Result<String> {
        let full = self.dir.join(path);
        let text = read_limited(&full)?;
        let mut read = self.read.borrow_mut();
        if !read.iter().any(|r| r.path == full) {
            read.push(Read {
                written: path.to_string(),
                path: full,
            });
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
            *loader.read.borrow(),
            [
                Read {
                    written: "sub/b.fcl".into(),
                    path: dir.join("sub/b.fcl")
                },
                Read {
                    written: "road.csv".into(),
                    path: dir.join("road.csv")
                }
            ]
        );
        // From `dir` itself nothing moves; from `sub/` both paths break, one of them
        // onto a different file once `sub/road.csv` exists.
        assert_eq!(loader.moved_to(&dir.join("sub/..")), Moved::default());
        std::fs::write(dir.join("sub/road.csv"), "t,z\n").unwrap();
        let moved = loader.moved_to(&dir.join("sub"));
        assert_eq!(moved.missing, ["sub/b.fcl"]);
        assert_eq!(moved.different, ["road.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
