//! The layout rule of the README's architecture section: inside each crate, no module imports
//! a module that imports it back, directly or through others. Read from the sources, test
//! modules and comments left out.
//!
//! Every module that has submodules is checked on its own level: the crate root among its
//! top-level modules (the root itself is no node: its re-exports are followed to the module
//! that defines the item), and each folder module (`a/mod.rs` with `a/b.rs`, ...) among its
//! children and itself (`a/mod.rs` is a node: a child that imports `super::Item` defined
//! there imports it). A file imports what its paths name: `crate::...`, `super::...` (the
//! parent module or a sibling), `self::...`, and paths beginning with one of its own
//! submodules (`use rk::stage;` in `a/mod.rs`); a name brought in by a `use` (or `pub use`)
//! is followed to where it comes from.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module path below the crate root (`[]` is the root, `["dop853", "rk"]` is `dop853::rk`).
type ModPath = Vec<String>;

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn ident(text: &str) -> String {
    text.trim_start()
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect()
}

/// The index of the `}` that closes the `{` at `open`.
fn closing_brace(text: &str, open: usize) -> usize {
    let mut depth = 0;
    for (i, c) in text[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return open + i;
                }
            }
            _ => {}
        }
    }
    text.len()
}

/// The code of a file without `//` comments and without its `#[cfg(test)]` items; and the
/// names of the modules declared under `#[cfg(test)]` (their files are test code too).
fn code(text: &str) -> (String, BTreeSet<String>) {
    let text = text
        .lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let mut out = String::new();
    let mut test_mods = BTreeSet::new();
    let mut rest = text.as_str();
    const ATTR: &str = "#[cfg(test)]";
    while let Some(i) = rest.find(ATTR) {
        out.push_str(&rest[..i]);
        let after = &rest[i + ATTR.len()..];
        // The item: up to its `;` where that comes before any `{`, else its `{...}` block.
        let end = match (after.find(';'), after.find('{')) {
            (Some(s), b) if b.is_none_or(|b| s < b) => s + 1,
            (_, Some(b)) => (closing_brace(after, b) + 1).min(after.len()),
            _ => after.len(),
        };
        let item = after[..end].trim_start();
        let item = item
            .strip_prefix("pub ")
            .or_else(|| item.strip_prefix("pub(crate) "))
            .unwrap_or(item);
        if let Some(name) = item.strip_prefix("mod ") {
            test_mods.insert(ident(name));
        }
        rest = &after[end..];
    }
    out.push_str(rest);
    (out, test_mods)
}

/// The paths of a use tree (or an expression path) at the start of `text`: `a::b::{c, d::e}`
/// gives `a::b::c` and `a::b::d::e`, `a::*` gives `a::*`; a segment `self` in a group names
/// the group's own path. Stops at the first character that continues no path.
fn tree(text: &str) -> Vec<Vec<String>> {
    let mut segs = Vec::new();
    let mut rest = text.trim_start();
    loop {
        if let Some(group) = rest.strip_prefix('{') {
            let end = closing_brace(rest, 0);
            let inner = &group[..end.saturating_sub(1).min(group.len())];
            let mut out = Vec::new();
            let mut depth = 0;
            let mut start = 0;
            for (i, c) in inner.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.extend(sub_tree(&segs, &inner[start..i]));
                        start = i + 1;
                    }
                    _ => {}
                }
            }
            out.extend(sub_tree(&segs, &inner[start..]));
            return out;
        }
        if rest.starts_with('*') {
            segs.push("*".to_string());
            return vec![segs];
        }
        let seg = ident(rest);
        if seg.is_empty() {
            return if segs.is_empty() { vec![] } else { vec![segs] };
        }
        rest = rest.trim_start()[seg.len()..].trim_start();
        segs.push(seg);
        match rest.strip_prefix("::") {
            Some(r) => rest = r.trim_start(),
            None => return vec![segs],
        }
    }
}

/// One member of a group: its paths behind `prefix`.
fn sub_tree(prefix: &[String], member: &str) -> Vec<Vec<String>> {
    if member.trim().is_empty() {
        return vec![];
    }
    tree(member)
        .into_iter()
        .map(|p| {
            let mut full = prefix.to_vec();
            full.extend(p.into_iter().filter(|s| s != "self"));
            full
        })
        .collect()
}

/// Whether the match at `i` in `text` begins a path (not `x_crate::` or `a::super::`).
fn starts_path(text: &str, i: usize) -> bool {
    let b = text.as_bytes();
    i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b':')
}

