//! Input files read with a size cap: a case file or a mesh larger than any real one (or a
//! device such as `/dev/zero` that never ends) is refused after reading at most the cap, not
//! after exhausting the machine's memory.

use std::io::Read;
use std::path::Path;

use crate::error::io_reason;
use crate::{Error, Result};

/// Largest case file (TOML) read: 4 MiB (the shipped ones are a few kB).
pub const CASE_FILE_CAP: u64 = 4 << 20;

/// Largest Gmsh `.msh` file read: 1 GiB (about ten million nodes in ASCII).
pub const MESH_FILE_CAP: u64 = 1 << 30;

/// Read at most `cap` bytes of `path`; a longer file is bad input naming the file, `what` it
/// should be and the cap.
pub fn read_capped(path: &Path, cap: u64, what: &str) -> Result<Vec<u8>> {
    let bad = |message: String| Error::File {
        file: path.display().to_string(),
        message,
    };
    if path.is_dir() {
        return Err(bad(format!("cannot read it as {what}: it is a folder")));
    }
    let file = std::fs::File::open(path)
        .map_err(|e| bad(format!("cannot read {what}: {}", io_reason(&e))))?;
    let mut bytes = Vec::new();
    file.take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| bad(format!("cannot read {what}: {}", io_reason(&e))))?;
    if bytes.len() as u64 > cap {
        let size = if cap >= 1 << 20 {
            format!("{} MiB", cap >> 20)
        } else {
            format!("{cap} bytes")
        };
        return Err(bad(format!(
            "larger than {size}, the most delam reads as {what}"
        )));
    }
    Ok(bytes)
}

/// [`read_capped`] as UTF-8 text.
pub fn read_text_capped(path: &Path, cap: u64, what: &str) -> Result<String> {
    let bytes = read_capped(path, cap, what)?;
    String::from_utf8(bytes).map_err(|e| Error::File {
        file: path.display().to_string(),
        message: format!(
            "not text: {what} must be UTF-8 (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_endless_device_is_refused_at_the_cap() {
        let p = Path::new("/dev/zero");
        if !p.exists() {
            return;
        }
        let e = read_capped(p, 1 << 10, "a case file").unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("larger than 1024 bytes"), "{e}");
    }
}
