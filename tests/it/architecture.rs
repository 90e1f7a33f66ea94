//! The architecture invariants of `docs/dev/architecture.md`, checked on the sources of every
//! crate (std only, the tidy-test habit of rust-analyzer and rustc): no import circle between
//! files, no import that runs upward between the folders of a stated order, no file over 600
//! non-test lines, and no path from outside a crate into its private modules (every user goes
//! through a face: `adhfit::fit::Name`, never `adhfit::fit::module::Name`).
//!
//! An edge is a `use` of, or an inline path to, an item of another file of the same crate
//! (`crate::…`, `super::…`, `self::…`, a child module), in code outside `#[cfg(test)] mod`
//! blocks and comments. A path into a folder's `mod.rs` (or a crate's `lib.rs`) follows its
//! re-exports to the file that defines the item; the re-exports of a face are not edges.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A folder whose children (sub-folders and files) form a one-way order: a file may import
/// from its own group and from the groups before it, never from one after it. Every child
/// but the folder's `mod.rs`/`lib.rs` must be placed.
struct Order {
    /// The crate's source folder, from the repository root.
    src: &'static str,
    /// The folder inside it (`""`: the crate root).
    folder: &'static str,
    /// Groups of children, lowest first (a sub-folder by name, a file by its name with `.rs`).
    groups: &'static [&'static [&'static str]],
}

/// The source folders of the crates (library crates, the CLI, the Python bindings).
const CRATES: [&str; 8] = [
    "crates/adhfit-core/src",
    "crates/adhfit-capi/src",
    "crates/adhfit-afm/src",
    "crates/adhfit-fit/src",
    "crates/adhfit-plot/src",
    "crates/adhfit/src",
    "src",
    "python/src",
];

/// The orders (each is an "Architecture invariant" line of docs/dev/architecture.md).
const ORDERS: &[Order] = &[
    Order {
        src: "crates/adhfit-core/src",
        folder: "",
        groups: &[
            &["real.rs", "error.rs", "si.rs"],
            &["contact"],
            &["impact"],
            &["dem"],
        ],
    },
    Order {
        src: "crates/adhfit-afm/src",
        folder: "",
        groups: &[&["afm"], &["io"]],
    },
    Order {
        src: "crates/adhfit-afm/src",
        folder: "afm",
        groups: &[
            &[
                "curve.rs",
                "features.rs",
                "friction_loop.rs",
                "noise.rs",
                "robust.rs",
                "smooth.rs",
                "synth.rs",
                "synth_lateral.rs",
                "synth_map.rs",
                "turning.rs",
            ],
            &["contact_point"],
        ],
    },
    Order {
        src: "crates/adhfit-afm/src",
        folder: "io",
        groups: &[
            &["base"],
            &["text"],
            &["jpk", "instruments"],
            &["curves"],
            &["records"],
            &["settings"],
            &["out"],
        ],
    },
    Order {
        src: "crates/adhfit-afm/src",
        folder: "io/jpk",
        groups: &[&["read"], &["write"]],
    },
    Order {
        src: "crates/adhfit-fit/src",
        folder: "",
        groups: &[
            &["quantity.rs", "model.rs", "options.rs", "ordered.rs"],
            &["experiment"],
            &["objective"],
            &["solve"],
            &["judge"],
            &["report"],
            &["run"],
            &["export"],
        ],
    },
    Order {
        src: "src",
        folder: "",
        groups: &[&["bench"], &["cli"]],
    },
];

/// Files over this many lines outside their `#[cfg(test)]` modules fail.
const MAX_FILE_LINES: usize = 600;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every `.rs` file under `dir`, relative to it, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

/// The module path of a file (`judge/checks/mod.rs` → `judge::checks`, `lib.rs` → root).
fn module_of(file: &Path) -> Vec<String> {
    let mut parts: Vec<String> = (file.with_extension("").iter())
        .map(|s| s.to_string_lossy().into_owned())
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

/// The source without comments, string and char literals (blanked, newlines kept).
fn strip(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    while i < b.len() {
        let rest = &src[i..];
        if rest.starts_with("//") {
            let end = rest.find('\n').map_or(b.len(), |e| i + e);
            i = end;
        } else if rest.starts_with("/*") {
            let end = rest.find("*/").map_or(b.len(), |e| i + e + 2);
            out.extend(src[i..end].chars().filter(|&c| c == '\n'));
            i = end;
        } else if rest.starts_with("r#\"") || rest.starts_with("r\"") {
            let hashes = rest[1..].chars().take_while(|&c| c == '#').count();
            let close = format!("\"{}", "#".repeat(hashes));
            let body = i + 2 + hashes;
            let end = src[body..]
                .find(&close)
                .map_or(b.len(), |e| body + e + close.len());
            out.extend(src[i..end].chars().filter(|&c| c == '\n'));
            out.push_str("\"\"");
            i = end;
        } else if b[i] == b'"' {
            let mut j = i + 1;
            while j < b.len() && b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            out.extend(src[i..j.min(b.len())].chars().filter(|&c| c == '\n'));
            out.push_str("\"\"");
            i = (j + 1).min(b.len());
        } else if b[i] == b'\'' && (rest.starts_with("'\\") || rest.chars().nth(2) == Some('\'')) {
            // A char literal ('x', '\n', '\u{..}'); lifetimes ('a) are left alone.
            let end = rest[1..].find('\'').map_or(b.len(), |e| i + e + 2);
            out.push_str("' '");
            i = end;
        } else {
            let c = rest.chars().next().unwrap();
            out.push(c);
            i += c.len_utf8();
        }
    }
    out
}

/// `src` (stripped) without its `#[cfg(test)]`/`#[cfg(all(test, …))]` modules (their lines
/// are gone: the rest is the file's non-test code).
fn without_tests(src: &str) -> String {
    let mut out = String::new();
    let mut rest = src;
    while let Some(at) = rest.find("#[cfg(") {
        let attr_end = rest[at..].find(']').map_or(rest.len(), |e| at + e + 1);
        let attr = &rest[at..attr_end];
        let after = rest[attr_end..].trim_start();
        let is_test = attr.contains("test") && !attr.contains("not(test");
        if is_test && (after.starts_with("mod ") || after.starts_with("pub(crate) mod ")) {
            let open = attr_end + rest[attr_end..].find('{').unwrap_or(0);
            let mut depth = 0;
            let mut end = rest.len();
            for (k, c) in rest[open..].char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            end = open + k + 1;
                            break;
                        }
                    }
                    _ => {}
                }
            }
            out.push_str(&rest[..at]);
            rest = &rest[end..];
        } else {
            out.push_str(&rest[..attr_end]);
            rest = &rest[attr_end..];
        }
    }
    out.push_str(rest);
    out
}

