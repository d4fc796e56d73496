//! Results folders a user can trust.
//!
//! A run claims its folder before writing anything:
//!
//! - it takes the lock file [`LOCK`] (created exclusively, holding the process id); a folder
//!   whose lock names a live process is refused, so two runs never write into one folder; a
//!   lock left by a process that no longer exists (a killed run) is taken over;
//! - a folder holding another run's results (`summary.json`, `table.json`, or folders holding
//!   them) is refused unless the user asked to overwrite, and then it is cleared first, so old
//!   files never sit beside new ones;
//! - a folder holding anything else is refused even with overwrite (delam clears only folders
//!   it wrote), except for `delam mesh`'s `mesh.vtu` and `mesh.png`, which are kept.
//!
//! The drivers then write `summary.json` with `status = "running"` first and `complete` or
//! `failed` at the end: a folder whose summary still says `running` while no process holds its
//! lock is the folder of a run that was killed.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::error::io_reason;
use crate::{Error, Result};

/// Name of the lock file inside a results folder.
pub const LOCK: &str = ".delam.lock";

/// Files of `delam mesh` that may stay in a folder a run then uses.
const KEPT: [&str; 2] = ["mesh.vtu", "mesh.png"];

/// A results folder claimed by this process; the lock is released when it is dropped.
#[derive(Debug)]
pub struct ResultsFolder {
    dir: PathBuf,
    lock: PathBuf,
}

impl ResultsFolder {
    /// Claim `dir` (created if missing) for a run; `overwrite` clears a folder holding an
    /// earlier run's results instead of refusing it. Errors are bad input (exit 2) naming
    /// `--out`, the folder and what to do.
    pub fn claim(dir: &Path, overwrite: bool) -> Result<Self> {
        create_dir(dir)?;
        let lock = dir.join(LOCK);
        let stale = take_lock(dir, &lock)?;
        let folder = Self {
            dir: dir.to_path_buf(),
            lock,
        };
        // On refusal `folder` drops here and releases the lock.
        folder.check_contents(overwrite, stale)?;
        Ok(folder)
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn check_contents(&self, overwrite: bool, stale: Option<u32>) -> Result<()> {
        let entries = entries(&self.dir)?;
        let earlier: Vec<&PathBuf> = entries.iter().filter(|p| !is_kept(p)).collect();
        let foreign = earlier
            .iter()
            .find(|p| !holds_results(p) && !is_delam_file(p));
        if let Some(f) = foreign {
            return Err(Error::invalid(
                "--out",
                self.dir.display(),
                format!(
                    "a new or empty folder, or one delam wrote: it holds {}, which is not a \
                     delam result (delam clears only its own results folders, even with \
                     --overwrite)",
                    f.display()
                ),
            ));
        }
        if earlier.is_empty() {
            return Ok(());
        }
        if !overwrite {
            let status = read_status(&self.dir.join("summary.json"));
            let what = match (status.as_deref(), stale) {
                (Some("running"), Some(pid)) => format!(
                    "the results of a run that did not finish (summary.json says running, and \
                     its process {pid} is gone: it was killed)"
                ),
                (Some(s), _) => format!("the results of an earlier run (status {s})"),
                (None, _) => format!("earlier results ({})", earlier[0].display()),
            };
            return Err(Error::invalid(
                "--out",
                self.dir.display(),
                format!(
                    "a folder without earlier results: it holds {what}; pass --overwrite to \
                     clear it and run again, or choose another folder"
                ),
            ));
        }
        for p in earlier {
            let r = if p.is_dir() {
                std::fs::remove_dir_all(p)
            } else {
                std::fs::remove_file(p)
            };
            r.map_err(|e| Error::File {
                file: p.display().to_string(),
                message: format!("cannot clear it for --overwrite: {}", io_reason(&e)),
            })?;
        }
        Ok(())
    }
}

impl Drop for ResultsFolder {
    fn drop(&mut self) {
        // A summary still saying running when the claim ends: the run left early (an output
        // error, a panic) without writing its end status.
        let summary = self.dir.join("summary.json");
        if read_status(&summary).as_deref() == Some("running") {
            let _ = mark_failed(&summary);
        }
        if read_pid(&self.lock) == Some(std::process::id()) {
            let _ = std::fs::remove_file(&self.lock);
        }
    }
}

/// Create the folder `dir` (and its parents) for results; the error says what is in the way
/// in the user's terms (a file of that name, permissions), not the system's code.
pub fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| {
        let clean: PathBuf = dir.components().collect();
        let blocker = clean
            .ancestors()
            .find(|a| a.is_file())
            .map(|f| format!("{} is a file, not a folder", f.display()));
        Error::File {
            file: dir.display().to_string(),
            message: format!(
                "cannot create the results folder: {}",
                blocker.unwrap_or_else(|| io_reason(&e))
            ),
        }
    })
}

