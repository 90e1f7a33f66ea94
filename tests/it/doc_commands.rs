//! The shell commands of README.md and of the pages under docs/ run as documented.
//!
//! A documented command is a line of a ```` ```sh ```` block (or a `$ ` line of a
//! ```` ```console ```` block) that starts with `adhfit ` or `cargo run --release -- `; a
//! trailing `\` continues it on the next line. Each runs with the built binary in a temporary
//! directory holding copies of `data/` and `tests/data/`, so its outputs never land in the
//! tree: one directory per page, the page's commands in their order (a command may read what
//! an earlier one on the same page wrote). It must exit with its documented code:
//!
//! - 0, unless the command ends with a comment `# exit N`: 3 where the page says the verdict
//!   is poor, 2 for a refused input, 1 for a failed fit (the comment is stripped);
//! - `# skip: REASON` skips it: a command that needs what CI may not have (a scheduler, your
//!   own files) or a slow one. Skips are counted and printed with their reasons.
//!
//! Every `data/…` or `tests/data/…` path a command names must exist in the repository, skipped
//! or not. A command that runs may not use shell syntax (pipes, redirections, variables, `;`)
//! or absolute paths. Other comments (`# the main job`) are ignored. docs/dev/testing.md
//! states the same convention for authors.

use std::path::{Path, PathBuf};
use std::process::Command;

/// What a documented command is expected to do.
#[derive(Debug, PartialEq)]
enum Expect {
    /// Run it and compare its exit code.
    Exit(i32),
    /// Do not run it (the reason is printed).
    Skip(String),
}

/// One documented command.
#[derive(Debug)]
struct DocCommand {
    /// The page, relative to the repository root.
    page: String,
    /// The line (1-based) where the command starts.
    line: usize,
    /// The command as written, without its comment.
    text: String,
    /// The arguments after `adhfit` (or after `cargo run --release --`).
    args: Vec<String>,
    /// Shell syntax outside quotes (a pipe, a redirection, a variable, …).
    shell_syntax: bool,
    expect: Expect,
}

impl DocCommand {
    fn place(&self) -> String {
        format!("{}:{}: `{}`", self.page, self.line, self.text)
    }
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every Markdown page under docs/, in a fixed order.
fn pages() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "md") {
                out.push(p);
            }
        }
    }
    let mut out = vec![root().join("README.md")];
    walk(&root().join("docs"), &mut out);
    out
}

/// The kind of the fenced block a line is in.
#[derive(Clone, Copy, PartialEq)]
enum Block {
    Outside,
    Shell,
    Console,
    Other,
}

/// The documented commands of one page (`page` names it in messages).
fn extract(page: &str, text: &str) -> Result<Vec<DocCommand>, String> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut block = Block::Outside;
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i].trim_start();
        if let Some(info) = line.strip_prefix("```") {
            block = if block != Block::Outside {
                Block::Outside
            } else {
                match info.split_whitespace().next().unwrap_or("") {
                    "sh" | "bash" | "shell" => Block::Shell,
                    "console" => Block::Console,
                    _ => Block::Other,
                }
            };
            i += 1;
            continue;
        }
        let start = i;
        let first = match block {
            Block::Shell => Some(line),
            Block::Console => line.strip_prefix("$ "),
            Block::Outside | Block::Other => None,
        };
        i += 1;
        let Some(first) = first else { continue };
        // A trailing backslash continues the command on the next line.
        let mut logical = first.trim_end().to_string();
        while logical.ends_with('\\') && i < lines.len() {
            logical.pop();
            logical.push(' ');
            logical.push_str(lines[i].trim());
            i += 1;
        }
        let rest = if let Some(r) = logical.strip_prefix("adhfit ") {
            r
        } else if let Some(r) = logical.strip_prefix("cargo run --release -- ") {
            r
        } else {
            continue;
        };
        let (words, shell_syntax, comment) =
            split(rest).map_err(|e| format!("{page}:{}: {e}", start + 1))?;
        let expect =
            expectation(comment.as_deref()).map_err(|e| format!("{page}:{}: {e}", start + 1))?;
        let text = match logical.find(" #") {
            Some(k) if comment.is_some() => logical[..k].trim_end().to_string(),
            _ => logical.clone(),
        };
        out.push(DocCommand {
            page: page.to_string(),
            line: start + 1,
            text,
            args: words,
            shell_syntax,
            expect,
        });
    }
    Ok(out)
}