/// The paths the code of module `module` names, as paths from the crate root: those after
/// `crate::`, `self::`, `super::` (repeated), and those that begin with one of `children`
/// (the module's own submodules).
fn paths(code: &str, module: &[String], children: &BTreeSet<String>) -> Vec<ModPath> {
    let mut out = Vec::new();
    let mut heads: Vec<(usize, String)> = Vec::new();
    for head in ["crate::", "self::", "super::"] {
        heads.extend(code.match_indices(head).map(|(i, m)| (i, m.to_string())));
    }
    for child in children {
        let head = format!("{child}::");
        heads.extend(code.match_indices(&head).map(|(i, _)| (i, head.clone())));
    }
    for (i, head) in heads {
        if !starts_path(code, i) {
            continue;
        }
        let mut base: ModPath = if head == "crate::" {
            vec![]
        } else {
            module.to_vec()
        };
        let mut rest = &code[i..];
        if head == "super::" {
            while let Some(r) = rest.strip_prefix("super::") {
                if base.pop().is_none() {
                    break;
                }
                rest = r;
            }
        } else if head == "crate::" || head == "self::" {
            rest = &rest[head.len()..];
        }
        for p in tree(rest) {
            let mut full = base.clone();
            full.extend(p.into_iter().filter(|s| s != "self"));
            out.push(full);
        }
    }
    out
}

/// Whether `before`, the text of a statement before a `use `, makes it a `use` declaration
/// (nothing but a visibility after the previous item or attribute).
fn is_use_decl(before: &str) -> bool {
    let mut b = before.trim_end();
    if let Some(r) = b.strip_suffix("pub") {
        b = r.trim_end();
    } else if b.ends_with(')') {
        if let Some(i) = b.rfind("pub(") {
            b = b[..i].trim_end();
        }
    }
    b.is_empty() || b.ends_with(['}', '{', ']'])
}

/// The name a use path `p` (from the use tree `body`) brings in: its last segment, or the
/// alias after `as`; none for a glob or `_`.
fn use_name(body: &str, p: &[String]) -> Option<String> {
    let last = p.last()?;
    if last == "*" {
        return None;
    }
    let needle = format!("{last} as ");
    let name = body
        .find(&needle)
        .map(|i| ident(&body[i + needle.len()..]))
        .filter(|a| !a.is_empty())
        .unwrap_or_else(|| last.clone());
    (name != "_").then_some(name)
}

/// A crate's modules: per module path, the paths its code names and the names its `use`
/// declarations bring in (with where they come from; `None`: another crate).
#[derive(Default)]
struct Crate {
    modules: BTreeSet<ModPath>,
    uses: BTreeMap<ModPath, Vec<ModPath>>,
    names: BTreeMap<(ModPath, String), Option<ModPath>>,
}

impl Crate {
    /// `files`: each module's path and its code (comments and test items removed).
    fn new(files: &[(ModPath, String)]) -> Self {
        let mut modules: BTreeSet<ModPath> = files.iter().map(|(m, _)| m.clone()).collect();
        modules.insert(vec![]);
        let children = |m: &ModPath| -> BTreeSet<String> {
            modules
                .iter()
                .filter(|c| c.len() == m.len() + 1 && c.starts_with(m))
                .map(|c| c.last().unwrap().clone())
                .collect()
        };
        let mut c = Crate {
            modules: modules.clone(),
            ..Crate::default()
        };
        for (m, code) in files {
            let kids = children(m);
            c.uses
                .entry(m.clone())
                .or_default()
                .extend(paths(code, m, &kids));
            // `use` declarations: the names they bring into m.
            for stmt in code.split(';') {
                let Some((at, _)) = stmt
                    .match_indices("use ")
                    .find(|&(at, _)| starts_path(stmt, at) && is_use_decl(&stmt[..at]))
                else {
                    continue;
                };
                let body = &stmt[at + 4..];
                for p in tree(body) {
                    let Some(name) = use_name(body, &p) else {
                        continue;
                    };
                    let from = match p.first().map(String::as_str) {
                        Some("crate") => Some(p[1..].to_vec()),
                        Some("self") => Some([m.clone(), p[1..].to_vec()].concat()),
                        Some("super") => {
                            let ups = p.iter().take_while(|s| *s == "super").count();
                            let base = &m[..m.len().saturating_sub(ups)];
                            Some([base.to_vec(), p[ups..].to_vec()].concat())
                        }
                        Some(first) if kids.contains(first) => Some([m.clone(), p].concat()),
                        _ => None,
                    };
                    c.names.insert((m.clone(), name), from);
                }
            }
        }
        c
    }