/// Create the lock exclusively; returns the pid of a dead process whose lock was taken over.
fn take_lock(dir: &Path, lock: &Path) -> Result<Option<u32>> {
    let mut stale = None;
    for _ in 0..3 {
        match OpenOptions::new().write(true).create_new(true).open(lock) {
            Ok(mut f) => {
                writeln!(f, "{}", std::process::id())
                    .and_then(|()| f.flush())
                    .map_err(|e| Error::File {
                        file: lock.display().to_string(),
                        message: format!("cannot write the lock: {}", io_reason(&e)),
                    })?;
                return Ok(stale);
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                match read_pid(lock) {
                    Some(pid) if !process_alive(pid) => {
                        // A killed run's lock: take it over.
                        stale = Some(pid);
                        let _ = std::fs::remove_file(lock);
                    }
                    Some(pid) => return Err(in_use(dir, &format!("delam process {pid}"))),
                    None if recently_modified(lock) => {
                        // Another run is writing its pid at this moment.
                        return Err(in_use(dir, "another delam process"));
                    }
                    None => {
                        let _ = std::fs::remove_file(lock);
                    }
                }
            }
            Err(e) => {
                return Err(Error::File {
                    file: lock.display().to_string(),
                    message: format!("cannot create the lock: {}", io_reason(&e)),
                });
            }
        }
    }
    Err(in_use(dir, "another delam process"))
}

fn in_use(dir: &Path, who: &str) -> Error {
    Error::invalid(
        "--out",
        dir.display(),
        format!(
            "a folder no other run is using: {who} is writing its results there (lock file \
             {}); wait for it to end or choose another folder",
            dir.join(LOCK).display()
        ),
    )
}

fn read_pid(lock: &Path) -> Option<u32> {
    std::fs::read_to_string(lock).ok()?.trim().parse().ok()
}

fn recently_modified(path: &Path) -> bool {
    std::fs::metadata(path)
        .and_then(|m| m.modified())
        .ok()
        .and_then(|t| t.elapsed().ok())
        .is_none_or(|age| age < Duration::from_secs(10))
}

/// True while process `pid` exists (Linux: `/proc/PID`; elsewhere assumed alive, so a stale
/// lock must be removed by hand).
fn process_alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

/// The entries of a folder other than the lock.
fn entries(dir: &Path) -> Result<Vec<PathBuf>> {
    let read = std::fs::read_dir(dir).map_err(|e| Error::File {
        file: dir.display().to_string(),
        message: format!("cannot list the results folder: {}", io_reason(&e)),
    })?;
    let mut out: Vec<PathBuf> = read
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.file_name().is_some_and(|n| n != LOCK))
        .collect();
    out.sort();
    Ok(out)
}

/// A run's or a table's results: `summary.json`, `table.json`, or a folder holding one.
fn holds_results(p: &Path) -> bool {
    let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
    match name.as_deref() {
        Some("summary.json" | "table.json") => true,
        _ => p.is_dir() && (p.join("summary.json").exists() || p.join("table.json").exists()),
    }
}

fn is_kept(p: &Path) -> bool {
    p.file_name().is_some_and(|n| KEPT.iter().any(|k| n == *k))
}

