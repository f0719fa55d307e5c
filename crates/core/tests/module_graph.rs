//! The layout of the crate's modules, read from its sources: the `use crate::` lines of the
//! library code (each file up to its `#[cfg(test)]` module) must not form an import circle
//! between modules (files). A module's use of a module inside it, or of the module it is
//! inside, is no edge: a folder module's files use each other's items freely.
//!
//! Run with `cargo test -p shapemorph-core --test module_graph`; on failure it names the
//! modules of the circle.

use std::collections::BTreeMap;
use std::path::Path;

/// Every source file of `dir` as (module path, library text), `lib.rs` as the root `""`.
fn modules(dir: &Path, prefix: &str, out: &mut BTreeMap<String, String>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("src is readable")
        .map(|e| e.expect("a directory entry").path())
        .collect();
    entries.sort();
    for path in entries {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            modules(&path, &join(prefix, &name), out);
        } else if let Some(stem) = name.strip_suffix(".rs") {
            let module = match stem {
                "lib" | "mod" => prefix.to_owned(),
                _ => join(prefix, stem),
            };
            let text = std::fs::read_to_string(&path).expect("a readable source");
            let library = match text.find("\n#[cfg(test)]") {
                Some(at) => text[..at].to_owned(),
                None => text,
            };
            out.insert(module, library);
        }
    }
}

fn join(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_owned()
    } else {
        format!("{prefix}::{name}")
    }
}

/// The paths a `use` tree names, braces expanded: `a::{b, c::{d}}` gives `a::b`, `a::c::d`.
fn expand(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        let path = tree.split(" as ").next().unwrap_or("").trim();
        return vec![path.to_owned()];
    };
    let (head, rest) = (tree[..open].trim_end_matches("::"), &tree[open + 1..]);
    let body = rest.strip_suffix('}').unwrap_or(rest);
    let (mut parts, mut depth, mut start) = (Vec::new(), 0usize, 0usize);
    for (k, ch) in body.char_indices() {
        match ch {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&body[start..k]);
                start = k + 1;
            }
            _ => {}
        }
    }
    parts.push(&body[start..]);
    parts
        .into_iter()
        .filter(|p| !p.trim().is_empty())
        .flat_map(expand)
        .map(|p| {
            if head.is_empty() {
                p
            } else {
                format!("{head}::{p}")
            }
        })
        .collect()
}

/// The modules each module's `use crate::` lines name (outside its own family).
fn graph(sources: &BTreeMap<String, String>) -> BTreeMap<String, Vec<String>> {
    let family = |a: &str, b: &str| {
        a == b || b.starts_with(&format!("{a}::")) || a.starts_with(&format!("{b}::"))
    };
    let mut edges = BTreeMap::new();
    for (module, text) in sources {
        let mut to = Vec::new();
        let code: String = text
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        let mut rest = code.as_str();
        while let Some(at) = rest.find("use crate::") {
            let tail = &rest[at + "use crate::".len()..];
            let end = tail.find(';').unwrap_or(tail.len());
            for path in expand(&tail[..end]) {
                // The longest prefix of the path that is a module of the crate.
                let segments: Vec<&str> = path.split("::").collect();
                let target = (1..=segments.len())
                    .rev()
                    .map(|k| segments[..k].join("::"))
                    .find(|m| sources.contains_key(m));
                if let Some(target) = target {
                    if !family(module, &target) && !to.contains(&target) {
                        to.push(target);
                    }
                }
            }
            rest = &tail[end..];
        }
        to.sort();
        edges.insert(module.clone(), to);
    }
    edges
}

/// A circle of the graph (as a list of modules, the first repeated at the end), if any.
fn circle(edges: &BTreeMap<String, Vec<String>>) -> Option<Vec<String>> {
    #[derive(Clone, Copy, PartialEq)]
    enum State {
        New,
        Open,
        Done,
    }
    fn visit(
        m: &str,
        edges: &BTreeMap<String, Vec<String>>,
        state: &mut BTreeMap<String, State>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(m.to_owned(), State::Open);
        stack.push(m.to_owned());
        for next in edges.get(m).into_iter().flatten() {
            match state.get(next).copied().unwrap_or(State::New) {
                State::Open => {
                    let from = stack.iter().position(|s| s == next).unwrap();
                    let mut c = stack[from..].to_vec();
                    c.push(next.clone());
                    return Some(c);
                }
                State::New => {
                    if let Some(c) = visit(next, edges, state, stack) {
                        return Some(c);
                    }
                }
                State::Done => {}
            }
        }
        stack.pop();
        state.insert(m.to_owned(), State::Done);
        None
    }
    let mut state = BTreeMap::new();
    for m in edges.keys() {
        if state.get(m).copied().unwrap_or(State::New) == State::New {
            if let Some(c) = visit(m, edges, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn the_use_lines_of_the_core_form_no_circle() {
    let mut sources = BTreeMap::new();
    modules(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        "",
        &mut sources,
    );
    assert!(sources.len() > 10, "the sources were found");
    let edges = graph(&sources);
    if let Some(c) = circle(&edges) {
        panic!("an import circle: {}", c.join(" -> "));
    }
}

#[test]
fn the_checker_finds_a_circle_and_expands_use_trees() {
    assert_eq!(
        expand("a::{b, c::{d, e as f}}"),
        ["a::b", "a::c::d", "a::c::e"]
    );
    let src = |s: &str| s.to_owned();
    let mut sources = BTreeMap::from([
        (src(""), src("mod a; mod b; mod c;")),
        (src("a"), src("use crate::b::{X, Y};")),
        (src("b"), src("use crate::c::Z;\nuse crate::a::inner::W;")),
        (src("a::inner"), src("use crate::a::V;")),
        (src("c"), src("// use crate::a;")),
    ]);
    let edges = graph(&sources);
    assert_eq!(edges["a"], ["b"]);
    assert_eq!(edges["b"], ["a::inner", "c"]);
    assert!(edges["c"].is_empty() && edges["a::inner"].is_empty());
    // A module's use of its own folder's modules is no edge: no circle yet.
    assert_eq!(circle(&edges), None);
    sources.insert(src("c"), src("pub(crate) use crate::{a::X as Y, b};"));
    let c = circle(&graph(&sources)).expect("a circle");
    assert_eq!(c, ["a", "b", "c", "a"]);
}