/// Splits a command into words as a POSIX shell would for simple commands (quotes, backslash
/// escapes), stopping at a comment; says whether shell syntax appears outside quotes.
fn split(s: &str) -> Result<(Vec<String>, bool, Option<String>), String> {
    let mut words = Vec::new();
    let mut word = String::new();
    let mut in_word = false;
    let mut shell = false;
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\'' => {
                in_word = true;
                loop {
                    match chars.next() {
                        Some('\'') => break,
                        Some(x) => word.push(x),
                        None => return Err("unclosed single quote".into()),
                    }
                }
            }
            '"' => {
                in_word = true;
                loop {
                    match chars.next() {
                        Some('"') => break,
                        Some('\\') => word.push(chars.next().ok_or("unclosed double quote")?),
                        Some('$' | '`') => {
                            shell = true;
                        }
                        Some(x) => word.push(x),
                        None => return Err("unclosed double quote".into()),
                    }
                }
            }
            '\\' => {
                in_word = true;
                word.push(chars.next().ok_or("a trailing backslash")?);
            }
            '#' if !in_word => {
                let comment: String = chars.collect();
                return Ok((words, shell, Some(comment.trim().to_string())));
            }
            c if c.is_whitespace() => {
                if in_word {
                    words.push(std::mem::take(&mut word));
                    in_word = false;
                }
            }
            '|' | '<' | '>' | ';' | '&' | '$' | '`' | '(' | ')' | '*' | '?' => {
                shell = true;
                in_word = true;
                word.push(c);
            }
            c => {
                in_word = true;
                word.push(c);
            }
        }
    }
    if in_word {
        words.push(word);
    }
    Ok((words, shell, None))
}

/// The expectation a trailing comment states: `exit N`, `skip: REASON`, or nothing (exit 0).
fn expectation(comment: Option<&str>) -> Result<Expect, String> {
    let Some(c) = comment else {
        return Ok(Expect::Exit(0));
    };
    if let Some(reason) = c.strip_prefix("skip:") {
        let reason = reason.trim();
        if reason.is_empty() {
            return Err("`# skip:` needs a reason".into());
        }
        return Ok(Expect::Skip(reason.to_string()));
    }
    if let Some(code) = c.strip_prefix("exit ") {
        let code = code.split_whitespace().next().unwrap_or("");
        return code
            .parse()
            .map(Expect::Exit)
            .map_err(|_| format!("`# exit {code}`: not an exit code"));
    }
    Ok(Expect::Exit(0))
}

/// The problems of a command's paths: shipped files that do not exist, absolute paths.
fn path_problems(c: &DocCommand) -> Vec<String> {
    let mut out = Vec::new();
    for w in &c.args {
        let value = w.split_once('=').map_or(w.as_str(), |(_, v)| v);
        for p in [w.as_str(), value] {
            if (p.starts_with("data/") || p.starts_with("tests/data/")) && !root().join(p).exists()
            {
                out.push(format!("{}: names {p}, which does not exist", c.place()));
            }
        }
        if value.starts_with('/') && !matches!(c.expect, Expect::Skip(_)) {
            out.push(format!(
                "{}: names the absolute path {value} (outputs must stay in the sandbox)",
                c.place()
            ));
        }
    }
    out
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let dst = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_tree(&e.path(), &dst);
        } else {
            std::fs::copy(e.path(), dst).unwrap();
        }
    }
}

/// Runs one page's commands in order in a fresh sandbox; returns the failures.
fn run_page(commands: &[&DocCommand]) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    for sub in ["data", "tests/data"] {
        copy_tree(&root().join(sub), &dir.path().join(sub));
    }
    let mut failures = Vec::new();
    for c in commands {
        let Expect::Exit(want) = c.expect else {
            continue;
        };
        let out = Command::new(env!("CARGO_BIN_EXE_adhfit"))
            .args(&c.args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        let got = out.status.code();
        if got != Some(want) {
            let stderr = String::from_utf8_lossy(&out.stderr);
            let tail: Vec<&str> = stderr.lines().rev().take(6).collect();
            let tail: Vec<&str> = tail.into_iter().rev().collect();
            failures.push(format!(
                "{}: exit {} where the page documents {want}{}\n    {}",
                c.place(),
                got.map_or("by a signal".to_string(), |g| g.to_string()),
                if want == 0 {
                    " (no `# exit N` comment)"
                } else {
                    ""
                },
                tail.join("\n    ")
            ));
        }
    }
    failures
}

