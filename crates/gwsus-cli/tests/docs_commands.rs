//! Every command shown in README.md and docs/*.md runs (issue 11: "every
//! shell command in README.md and docs/*.md runs in a test").
//!
//! Commands are taken from code blocks (fenced, or indented by four
//! spaces): lines that start with `gwsus `, `$ gwsus ` or `cargo run ... --`.
//! A fenced `sh`/`bash` block runs as one script (loops and `cp` included);
//! other command lines run one by one. Each runs under bash with `set -e`
//! in a fresh folder that holds `examples/`, with `gwsus` on the PATH and a
//! `cargo` stand-in that turns `cargo run [--release] -- ARGS` into
//! `gwsus ARGS` (the test must not start a build of its own).
//!
//! A command followed in its block by a line `error: ...` is an example of a
//! refused input: it must fail, and its stderr must contain that message.
//! Synopsis lines with placeholders (`--material M`, `FILE`, `[..]`, `|`)
//! are not commands; they are listed and counted, never silently dropped.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Debug)]
struct Snippet {
    doc: String,
    script: String,
    /// The message of an `error:` line that follows, if any.
    expect_error: Option<String>,
}

fn is_command(line: &str) -> bool {
    let l = line.trim_start().trim_start_matches("$ ");
    // `gwsus report: AIGO ...` is a line of output, not a command
    let sub_is_word = l
        .split_whitespace()
        .nth(1)
        .is_none_or(|w| !w.ends_with(':'));
    ((l.starts_with("gwsus ") || l == "gwsus") && sub_is_word)
        || l.starts_with("cargo run ")
        || l.starts_with("cp ")
}

/// A synopsis (placeholders), not a command to run.
fn is_synopsis(line: &str) -> bool {
    // placeholders are outside quotes: drop the quoted values first
    let unquoted: String = line.split('"').step_by(2).collect::<Vec<_>>().join(" ");
    if unquoted.contains('|') || unquoted.contains("...") || unquoted.contains(" [") {
        return true;
    }
    unquoted.split_whitespace().skip(1).any(|t| {
        let placeholder_word = matches!(
            t,
            "FILE" | "MODEL" | "SPEC" | "DIR" | "WHAT" | "PATH=VALUE" | "N" | "F"
        );
        let short_caps = t.len() <= 2
            && t.chars().next().is_some_and(|c| c.is_ascii_uppercase())
            && !t.chars().any(|c| c.is_ascii_digit() && t.len() == 1);
        placeholder_word || short_caps
    })
}

