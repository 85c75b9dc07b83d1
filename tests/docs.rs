//! The documentation stays true to the code.
//!
//! * Every relative link in README.md and docs/*.md resolves to a file, and
//!   a `#anchor` into a Markdown file to one of its headings (GitHub's
//!   heading ids). http(s) and mailto links are not followed.
//! * docs/cli.md has a section for every subcommand `dea --help` lists,
//!   names every flag it lists, and names every output field the commands
//!   print (JSON keys and CSV columns, read from the built binary's output).
//! * docs/links.md names every link key: the design keys and choices of
//!   `SPECS`/`CHOICES`, `bend_len`, `material`, `scene`, `effects`, `ver`,
//!   the view keys (every key of the JSON export, which writes them all),
//!   the A/B keys, and every value a key can take from a fixed list
//!   (scenes, effects, materials, model and medium options, solver methods,
//!   map outputs).
//!
//! A key, flag or field counts as named when it appears in backticks,
//! alone (`` `h_a0` ``) or followed by `=` (`` `ab=1` ``); a flag also
//! with its value (`` `--steps N` ``).

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use dea::design::map::MapOut;
use dea::model::effects::Effect;
use dea::model::materials::MATERIALS;
use dea::model::params::{CHOICES, SPECS};
use dea::model::scene::SCENES;
use dea::numerics::solver::Method;
use dea::share::{to_json, PIN_KEY, PIN_PREFIX, V1_DEFAULTS};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    let p = root().join(rel);
    fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// README.md and every docs/*.md, as paths relative to the repository.
fn doc_files() -> Vec<String> {
    let mut out = vec!["README.md".to_string()];
    let mut docs: Vec<String> = fs::read_dir(root().join("docs"))
        .expect("docs/ exists")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    docs.sort();
    out.extend(docs);
    out
}

/// The lines of a Markdown file outside fenced code blocks, numbered
/// from 1.
fn prose_lines(text: &str) -> Vec<(usize, &str)> {
    let mut fenced = false;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if !fenced {
            out.push((i + 1, line));
        }
    }
    out
}

/// A line without its inline code spans (a link's text may hold one; its
/// `](target)` stays outside).
fn without_code(line: &str) -> String {
    line.split('`').step_by(2).collect()
}

/// The targets of the inline links and images of one line.
fn link_targets(line: &str) -> Vec<String> {
    let line = without_code(line);
    let mut out = Vec::new();
    let mut rest = line.as_str();
    while let Some(i) = rest.find("](") {
        let after = &rest[i + 2..];
        let Some(end) = after.find(')') else { break };
        let target = after[..end].split_whitespace().next().unwrap_or("");
        out.push(target.trim_matches(|c| c == '<' || c == '>').to_string());
        rest = &after[end..];
    }
    out
}

/// GitHub's id for a heading: lower case, spaces to `-`, punctuation
/// other than `-` and `_` dropped (letters of any script kept).
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The heading ids of a Markdown file, with GitHub's `-1`, `-2` … for
/// repeated headings.
fn anchors(text: &str) -> BTreeSet<String> {
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut out = BTreeSet::new();
    for (_, line) in prose_lines(text) {
        let t = line.trim_start();
        if !t.starts_with('#') {
            continue;
        }
        let title = t.trim_start_matches('#');
        if !title.starts_with(' ') {
            continue;
        }
        let s = slug(title);
        let n = seen.entry(s.clone()).or_insert(0);
        out.insert(if *n == 0 {
            s.clone()
        } else {
            format!("{s}-{n}")
        });
        *n += 1;
    }
    out
}

