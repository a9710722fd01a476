//! The layout has no module cycle and no upward import. Within each crate, the graph of modules
//! is built at every depth (`a.rs` and `a/mod.rs` are `a`, `a/b.rs` is `a::b`): an edge m → n
//! when code in m, outside comments and unit tests, names a path (`crate::…`, `super::…`,
//! `self::…`, with `{…}` groups) whose longest module prefix is n; a name re-exported by the
//! crate root (`pub use a::b::Item;` in lib.rs) counts as its module's. The checks:
//! - no cycle among the modules of any crate, at any depth;
//! - no upward import: in the study crate, no module uses one of a group (top-level module)
//!   after its own in the layers of ARCHITECTURE.md (such as `model::models` →
//!   `commands::csv_out`). A child's use of its own parent (`super::Item`) is the parent's scope, not a
//!   layer: it is allowed.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// A module path: `["model", "hydro"]`; the crate root is `[]`.
type ModPath = Vec<String>;
/// Module graph: each module and the modules it uses.
type Graph = BTreeMap<ModPath, BTreeSet<ModPath>>;

/// Module of a source file: `a.rs` and `a/mod.rs` → `a`, `a/b.rs` → `a::b`, `lib.rs` → root.
fn module_of(src: &Path, file: &Path) -> ModPath {
    let rel = file.strip_prefix(src).unwrap();
    let mut parts: ModPath = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().unwrap();
    let stem = last.trim_end_matches(".rs");
    if !(stem == "mod" || (parts.is_empty() && (stem == "lib" || stem == "main"))) {
        parts.push(stem.to_string());
    }
    parts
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

fn ident(s: &str) -> String {
    s.chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect()
}

/// The paths named at the start of `rest` (the text after `crate::`, `super::` or `self::`):
/// `a::b::C` → `[a, b, C]`; `a::{b, c::D}` → `[a, b]`, `[a, c, D]`.
fn paths_at(rest: &str) -> Vec<Vec<String>> {
    let mut prefix = Vec::new();
    let mut s = rest;
    loop {
        if let Some(group) = s.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            return group[..end]
                .split(',')
                .map(|item| {
                    let mut p = prefix.clone();
                    p.extend(paths_at(item.trim()).into_iter().next().unwrap_or_default());
                    p
                })
                .collect();
        }
        let name = ident(s);
        if name.is_empty() {
            return vec![prefix];
        }
        s = &s[name.len()..];
        prefix.push(name);
        match s.strip_prefix("::") {
            Some(r) => s = r,
            None => return vec![prefix],
        }
    }
}

/// The longest prefix of `path` that is a module (the root when none is).
fn longest_module(path: &[String], modules: &BTreeSet<ModPath>) -> ModPath {
    (0..=path.len())
        .rev()
        .map(|n| path[..n].to_vec())
        .find(|p| modules.contains(p))
        .unwrap_or_default()
}

/// `pub use a::b::Item;` and `pub use a::{b::C, D};` of the root file: item name → module.
fn root_reexports(root_text: &str, modules: &BTreeSet<ModPath>) -> BTreeMap<String, ModPath> {
    let mut out = BTreeMap::new();
    for line in root_text.lines() {
        let Some(rest) = line.trim().strip_prefix("pub use ") else {
            continue;
        };
        let rest = rest.trim_end_matches(';');
        for p in paths_at(rest) {
            if let Some(name) = p.last() {
                out.insert(name.clone(), longest_module(&p, modules));
            }
        }
    }
    out
}

