//! End-to-end tests of what surrounds the commands: `sta completions` and `sta man`, and the
//! help texts (defaults in scientific notation, `--save` naming every command that loads).

use crate::common;

use common::{ok, sta, tmp};

#[test]
fn completions_and_man_page() {
    for shell in ["bash", "zsh", "fish"] {
        let s = String::from_utf8(ok(&["completions", shell])).unwrap();
        assert!(
            s.len() > 1000 && s.contains("min-time") && s.contains("export"),
            "{shell}"
        );
    }
    let man = String::from_utf8(ok(&["man"])).unwrap();
    assert!(
        man.contains(".TH sta") && man.contains("min\\-time"),
        "{}",
        &man[..200]
    );
    let dir = tmp("man");
    ok(&["man", "--dir", dir.to_str().unwrap()]);
    assert!(dir.join("sta.1").exists() && dir.join("sta-export.1").exists());
    assert_eq!(sta(&["completions", "tcsh"]).status.code(), Some(2));
}

#[test]
fn help_shows_tolerances_in_scientific_notation() {
    let help = String::from_utf8(ok(&["simulate", "--help"])).unwrap();
    assert!(
        help.contains("[default: 1e-10]") && help.contains("[default: 1e-12]"),
        "{help}"
    );
    assert!(!help.contains("0.0000000001"));
}

#[test]
fn save_help_names_every_command_that_loads_a_design() {
    let commands = [
        "simulate",
        "export",
        "track",
        "animate",
        "plot",
        "sensitivity",
        "sweep",
        "map",
        "min-time",
        "optimal-tf",
        "figures",
        "identify",
    ];
    let help = String::from_utf8(ok(&["design", "--help"])).unwrap();
    let save = &help[help.find("--save <FILE>").expect("--save in the help")..];
    let save = save
        .split("\n\n")
        .next()
        .unwrap()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    for command in commands {
        let own = String::from_utf8(ok(&[command, "--help"])).unwrap();
        if own.contains("--load <FILE>") {
            assert!(save.contains(command), "{command} takes --load: {save}");
        }
    }
}
