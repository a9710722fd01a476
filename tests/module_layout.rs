//! The layout has no module cycle: within each crate, the graph of top-level modules (an edge
//! m → n when code in m, outside comments, names `crate::n` or `super::n` at the top level)
//! is acyclic. A submodule directory (`export/`, or a group of crates/study such as `spec/`)
//! counts as one module. The study crate's groups are layered as ARCHITECTURE.md shows.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Top-level module of a source file: `a.rs` → `a`, `a/b.rs` → `a`, `lib.rs` → `lib`.
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel
        .components()
        .next()
        .unwrap()
        .as_os_str()
        .to_string_lossy();
    first.trim_end_matches(".rs").to_string()
}

fn rs_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            rs_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Module graph of one crate's `src/`.
fn graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut files = Vec::new();
    rs_files(src, &mut files);
    let modules: BTreeSet<String> = files.iter().map(|f| module_of(src, f)).collect();
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for f in &files {
        let m = module_of(src, f);
        let top_level = f.parent() == Some(src);
        let text = std::fs::read_to_string(f).unwrap();
        let mut in_tests = false;
        for line in text.lines() {
            let code = line.split("//").next().unwrap_or("");
            if code.trim_start().starts_with("#[cfg(test)]") {
                in_tests = true; // unit tests may use anything of the crate
            }
            if in_tests {
                continue;
            }
            let mut refs: Vec<&str> = Vec::new();
            for (i, _) in code.match_indices("crate::") {
                refs.push(&code[i + 7..]);
            }
            if top_level {
                for (i, _) in code.match_indices("super::") {
                    refs.push(&code[i + 7..]);
                }
            }
            for r in refs {
                let name: String = r
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if name != m && modules.contains(&name) && name != "lib" {
                    g.entry(m.clone()).or_default().insert(name);
                }
            }
        }
    }
    g
}

/// A cycle of the graph, if any (depth-first search).
fn cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        stack: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = stack.iter().position(|s| s == n) {
            let mut c = stack[i..].to_vec();
            c.push(n.to_string());
            return Some(c);
        }
        if done.contains(n) {
            return None;
        }
        stack.push(n.to_string());
        for m in g.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, g, stack, done) {
                return Some(c);
            }
        }
        stack.pop();
        done.insert(n.to_string());
        None
    }
    let mut done = BTreeSet::new();
    for n in g.keys() {
        if let Some(c) = visit(n, g, &mut Vec::new(), &mut done) {
            return Some(c);
        }
    }
    None
}

#[test]
fn no_module_cycle_in_any_crate() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates");
    let mut cycles = Vec::new();
    for e in std::fs::read_dir(&root).unwrap().flatten() {
        let src = e.path().join("src");
        if src.is_dir() {
            if let Some(c) = cycle(&graph(&src)) {
                cycles.push(format!(
                    "{}: {}",
                    e.file_name().to_string_lossy(),
                    c.join(" -> ")
                ));
            }
        }
    }
    assert!(cycles.is_empty(), "module cycles:\n{}", cycles.join("\n"));
}

#[test]
fn the_cycle_check_finds_a_cycle() {
    let mut g = BTreeMap::new();
    g.insert("a".to_string(), BTreeSet::from(["b".to_string()]));
    g.insert("b".to_string(), BTreeSet::from(["a".to_string()]));
    assert!(cycle(&g).is_some());
    g.insert("b".to_string(), BTreeSet::new());
    assert!(cycle(&g).is_none());
}

/// crates/study's groups in layer order (ARCHITECTURE.md): each may use only those before it.
const STUDY_LAYERS: [&str; 10] = [
    "error", "number", "model", "spec", "evaluate", "output", "run", "optimize", "commands", "lib",
];

#[test]
fn the_study_groups_are_layered_as_documented() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/study/src");
    let g = graph(&src);
    let rank = |m: &str| STUDY_LAYERS.iter().position(|l| *l == m);
    let mut wrong = Vec::new();
    for (m, uses) in &g {
        let r = rank(m).unwrap_or_else(|| panic!("module `{m}` is in no layer"));
        for n in uses {
            if rank(n).is_none_or(|k| k >= r) {
                wrong.push(format!("{m} -> {n}"));
            }
        }
    }
    assert!(wrong.is_empty(), "edges against the layers: {wrong:?}");
    // the check sees the groups' edges
    assert!(
        g["spec"].contains("model") && g["run"].contains("output"),
        "{g:?}"
    );
}
