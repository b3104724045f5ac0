//! Every file a command writes goes through here, so that no command overwrites or
//! damages a user's file.
//!
//! A command first names its inputs ([`Outputs::reading`]) and plans each output
//! ([`Outputs::plan`]) before doing the work, so that a refusal costs nothing. Then:
//!
//! - Outputs are compared with the inputs and with each other by identity (device and
//!   inode after following symbolic links; for a file that does not exist yet, its
//!   directory's identity and its name), never by spelling: `-o ./x.fcl`, a link to the
//!   input and `--report X -o X` are all caught. Only [`Outputs::plan_in_place`] (`fmt`,
//!   `tune --in-place`) may name an input.
//! - A symbolic link is written through: its target is replaced, atomically (a temporary
//!   file in the target's own directory, flushed, renamed), and the link stays a link.
//! - An existing output that is not a regular file (a FIFO, a device, a directory) is
//!   refused with a message saying what it is.
//! - A file without any write permission bit, or one this process may not open for
//!   writing, is refused: a rename needs only the directory's permission, so this is
//!   checked first.
//! - A replaced file keeps its mode; a new file gets `0666` less the umask.
//! - A file with more than one hard link is written in place, so that every link sees the
//!   new content (a rename would split them): the content is first staged and flushed
//!   beside it, then copied in; that copy is not atomic, and if it fails the staged copy
//!   is kept and named. docs/limits.md states the choice.

mod target;
mod write;

use std::path::{Path, PathBuf};

use target::{Identity, Target, input_identity};

pub use target::kind;

/// The files one command reads and writes, checked against each other.
pub struct Outputs {
    inputs: Vec<(PathBuf, Identity)>,
    planned: Vec<(PathBuf, Identity)>,
}

/// An output that passed the checks: write it with [`Destination::write`].
#[derive(Debug)]
pub struct Destination {
    path: PathBuf,
}

impl Outputs {
    /// The planner for a command that reads `inputs` (they may not be written, except
    /// through [`Outputs::plan_in_place`]).
    pub fn reading<P: AsRef<Path>>(inputs: &[P]) -> Self {
        let mut outputs = Outputs {
            inputs: Vec::new(),
            planned: Vec::new(),
        };
        for path in inputs {
            outputs.add_input(path.as_ref());
        }
        outputs
    }

    /// Adds one more input (an imported file, a data file) after the fact.
    pub fn add_input(&mut self, path: &Path) {
        if let Some(id) = input_identity(path) {
            self.inputs.push((path.to_path_buf(), id));
        }
    }

    /// Checks that `path` may be written: not an input, not another output, a regular
    /// file (or none yet) that the user may write, in a directory that exists.
    pub fn plan(&mut self, path: &Path) -> Result<Destination, String> {
        let id = self.checked(path)?;
        if let Some((input, _)) = self.inputs.iter().find(|(_, i)| *i == id) {
            return Err(format!(
                "refusing to write {}: it is the input {}",
                path.display(),
                input.display()
            ));
        }
        self.planned.push((path.to_path_buf(), id));
        Ok(Destination {
            path: path.to_path_buf(),
        })
    }

    /// Like [`Outputs::plan`], for a command whose point is to rewrite its input.
    pub fn plan_in_place(&mut self, path: &Path) -> Result<Destination, String> {
        let id = self.checked(path)?;
        self.planned.push((path.to_path_buf(), id));
        Ok(Destination {
            path: path.to_path_buf(),
        })
    }

    fn checked(&self, path: &Path) -> Result<Identity, String> {
        let cannot = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
        let target = Target::resolve(path).map_err(cannot)?;
        write::check(&target).map_err(cannot)?;
        let id = target.identity().map_err(cannot)?;
        if let Some((other, _)) = self.planned.iter().find(|(_, i)| *i == id) {
            return Err(format!(
                "refusing to write {} twice: it is also the output {}",
                path.display(),
                other.display()
            ));
        }
        Ok(id)
    }
}

impl Destination {
    /// The path as the user gave it.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes `bytes` by the rules of this module (the target is resolved again: the
    /// file system may have changed since the plan).
    pub fn write(&self, bytes: &[u8]) -> Result<(), String> {
        let cannot = |e: std::io::Error| format!("cannot write {}: {e}", self.path.display());
        let target = Target::resolve(&self.path).map_err(cannot)?;
        write::write(&target, bytes).map_err(cannot)
    }
}

/// A name usable in a file name: `name` (or `block` when it is empty), with anything
/// but letters, digits, `-` and `_` replaced by `_`; the plots name their files
/// `<block>_<output>…` with it.
pub fn file_name_part(name: &str) -> String {
    let name = if name.is_empty() { "block" } else { name };
    name.chars()
        .map(|c| {
            if c.is_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

#[cfg(test)]
mod tests;