/// Module graph of one crate's `src/` (unit tests left out: they may use anything).
fn graph(src: &Path) -> Graph {
    let mut files = Vec::new();
    rs_files(src, &mut files);
    let modules: BTreeSet<ModPath> = files.iter().map(|f| module_of(src, f)).collect();
    let root_text = ["lib.rs", "main.rs"]
        .iter()
        .find_map(|f| std::fs::read_to_string(src.join(f)).ok())
        .unwrap_or_default();
    let reexports = root_reexports(&root_text, &modules);
    let mut g = Graph::new();
    for f in &files {
        let m = module_of(src, f);
        g.entry(m.clone()).or_default();
        if m.last().is_some_and(|l| l == "tests") {
            continue; // a unit-test module in its own file
        }
        let text = std::fs::read_to_string(f).unwrap();
        for line in text.lines() {
            let code = line.split("//").next().unwrap_or("");
            if code.trim_start().starts_with("#[cfg(test)]") {
                break; // unit tests may use anything of the crate
            }
            for uses in uses_of(code, &m) {
                let mut n = longest_module(&uses, &modules);
                if n.is_empty() {
                    if let Some(target) = uses.first().and_then(|i| reexports.get(i)) {
                        n = target.clone();
                    }
                }
                if n != m {
                    g.get_mut(&m).unwrap().insert(n);
                }
            }
        }
    }
    g
}

/// The absolute paths that a line of code in module `m` names.
fn uses_of(code: &str, m: &ModPath) -> Vec<ModPath> {
    let mut out = Vec::new();
    for (i, _) in code.match_indices("crate::") {
        if code[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_' || c == '$') {
            continue; // `rmct_crate::`, `$crate::`
        }
        out.extend(paths_at(&code[i + 7..]));
    }
    for (i, _) in code.match_indices("super::") {
        if code[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_' || c == ':') {
            continue; // counted with the `super::super::` that starts it
        }
        let mut rest = &code[i..];
        let mut base = m.clone();
        while let Some(r) = rest.strip_prefix("super::") {
            base.pop();
            rest = r;
        }
        for p in paths_at(rest) {
            let mut abs = base.clone();
            abs.extend(p);
            out.push(abs);
        }
    }
    for (i, _) in code.match_indices("self::") {
        if code[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_' || c == ':') {
            continue;
        }
        for p in paths_at(&code[i + 6..]) {
            let mut abs = m.clone();
            abs.extend(p);
            out.push(abs);
        }
    }
    out
}

/// A cycle of the graph, if any (depth-first search).
fn cycle<N: Ord + Clone>(g: &BTreeMap<N, BTreeSet<N>>) -> Option<Vec<N>> {
    fn visit<N: Ord + Clone>(
        n: &N,
        g: &BTreeMap<N, BTreeSet<N>>,
        stack: &mut Vec<N>,
        done: &mut BTreeSet<N>,
    ) -> Option<Vec<N>> {
        if let Some(i) = stack.iter().position(|s| s == n) {
            let mut c = stack[i..].to_vec();
            c.push(n.clone());
            return Some(c);
        }
        if done.contains(n) {
            return None;
        }
        stack.push(n.clone());
        for m in g.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, g, stack, done) {
                return Some(c);
            }
        }
        stack.pop();
        done.insert(n.clone());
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

fn show(p: &ModPath) -> String {
    if p.is_empty() {
        "crate".into()
    } else {
        p.join("::")
    }
}