#[test]
fn relative_links_resolve() {
    let mut broken = Vec::new();
    let mut checked = 0;
    for file in doc_files() {
        let text = read(&file);
        let dir = Path::new(&file).parent().unwrap_or(Path::new(""));
        for (n, line) in prose_lines(&text) {
            for target in link_targets(line) {
                if target.is_empty()
                    || target.starts_with("http://")
                    || target.starts_with("https://")
                    || target.starts_with("mailto:")
                {
                    continue;
                }
                checked += 1;
                let (path, anchor) = match target.split_once('#') {
                    Some((p, a)) => (p, Some(a)),
                    None => (target.as_str(), None),
                };
                // `#anchor` alone is a heading of this file.
                let rel = if path.is_empty() {
                    PathBuf::from(&file)
                } else {
                    dir.join(path)
                };
                let full = root().join(&rel);
                if !full.exists() {
                    broken.push(format!("{file}:{n}: {target}: no file {}", rel.display()));
                    continue;
                }
                if let Some(a) = anchor.filter(|_| rel.extension().is_some_and(|e| e == "md")) {
                    let ids = anchors(&fs::read_to_string(&full).unwrap_or_default());
                    if !ids.contains(a) {
                        broken.push(format!(
                            "{file}:{n}: {target}: no heading #{a} in {}",
                            rel.display()
                        ));
                    }
                }
            }
        }
    }
    assert!(checked > 10, "only {checked} relative links found");
    assert!(
        broken.is_empty(),
        "broken links:\n  {}",
        broken.join("\n  ")
    );
}

/// Whether a document names `key` in backticks: `` `key` `` or
/// `` `key=…` ``.
fn names(doc: &str, key: &str) -> bool {
    doc.contains(&format!("`{key}`")) || doc.contains(&format!("`{key}="))
}

/// The entries of `want` that `doc` does not name.
fn unnamed<'a>(doc: &str, want: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let set: BTreeSet<&str> = want.into_iter().collect();
    set.into_iter().filter(|k| !names(doc, k)).collect()
}

fn dea(args: &[&str], stdin: Option<&str>) -> String {
    use std::io::Write;
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_dea"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("dea runs");
    {
        let mut input = child.stdin.take().expect("stdin");
        input
            .write_all(stdin.unwrap_or("").as_bytes())
            .expect("stdin written");
    }
    let out = child.wait_with_output().expect("dea finishes");
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// The subcommands and flags `dea --help` lists.
fn usage() -> (BTreeSet<String>, BTreeSet<String>) {
    let help = dea(&["--help"], None);
    let mut commands = BTreeSet::new();
    let mut flags = BTreeSet::new();
    for line in help.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if let ["dea", cmd, ..] = words[..] {
            commands.insert(cmd.to_string());
        }
        for w in &words {
            let w = w.trim_start_matches('[');
            if let Some(name) = w.strip_prefix("--") {
                let name: String = name
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
                    .collect();
                if !name.is_empty() {
                    flags.insert(format!("--{name}"));
                }
            }
        }
    }
    (commands, flags)
}

/// Every key of the JSON objects in `text` (one per line, or one
/// pretty-printed), and of the objects in their arrays and nested objects
/// whose keys are field names (not parameter keys).
fn json_keys(text: &str, out: &mut BTreeSet<String>) {
    fn walk(v: &serde_json::Value, out: &mut BTreeSet<String>, depth: usize) {
        let serde_json::Value::Object(m) = v else {
            return;
        };
        for (k, x) in m {
            out.insert(k.clone());
            // Nested objects keyed by parameter or effect (`fitted`,
            // `relative`, `evaluations_by_effect` …) are not fields; arrays
            // of rows are, and so is the accuracy table's `reference`.
            if depth == 0 {
                if let serde_json::Value::Array(a) = x {
                    for row in a {
                        walk(row, out, depth + 1);
                    }
                } else if k == "reference" {
                    walk(x, out, depth + 1);
                }
            }
        }
    }
    let trimmed = text.trim();
    if let Ok(v) = serde_json::from_str::<serde_json::Value>(trimmed) {
        walk(&v, out, 0);
        return;
    }
    for line in trimmed.lines() {
        let v: serde_json::Value =
            serde_json::from_str(line).unwrap_or_else(|e| panic!("not JSON: {line}: {e}"));
        walk(&v, out, 0);
    }
}