/// Tokens: identifiers, `::` and single punctuation characters.
fn tokens(src: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let b = src.as_bytes();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_alphanumeric() || c == b'_' {
            let s = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push(&src[s..i]);
        } else if src[i..].starts_with("::") {
            out.push("::");
            i += 2;
        } else if c.is_ascii_whitespace() {
            i += 1;
        } else {
            let len = src[i..].chars().next().map_or(1, char::len_utf8);
            out.push(&src[i..i + len]);
            i += len;
        }
    }
    out
}

/// One `use` declaration's leaves: (path, the name it binds, whether the declaration is
/// `pub` of any kind).
struct UseLeaf {
    path: Vec<String>,
    name: String,
    public: bool,
}

/// The `use` leaves of a token stream, and its inline paths (`crate::a::B`, `super::x::y`,
/// runs of `::`-joined identifiers outside `use` declarations).
fn uses_and_paths(toks: &[&str]) -> (Vec<UseLeaf>, Vec<Vec<String>>) {
    let (mut leaves, mut paths) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < toks.len() {
        if toks[i] == "use"
            && (i == 0 || matches!(toks[i - 1], ";" | "}" | "{" | ")" | "]" | "pub"))
        {
            let public = i > 0
                && (toks[i - 1] == "pub" || (toks[i - 1] == ")" && toks[..i].contains(&"pub")));
            let end = (i..toks.len())
                .find(|&k| toks[k] == ";")
                .unwrap_or(toks.len());
            let mut k = i + 1;
            tree(toks, &mut k, end, &mut Vec::new(), public, &mut leaves);
            i = end + 1;
            continue;
        }
        if toks[i] == "crate" || toks[i] == "super" || toks[i] == "self" {
            let prev_is_path = i > 0 && toks[i - 1] == "::";
            let mut p = vec![toks[i].to_string()];
            let mut k = i + 1;
            while k + 1 < toks.len() && toks[k] == "::" && is_ident(toks[k + 1]) {
                p.push(toks[k + 1].to_string());
                k += 2;
            }
            if !prev_is_path && p.len() > 1 {
                paths.push(p);
            }
            i = k;
            continue;
        }
        i += 1;
    }
    (leaves, paths)
}

