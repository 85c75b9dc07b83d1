//! The import rule of docs/architecture.md, checked on the source text.
//!
//! Every `.rs` file under `src/` is read; its crate-internal imports are
//! collected (`use` trees, `pub use` re-exports, `crate::…`, `super::…`,
//! `self::…` and `dea::…` paths in code, and paths through a child module
//! the file declares, as `strain::Strain` in the effect registry), each is
//! resolved to the file that defines the item (following `pub use`
//! re-exports), and the file graph must
//!
//! * have no cycle anywhere in `src/` (a cycle's files are listed), and
//! * run down the layers: a file imports only files of its own layer or a
//!   lower one (see [`LAYERS`]).
//!
//! A lint, not a compiler: comments, string and char literals are blanked
//! out first; `mod x;` declares a child and is not an import of it (a
//! file's children are also the files under it, as a macro may declare
//! them: the effect registry does);
//! inherent methods (`model.solve()`) need no import and are not seen.
//!
//! To check another tree (the old one, say: `git archive f823ee2 src |
//! tar -x -C /tmp/old`), set `LAYERS_SRC=/tmp/old/src`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers, lowest first: (name, path prefixes under `src/`). A file
/// may import files of its own layer and of the layers before it.
const LAYERS: &[(&str, &[&str])] = &[
    (
        "numerics",
        &["numerics/", "decimal.rs", "frames.rs", "parallel.rs"],
    ),
    ("model", &["model/"]),
    ("analysis", &["analysis/"]),
    ("design", &["design/"]),
    ("output", &["plot/", "share/", "export.rs"]),
    ("app", &["ui/", "bin/", "main.rs", "lib.rs"]),
];

/// Which crate a file belongs to: the library, or a binary (by root file).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Krate {
    Lib,
    Bin(String),
}

#[derive(Debug)]
struct File {
    /// Path relative to `src/`, with `/`.
    rel: String,
    krate: Krate,
    /// Module path inside its crate.
    module: Vec<String>,
    /// Source with comments and literals blanked.
    code: String,
}

/// One expanded `use` path: segments, the name it binds, whether it is a
/// glob, whether it is `pub` (any visibility: a re-export), and where in
/// the file it stands.
#[derive(Debug, Clone)]
struct UsePath {
    segs: Vec<String>,
    name: Option<String>,
    public: bool,
    at: usize,
}

// ---------------------------------------------------------------------
// Blanking comments and literals.

