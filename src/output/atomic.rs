//! Atomic file writes: every file delam writes is first written under a temporary name in the
//! same folder and then renamed over its final name, so that a reader (or a run that is killed)
//! sees either the previous complete file or the new complete one, never half a file.
//!
//! The temporary name is `.{name}.{pid}.tmp{ext}`: hidden, unique to the process, and ending
//! with the final name's extension (image encoders choose the format from it).

use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// The temporary name beside `path` that [`publish`] renames over it.
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp{ext}", std::process::id()))
}

/// Rename the finished temporary file `tmp` over `path` (removing `tmp` if that fails).
pub fn publish(tmp: &Path, path: &Path) -> Result<()> {
    std::fs::rename(tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(tmp);
        cannot_write(path, &e)
    })
}

/// Write `bytes` to `path` atomically (temporary name, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_path(path);
    if let Err(e) = std::fs::write(&tmp, bytes) {
        let _ = std::fs::remove_file(&tmp);
        return Err(cannot_write(path, &e));
    }
    publish(&tmp, path)
}

/// Run `write` on the temporary path of `path`, then publish it; on an error the temporary
/// file is removed and `path` keeps its previous contents.
pub fn write_with(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let tmp = temp_path(path);
    if let Err(e) = write(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    publish(&tmp, path)
}

/// The error of a file that cannot be written, in the user's terms.
pub fn cannot_write(path: &Path, e: &std::io::Error) -> Error {
    Error::File {
        file: path.display().to_string(),
        message: format!("cannot write: {}", crate::error::io_reason(e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_keeps_the_old_file_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("delam-atomic-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.json");
        write_atomic(&path, b"old").unwrap();
        let e = write_with(&path, |_| Err(Error::Computation("stop".into()))).unwrap_err();
        assert!(e.to_string().contains("stop"));
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        write_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(
            names,
            vec![std::ffi::OsString::from("a.json")],
            "no temporary left"
        );
        assert!(temp_path(&path).to_string_lossy().ends_with(".tmp.json"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
