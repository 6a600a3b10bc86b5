//! What the verbs put out, the same way in each: output folders that appear whole or not at
//! all (written into a temporary sibling folder, renamed into place at the end), the flags that
//! ask for them, and JSON on stdout.

use anyhow::{bail, Context, Result};
use clap::{Arg, Args};
use serde::Serialize;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// Output folders being written (their temporary paths), removed if the user interrupts.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Set by the first Ctrl-C.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);
/// Whether the running verb stops by itself when interrupted ([`stop_gracefully`]).
static GRACEFUL: AtomicBool = AtomicBool::new(false);

/// Installs the Ctrl-C handler, once, when a verb first needs it: when it starts an output
/// folder or asks to stop by itself. A verb that asked to stop by itself ([`stop_gracefully`])
/// is told and finishes its work; any other verb, or a second Ctrl-C, removes the output
/// folders still being written and ends the process as the interrupt would have (killed by
/// SIGINT, so that a calling shell loop stops too): an interrupt never leaves a `.wbv-tmp-*`
/// folder behind. Until then the default action does the same with nothing to remove, and a
/// verb that writes no folder does not pay for the handler's thread.
fn handle_interrupts() {
    static INSTALLED: std::sync::Once = std::sync::Once::new();
    INSTALLED.call_once(install_handler);
}

fn install_handler() {
    let _ = ctrlc::set_handler(|| {
        let again = INTERRUPTED.swap(true, Ordering::SeqCst);
        if GRACEFUL.load(Ordering::SeqCst) && !again {
            return;
        }
        // Held to the end: a folder being created or moved into place waits for this lock, so
        // it is either listed here or already whole in place.
        let mut pending = pending();
        for temp in pending.drain(..) {
            // Twice: the verb may still be adding files while the first pass runs.
            if std::fs::remove_dir_all(&temp).is_err() {
                let _ = std::fs::remove_dir_all(&temp);
            }
        }
        eprintln!("interrupted");
        #[cfg(unix)]
        // SAFETY: restoring the default action of SIGINT and raising it ends the process.
        unsafe {
            libc::signal(libc::SIGINT, libc::SIG_DFL);
            libc::raise(libc::SIGINT);
        }
        std::process::exit(130);
    });
}

/// The list of folders being written.
fn pending() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

/// For a verb that stops by itself on Ctrl-C (optimize writes the best design so far): the
/// flag the first Ctrl-C sets. A second Ctrl-C still ends the process.
pub fn stop_gracefully() -> &'static AtomicBool {
    handle_interrupts();
    GRACEFUL.store(true, Ordering::SeqCst);
    &INTERRUPTED
}

/// The marker file that says a folder was written by wbv (and may be replaced by it).
pub const MARKER: &str = ".wbv-output";

/// A folder being written.
struct OutputDir {
    target: PathBuf,
    /// None once committed.
    temp: Option<tempfile::TempDir>,
}

impl OutputDir {
    /// Prepares to write `target`. An existing folder is replaced only if wbv wrote it (or with
    /// `force`); a file in the way, or a parent that cannot be written, is an error now, before
    /// any work is done.
    fn create(target: &Path, force: bool) -> Result<OutputDir> {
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
        handle_interrupts();
        // Made and listed under the lock, so that an interrupt finds it listed or not at all.
        let temp = {
            let mut pending = pending();
            let temp = tempfile::Builder::new().prefix(".wbv-tmp-").tempdir_in(&parent).with_context(|| format!("cannot write output folder '{}'", target.display()))?;
            pending.push(temp.path().to_path_buf());
            temp
        };
        let dir = OutputDir { target: target.to_path_buf(), temp: Some(temp) };
        std::fs::write(dir.path().join(MARKER), "written by wbv; wbv may replace this folder\n")
            .with_context(|| format!("cannot write output folder '{}'", target.display()))?;
        Ok(dir)
    }

    /// The folder to write files into now.
    fn path(&self) -> &Path {
        self.temp.as_ref().map_or(Path::new(""), |t| t.path())
    }