/// `src` with every comment, string literal and char literal replaced by
/// spaces (newlines kept), so what remains is code.
fn blank(src: &str) -> String {
    let b: Vec<char> = src.chars().collect();
    let mut out: Vec<char> = b.clone();
    let n = b.len();
    let mut i = 0;
    let clear = |out: &mut Vec<char>, from: usize, to: usize| {
        for c in out.iter_mut().take(to.min(n)).skip(from) {
            if *c != '\n' {
                *c = ' ';
            }
        }
    };
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    while i < n {
        let c = b[i];
        if c == '/' && i + 1 < n && b[i + 1] == '/' {
            let mut j = i;
            while j < n && b[j] != '\n' {
                j += 1;
            }
            clear(&mut out, i, j);
            i = j;
        } else if c == '/' && i + 1 < n && b[i + 1] == '*' {
            let (mut j, mut depth) = (i + 2, 1);
            while j < n && depth > 0 {
                if b[j] == '/' && j + 1 < n && b[j + 1] == '*' {
                    depth += 1;
                    j += 2;
                } else if b[j] == '*' && j + 1 < n && b[j + 1] == '/' {
                    depth -= 1;
                    j += 2;
                } else {
                    j += 1;
                }
            }
            clear(&mut out, i, j);
            i = j;
        } else if (c == 'r' || c == 'b') && (i == 0 || !ident(b[i - 1])) && raw_start(&b, i) {
            // r"…", r#"…"#, br"…", br#"…"#
            let mut j = i + if c == 'b' { 2 } else { 1 };
            let mut hashes = 0;
            while b[j] == '#' {
                hashes += 1;
                j += 1;
            }
            j += 1; // the opening quote
            loop {
                if j >= n {
                    break;
                }
                if b[j] == '"' && (0..hashes).all(|h| j + 1 + h < n && b[j + 1 + h] == '#') {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            clear(&mut out, i, j);
            i = j;
        } else if c == '"' {
            let mut j = i + 1;
            while j < n && b[j] != '"' {
                if b[j] == '\\' {
                    j += 1;
                }
                j += 1;
            }
            clear(&mut out, i, j + 1);
            i = j + 1;
        } else if c == '\'' {
            // A char literal ('a', '\n', '\u{2014}') or a lifetime ('a).
            if i + 1 < n && b[i + 1] == '\\' {
                let mut j = i + 2;
                while j < n && b[j] != '\'' {
                    j += 1;
                }
                clear(&mut out, i, j + 1);
                i = j + 1;
            } else if i + 2 < n && b[i + 2] == '\'' {
                clear(&mut out, i, i + 3);
                i += 3;
            } else {
                i += 1;
            }
        } else {
            i += 1;
        }
    }
    out.into_iter().collect()
}

/// Whether a raw (byte) string starts at `i` (`r"`, `r#`, `br"`, `br#`).
fn raw_start(b: &[char], i: usize) -> bool {
    let mut j = i;
    if b[j] == 'b' {
        j += 1;
        if j >= b.len() || b[j] != 'r' {
            return false;
        }
    }
    j += 1;
    while j < b.len() && b[j] == '#' {
        j += 1;
    }
    j < b.len() && b[j] == '"' && (j > i + 1 || b[i] == 'r')
}

// ---------------------------------------------------------------------
// Tokens and `use` trees.

fn is_ident_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The `use` statements of blanked code, expanded into paths.
fn use_paths(code: &str) -> Vec<UsePath> {
    use_statements(code).0
}

/// The `use` statements of blanked code: their paths, and the char ranges
/// they span (positions are char indices, as everywhere in this file).
fn use_statements(code: &str) -> (Vec<UsePath>, Vec<(usize, usize)>) {
    let mut out = Vec::new();
    let mut spans = Vec::new();
    let text = code;
    let mut char_at = vec![0; text.len() + 1];
    let mut ci = 0;
    for (b, ch) in text.char_indices() {
        for x in char_at.iter_mut().skip(b).take(ch.len_utf8()) {
            *x = ci;
        }
        ci += 1;
    }
    char_at[text.len()] = ci;
    let mut search = 0;
    while let Some(off) = text[search..].find("use") {
        let at = search + off;
        search = at + 3;
        let before = text[..at].chars().next_back();
        let after = text[at + 3..].chars().next();
        if before.is_some_and(|c| is_ident_char(c) || c == ':')
            || !after.is_some_and(char::is_whitespace)
        {
            continue;
        }
        // `pub`, `pub(crate)`, `pub(super)`, `pub(in …)` just before.
        let head = text[..at].trim_end();
        let public = head.ends_with("pub")
            && !head[..head.len() - 3]
                .chars()
                .next_back()
                .is_some_and(is_ident_char)
            || (head.ends_with(')') && {
                let open = head.rfind('(').unwrap_or(0);
                head[..open].trim_end().ends_with("pub")
            });
        let Some(end) = text[at..].find(';') else {
            break;
        };
        let body = &text[at + 3..at + end];
        let toks = tokens(body);
        let mut pos = 0;
        let mut paths = Vec::new();
        tree(&toks, &mut pos, Vec::new(), &mut paths);
        for (segs, name) in paths {
            out.push(UsePath {
                segs,
                name,
                public,
                at: char_at[at],
            });
        }
        spans.push((char_at[at], char_at[at + end]));
        search = at + end;
    }
    (out, spans)
}

fn tokens(s: &str) -> Vec<String> {
    let c: Vec<char> = s.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        if c[i].is_whitespace() {
            i += 1;
        } else if c[i] == ':' && i + 1 < c.len() && c[i + 1] == ':' {
            out.push("::".to_string());
            i += 2;
        } else if is_ident_char(c[i]) || c[i] == '$' {
            let mut j = i + 1;
            while j < c.len() && is_ident_char(c[j]) {
                j += 1;
            }
            out.push(c[i..j].iter().collect::<String>().replace('$', ""));
            i = j;
        } else {
            out.push(c[i].to_string());
            i += 1;
        }
    }
    out
}

/// Expands one use tree at `toks[*pos]` under `prefix` into (path, bound
/// name): `a::{b, c::d as e, f::*}` → a::b (b), a::c::d (e), a::f::* (none).
fn tree(
    toks: &[String],
    pos: &mut usize,
    prefix: Vec<String>,
    out: &mut Vec<(Vec<String>, Option<String>)>,
) {
    let mut path = prefix;
    if *pos < toks.len() && toks[*pos] == "::" {
        *pos += 1;
    }
    while let Some(t) = toks.get(*pos) {
        match t.as_str() {
            "{" => {
                *pos += 1;
                loop {
                    match toks.get(*pos).map(String::as_str) {
                        None => return,
                        Some("}") => {
                            *pos += 1;
                            return;
                        }
                        Some(",") => *pos += 1,
                        Some(_) => tree(toks, pos, path.clone(), out),
                    }
                }
            }
            "*" => {
                *pos += 1;
                path.push("*".to_string());
                out.push((path, None));
                return;
            }
            "::" => *pos += 1,
            "," | "}" => {
                let name = path.last().cloned();
                out.push((path, name));
                return;
            }
            "as" => {
                *pos += 1;
                let alias = toks.get(*pos).cloned();
                *pos += 1;
                out.push((path, alias));
                return;
            }
            // `a::{self, b}`: `self` is `a` itself.
            "self" if !path.is_empty() => *pos += 1,
            _ => {
                path.push(t.clone());
                *pos += 1;
            }
        }
    }
    if !path.is_empty() {
        let name = path.last().cloned();
        out.push((path, name));
    }
}

/// Paths in code (outside `use`) that start with `crate`, `super`, `self`,
/// `dea` or one of `children`: (segments, position).
fn code_paths(code: &str, children: &BTreeSet<String>) -> Vec<(Vec<String>, usize)> {
    let c: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        if !is_ident_char(c[i]) || (i > 0 && (is_ident_char(c[i - 1]) || c[i - 1] == '.')) {
            i += 1;
            continue;
        }
        // A path must not continue one (`a::crate` is no start).
        let after_colons = i >= 2 && c[i - 1] == ':' && c[i - 2] == ':';
        let start = i;
        let mut segs = Vec::new();
        let mut j = i;
        loop {
            let s = j;
            while j < c.len() && is_ident_char(c[j]) {
                j += 1;
            }
            if s == j {
                break;
            }
            segs.push(c[s..j].iter().collect::<String>());
            let mut k = j;
            while k < c.len() && c[k].is_whitespace() {
                k += 1;
            }
            if k + 1 < c.len() && c[k] == ':' && c[k + 1] == ':' {
                k += 2;
                while k < c.len() && c[k].is_whitespace() {
                    k += 1;
                }
                if k < c.len() && is_ident_char(c[k]) {
                    j = k;
                    continue;
                }
            }
            break;
        }
        i = j.max(start + 1);
        if after_colons || segs.len() < 2 {
            continue;
        }
        let first = segs[0].as_str();
        if matches!(first, "crate" | "super" | "self" | "dea") || children.contains(first) {
            out.push((segs, start));
        }
    }
    out
}

