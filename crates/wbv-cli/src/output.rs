//! Output folders that appear whole or not at all: written into a temporary sibling folder,
//! renamed into place at the end.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// The marker file that says a folder was written by wbv (and may be replaced by it).
pub const MARKER: &str = ".wbv-output";

/// A folder being written.
pub struct OutputDir {
    target: PathBuf,
    temp: tempfile::TempDir,
}

impl OutputDir {
    /// Prepares to write `target`. An existing folder is replaced only if wbv wrote it (or with
    /// `force`); a file in the way, or a parent that cannot be written, is an error now, before
    /// any work is done.
    pub fn create(target: &Path, force: bool) -> Result<OutputDir> {
        if target.exists() {
            if !target.is_dir() {
                bail!("output folder '{}' exists and is not a folder", target.display());
            }
            let ours = target.join(MARKER).exists();
            let empty = std::fs::read_dir(target).map(|mut d| d.next().is_none()).unwrap_or(false);
            if !ours && !empty && !force {
                bail!("output folder '{}' exists and was not written by wbv; choose another --out or add --force", target.display());
            }
        }
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !parent.is_dir() {
            bail!("cannot write output folder '{}': its parent '{}' does not exist", target.display(), parent.display());
        }
        let temp = tempfile::Builder::new()
            .prefix(".wbv-tmp-")
            .tempdir_in(&parent)
            .with_context(|| format!("cannot write output folder '{}'", target.display()))?;
        std::fs::write(temp.path().join(MARKER), "written by wbv; wbv may replace this folder\n")
            .with_context(|| format!("cannot write output folder '{}'", target.display()))?;
        Ok(OutputDir { target: target.to_path_buf(), temp })
    }

    /// The folder to write files into now.
    pub fn path(&self) -> &Path {
        self.temp.path()
    }

    /// Moves the finished folder into place and returns its final path.
    pub fn commit(self) -> Result<PathBuf> {
        let temp = self.temp.keep();
        if self.target.exists() {
            std::fs::remove_dir_all(&self.target).with_context(|| format!("cannot replace '{}'", self.target.display()))?;
        }
        std::fs::rename(&temp, &self.target).with_context(|| format!("cannot move output into '{}'", self.target.display()))?;
        Ok(self.target)
    }
}

/// The shape of every verb that can write a folder: prepare `out` before any work (so a bad
/// folder fails fast), compute, write the files into the temporary folder, move it into place.
/// Returns the result and the folder written, if any.
pub fn with_output<T>(
    out: Option<&Path>,
    force: bool,
    compute: impl FnOnce() -> Result<T>,
    write: impl FnOnce(&Path, &T) -> Result<()>,
) -> Result<(T, Option<PathBuf>)> {
    let dir = out.map(|p| OutputDir::create(p, force)).transpose()?;
    let value = compute()?;
    let written = match dir {
        Some(dir) => {
            write(dir.path(), &value)?;
            Some(dir.commit()?)
        }
        None => None,
    };
    Ok((value, written))
}