    /// Moves the finished folder into place and returns its final path.
    fn commit(mut self) -> Result<PathBuf> {
        let Some(temp) = self.temp.take() else { bail!("output folder '{}' already committed", self.target.display()) };
        // Under the lock an interrupt waits for: the folder is moved into place whole, or (on
        // an error) removed, and only then off the list.
        let mut pending = pending();
        let temp = temp.keep();
        let moved = (|| {
            if self.target.exists() {
                std::fs::remove_dir_all(&self.target).with_context(|| format!("cannot replace '{}'", self.target.display()))?;
            }
            std::fs::rename(&temp, &self.target).with_context(|| format!("cannot move output into '{}'", self.target.display()))
        })();
        if moved.is_err() {
            let _ = std::fs::remove_dir_all(&temp);
        }
        pending.retain(|p| p != &temp);
        moved.map(|()| self.target.clone())
    }
}

impl Drop for OutputDir {
    /// An unfinished folder (an error before the commit) is removed, then taken off the list.
    fn drop(&mut self) {
        if let Some(temp) = self.temp.take() {
            let mut pending = pending();
            let path = temp.path().to_path_buf();
            let _ = temp.close();
            pending.retain(|p| p != &path);
        }
    }
}

/// `--out DIR`, `--force` and `--json`, flattened into every verb that writes a folder so that
/// the flags, their help and their meaning are the same everywhere.
///
/// What the folder holds differs by verb, so each verb replaces the help of `--out` with
/// [`out_help`] (an optional folder) or [`out_default`] (a folder always written), as
/// `#[command(mut_arg("out", out_help("…")))]`.
#[derive(Args, Clone, Debug)]
pub struct OutputArgs {
    /// Write the results to this folder (each verb says which files).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Replace an existing output folder that wbv did not write.
    #[arg(long)]
    pub force: bool,
    /// Print one JSON object on stdout instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// The help of an optional `--out` (for `#[command(mut_arg("out", …))]`; no final full stop,
/// as clap shows a one-line doc comment).
pub fn out_help(help: &'static str) -> impl FnOnce(Arg) -> Arg {
    move |a| a.help(help)
}

/// The help and the default folder of a verb that always writes one (`wbv run`, `wbv road`).
pub fn out_default(help: &'static str, folder: &'static str) -> impl FnOnce(Arg) -> Arg {
    move |a| a.help(help).default_value(folder)
}

/// The shape of every verb that can write a folder: prepare `--out` before any work (so a bad
/// folder fails fast), compute, write the files into the temporary folder, move it into place.
/// Returns the result and the folder written, if any; on any error nothing is left behind.
pub fn with_output<T>(output: &OutputArgs, compute: impl FnOnce() -> Result<T>, write: impl FnOnce(&Path, &T) -> Result<()>) -> Result<(T, Option<PathBuf>)> {
    let dir = output.out.as_deref().map(|p| OutputDir::create(p, output.force)).transpose()?;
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

/// A buffered new file `name` in `dir`; the error names it.
pub fn create_file(dir: &Path, name: &str) -> Result<BufWriter<File>> {
    let path = dir.join(name);
    let file = File::create(&path).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(BufWriter::new(file))
}

/// Writes `value` as pretty JSON with a final newline to `name` in `dir` (summary.json).
pub fn write_json(dir: &Path, name: &str, value: &impl Serialize) -> Result<()> {
    std::fs::write(dir.join(name), serde_json::to_string_pretty(value)? + "\n").with_context(|| format!("cannot write {name}"))
}

/// Prints `value` as one pretty JSON object on stdout (the `--json` form of every verb).
pub fn print_json(value: &impl Serialize) -> Result<()> {
    println!("{}", serde_json::to_string_pretty(value)?);
    Ok(())
}

/// Tells people where the results went: `Wrote DIR/ (what)`, after a blank line.
pub fn print_written(folder: &Path, what: &str) {
    let shown = folder.display().to_string();
    println!("\nWrote {}/ ({what})", shown.trim_end_matches('/'));
}
