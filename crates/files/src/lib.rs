//! Writing files so that a crash or a full disk never loses what was there before: write a
//! temporary file beside the target, sync it, then rename it over the target. And one way to
//! show such an error to a person with its causes, [`error_chain`].

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A failed atomic write: what was being done and the I/O error. The original file, if any, is
/// untouched.
#[derive(Debug, thiserror::Error)]
#[error("{action}")]
pub struct WriteError {
    pub action: &'static str,
    #[source]
    pub source: std::io::Error,
}

impl WriteError {
    fn new(action: &'static str, source: std::io::Error) -> Self {
        Self { action, source }
    }
}

/// Temp file + fsync + rename + directory fsync. On failure the temp file is removed and the
/// target is untouched.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = path.file_name().ok_or_else(|| {
        WriteError::new(
            "cannot write",
            std::io::Error::other("the path names no file"),
        )
    })?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(file_name);
    tmp_name.push(format!(".tmp-{}", std::process::id()));
    let tmp = dir.join(tmp_name);

    let result = (|| {
        let mut f = fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .open(&tmp)
            .map_err(|e| WriteError::new("cannot create a temporary file", e))?;
        f.write_all(bytes)
            .map_err(|e| WriteError::new("cannot write", e))?;
        f.sync_all()
            .map_err(|e| WriteError::new("cannot sync", e))?;
        drop(f);
        fs::rename(&tmp, path).map_err(|e| WriteError::new("cannot replace", e))?;
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
        return result;
    }
    // Make the rename itself durable; not all platforms can open a directory, so best effort.
    if let Ok(d) = fs::File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// An error and its sources as one line (`a: b: c`), for the places that show an error to a
/// person without `anyhow` (the window's status line, a batch's report of failed runs).
pub fn error_chain(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut source = error.source();
    while let Some(cause) = source {
        text.push_str(": ");
        text.push_str(&cause.to_string());
        source = cause.source();
    }
    text
}