#[test]
fn the_documented_commands_exit_as_documented() {
    let mut commands = Vec::new();
    let mut failures = Vec::new();
    for p in pages() {
        let page = p.strip_prefix(root()).unwrap().display().to_string();
        match extract(&page, &std::fs::read_to_string(&p).unwrap()) {
            Ok(c) => commands.extend(c),
            Err(e) => failures.push(e),
        }
    }
    // The extraction itself works: the README's main job is among the commands, run.
    assert!(
        commands.iter().any(|c| c.page == "README.md"
            && c.text
                .starts_with("cargo run --release -- fit data/curves/silica_0.5uN.csv")
            && c.expect == Expect::Exit(0)),
        "the README's main job was not found among the documented commands"
    );
    for c in &commands {
        failures.extend(path_problems(c));
        if c.shell_syntax && !matches!(c.expect, Expect::Skip(_)) {
            failures.push(format!(
                "{}: uses shell syntax this test does not run; write it without, or mark it \
                 `# skip: REASON`",
                c.place()
            ));
        }
    }
    let mut by_page: Vec<(&str, Vec<&DocCommand>)> = Vec::new();
    for c in &commands {
        match by_page.iter_mut().find(|(p, _)| *p == c.page) {
            Some((_, v)) => v.push(c),
            None => by_page.push((&c.page, vec![c])),
        }
    }
    let ran: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = by_page
            .iter()
            .map(|(_, cs)| s.spawn(|| run_page(cs)))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    failures.extend(ran);
    let skipped: Vec<&DocCommand> = commands
        .iter()
        .filter(|c| matches!(c.expect, Expect::Skip(_)))
        .collect();
    println!(
        "documented commands: {} run, {} skipped, on {} pages",
        commands.len() - skipped.len(),
        skipped.len(),
        by_page.len()
    );
    for c in &skipped {
        if let Expect::Skip(reason) = &c.expect {
            println!("  skipped {}:{}: {reason}", c.page, c.line);
        }
    }
    assert!(
        failures.is_empty(),
        "{} documented command(s) failed (the convention: docs/dev/testing.md):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn the_convention_is_read_as_documented() {
    let page = "\
text
```sh
adhfit fit data/a.csv --free E   # exit 3
cargo run --release -- simulate \"data/s s.toml\" \\
  --model all
adhfit fit maps/ --shard $TASK/16   # skip: needs SLURM
pip install ./python
# adhfit in a comment line is not a command
```
```console
$ adhfit info data/b.jpk-force   # the first curve
output line adhfit
```
```text
adhfit fit CURVE
```
";
    let c = extract("p.md", page).unwrap();
    assert_eq!(c.len(), 4);
    assert_eq!(c[0].args, ["fit", "data/a.csv", "--free", "E"]);
    assert_eq!(c[0].expect, Expect::Exit(3));
    assert_eq!(c[0].text, "adhfit fit data/a.csv --free E");
    assert_eq!(
        c[1].args,
        ["simulate", "data/s s.toml", "--model", "all"],
        "quotes and a continued line"
    );
    assert_eq!((c[1].line, &c[1].expect), (4, &Expect::Exit(0)));
    assert!(c[2].shell_syntax);
    assert_eq!(c[2].expect, Expect::Skip("needs SLURM".into()));
    assert_eq!(c[3].args, ["info", "data/b.jpk-force"]);
    assert_eq!(c[3].expect, Expect::Exit(0), "another comment means exit 0");
    assert!(extract("p.md", "```sh\nadhfit x   # skip:\n```\n").is_err());
    assert!(path_problems(&c[0])
        .iter()
        .any(|p| p.contains("data/a.csv, which does not exist")));
}
