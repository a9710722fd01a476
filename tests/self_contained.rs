//! The repository is self-contained: code and docs cite `docs/references.md`, never a document
//! outside the repository (the shared folder, or numbered sections of a reference file not here),
//! and every repository path they cite (`crates/magnet/src/solve.rs`, `studies/x.toml`) exists.

use std::path::{Path, PathBuf};

fn walk(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if p.is_dir() {
            if name != "target" && !name.starts_with('.') {
                walk(&p, out);
            }
        } else if ["rs", "md", "toml", "py"]
            .iter()
            .any(|x| name.ends_with(&format!(".{x}")))
        {
            out.push(p);
        }
    }
}

#[test]
fn no_citation_of_documents_outside_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for d in [
        "crates", "src", "docs", "tests", "geometry", "studies", "benches",
    ] {
        if root.join(d).is_dir() {
            walk(&root.join(d), &mut files);
        }
    }
    files.push(root.join("README.md"));
    files.push(root.join("ARCHITECTURE.md"));
    let this = Path::new(file!()).file_name().unwrap();
    let (a, b) = ("REFER", "ENCE");
    let (up, shared) = ("../", "shared");
    let banned = [format!("{a}{b}"), format!("{up}{shared}")];
    let mut hits = Vec::new();
    for f in &files {
        if f.file_name() == Some(this) {
            continue;
        }
        let text = std::fs::read_to_string(f).unwrap_or_default();
        for (i, line) in text.lines().enumerate() {
            if banned.iter().any(|b| line.contains(b.as_str())) {
                hits.push(format!("{}:{}: {line}", f.display(), i + 1));
            }
        }
    }
    assert!(
        hits.is_empty(),
        "cite docs/references.md instead:\n{}",
        hits.join("\n")
    );
    assert!(root.join("docs/references.md").is_file());
}

/// Top-level folders of the repository: a citation is a path that starts with one of them.
const TOP_DIRS: [&str; 11] = [
    "crates",
    "docs",
    "tests",
    "geometry",
    "studies",
    "benches",
    "examples",
    "src",
    "fuzz",
    "validation",
    "python",
];

/// Cited paths that name what a command creates, not a file of the repository: the fuzz
/// corpus and artefacts (`cargo fuzz`), and the virtual study file of the fuzz harness.
const GENERATED: [&str; 3] = ["fuzz/corpus", "fuzz/artifacts", "studies/fuzz.toml"];

/// The repository paths cited in `line`: words that start with a top-level folder and a `/`,
/// not inside a longer path, without a trailing `.`/`,`/`:`, and not a pattern or placeholder
/// (`*`, `<…>`, `{…}`, an all-capitals part such as `NAME` or `DIR`, other than `README`).
fn cited_paths(line: &str) -> Vec<String> {
    let is_path = |c: char| c.is_ascii_alphanumeric() || "_./-".contains(c);
    let bytes: Vec<char> = line.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts = i == 0 || !(is_path(bytes[i - 1]) || "<>{}".contains(bytes[i - 1]));
        let rest: String = bytes[i..].iter().collect();
        let top = TOP_DIRS
            .iter()
            .find(|d| starts && rest.starts_with(&format!("{d}/")));
        if let Some(_d) = top {
            let mut j = i;
            while j < bytes.len() && is_path(bytes[j]) {
                j += 1;
            }
            let next = bytes.get(j).copied().unwrap_or(' ');
            let word: String = bytes[i..j].iter().collect();
            let word = word.trim_end_matches(['.', ',', ':', '-']).to_string();
            let placeholder = word.split('/').any(|part| {
                let stem = part.split('.').next().unwrap_or("");
                stem.len() > 1
                    && stem.chars().all(|c| c.is_ascii_uppercase() || c == '_')
                    && !["README", "ARCHITECTURE"].contains(&stem)
            });
            if !"*<{".contains(next) && !placeholder && word.contains('/') {
                out.push(word);
            }
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// Whether a cited `path` names a file or folder, from the repository root, the citing file's
/// crate (or folder), or any crate (`examples/x.rs` "in `crates/magnet`").
fn resolves(root: &Path, citing: &Path, path: &str) -> bool {
    if GENERATED.iter().any(|g| path.starts_with(g)) {
        return true;
    }
    let mut bases: Vec<PathBuf> = vec![root.to_path_buf()];
    let mut dir = citing.parent();
    while let Some(d) = dir {
        if !d.starts_with(root) {
            break;
        }
        bases.push(d.to_path_buf());
        dir = d.parent();
    }
    if let Ok(crates) = std::fs::read_dir(root.join("crates")) {
        bases.extend(crates.flatten().map(|e| e.path()));
    }
    bases.iter().any(|b| b.join(path).exists())
}

/// The citations of files in `files` that name no path of the repository, as `file:line: path`.
fn missing_citations(root: &Path, files: &[PathBuf]) -> Vec<String> {
    let mut hits = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(f).unwrap_or_default();
        for (i, line) in text.lines().enumerate() {
            for p in cited_paths(line) {
                if !resolves(root, f, &p) {
                    hits.push(format!("{}:{}: {p}", f.display(), i + 1));
                }
            }
        }
    }
    hits
}

#[test]
fn every_cited_repository_path_exists() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for d in TOP_DIRS {
        if root.join(d).is_dir() {
            walk(&root.join(d), &mut files);
        }
    }
    files.push(root.join("README.md"));
    files.push(root.join("ARCHITECTURE.md"));
    files.push(root.join("Cargo.toml"));
    let this = Path::new(file!()).file_name().unwrap();
    files.retain(|f| f.file_name() != Some(this));
    let hits = missing_citations(root, &files);
    assert!(
        hits.is_empty(),
        "cited paths that do not exist:\n{}",
        hits.join("\n")
    );
}

#[test]
fn a_citation_of_a_missing_file_is_caught() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let doc = dir.path().join("note.md");
    std::fs::write(
        &doc,
        "See `crates/magnet/src/solve.rs` and crates/magnet/src/no_such_module.rs, \
         docs/models.md, `studies/NAME.toml`, out/x and geometry/*.toml.\n\
         The example examples/mesh_speed.rs (in crates/magnet), then docs/gone.md.\n",
    )
    .unwrap();
    let hits = missing_citations(root, &[doc]);
    assert_eq!(hits.len(), 2, "{hits:?}");
    assert!(
        hits[0].ends_with(":1: crates/magnet/src/no_such_module.rs"),
        "{hits:?}"
    );
    assert!(hits[1].ends_with(":2: docs/gone.md"), "{hits:?}");
    assert_eq!(
        cited_paths("(`tests/data/fem/a.csv`, crates/x/y.rs:12)."),
        ["tests/data/fem/a.csv", "crates/x/y.rs"]
    );
}