/// Join `\`-continued lines and drop a trailing `# comment`.
fn logical_lines(block: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    for raw in block.lines() {
        let l = raw.trim_end();
        if let Some(head) = l.strip_suffix('\\') {
            cur.push_str(head.trim());
            cur.push(' ');
            continue;
        }
        cur.push_str(l.trim_start());
        out.push(std::mem::take(&mut cur));
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

fn strip_comment(line: &str) -> String {
    // a `#` after white space outside quotes starts a comment
    let mut in_quote = false;
    let b = line.as_bytes();
    for (i, c) in line.char_indices() {
        if c == '"' {
            in_quote = !in_quote;
        }
        if c == '#' && !in_quote && i > 0 && b[i - 1] == b' ' {
            return line[..i].trim_end().to_string();
        }
    }
    line.to_string()
}

/// The code blocks of a Markdown text: (is a fenced shell block, text).
fn blocks(text: &str) -> Vec<(bool, String)> {
    let mut out = Vec::new();
    let mut lines = text.lines().peekable();
    let mut prev_blank = true;
    while let Some(line) = lines.next() {
        if let Some(lang) = line.trim_start().strip_prefix("```") {
            let shell = matches!(lang.trim(), "sh" | "bash" | "shell" | "console");
            let mut body = String::new();
            for l in lines.by_ref() {
                if l.trim_start().starts_with("```") {
                    break;
                }
                body.push_str(l);
                body.push('\n');
            }
            if lang.trim() != "rust" && lang.trim() != "toml" {
                out.push((shell, body));
            }
            prev_blank = false;
            continue;
        }
        if prev_blank && line.starts_with("    ") && !line.trim().is_empty() {
            let mut body = format!("{}\n", &line[4..]);
            while let Some(next) = lines.peek() {
                if next.starts_with("    ") || next.trim().is_empty() {
                    let l = lines.next().unwrap();
                    body.push_str(l.get(4..).unwrap_or(""));
                    body.push('\n');
                } else {
                    break;
                }
            }
            out.push((false, body));
            prev_blank = true;
            continue;
        }
        prev_blank = line.trim().is_empty();
    }
    out
}

fn snippets(doc: &str, text: &str, synopses: &mut Vec<String>) -> Vec<Snippet> {
    let mut out = Vec::new();
    for (shell, body) in blocks(text) {
        let lines = logical_lines(&body);
        if shell && lines.iter().any(|l| is_command(l)) {
            let script: Vec<String> = lines.iter().map(|l| strip_comment(l)).collect();
            out.push(Snippet {
                doc: doc.to_string(),
                script: script.join("\n"),
                expect_error: None,
            });
            continue;
        }
        for (i, l) in lines.iter().enumerate() {
            if !is_command(l) {
                continue;
            }
            let cmd = strip_comment(l.trim_start().trim_start_matches("$ "));
            if is_synopsis(&cmd) {
                synopses.push(format!("{doc}: {cmd}"));
                continue;
            }
            let expect_error = lines
                .get(i + 1)
                .and_then(|n| n.trim().strip_prefix("error: "))
                .map(str::to_string);
            out.push(Snippet {
                doc: doc.to_string(),
                script: cmd,
                expect_error,
            });
        }
    }
    out
}

fn docs() -> Vec<(String, String)> {
    let root = common::root();
    let mut files = vec![root.join("README.md")];
    let mut d: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    d.sort();
    files.extend(d);
    files
        .into_iter()
        .map(|p| {
            let name = p.strip_prefix(&root).unwrap().display().to_string();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        .collect()
}

/// A folder with `examples/`, and `bin/` holding `gwsus` and the `cargo`
/// stand-in.
fn sandbox() -> PathBuf {
    let dir = common::temp_dir("docs-commands");
    std::os::unix::fs::symlink(common::root().join("examples"), dir.join("examples")).unwrap();
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_gwsus"), bin.join("gwsus")).unwrap();
    let cargo = "#!/usr/bin/env bash\n\
        # cargo run [--release] [-p X] -- ARGS  ->  gwsus ARGS\n\
        [ \"$1\" = run ] || { echo \"docs test: only 'cargo run' is stood in for\" >&2; exit 2; }\n\
        while [ $# -gt 0 ] && [ \"$1\" != -- ]; do shift; done\n\
        shift\n\
        exec gwsus \"$@\"\n";
    let p = bin.join("cargo");
    std::fs::write(&p, cargo).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
    dir
}

fn run(dir: &Path, script: &str) -> (bool, String) {
    let path = format!(
        "{}:{}",
        dir.join("bin").display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let out = Command::new("bash")
        .arg("-c")
        .arg(format!("set -e\n{script}"))
        .current_dir(dir)
        .env("PATH", path)
        .output()
        .expect("bash runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn every_documented_command_runs() {
    let mut synopses = Vec::new();
    let mut all = Vec::new();
    for (doc, text) in docs() {
        all.extend(snippets(&doc, &text, &mut synopses));
    }
    // The docs show at least the README's tour and the conventions'
    // examples; an extraction that finds none is broken, not green.
    assert!(all.len() >= 20, "only {} commands found", all.len());
    let dir = sandbox();
    let mut failures = Vec::new();
    let mut slow = Vec::new();
    for s in &all {
        let t = std::time::Instant::now();
        let (ok, stderr) = run(&dir, &s.script);
        slow.push((t.elapsed().as_secs_f64(), s.script.clone()));
        match &s.expect_error {
            None if !ok => failures.push(format!(
                "{}: `{}` failed:\n{}",
                s.doc,
                s.script,
                stderr.lines().last().unwrap_or("")
            )),
            Some(msg) if ok || !stderr.contains(msg.as_str()) => failures.push(format!(
                "{}: `{}` should fail with {msg:?}; got (ok = {ok}):\n{stderr}",
                s.doc, s.script
            )),
            _ => {}
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    slow.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (t, script) in slow.iter().take(5) {
        eprintln!("{t:6.2} s  {}", script.lines().next().unwrap_or(""));
    }
    eprintln!(
        "{} documented commands run; {} synopsis lines not run:\n  {}",
        all.len(),
        synopses.len(),
        synopses.join("\n  ")
    );
    assert!(
        failures.is_empty(),
        "{} of {} documented commands fail:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n\n")
    );
}

#[test]
fn extraction_finds_commands_synopses_and_expected_errors() {
    let md = "Intro\n\n    gwsus modes FILE [--fmax F]\n    gwsus report --json\n    \
              error: nope\n\n```sh\nfor t in 1 2; do\n  gwsus noise --freq 100 \\\n    --json\ndone\n```\n\n\
              ```text\n$ gwsus modes examples/a.toml --fmax 260   # all modes\n  1  0.9 Hz\n```\n";
    let mut syn = Vec::new();
    let s = snippets("t.md", md, &mut syn);
    assert_eq!(syn.len(), 1, "{syn:?}");
    assert_eq!(s.len(), 3, "{s:?}");
    assert_eq!(s[0].script, "gwsus report --json");
    assert_eq!(s[0].expect_error.as_deref(), Some("nope"));
    assert!(
        s[1].script.contains("gwsus noise --freq 100 --json"),
        "{s:?}"
    );
    assert_eq!(s[2].script, "gwsus modes examples/a.toml --fmax 260");
    assert!(is_synopsis(
        "gwsus cryo --material M --absorbed-power P --mirror-temperature Tm"
    ));
    assert!(!is_synopsis("gwsus materials --temperature 20K"));
}