fn crates() -> Vec<(String, Graph)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates");
    let mut out = Vec::new();
    for e in std::fs::read_dir(&root).unwrap().flatten() {
        let src = e.path().join("src");
        if src.is_dir() {
            out.push((e.file_name().to_string_lossy().into_owned(), graph(&src)));
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

#[test]
fn no_module_cycle_in_any_crate() {
    let mut cycles = Vec::new();
    for (name, g) in crates() {
        if let Some(c) = cycle(&g) {
            let c: Vec<String> = c.iter().map(show).collect();
            cycles.push(format!("{name}: {}", c.join(" -> ")));
        }
    }
    assert!(cycles.is_empty(), "module cycles:\n{}", cycles.join("\n"));
}

/// The edges of `g` against `layers` (a module may use only modules of groups before its own,
/// and of its own group); a module in no layer is an error too.
fn against_layers(g: &Graph, layers: &[&str]) -> Vec<String> {
    let rank = |m: &ModPath| m.first().and_then(|t| layers.iter().position(|l| l == t));
    let mut wrong = Vec::new();
    for (m, uses) in g {
        let Some(r) = rank(m) else {
            if !m.is_empty() {
                wrong.push(format!("module `{}` is in no layer", show(m)));
            }
            continue;
        };
        for n in uses {
            if n.first() != m.first() && rank(n).is_none_or(|k| k >= r) {
                wrong.push(format!("{} -> {}", show(m), show(n)));
            }
        }
    }
    wrong
}

fn p(s: &str) -> ModPath {
    s.split("::")
        .filter(|x| !x.is_empty())
        .map(str::to_string)
        .collect()
}

#[test]
fn the_checks_see_nested_paths_and_can_fail() {
    let mut g = BTreeMap::new();
    g.insert("a".to_string(), BTreeSet::from(["b".to_string()]));
    g.insert("b".to_string(), BTreeSet::from(["a".to_string()]));
    assert!(cycle(&g).is_some());
    g.insert("b".to_string(), BTreeSet::new());
    assert!(cycle(&g).is_none());
    // a nested cycle through a group, as model::models -> commands::csv_out -> model::hydro
    let modules: BTreeSet<ModPath> = [
        "",
        "model",
        "model::models",
        "model::hydro",
        "commands",
        "commands::csv_out",
    ]
    .iter()
    .map(|s| p(s))
    .collect();
    let m = p("model::models");
    let uses = uses_of("let b = crate::commands::csv_out::PIPELINE_BLOCK;", &m);
    assert_eq!(longest_module(&uses[0], &modules), p("commands::csv_out"));
    let back = uses_of(
        "use super::super::model::{hydro::f, models};",
        &p("commands::csv_out"),
    );
    let targets: Vec<ModPath> = back.iter().map(|u| longest_module(u, &modules)).collect();
    assert_eq!(targets, [p("model::hydro"), p("model::models")]);
    let mut g = Graph::new();
    g.insert(m.clone(), BTreeSet::from([p("commands::csv_out")]));
    g.insert(p("commands::csv_out"), BTreeSet::from([p("model::hydro")]));
    g.insert(p("model::hydro"), BTreeSet::from([m.clone()]));
    assert!(cycle(&g).is_some());
    // an upward import against the layers, found through the nested path
    let mut g = Graph::new();
    g.insert(
        m.clone(),
        BTreeSet::from([longest_module(&uses[0], &modules)]),
    );
    g.insert(p("commands::csv_out"), BTreeSet::from([p("model::hydro")]));
    assert_eq!(
        against_layers(&g, &["model", "commands"]),
        ["model::models -> commands::csv_out"]
    );
    // a child's use of its parent resolves to the parent
    let up = uses_of("use super::Thing;", &p("model::hydro"));
    assert_eq!(longest_module(&up[0], &modules), p("model"));
    // the root's re-exports resolve to their modules
    let r = root_reexports(
        "pub use model::hydro::{Load, f};\npub use commands::csv_out::Csv;",
        &modules,
    );
    assert_eq!(r["Load"], p("model::hydro"));
    assert_eq!(r["Csv"], p("commands::csv_out"));
}

/// crates/study's groups in layer order (ARCHITECTURE.md): each may use only those before it.
const STUDY_LAYERS: [&str; 9] = [
    "error", "number", "model", "spec", "evaluate", "output", "run", "optimize", "commands",
];

#[test]
fn the_study_groups_are_layered_as_documented() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/study/src");
    let g = graph(&src);
    let wrong = against_layers(&g, &STUDY_LAYERS);
    assert!(wrong.is_empty(), "edges against the layers: {wrong:?}");
    // the check sees the groups' nested edges
    let uses = |from: &str, to: &str| {
        g.iter().any(|(m, n)| {
            m.first().is_some_and(|t| t == from) && n.iter().any(|n| n.len() > 1 && n[0] == to)
        })
    };
    assert!(uses("spec", "model") && uses("run", "output"), "{g:?}");
}