fn is_ident(t: &str) -> bool {
    t.chars()
        .next()
        .is_some_and(|c| c.is_alphanumeric() || c == '_')
}

/// Parses a use tree from `toks[*k..end]` below `prefix` into `out`.
fn tree(
    toks: &[&str],
    k: &mut usize,
    end: usize,
    prefix: &mut Vec<String>,
    public: bool,
    out: &mut Vec<UseLeaf>,
) {
    let depth = prefix.len();
    while *k < end {
        match toks[*k] {
            "{" => {
                *k += 1;
                while *k < end && toks[*k] != "}" {
                    tree(toks, k, end, prefix, public, out);
                    if *k < end && toks[*k] == "," {
                        *k += 1;
                    }
                }
                *k += 1;
                break;
            }
            "::" => *k += 1,
            "*" => {
                *k += 1;
                break;
            }
            t if is_ident(t) => {
                prefix.push(t.to_string());
                *k += 1;
                if *k < end && toks[*k] == "::" {
                    continue;
                }
                let mut name = t.to_string();
                if *k + 1 < end && toks[*k] == "as" {
                    name = toks[*k + 1].to_string();
                    *k += 2;
                }
                out.push(UseLeaf {
                    path: prefix.clone(),
                    name,
                    public,
                });
                break;
            }
            _ => {
                *k += 1;
                break;
            }
        }
    }
    prefix.truncate(depth);
}

/// A crate's files, their modules, and the names each module file re-exports.
struct Crate {
    src: &'static str,
    files: Vec<PathBuf>,
    modules: BTreeMap<Vec<String>, usize>,
    /// Per file: its stripped non-test text.
    code: Vec<String>,
    /// Per module file: re-exported name → absolute path of its target.
    reexports: Vec<BTreeMap<String, Vec<String>>>,
}

impl Crate {
    fn read(src: &'static str) -> Crate {
        let files = rust_files(&root().join(src));
        let modules = (files.iter().enumerate())
            .map(|(i, f)| (module_of(f), i))
            .collect();
        let code: Vec<String> = files
            .iter()
            .map(|f| {
                without_tests(&strip(
                    &std::fs::read_to_string(root().join(src).join(f)).unwrap(),
                ))
            })
            .collect();
        let mut c = Crate {
            src,
            files,
            modules,
            code,
            reexports: Vec::new(),
        };
        c.reexports = (0..c.files.len())
            .map(|i| {
                let (leaves, _) = uses_and_paths(&tokens(&c.code[i]));
                let here = module_of(&c.files[i]);
                leaves
                    .into_iter()
                    .filter(|l| l.public)
                    .filter_map(|l| c.absolute(&here, true, &l.path).map(|p| (l.name, p)))
                    .collect()
            })
            .collect();
        c
    }

    /// `path` as written in module `here` (`is_mod`: the file declares `here` itself, a
    /// `mod.rs` or `lib.rs`) as a path from the crate root, if it is one of this crate's.
    fn absolute(&self, here: &[String], is_mod: bool, path: &[String]) -> Option<Vec<String>> {
        let _ = is_mod;
        let mut base: Vec<String> = here.to_vec();
        let mut rest = path;
        match rest.first().map(String::as_str) {
            Some("crate") => {
                base.clear();
                rest = &rest[1..];
            }
            Some("self") => rest = &rest[1..],
            Some("super") => {
                while rest.first().map(String::as_str) == Some("super") {
                    base.pop();
                    rest = &rest[1..];
                }
            }
            Some(first) => {
                let mut child = base.clone();
                child.push(first.to_string());
                if !self.modules.contains_key(&child) {
                    return None; // an external crate or a local item
                }
            }
            None => return None,
        }
        base.extend(rest.iter().cloned());
        Some(base)
    }

    /// The file that defines the item at `path` (from the crate root), following
    /// re-exports of module files.
    fn resolve(&self, path: &[String], depth: usize) -> Option<usize> {
        let mut module = Vec::new();
        let mut i = 0;
        while i < path.len() {
            let mut next = module.clone();
            next.push(path[i].clone());
            if !self.modules.contains_key(&next) {
                break;
            }
            module = next;
            i += 1;
        }
        let file = *self.modules.get(&module)?;
        if i < path.len() && depth < 16 {
            if let Some(target) = self.reexports[file].get(&path[i]) {
                let mut t = target.clone();
                t.extend(path[i + 1..].iter().cloned());
                if t != path {
                    return self.resolve(&t, depth + 1);
                }
            }
        }
        Some(file)
    }

