//! Every command's help ends with examples, and every example runs: the lines under
//! `Examples:` of `sta help CMD` are run in order in a fresh directory and must succeed. The man pages
//! carry the same examples.

use crate::common;

use std::path::Path;

use common::{command, ok_text, tmp};

/// The commands `sta --help` lists.
fn commands() -> Vec<String> {
    let help = ok_text(&["--help"]);
    let list: Vec<String> = help
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_string)
        .collect();
    assert!(
        list.len() >= 10,
        "too few commands parsed from --help: {list:?}"
    );
    list
}

/// The example lines of a help text (`  sta …` under `Examples:`), as argument vectors.
fn examples(help: &str) -> Vec<Vec<String>> {
    help.lines()
        .skip_while(|l| l.trim() != "Examples:")
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .map(|l| {
            let words: Vec<String> = l.split_whitespace().map(str::to_string).collect();
            assert_eq!(words[0], "sta", "an example that is not a sta command: {l}");
            words[1..].to_vec()
        })
        .collect()
}

fn run_in(dir: &Path, args: &[String]) {
    let out = command()
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "the help example `sta {}` failed ({:?}): {}",
        args.join(" "),
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_command_has_examples_and_each_one_runs() {
    for cmd in commands() {
        let help = ok_text(&["help", &cmd]);
        let list = examples(&help);
        assert!(!list.is_empty(), "`sta help {cmd}` has no examples");
        assert!(
            list.iter().any(|args| args[0] == cmd),
            "no example of `sta help {cmd}` runs {cmd}"
        );
        // in order, in one fresh directory: an example may make the file the next one reads;
        // the measured files the examples name are there too (tests/fixtures/help)
        let dir = tmp(&format!("help-{cmd}"));
        std::fs::create_dir_all(&dir).unwrap();
        let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/help");
        for entry in std::fs::read_dir(&fixtures).unwrap() {
            let path = entry.unwrap().path();
            std::fs::copy(&path, dir.join(path.file_name().unwrap())).unwrap();
        }
        for args in &list {
            run_in(&dir, args);
        }
    }
}

#[test]
fn the_top_level_examples_run_in_order() {
    let dir = tmp("help-top");
    std::fs::create_dir_all(&dir).unwrap();
    let list = examples(&ok_text(&["--help"]));
    assert!(list.len() >= 3);
    for args in &list {
        run_in(&dir, args);
    }
}

#[test]
fn the_man_pages_carry_the_examples() {
    let top = ok_text(&["man"]);
    assert!(top.contains("Examples:"), "sta.1 has no examples");
    let dir = tmp("help-man");
    ok_text(&["man", "--dir", dir.to_str().unwrap()]);
    for cmd in commands() {
        let page = std::fs::read_to_string(dir.join(format!("sta-{cmd}.1")))
            .unwrap_or_else(|e| panic!("no man page for {cmd}: {e}"));
        let first = &examples(&ok_text(&["help", &cmd]))[0];
        // roff escapes hyphens: compare the words without them
        let plain = |s: &str| s.replace("\\-", "-");
        assert!(
            plain(&page).contains(&first.join(" ")),
            "sta-{cmd}.1 lacks its example `sta {}`",
            first.join(" ")
        );
    }
}