/// The columns of a CSV header (the first line that is not a comment).
fn csv_columns(text: &str, out: &mut BTreeSet<String>) {
    if let Some(h) = text.lines().find(|l| !l.starts_with('#')) {
        out.extend(h.split(',').map(str::to_string));
    }
}

#[test]
fn cli_md_names_every_command_flag_and_field() {
    let doc = read("docs/cli.md");
    let (commands, flags) = usage();
    assert!(commands.len() >= 10, "dea --help lists {commands:?}");

    // A section per subcommand: a heading that names `dea <cmd>`.
    let headings: Vec<&str> = doc.lines().filter(|l| l.starts_with('#')).collect();
    let missing: Vec<&String> = commands
        .iter()
        .filter(|c| !headings.iter().any(|h| h.contains(&format!("`dea {c}`"))))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/cli.md has no section (a heading with `dea <cmd>`) for: {missing:?}"
    );
    // A flag may be shown with its value: `--steps N`.
    let missing: Vec<&String> = flags
        .iter()
        .filter(|f| !names(&doc, f) && !doc.contains(&format!("`{f} ")))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/cli.md does not name the flags {missing:?}"
    );

    // Output fields, from the commands' own output.
    let all_effects = Effect::ALL.map(|e| e.key()).join(",");
    let custom = format!("scene=custom&effects={all_effects}");
    let mut fields = BTreeSet::new();
    for q in ["", "scene=limits", "scene=gripper", "V=25", &custom] {
        json_keys(&dea(&["solve", q], None), &mut fields);
    }
    json_keys(&dea(&["solve", "h_a0=-3"], None), &mut fields);
    json_keys(&dea(&["batch"], Some("V=5\nh_a0=-3\n")), &mut fields);
    for q in [
        "theta_deg=90",
        "theta_deg=200&scene=limits",
        "tip_mm=20",
        "blocked_force_mN=2&scene=gripper",
    ] {
        json_keys(&dea(&["inverse", q], None), &mut fields);
    }
    json_keys(&dea(&["sensitivity", "V=5"], None), &mut fields);
    json_keys(&dea(&["table1", ""], None), &mut fields);
    json_keys(
        &dea(&["optimize", "V=5", "--vary", "h_a0"], None),
        &mut fields,
    );
    json_keys(&dea(&["accuracy", "V=5"], None), &mut fields);
    csv_columns(
        &dea(&["accuracy", "V=5", "--format", "csv"], None),
        &mut fields,
    );
    let dynq = "scene=dynamics&V=6&t_end_s=0.2";
    json_keys(&dea(&["dynamics", dynq], None), &mut fields);
    csv_columns(
        &dea(&["dynamics", dynq, "--format", "csv"], None),
        &mut fields,
    );
    let freq = ["frequency", dynq, "--from", "1", "--to", "1", "--n", "1"];
    json_keys(&dea(&freq, None), &mut fields);
    csv_columns(
        &dea(&[&freq[..], &["--format", "csv"]].concat(), None),
        &mut fields,
    );
    json_keys(
        &dea(&["accuracy", dynq, "--dynamics", "--t_end_s", "0.05"], None),
        &mut fields,
    );
    for (curve, q) in [
        ("theta-v", "npts=20"),
        ("energy", "V=5&nth=20"),
        ("force", "scene=gripper&V=5"),
        ("materials", "scene=materials&npts=10"),
    ] {
        json_keys(&dea(&["curve", curve, q], None), &mut fields);
        csv_columns(
            &dea(&["curve", curve, q, "--format", "csv"], None),
            &mut fields,
        );
    }
    let ab = "ab=1&a.V=4&V=6&scene=limits";
    json_keys(&dea(&["compare", ab], None), &mut fields);
    csv_columns(&dea(&["compare", ab, "--format", "csv"], None), &mut fields);
    let sweep = dea(
        &["sweep", "", "--from", "1", "--to", "8", "--steps", "8"],
        None,
    );
    csv_columns(&sweep, &mut fields);
    let dir = std::env::temp_dir().join(format!("dea-docs-{}", std::process::id()));
    fs::create_dir_all(&dir).expect("temp dir");
    let data = dir.join("sweep.csv");
    fs::write(&data, &sweep).expect("data written");
    let data = data.to_string_lossy().into_owned();
    json_keys(
        &dea(&["fit", "V=5", "--data", &data, "--fit", "c1,Y"], None),
        &mut fields,
    );
    let _ = fs::remove_dir_all(&dir);
    for args in [
        vec!["sweep", &custom, "--from", "0", "--to", "1", "--steps", "2"],
        vec![
            "sweep",
            "",
            "--from",
            "0",
            "--to",
            "1",
            "--steps",
            "2",
            "--hysteresis",
        ],
    ] {
        csv_columns(&dea(&args, None), &mut fields);
    }
    let map = dea(
        &["map", "", "--x", "h_a0:0.2:1:2", "--y", "Y:0.1:0.6:2"],
        None,
    );
    let mut map_cols = BTreeSet::new();
    csv_columns(&map, &mut map_cols);
    assert!(map_cols.contains("status"), "dea map header: {map_cols:?}");
    fields.insert("status".into());
    assert!(fields.len() > 60, "only {} fields found", fields.len());
    let missing = unnamed(&doc, fields.iter().map(String::as_str));
    assert!(
        missing.is_empty(),
        "docs/cli.md does not name the output fields {missing:?}"
    );
}

