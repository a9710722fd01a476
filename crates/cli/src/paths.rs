//! Output paths that would overwrite an input, or another output of the same command, are
//! refused before anything is computed or written.
//!
//! Paths are compared in their resolved form (absolute, symlinks followed): an output file that
//! does not exist yet is its nearest existing ancestor, resolved, joined with the rest.

use std::path::{Path, PathBuf};

/// The absolute, symlink-free form of `p`, or of its nearest existing ancestor joined with
/// the rest (for a file not created yet; there `.` and `..` are applied to the path's text, as
/// creating the missing directories and then the file does).
pub(crate) fn resolved(p: &Path) -> PathBuf {
    use std::path::Component;
    let abs = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let parts: Vec<Component> = abs.components().collect();
    // the longest prefix that exists, resolved; the rest applied to its text
    for k in (1..=parts.len()).rev() {
        let prefix: PathBuf = parts[..k].iter().collect();
        let Ok(mut out) = prefix.canonicalize() else {
            continue;
        };
        for c in &parts[k..] {
            match c {
                Component::CurDir => {}
                Component::ParentDir => {
                    out.pop();
                }
                other => out.push(other.as_os_str()),
            }
        }
        return out;
    }
    abs
}

/// A file a command reads or writes, with what names it on the command line (`DESIGN`,
/// `--out`).
pub(crate) struct Named<'a> {
    /// The flag or argument that names the file.
    pub name: String,
    /// The file.
    pub path: &'a Path,
}

impl<'a> Named<'a> {
    pub(crate) fn new(name: impl Into<String>, path: &'a Path) -> Self {
        Self {
            name: name.into(),
            path,
        }
    }
}

/// `Err` naming both when an output resolves to an input or to an earlier output.
pub(crate) fn refuse_clashes(inputs: &[Named<'_>], outputs: &[Named<'_>]) -> anyhow::Result<()> {
    let ins: Vec<PathBuf> = inputs.iter().map(|n| resolved(n.path)).collect();
    let outs: Vec<PathBuf> = outputs.iter().map(|n| resolved(n.path)).collect();
    for (k, (o, out)) in outputs.iter().zip(&outs).enumerate() {
        if let Some((i, _)) = inputs.iter().zip(&ins).find(|(_, p)| *p == out) {
            return Err(rmct_study::Error::argument(
                &o.name,
                format!(
                    "{} is the input {} ({}): it would be overwritten; write the output elsewhere",
                    o.path.display(),
                    i.name,
                    i.path.display()
                ),
            )
            .into());
        }
        if let Some((e, _)) = outputs[..k].iter().zip(&outs).find(|(_, p)| *p == out) {
            return Err(rmct_study::Error::argument(
                &o.name,
                format!(
                    "{} is also the output {} ({}): give two different files",
                    o.path.display(),
                    e.name,
                    e.path.display()
                ),
            )
            .into());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_not_created_yet_resolves_through_its_parent() {
        let here = std::env::current_dir().unwrap().canonicalize().unwrap();
        assert_eq!(
            resolved(Path::new("./no/such/file.csv")),
            here.join("no/such/file.csv")
        );
        assert_eq!(
            resolved(Path::new("no/such/../../x.csv")),
            here.join("x.csv")
        );
        let design = Path::new("Cargo.toml");
        let same = here.join("Cargo.toml");
        let e = refuse_clashes(
            &[Named::new("DESIGN", design)],
            &[Named::new("--out", &same)],
        )
        .unwrap_err();
        assert!(e.to_string().contains("DESIGN"), "{e}");
        let e = refuse_clashes(
            &[],
            &[
                Named::new("--out", Path::new("x.csv")),
                Named::new("--plot", Path::new("./x.csv")),
            ],
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("--plot") && e.to_string().contains("--out"),
            "{e}"
        );
    }
}