    /// The edges of file `i`: (target file, the path that ties them).
    fn edges(&self, i: usize) -> Vec<(usize, String)> {
        let here = module_of(&self.files[i]);
        let is_face = matches!(
            self.files[i].file_name().and_then(|n| n.to_str()),
            Some("mod.rs" | "lib.rs")
        );
        let (leaves, paths) = uses_and_paths(&tokens(&self.code[i]));
        let mut written: Vec<Vec<String>> = leaves
            .into_iter()
            .filter(|l| !(is_face && l.public))
            .map(|l| l.path)
            .collect();
        written.extend(paths);
        let mut out = Vec::new();
        for p in written {
            let Some(abs) = self.absolute(&here, is_face, &p) else {
                continue;
            };
            if let Some(t) = self.resolve(&abs, 0) {
                if t != i {
                    out.push((t, p.join("::")));
                }
            }
        }
        out
    }

    fn name(&self, i: usize) -> String {
        format!("{}/{}", self.src, self.files[i].display())
    }
}

/// Strongly connected components with more than one file (Tarjan).
fn circles(n: usize, adj: &[BTreeSet<usize>]) -> Vec<Vec<usize>> {
    struct T<'a> {
        adj: &'a [BTreeSet<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        stack: Vec<usize>,
        on: Vec<bool>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(t: &mut T<'_>, v: usize) {
        t.index[v] = Some(t.next);
        t.low[v] = t.next;
        t.next += 1;
        t.stack.push(v);
        t.on[v] = true;
        for &w in t.adj[v].iter() {
            match t.index[w] {
                None => {
                    visit(t, w);
                    t.low[v] = t.low[v].min(t.low[w]);
                }
                Some(iw) if t.on[w] => t.low[v] = t.low[v].min(iw),
                _ => {}
            }
        }
        if Some(t.low[v]) == t.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                t.out.push(comp);
            }
        }
    }
    let mut t = T {
        adj,
        index: vec![None; n],
        low: vec![0; n],
        stack: Vec::new(),
        on: vec![false; n],
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if t.index[v].is_none() {
            visit(&mut t, v);
        }
    }
    t.out
}

/// The group of `file` (relative to the crate's source folder) in `order`, if `order`'s
/// folder contains it: (group index, the child of the folder it lies in).
fn group_of(order: &Order, file: &Path) -> Option<(Option<usize>, String)> {
    let rel = file.strip_prefix(order.folder).ok()?;
    let child = rel.iter().next()?.to_string_lossy().into_owned();
    if matches!(child.as_str(), "mod.rs" | "lib.rs" | "main.rs") {
        return None;
    }
    let g = order
        .groups
        .iter()
        .position(|g| g.contains(&child.as_str()));
    Some((g, child))
}

/// The "Architecture invariant" line of an order, as docs/dev/architecture.md writes it.
fn invariant_line(o: &Order) -> String {
    let groups: Vec<String> = o
        .groups
        .iter()
        .map(|g| format!("`{}`", g.join(" ")))
        .collect();
    let at = match o.folder {
        "" => o.src.to_string(),
        f => format!("{}/{f}", o.src),
    };
    format!("Architecture invariant: in `{at}`, {}", groups.join(" < "))
}

#[test]
fn no_import_circles_no_upward_imports_no_long_files() {
    let mut problems = String::new();
    for src in CRATES {
        let c = Crate::read(src);
        let n = c.files.len();
        let mut adj = vec![BTreeSet::new(); n];
        let mut ties: BTreeMap<(usize, usize), String> = BTreeMap::new();
        for (i, out) in adj.iter_mut().enumerate() {
            for (t, path) in c.edges(i) {
                out.insert(t);
                ties.entry((i, t)).or_insert(path);
            }
            let lines = c.code[i].lines().count();
            if lines > MAX_FILE_LINES {
                let _ = writeln!(
                    problems,
                    "{}: {lines} non-test lines (at most {MAX_FILE_LINES})",
                    c.name(i)
                );
            }
        }
        for comp in circles(n, &adj) {
            let set: BTreeSet<usize> = comp.iter().copied().collect();
            let _ = writeln!(problems, "import circle in {src}:");
            for &a in &comp {
                for &b in adj[a].intersection(&set) {
                    let _ = writeln!(
                        problems,
                        "  {} -> {} ({})",
                        c.name(a),
                        c.name(b),
                        ties[&(a, b)]
                    );
                }
            }
        }
        for o in ORDERS.iter().filter(|o| o.src == src) {
            for (i, f) in c.files.iter().enumerate() {
                let Some((gi, child)) = group_of(o, f) else {
                    continue;
                };
                let Some(gi) = gi else {
                    let _ = writeln!(
                        problems,
                        "{}: `{child}` has no place in the order of {}",
                        c.name(i),
                        invariant_line(o)
                    );
                    continue;
                };
                for &t in &adj[i] {
                    if let Some((Some(gt), _)) = group_of(o, &c.files[t]) {
                        if gt > gi {
                            let _ = writeln!(
                                problems,
                                "upward import: {} -> {} ({}), against {}",
                                c.name(i),
                                c.name(t),
                                ties[&(i, t)],
                                invariant_line(o)
                            );
                        }
                    }
                }
            }
        }
    }
    assert!(
        problems.is_empty(),
        "architecture invariants broken:\n{problems}"
    );
}