/// `mod name;` declarations (children in files) and inline `mod name {…}`
/// blocks (name, start, end) of blanked code.
fn modules(code: &str) -> (BTreeSet<String>, Vec<(String, usize, usize)>) {
    let (children, inline) = modules_cfg(code);
    (
        children,
        inline.into_iter().map(|(n, s, e, _)| (n, s, e)).collect(),
    )
}

/// As [`modules`], with whether each inline module is `#[cfg(test)]`.
#[allow(clippy::type_complexity)]
fn modules_cfg(code: &str) -> (BTreeSet<String>, Vec<(String, usize, usize, bool)>) {
    let chars: Vec<char> = code.chars().collect();
    let toks: Vec<(String, usize)> = {
        let c: Vec<char> = code.chars().collect();
        let mut v = Vec::new();
        let mut i = 0;
        while i < c.len() {
            if is_ident_char(c[i]) {
                let s = i;
                while i < c.len() && is_ident_char(c[i]) {
                    i += 1;
                }
                v.push((c[s..i].iter().collect(), s));
            } else {
                if !c[i].is_whitespace() {
                    v.push((c[i].to_string(), i));
                }
                i += 1;
            }
        }
        v
    };
    let mut children = BTreeSet::new();
    let mut inline = Vec::new();
    for k in 0..toks.len().saturating_sub(2) {
        if toks[k].0 != "mod" || (k > 0 && toks[k - 1].0 == "::") {
            continue;
        }
        let name = toks[k + 1].0.clone();
        match toks[k + 2].0.as_str() {
            ";" => {
                children.insert(name);
            }
            "{" => {
                let mut depth = 0;
                let mut end = code.len();
                for t in &toks[k + 2..] {
                    match t.0.as_str() {
                        "{" => depth += 1,
                        "}" => {
                            depth -= 1;
                            if depth == 0 {
                                end = t.1;
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                let from = toks[k].1.saturating_sub(60);
                let before: String = chars[from..toks[k].1].iter().collect();
                let test = before
                    .rsplit(']')
                    .nth(1)
                    .is_some_and(|attr| attr.replace(' ', "").ends_with("#[cfg(test)"));
                inline.push((name, toks[k + 2].1, end, test));
            }
            _ => {}
        }
    }
    (children, inline)
}

// ---------------------------------------------------------------------
// The file graph.

struct Tree {
    files: Vec<File>,
    /// (crate, module path) → file index.
    by_module: BTreeMap<(Krate, Vec<String>), usize>,
    /// Per file: bound name → absolute target (crate, path) of a `pub use`.
    reexports: Vec<BTreeMap<String, (Krate, Vec<String>)>>,
}

fn read_tree(src: &Path) -> Tree {
    let mut paths = Vec::new();
    walk(src, &mut paths);
    paths.sort();
    let mut files = Vec::new();
    for p in paths {
        let rel = p
            .strip_prefix(src)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let (krate, module) = module_of(&rel);
        let text = std::fs::read_to_string(&p).unwrap();
        files.push(File {
            rel,
            krate,
            module,
            code: blank(&text),
        });
    }
    let by_module = files
        .iter()
        .enumerate()
        .map(|(i, f)| ((f.krate.clone(), f.module.clone()), i))
        .collect();
    let mut t = Tree {
        files,
        by_module,
        reexports: Vec::new(),
    };
    t.reexports = (0..t.files.len())
        .map(|i| {
            let f = &t.files[i];
            let (mut children, inline) = modules(&f.code);
            children.extend(t.child_files(i));
            use_paths(&f.code)
                .into_iter()
                .filter(|u| u.public)
                .filter_map(|u| {
                    let name = u.name.clone()?;
                    let abs = t.absolute(i, &u.segs, u.at, &children, &inline, true)?;
                    Some((name, abs))
                })
                .collect()
        })
        .collect();
    t
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            walk(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The crate and module path of a file from its path under `src/`:
/// `lib.rs` is the library's root, `main.rs` and `bin/<name>.rs` are
/// binaries' roots, `bin/<name>/x.rs` their modules (by `#[path]`).
fn module_of(rel: &str) -> (Krate, Vec<String>) {
    let no_ext = rel.trim_end_matches(".rs");
    let mut segs: Vec<String> = no_ext.split('/').map(str::to_string).collect();
    if rel == "main.rs" {
        return (Krate::Bin("main".into()), vec![]);
    }
    if segs[0] == "bin" {
        let name = segs[1].clone();
        let rest: Vec<String> = segs[2..].to_vec();
        let rest = match rest.last().map(String::as_str) {
            Some("mod") => rest[..rest.len() - 1].to_vec(),
            _ => rest,
        };
        return (Krate::Bin(name), rest);
    }
    if rel == "lib.rs" {
        return (Krate::Lib, vec![]);
    }
    if segs.last().is_some_and(|s| s == "mod") {
        segs.pop();
    }
    (Krate::Lib, segs)
}

impl Tree {
    /// The names of file `i`'s child modules that are files of the tree
    /// (`effects/strain.rs` of `effects/mod.rs`): children as much as a
    /// `mod strain;` would make them, and the only sign of those a macro
    /// declares (the effect registry's `Strain => strain::Strain` line
    /// emits `pub mod strain;`).
    fn child_files(&self, i: usize) -> BTreeSet<String> {
        let f = &self.files[i];
        self.files
            .iter()
            .filter(|c| {
                c.krate == f.krate
                    && c.module.len() == f.module.len() + 1
                    && c.module.starts_with(&f.module)
            })
            .filter_map(|c| c.module.last().cloned())
            .collect()
    }

    /// The absolute (crate, path) a path written in file `i` at `at`
    /// means; None for an external crate (std, serde, …).
    fn absolute(
        &self,
        i: usize,
        segs: &[String],
        at: usize,
        children: &BTreeSet<String>,
        inline: &[(String, usize, usize)],
        in_use: bool,
    ) -> Option<(Krate, Vec<String>)> {
        let f = &self.files[i];
        // The module the path is written in: the file's, plus the inline
        // modules around `at`.
        let mut base = f.module.clone();
        for (name, s, e) in inline {
            if *s <= at && at <= *e {
                base.push(name.clone());
            }
        }
        let first = segs.first()?.as_str();
        let (krate, mut path, rest) = match first {
            "crate" => (f.krate.clone(), vec![], &segs[1..]),
            "dea" if f.krate != Krate::Lib => (Krate::Lib, vec![], &segs[1..]),
            "self" => (f.krate.clone(), base.clone(), &segs[1..]),
            "super" => {
                let mut b = base.clone();
                let mut k = 0;
                while segs.get(k).is_some_and(|s| s == "super") {
                    b.pop();
                    k += 1;
                }
                (f.krate.clone(), b, &segs[k..])
            }
            _ if children.contains(first) => (f.krate.clone(), f.module.clone(), segs),
            _ => {
                let _ = in_use;
                return None;
            }
        };
        path.extend(rest.iter().cloned());
        Some((krate, path))
    }

    /// The file that defines what `(krate, path)` names: the deepest file
    /// module on the path, then through its `pub use` of the next name.
    fn resolve(&self, krate: &Krate, path: &[String], depth: u32) -> Option<usize> {
        let mut k = path.len();
        let file = loop {
            if let Some(&f) = self.by_module.get(&(krate.clone(), path[..k].to_vec())) {
                break f;
            }
            if k == 0 {
                return None;
            }
            k -= 1;
        };
        if depth < 16 {
            if let Some(name) = path.get(k) {
                if let Some((kr, target)) = self.reexports[file].get(name) {
                    let mut p = target.clone();
                    p.extend(path[k + 1..].iter().cloned());
                    if (kr, &p) != (krate, &path.to_vec()) {
                        if let Some(g) = self.resolve(kr, &p, depth + 1) {
                            return Some(g);
                        }
                    }
                }
            }
        }
        Some(file)
    }

    /// Edges: file → the files it imports (itself excluded), with one
    /// example path each; `tests` says whether to count imports made only
    /// inside `#[cfg(test)]` modules.
    fn graph(&self, tests: bool) -> Vec<BTreeMap<usize, String>> {
        (0..self.files.len())
            .map(|i| {
                let f = &self.files[i];
                let (mut children, inline_cfg) = modules_cfg(&f.code);
                children.extend(self.child_files(i));
                let inline: Vec<(String, usize, usize)> = inline_cfg
                    .iter()
                    .map(|(n, s, e, _)| (n.clone(), *s, *e))
                    .collect();
                let in_test = |at: usize| {
                    inline_cfg
                        .iter()
                        .any(|&(_, s, e, t)| t && s <= at && at <= e)
                };
                let mut edges = BTreeMap::new();
                let mut add = |segs: &[String], at: usize, in_use: bool| {
                    if !tests && in_test(at) {
                        return;
                    }
                    if segs.last().is_some_and(|s| s == "*") && segs.len() == 1 {
                        return;
                    }
                    let segs: Vec<String> = segs.iter().filter(|s| *s != "*").cloned().collect();
                    if let Some((kr, p)) = self.absolute(i, &segs, at, &children, &inline, in_use) {
                        if let Some(g) = self.resolve(&kr, &p, 0) {
                            if g != i {
                                edges.entry(g).or_insert_with(|| segs.join("::"));
                            }
                        }
                    }
                };
                let (uses, spans) = use_statements(&f.code);
                for u in uses {
                    add(&u.segs, u.at, true);
                }
                for (segs, at) in code_paths(&f.code, &children) {
                    if !spans.iter().any(|&(a, b)| a <= at && at < b) {
                        add(&segs, at, false);
                    }
                }
                edges
            })
            .collect()
    }
}

/// Strongly connected components with more than one file (Tarjan).
fn cycles(edges: &[BTreeMap<usize, String>]) -> Vec<Vec<usize>> {
    struct St<'a> {
        e: &'a [BTreeMap<usize, String>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut St, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on[v] = true;
        let targets: Vec<usize> = s.e[v].keys().copied().collect();
        for w in targets {
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on[w] => s.low[v] = s.low[v].min(iw),
                _ => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut comp = Vec::new();
            loop {
                let w = s.stack.pop().unwrap();
                s.on[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                s.out.push(comp);
            }
        }
    }
    let n = edges.len();
    let mut s = St {
        e: edges,
        index: vec![None; n],
        low: vec![0; n],
        on: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.out
}

/// One concrete circle inside a component, for the message: the shortest
/// path from its first file back to itself.
fn one_circle(edges: &[BTreeMap<usize, String>], comp: &[usize]) -> Vec<usize> {
    let inside: BTreeSet<usize> = comp.iter().copied().collect();
    let start = comp[0];
    let mut prev: BTreeMap<usize, usize> = BTreeMap::new();
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        for &w in edges[v].keys() {
            if !inside.contains(&w) {
                continue;
            }
            if w == start {
                let mut path = vec![v];
                let mut x = v;
                while x != start {
                    x = prev[&x];
                    path.push(x);
                }
                path.reverse();
                return path;
            }
            if let std::collections::btree_map::Entry::Vacant(e) = prev.entry(w) {
                e.insert(v);
                queue.push_back(w);
            }
        }
    }
    vec![start]
}

fn layer_of(rel: &str) -> Option<usize> {
    LAYERS
        .iter()
        .position(|(_, prefixes)| prefixes.iter().any(|p| rel.starts_with(p)))
}

fn src_dir() -> PathBuf {
    match std::env::var_os("LAYERS_SRC") {
        Some(p) => PathBuf::from(p),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
    }
}

fn cycle_report(t: &Tree, edges: &[BTreeMap<usize, String>]) -> String {
    let mut msg = String::new();
    for comp in cycles(edges) {
        msg += &format!("import circle of {} files:\n", comp.len());
        for &f in &comp {
            msg += &format!("  src/{}\n", t.files[f].rel);
        }
        let circle = one_circle(edges, &comp);
        msg += "  for example: ";
        for (k, &f) in circle.iter().enumerate() {
            let next = circle[(k + 1) % circle.len()];
            msg += &format!("{} --[{}]--> ", t.files[f].rel, edges[f][&next]);
        }
        msg += &format!("{}\n", t.files[circle[0]].rel);
    }
    msg
}

fn layer_report(t: &Tree, edges: &[BTreeMap<usize, String>]) -> String {
    let mut msg = String::new();
    for (i, f) in t.files.iter().enumerate() {
        let Some(li) = layer_of(&f.rel) else {
            msg += &format!("src/{} is in no layer (add it to LAYERS)\n", f.rel);
            continue;
        };
        for (&g, example) in &edges[i] {
            let lg = layer_of(&t.files[g].rel);
            if lg.is_some_and(|lg| lg > li) {
                msg += &format!(
                    "src/{} ({}) imports src/{} ({}): `{}`\n",
                    f.rel,
                    LAYERS[li].0,
                    t.files[g].rel,
                    LAYERS[lg.unwrap()].0,
                    example
                );
            }
        }
    }
    msg
}

/// No circle among the files' imports. Unit-test modules
/// (`#[cfg(test)] mod tests`) are left out here: a test may build its
/// fixture with a higher part of its layer (a validated Table 2 design in
/// `section.rs`'s tests) without the module depending on it; the layer
/// rule below still holds for them.
#[test]
fn no_import_circle_in_src() {
    let t = read_tree(&src_dir());
    let edges = t.graph(false);
    let msg = cycle_report(&t, &edges);
    assert!(msg.is_empty(), "{msg}");
}

#[test]
fn imports_run_down_the_layers() {
    let t = read_tree(&src_dir());
    let edges = t.graph(true);
    let msg = layer_report(&t, &edges);
    assert!(msg.is_empty(), "{msg}");
}

/// The lint sees the imports it must: a sanity floor on the real tree, so
/// a parser that found nothing could not pass the two tests above.
#[test]
fn the_lint_sees_the_imports() {
    let t = read_tree(&src_dir());
    let edges = t.graph(true);
    let file = |rel: &str| t.files.iter().position(|f| f.rel == rel).unwrap();
    let has = |a: &str, b: &str| edges[file(a)].contains_key(&file(b));
    if std::env::var_os("LAYERS_SRC").is_none() {
        // `use super::def::{…}` (a use tree).
        assert!(has("model/effects/strain.rs", "model/effects/def.rs"));
        // The registry names each effect through its child module.
        assert!(has("model/effects/mod.rs", "model/effects/strain.rs"));
        // `crate::model::Model` is resolved through model/mod.rs's
        // `pub use energy::Model` to the file that defines it.
        assert!(has("analysis/limits.rs", "model/energy.rs"));
        // `dea::…` from a binary.
        assert!(has("bin/dea.rs", "model/params.rs"));
        assert!(edges.iter().map(BTreeMap::len).sum::<usize>() > 300);
    }
}

#[test]
fn blanking_keeps_code_and_drops_comments_and_literals() {
    let src = "use crate::a; // use crate::b;\n/* crate::c /* nested */ crate::d */ \
               let s = \"crate::e\"; let r = r#\"crate::f\"#; let c = '\"'; fn f<'a>(x: &'a str) {} crate::g::h();";
    let code = blank(src);
    assert!(code.contains("use crate::a;"));
    assert!(code.contains("crate::g::h"));
    assert!(code.contains("fn f<'a>(x: &'a str)"));
    for gone in ["crate::b", "crate::c", "crate::d", "crate::e", "crate::f"] {
        assert!(!code.contains(gone), "{gone} in {code}");
    }
    assert_eq!(code.len(), src.len());
}

#[test]
fn use_trees_expand() {
    let code =
        "pub use super::{a::{B, C as D}, e::*, f};\nuse crate::g::{self};\npub(crate) use x::y;";
    let u = use_paths(code);
    let got: Vec<(String, Option<String>, bool)> = u
        .iter()
        .map(|u| (u.segs.join("::"), u.name.clone(), u.public))
        .collect();
    let s = |x: &str| x.to_string();
    assert_eq!(
        got,
        vec![
            (s("super::a::B"), Some(s("B")), true),
            (s("super::a::C"), Some(s("D")), true),
            (s("super::e::*"), None, true),
            (s("super::f"), Some(s("f")), true),
            (s("crate::g"), Some(s("g")), false),
            (s("x::y"), Some(s("y")), true),
        ]
    );
}

#[test]
fn code_paths_are_found_from_their_start() {
    let children: BTreeSet<String> = [s("strain")].into_iter().collect();
    fn s(x: &str) -> String {
        x.to_string()
    }
    let code = "let m = crate::model::Model::new(d); x.super_y; strain::Strain; other::crate_x; a::self::b;";
    let got: Vec<String> = code_paths(code, &children)
        .into_iter()
        .map(|(p, _)| p.join("::"))
        .collect();
    assert_eq!(got, vec!["crate::model::Model::new", "strain::Strain"]);
}