/// A file (or folder) delam writes into a results folder.
fn is_delam_file(p: &Path) -> bool {
    let name = p
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = p
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_default();
    (name.starts_with('.') && name.contains(".tmp"))
        || (p.is_dir() && name == "vtu")
        || matches!(
            ext.as_str(),
            "csv" | "vtu" | "pvd" | "png" | "mtx" | "md" | "json"
        )
}

/// Set the status of `summary.json` to `failed`, with a note saying why.
fn mark_failed(summary: &Path) -> Result<()> {
    let text = std::fs::read_to_string(summary).map_err(|e| Error::File {
        file: summary.display().to_string(),
        message: io_reason(&e),
    })?;
    let mut v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| Error::Computation(e.to_string()))?;
    v["status"] = "failed".into();
    if let Some(notes) = v.get_mut("notes").and_then(|n| n.as_array_mut()) {
        notes.push("the run ended without writing its end status (see its error message)".into());
    }
    let text = serde_json::to_string_pretty(&v).map_err(|e| Error::Computation(e.to_string()))?;
    super::atomic::write_atomic(summary, text.as_bytes())
}

/// The `status` of a `summary.json`, if it has one.
pub fn read_status(summary: &Path) -> Option<String> {
    let text = std::fs::read_to_string(summary).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v.get("status")?.as_str().map(str::to_string)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fresh(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("delam-folder-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_live_lock_refuses_and_a_dropped_claim_releases_it() {
        let d = fresh("lock");
        let first = ResultsFolder::claim(&d, false).unwrap();
        let e = ResultsFolder::claim(&d, false).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        let text = e.to_string();
        assert!(
            text.contains("--out") && text.contains(&std::process::id().to_string()),
            "{text}"
        );
        drop(first);
        assert!(!d.join(LOCK).exists());
        ResultsFolder::claim(&d, false).unwrap();
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_dead_process_lock_is_taken_over_and_reported_with_a_running_summary() {
        let d = fresh("stale");
        std::fs::create_dir_all(&d).unwrap();
        // No process has pid u32::MAX - 1 (Linux pids are below 2^22).
        let dead = u32::MAX - 1;
        std::fs::write(d.join(LOCK), format!("{dead}\n")).unwrap();
        std::fs::write(d.join("summary.json"), r#"{"status": "running"}"#).unwrap();
        let e = ResultsFolder::claim(&d, false).unwrap_err().to_string();
        assert!(e.contains("killed") && e.contains(&dead.to_string()), "{e}");
        assert!(!d.join(LOCK).exists(), "the refused claim leaves no lock");
        let f = ResultsFolder::claim(&d, true).unwrap();
        assert!(
            !d.join("summary.json").exists(),
            "overwrite clears the folder"
        );
        drop(f);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_claim_dropped_while_the_summary_says_running_marks_it_failed() {
        let d = fresh("settle");
        let f = ResultsFolder::claim(&d, false).unwrap();
        std::fs::write(
            d.join("summary.json"),
            r#"{"status": "running", "notes": []}"#,
        )
        .unwrap();
        drop(f);
        assert_eq!(
            read_status(&d.join("summary.json")).as_deref(),
            Some("failed")
        );
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn foreign_files_are_never_cleared_and_mesh_pictures_are_kept() {
        let d = fresh("foreign");
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("thesis.tex"), "x").unwrap();
        let e = ResultsFolder::claim(&d, true).unwrap_err().to_string();
        assert!(e.contains("thesis.tex"), "{e}");
        assert!(d.join("thesis.tex").exists());
        std::fs::remove_file(d.join("thesis.tex")).unwrap();
        std::fs::write(d.join("mesh.vtu"), "x").unwrap();
        std::fs::write(d.join("summary.json"), "{}").unwrap();
        let f = ResultsFolder::claim(&d, true).unwrap();
        assert!(d.join("mesh.vtu").exists() && !d.join("summary.json").exists());
        drop(f);
        std::fs::remove_dir_all(&d).unwrap();
    }
}