/// Outside a crate, only its face: no path names a module below a crate's top-level module
/// (`adhfit::fit::plan::FitPlan`, `adhfit_afm::io::jpk::write_force`), in the front ends
/// (CLI, Python, tests, examples, benches) and between the library crates.
#[test]
fn users_go_through_the_faces() {
    let mut problems = String::new();
    let mut files = Vec::new();
    for dir in CRATES.iter().chain(&["tests", "examples", "benches"]) {
        files.extend(
            rust_files(&root().join(dir))
                .into_iter()
                .map(|f| Path::new(dir).join(f)),
        );
    }
    for f in files {
        let code = without_tests(&strip(&std::fs::read_to_string(root().join(&f)).unwrap()));
        let toks = tokens(&code);
        for (k, t) in toks.iter().enumerate() {
            let own = f.starts_with(format!("crates/{}", t.replace('_', "-")));
            if !matches!(
                *t,
                "adhfit" | "adhfit_core" | "adhfit_afm" | "adhfit_fit" | "adhfit_plot"
            ) || own
            {
                continue;
            }
            if k > 0 && toks[k - 1] == "::" {
                continue;
            }
            // crate :: module :: module :: …  (two lowercase module names below the crate)
            let seg = |j: usize| toks.get(k + 2 * j).copied().unwrap_or("");
            let sep = |j: usize| toks.get(k + 2 * j - 1).copied() == Some("::");
            let lower = |s: &str| s.chars().next().is_some_and(|c| c.is_ascii_lowercase());
            if sep(1)
                && sep(2)
                && sep(3)
                && lower(seg(1))
                && lower(seg(2))
                && !seg(3).is_empty()
                && seg(3) != "{"
            {
                let _ = writeln!(
                    problems,
                    "{}: {t}::{}::{}::{}",
                    f.display(),
                    seg(1),
                    seg(2),
                    seg(3)
                );
            }
        }
    }
    assert!(
        problems.is_empty(),
        "deep paths past the faces:\n{problems}"
    );
}

/// Every order of this test is written in docs/dev/architecture.md, word for word.
#[test]
fn the_orders_are_the_documented_invariants() {
    let doc = std::fs::read_to_string(root().join("docs/dev/architecture.md")).unwrap();
    for o in ORDERS {
        let line = invariant_line(o);
        assert!(
            doc.contains(&line),
            "docs/dev/architecture.md lacks the line\n{line}"
        );
    }
}

/// The parser itself: paths in use trees, re-exports, comments and strings left out.
#[test]
fn the_source_reader_finds_the_paths() {
    let src = "use crate::a::{b::C, d as e};\n// use crate::x::Y;\nlet s = \"crate::q::R\";\nfn f() { crate::m::n::g(); }\n";
    let (leaves, paths) = uses_and_paths(&tokens(&strip(src)));
    let got: Vec<String> = leaves
        .iter()
        .map(|l| format!("{} as {}", l.path.join("::"), l.name))
        .collect();
    assert_eq!(got, ["crate::a::b::C as C", "crate::a::d as e"]);
    assert_eq!(paths, [vec!["crate", "m", "n", "g"]]);
    let t = "fn a() {}\n#[cfg(test)]\nmod tests {\n    use crate::z::W;\n}\nfn b() {}\n";
    let kept = without_tests(&strip(t));
    assert!(!kept.contains("z::W") && kept.contains("fn a()") && kept.contains("fn b()"));
    assert_eq!(kept.lines().count(), t.lines().count() - 3);
}
