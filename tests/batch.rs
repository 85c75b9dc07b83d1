//! `dea batch`: one JSON object per input line, in order, the same object
//! as `dea solve`; bad lines give their own `invalid` objects; the GNU
//! parallel form gives the same output as one process.

use std::io::Write;
use std::process::{Command, Output, Stdio};

use serde_json::Value;

fn dea_with_input(args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_dea"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run dea");
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    // Written from a thread so that a large input cannot deadlock against
    // a full stdout pipe.
    let feeder = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().unwrap();
    feeder.join().unwrap();
    out
}

fn solve(q: &str) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_dea"))
        .args(["solve", q])
        .output()
        .unwrap();
    serde_json::from_slice(&out.stdout).unwrap()
}

fn objects(out: &Output) -> Vec<Value> {
    String::from_utf8(out.stdout.clone())
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object per line"))
        .collect()
}

/// Random valid designs (LCG; ranges inside SPECS), a few per scene.
fn designs(n: usize, seed: u64) -> Vec<String> {
    let mut s = seed;
    let mut u = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|i| {
            let scene = ["si", "limits"][i % 2];
            format!(
                "scene={scene}&V={:.4}&h_a0={:.4}&l_opp={:.3}&Y={:.4}",
                1.0 + 24.0 * u(),
                0.1 + 0.9 * u(),
                20.0 + 80.0 * u(),
                0.1 + 0.5 * u()
            )
        })
        .collect()
}

#[test]
fn bad_lines_give_their_own_invalid_objects_in_order_and_the_rest_is_dea_solve() {
    let lines = [
        "V=5",
        "h_a0=-3",
        "https://dea.example/designer/?ver=1&V=6.5&h_a0=0.4&bend_len=opp",
        "V=abc",
        "",
        "scene=limits&V=8",
        "V=25",
        "scene=gripperz",
        "V=5&colour=red",
    ];
    let mut input = lines.join("\n").into_bytes();
    input.extend_from_slice(b"\n\xff\xfe\n"); // line 10: not UTF-8
    input.extend_from_slice(&vec![b'V'; 100_000]); // line 11: too long, no newline
    for jobs in ["1", "2"] {
        let out = dea_with_input(&["batch", "--jobs", jobs], &input);
        assert_eq!(out.status.code(), Some(0));
        let got = objects(&out);
        assert_eq!(got.len(), 11, "one object per line");
        let bad = [
            (2, "h_a0"),
            (4, "V"),
            (8, "scene"),
            (10, "query"),
            (11, "query"),
        ];
        for (i, obj) in got.iter().enumerate() {
            let no = i + 1;
            if let Some((_, key)) = bad.iter().find(|b| b.0 == no) {
                assert_eq!(obj["status"], "invalid", "line {no}");
                assert_eq!(obj["line"], no, "line {no}");
                assert_eq!(obj["key"], *key, "line {no}");
            } else {
                // Exactly the object of `dea solve` (the evaluation counts
                // included: they are per thread and reset per design).
                assert_eq!(*obj, solve(lines[i]), "line {no}");
            }
        }
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("line 9: warning: unknown key `colour`"),
            "{err}"
        );
        assert!(err.contains("11 lines, 5 invalid"), "{err}");
    }
}

/// `dea batch` writes its objects directly, without serde_json: each line
/// is, byte for byte, what `dea solve` prints for that query (serde_json's
/// key order, number text and escapes), over random designs in every
/// built-in scene, on and past the branch, with and without limits.
#[test]
fn batch_lines_are_byte_for_byte_what_dea_solve_prints() {
    let scenes = ["si", "limits", "gripper", "materials"];
    let mut qs = designs(150, 17);
    for (i, q) in qs.iter_mut().enumerate() {
        let scene = scenes[i % scenes.len()];
        *q = q.replacen("scene=si", &format!("scene={scene}"), 1);
        *q = q.replacen("scene=limits", &format!("scene={scene}"), 1);
    }
    let input = qs.join("\n") + "\n";
    let out = dea_with_input(&["batch"], input.as_bytes());
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), qs.len());
    let mut statuses = std::collections::BTreeSet::new();
    for (line, q) in lines.iter().zip(&qs) {
        let solo = Command::new(env!("CARGO_BIN_EXE_dea"))
            .args(["solve", q])
            .output()
            .unwrap();
        let solo = String::from_utf8(solo.stdout).unwrap();
        assert_eq!(*line, solo.trim_end(), "{q}");
        statuses.insert(serde_json::from_str::<Value>(line).unwrap()["status"].to_string());
    }
    // The designs reach both outcomes (V up to 25 kV is past pull-in for many).
    assert!(statuses.len() >= 2, "{statuses:?}");
}