#[test]
fn links_md_names_every_key_and_value() {
    let doc = read("docs/links.md");
    let mut keys: BTreeSet<String> = SPECS.iter().map(|s| s.key.to_string()).collect();
    keys.extend(CHOICES.iter().map(|c| c.key.to_string()));
    for k in ["ver", "bend_len", "material", "scene", "effects", PIN_KEY] {
        keys.insert(k.to_string());
    }
    // The JSON export writes every key a link can carry, view keys included.
    let export: serde_json::Value =
        serde_json::from_str(&to_json(&V1_DEFAULTS)).expect("the export is JSON");
    keys.extend(export.as_object().expect("an object").keys().cloned());
    assert!(keys.len() > 30, "only {} keys", keys.len());
    let missing = unnamed(&doc, keys.iter().map(String::as_str));
    assert!(
        missing.is_empty(),
        "docs/links.md does not name the keys {missing:?}"
    );
    assert!(
        doc.contains(&format!("`{PIN_PREFIX}")),
        "docs/links.md does not name the prefix {PIN_PREFIX}"
    );

    let mut values: Vec<&str> = Vec::new();
    values.extend(SCENES.iter().map(|s| s.key));
    values.extend(Effect::ALL.map(|e| e.key()));
    values.extend(MATERIALS.iter().map(|m| m.key));
    for c in CHOICES {
        values.extend(c.options.iter().map(|o| o.0));
    }
    values.extend(Method::ALL.map(|m| m.key()));
    values.extend(MapOut::ALL.map(|m| m.key()));
    values.extend(["deformed", "opp"]);
    // Lists such as `strain,electric,…` name each effect too.
    let listed: BTreeSet<&str> = doc
        .split('`')
        .skip(1)
        .step_by(2)
        .flat_map(|code| code.split(','))
        .collect();
    let missing: Vec<&str> = unnamed(&doc, values.iter().copied())
        .into_iter()
        .filter(|v| !listed.contains(v))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/links.md does not name the values {missing:?}"
    );
}

#[test]
fn slugs_are_githubs() {
    assert_eq!(slug(" Breakdown (`breakdown`)"), "breakdown-breakdown");
    assert_eq!(slug(" The θ–V chart"), "the-θv-chart");
    assert_eq!(slug(" `dea map`"), "dea-map");
    let ids = anchors("# A\n## B\n```\n# not a heading\n```\n## B\n");
    assert_eq!(
        ids,
        ["a", "b", "b-1"].map(String::from).into_iter().collect()
    );
}
