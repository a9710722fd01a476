//! Reading input files with a size cap, so that a wrong path (`/dev/zero`, a 200 MB log named
//! `.csv`) is one clear error and not an unbounded allocation. The caps are documented in
//! docs/design-file.md ("Input files").
//!
//! A regular file larger than its cap is refused from its metadata, before any byte is read; a
//! file without a size (a device, a pipe) is read up to the cap and refused beyond it.

use crate::Error;
use std::io::{BufRead, Read};
use std::path::Path;

/// Largest design or study file (TOML) [bytes]: 4 MiB, a thousand times the largest bundled one.
pub const MAX_TOML_BYTES: u64 = 4 << 20;
/// Largest torque table or K_T/K_Q table (CSV) [bytes]: 64 MiB, about a million rows.
pub const MAX_TABLE_BYTES: u64 = 64 << 20;
/// Longest header line of a CSV table [bytes].
pub const MAX_HEADER_BYTES: u64 = 64 << 10;

fn too_large(path: &Path, cap: u64, what: &str) -> Error {
    Error::io(
        path,
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "larger than the limit of {} MiB for {what}; is this the right file?",
                cap >> 20
            ),
        ),
    )
}

fn open(path: &Path, cap: u64, what: &str) -> Result<std::fs::File, Error> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let meta = file.metadata().map_err(|e| Error::io(path, e))?;
    if meta.is_dir() {
        return Err(Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("is a directory, not {what}"),
            ),
        ));
    }
    if meta.is_file() && meta.len() > cap {
        return Err(too_large(path, cap, what));
    }
    Ok(file)
}

/// The UTF-8 text of `path`, at most `cap` bytes; `what` names the kind of file in errors
/// ("a design file").
pub fn read_capped(path: &Path, cap: u64, what: &str) -> Result<String, Error> {
    let file = open(path, cap, what)?;
    let mut bytes = Vec::new();
    file.take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > cap {
        return Err(too_large(path, cap, what));
    }
    String::from_utf8(bytes).map_err(|e| {
        Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("not UTF-8 text ({e})"),
            ),
        )
    })
}

/// A CSV table: its first line is read alone (at most [`MAX_HEADER_BYTES`]) and handed to
/// `check_header`; only when it passes is the rest read (the whole file at most
/// [`MAX_TABLE_BYTES`]). Returns the whole text.
pub fn read_table_capped(
    path: &Path,
    what: &str,
    check_header: impl FnOnce(&str) -> Result<(), Error>,
) -> Result<String, Error> {
    let file = open(path, MAX_TABLE_BYTES, what)?;
    let mut reader = std::io::BufReader::new(file);
    let mut head = Vec::new();
    (&mut reader)
        .take(MAX_HEADER_BYTES)
        .read_until(b'\n', &mut head)
        .map_err(|e| Error::io(path, e))?;
    if !head.ends_with(b"\n") && head.len() as u64 >= MAX_HEADER_BYTES {
        return Err(Error::TableFile {
            source: None,
            path: path.to_path_buf(),
            line: Some(1),
            column: None,
            message: format!(
                "the header line is longer than {} KiB: not a table",
                MAX_HEADER_BYTES >> 10
            ),
        });
    }
    check_header(&String::from_utf8_lossy(&head))?;
    let mut rest = Vec::new();
    reader
        .take(MAX_TABLE_BYTES + 1 - head.len() as u64)
        .read_to_end(&mut rest)
        .map_err(|e| Error::io(path, e))?;
    head.extend_from_slice(&rest);
    if head.len() as u64 > MAX_TABLE_BYTES {
        return Err(too_large(path, MAX_TABLE_BYTES, what));
    }
    String::from_utf8(head).map_err(|e| {
        Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("not UTF-8 text ({e})"),
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_device_is_read_up_to_the_cap_only() {
        let e = read_capped(Path::new("/dev/zero"), 1 << 10, "a design file").unwrap_err();
        assert!(e.to_string().contains("limit"), "{e}");
        let e =
            read_table_capped(Path::new("/dev/zero"), "a torque table", |_| Ok(())).unwrap_err();
        assert!(e.to_string().contains("header line"), "{e}");
    }
}