    /// The module a path from the crate root leads to (through the names `use` brought in);
    /// `None` for another crate's item.
    fn target(&self, path: &[String], depth: usize) -> Option<ModPath> {
        let mut m: ModPath = vec![];
        for seg in path {
            let mut next = m.clone();
            next.push(seg.clone());
            if self.modules.contains(&next) {
                m = next;
                continue;
            }
            if depth < 16 {
                if let Some(from) = self.names.get(&(m.clone(), seg.clone())) {
                    return from.as_ref().and_then(|p| self.target(p, depth + 1));
                }
            }
            break;
        }
        Some(m)
    }

    /// Per module with submodules (by its path, `crate` for the root): the graph of its
    /// children (and itself, but for the root) by the modules each imports.
    fn levels(&self) -> BTreeMap<String, BTreeMap<String, BTreeSet<String>>> {
        let name = |m: &[String]| m.join("::");
        let mut out = BTreeMap::new();
        for level in &self.modules {
            let has_children = self
                .modules
                .iter()
                .any(|c| c.len() == level.len() + 1 && c.starts_with(level));
            if !has_children {
                continue;
            }
            // The node of module m on this level: the child holding it, or the level itself.
            let node = |m: &[String]| -> Option<String> {
                if !m.starts_with(level) {
                    None
                } else if m.len() == level.len() {
                    (!level.is_empty()).then(|| name(level))
                } else {
                    Some(name(&m[..=level.len()]))
                }
            };
            let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
            for (m, uses) in &self.uses {
                let Some(from) = node(m) else { continue };
                let edges = g.entry(from.clone()).or_default();
                for p in uses {
                    let to = self.target(p, 0).and_then(|t| node(&t));
                    if let Some(to) = to.filter(|t| *t != from) {
                        edges.insert(to);
                    }
                }
            }
            let key = if level.is_empty() {
                "crate".to_string()
            } else {
                name(level)
            };
            out.insert(key, g);
        }
        out
    }
}

/// The module path of the file `p` below `src`.
fn module_path(src: &Path, p: &Path) -> ModPath {
    let rel = p.strip_prefix(src).unwrap();
    let mut segs: ModPath = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let file = segs.pop().unwrap();
    let stem = file.trim_end_matches(".rs");
    let root_file = segs.is_empty() && (stem == "lib" || stem == "main");
    if stem != "mod" && !root_file {
        segs.push(stem.to_string());
    }
    segs
}

/// The crate at `src`: its files but test modules, each with its module path and code.
fn read_crate(src: &Path) -> Vec<(ModPath, String)> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mut out = Vec::new();
    let mut test_mods: BTreeSet<ModPath> = BTreeSet::new();
    for p in &files {
        let m = module_path(src, p);
        let (text, tests) = code(&std::fs::read_to_string(p).unwrap());
        for t in tests {
            test_mods.insert([m.clone(), vec![t]].concat());
        }
        out.push((m, text));
    }
    out.retain(|(m, _)| !test_mods.iter().any(|t| m.starts_with(t)));
    out
}

/// A cycle through `start`, if there is one: the path of modules back to it.
fn cycle_through(g: &BTreeMap<String, BTreeSet<String>>, start: &str) -> Option<Vec<String>> {
    let mut stack = vec![(start.to_string(), vec![start.to_string()])];
    let mut seen = BTreeSet::new();
    while let Some((m, path)) = stack.pop() {
        for next in g.get(&m).into_iter().flatten() {
            if next == start {
                let mut p = path.clone();
                p.push(start.to_string());
                return Some(p);
            }
            if seen.insert(next.clone()) {
                let mut p = path.clone();
                p.push(next.clone());
                stack.push((next.clone(), p));
            }
        }
    }
    None
}

/// The cycles of every level of a crate, one line each.
fn cycles(files: &[(ModPath, String)]) -> Vec<String> {
    let mut out = Vec::new();
    for (level, g) in Crate::new(files).levels() {
        for m in g.keys() {
            if let Some(c) = cycle_through(&g, m) {
                out.push(format!("{level}: {}", c.join(" -> ")));
            }
        }
    }
    out
}

#[test]
fn no_module_imports_one_that_imports_it_back() {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut found = Vec::new();
    let mut top_level = 0;
    let mut folders = Vec::new();
    for e in std::fs::read_dir(&crates).unwrap() {
        let src = e.unwrap().path().join("src");
        if !src.is_dir() {
            continue;
        }
        let files = read_crate(&src);
        for (level, g) in Crate::new(&files).levels() {
            if level == "crate" {
                top_level += g.len();
            } else {
                folders.push(format!("{}: {level} ({} nodes)", src.display(), g.len()));
            }
        }
        found.extend(
            cycles(&files)
                .into_iter()
                .map(|c| format!("{}: {c}", src.display())),
        );
    }
    assert!(
        top_level > 60,
        "only {top_level} modules found under {}",
        crates.display()
    );
    assert!(
        folders.iter().any(|f| f.contains(": dop853 (")),
        "the folder modules found: {folders:?}"
    );
    assert!(found.is_empty(), "module cycles:\n{}", found.join("\n"));
}