#[test]
fn fields_print_only_those_fields_in_that_order() {
    let qs = designs(40, 3);
    let input = qs.join("\n") + "\nh_a0=-3\n";
    let fields = "status,theta_deg,field_over_breakdown,V_breakdown_kV,limit_kV";
    let out = dea_with_input(&["batch", "--fields", fields], input.as_bytes());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 41);
    for (line, q) in lines.iter().zip(&qs) {
        // Field order as asked (the text, not just the parsed object).
        let keys: Vec<&str> = line
            .split('"')
            .skip(1)
            .step_by(2)
            .filter(|k| fields.contains(k))
            .collect();
        assert_eq!(keys.join(","), fields, "{line}");
        let got: Value = serde_json::from_str(line).unwrap();
        let full = solve(q);
        for f in fields.split(',') {
            assert_eq!(
                got[f],
                full.get(f).cloned().unwrap_or(Value::Null),
                "{q}: {f}"
            );
        }
    }
    // An invalid line is printed whole.
    let last: Value = serde_json::from_str(lines[40]).unwrap();
    assert_eq!(last["status"], "invalid");
    assert_eq!(last["line"], 41);
    assert_eq!(last["key"], "h_a0");
    // A misspelt field is an error naming --fields.
    let out = dea_with_input(&["batch", "--fields", "theta_dge"], b"");
    assert_eq!(out.status.code(), Some(2));
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["key"], "--fields");
    assert!(j["message"].as_str().unwrap().contains("theta_dge"));
}

#[test]
fn output_does_not_depend_on_the_thread_count() {
    let input = designs(3000, 11).join("\n") + "\n";
    let one = dea_with_input(&["batch", "--jobs", "1"], input.as_bytes());
    let two = dea_with_input(&["batch", "--jobs", "2"], input.as_bytes());
    assert_eq!(objects(&one).len(), 3000);
    assert!(one.stdout == two.stdout);
}

/// The GNU parallel form of docs/cli.md ("Batch runs on many machines"):
/// `parallel --pipe -k` splits stdin into blocks of lines, runs one
/// `dea batch` per block and concatenates the outputs in input order. Equal, byte for byte, to one process. (Line
/// numbers in `invalid` objects count per block, so the input is valid.)
/// `parallel` comes from Debian via scripts/setup.sh; without it the test
/// is skipped with a notice, except under CI, where it fails.
#[test]
fn gnu_parallel_equals_a_single_process() {
    let have = Command::new("parallel")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !have {
        assert!(
            std::env::var_os("CI").is_none(),
            "GNU parallel missing: run scripts/setup.sh"
        );
        eprintln!("SKIPPED: GNU parallel not installed (scripts/setup.sh installs it)");
        return;
    }
    let input = designs(5000, 5).join("\n") + "\n";
    let single = dea_with_input(
        &[
            "batch",
            "--fields",
            "theta_deg,field_over_breakdown,limit_kV",
        ],
        input.as_bytes(),
    );
    let bin = env!("CARGO_BIN_EXE_dea");
    let par = {
        let mut child = Command::new("parallel")
            .args([
                "--will-cite",
                "--pipe",
                "-k",
                "-N",
                "700",
                "-j",
                "2",
                bin,
                "batch",
                "--jobs",
                "1",
            ])
            .args(["--fields", "theta_deg,field_over_breakdown,limit_kV"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run parallel");
        let mut stdin = child.stdin.take().unwrap();
        let data = input.clone().into_bytes();
        let feeder = std::thread::spawn(move || stdin.write_all(&data));
        let out = child.wait_with_output().unwrap();
        feeder.join().unwrap().unwrap();
        out
    };
    assert_eq!(
        par.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&par.stderr)
    );
    assert_eq!(objects(&single).len(), 5000);
    assert!(
        par.stdout == single.stdout,
        "parallel output differs from one process"
    );
}
