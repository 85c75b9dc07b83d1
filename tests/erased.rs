//! The page makes every effect and memo through `ui/erased.rs`, so that
//! the reactive machinery around them is compiled once per value type,
//! not once per call site (docs/benchmarks.md, "Bundle"). A direct
//! `Effect::new` or `Memo::new` in `src/ui/` compiles, works and only
//! costs bundle size, so nothing else would notice it: this test does.

use std::path::{Path, PathBuf};

fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("src/ui is readable") {
        let p = e.expect("a directory entry").path();
        if p.is_dir() {
            rs_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn effects_and_memos_go_through_erased() {
    let ui = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/ui");
    let mut files = Vec::new();
    rs_files(&ui, &mut files);
    assert!(files.len() > 20, "src/ui has its files ({})", files.len());
    let mut direct = Vec::new();
    for f in &files {
        if f.ends_with("erased.rs") {
            continue;
        }
        let text = std::fs::read_to_string(f).expect("a readable source file");
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            for call in ["Effect::new(", "Memo::new(", "Memo::new_with_compare("] {
                if code.contains(call) {
                    direct.push(format!("{}:{}: {}", f.display(), n + 1, line.trim()));
                }
            }
        }
    }
    assert!(
        direct.is_empty(),
        "use ui::erased::{{effect, memo}} instead of:\n{}",
        direct.join("\n")
    );
    // The check can see a call: erased.rs itself makes them.
    let erased = std::fs::read_to_string(ui.join("erased.rs")).expect("ui/erased.rs");
    assert!(erased.contains("Effect::new(") && erased.contains("Memo::new("));
}