#[test]
fn the_cycle_finder_finds_a_cycle() {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    g.entry("a".into()).or_default().insert("b".into());
    g.entry("b".into()).or_default().insert("c".into());
    g.entry("c".into()).or_default().insert("a".into());
    g.entry("d".into()).or_default().insert("a".into());
    assert_eq!(cycle_through(&g, "a").unwrap(), ["a", "b", "c", "a"]);
    assert!(cycle_through(&g, "d").is_none());
}

#[test]
fn paths_are_read_from_crate_self_super_and_children() {
    let none = BTreeSet::new();
    let top = |p: &[ModPath]| p.iter().map(|p| p[0].clone()).collect::<Vec<_>>();
    assert_eq!(
        top(&paths(
            "use crate::grid::Cell; x = huntmap_crate::y; crate::store::save",
            &[],
            &none
        )),
        ["grid", "store"]
    );
    assert_eq!(
        paths("use crate::{error::ScanError, Cell};", &[], &none),
        [vec!["error", "ScanError"], vec!["Cell"]]
    );
    let m: ModPath = vec!["a".into(), "b".into()];
    assert_eq!(
        paths(
            "use super::{c::{D, e::F}, G}; super::super::h::I",
            &m,
            &none
        ),
        [
            vec!["a", "c", "D"],
            vec!["a", "c", "e", "F"],
            vec!["a", "G"],
            vec!["h", "I"]
        ]
    );
    let kids: BTreeSet<String> = ["rk".to_string()].into();
    assert_eq!(
        paths("use rk::stage; let x = work::rk::y; self::rk::z", &m, &kids),
        [vec!["a", "b", "rk", "z"], vec!["a", "b", "rk", "stage"]]
    );
}

fn files(list: &[(&str, &str)]) -> Vec<(ModPath, String)> {
    list.iter()
        .map(|(m, text)| {
            let m = if m.is_empty() {
                vec![]
            } else {
                m.split("::").map(String::from).collect()
            };
            (m, code(text).0)
        })
        .collect()
}

#[test]
fn a_part_that_imports_its_parent_back_is_a_cycle() {
    // The old `dop853/` layout: the parts add methods to the struct of mod.rs, which uses
    // their helpers (its test module, importing everything, does not count).
    let old = [
        ("", "pub mod ode; pub use ode::Ode;"),
        (
            "ode",
            "mod rk;\n#[cfg(test)]\nmod tests;\nuse rk::NO_ENTRY; pub struct Ode;",
        ),
        ("ode::rk", "use super::Ode; use crate::Settings;"),
        ("ode::tests", "use super::*;"),
    ];
    assert_eq!(
        cycles(&files(&old)),
        [
            "ode: ode -> ode::rk -> ode",
            "ode: ode::rk -> ode -> ode::rk"
        ]
    );
    // A name mod.rs only brings in (from elsewhere) is no import of mod.rs.
    let parts = [
        (
            "ode",
            "mod rk; mod state; use crate::Settings; pub use rk::Step; use state::State;",
        ),
        ("ode::state", "pub struct State;"),
        (
            "ode::rk",
            "use super::{state::State, Settings}; pub struct Step;",
        ),
    ];
    assert!(cycles(&files(&parts)).is_empty());
    // Siblings importing each other are a cycle too; so is a top-level module using
    // `super::` back to one that uses it.
    let siblings = [
        ("a", "mod b; mod c;"),
        ("a::b", "use super::c::X; pub struct Y;"),
        ("a::c", "pub struct X; fn f() -> super::b::Y { todo!() }"),
        ("p", "use super::q::Q; pub struct P;"),
        ("q", "pub struct Q(crate::p::P);"),
    ];
    let found = cycles(&files(&siblings));
    for c in ["a: a::b -> a::c -> a::b", "crate: p -> q -> p"] {
        assert!(found.iter().any(|f| f == c), "{c} not in {found:?}");
    }
}

#[test]
fn test_items_and_comments_are_left_out() {
    let (text, tests) = code(
        "use a::b; // use crate::x\n#[cfg(test)]\nmod tests {\n use super::*; { }\n}\n\
         use crate::c;\n#[cfg(test)]\nmod more;\nfn f() {}",
    );
    assert!(
        !text.contains("crate::x") && !text.contains("super::*"),
        "{text}"
    );
    assert!(
        text.contains("use crate::c;") && text.contains("fn f()"),
        "{text}"
    );
    assert_eq!(tests, ["more".to_string(), "tests".to_string()].into());
}
