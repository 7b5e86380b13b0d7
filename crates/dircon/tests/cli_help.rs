//! `dircon --help` and every subcommand's help (issue 4): each option
//! or argument that takes a value says its default, whether clap's
//! `[default: ...]` or the doc's own, so that a user never has to read
//! the source to know what a run does.  The subcommands are read from
//! `dircon --help`, so a new one is checked too.

use std::process::Command;

fn help(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_dircon"))
        .args(args)
        .arg("--help")
        .output()
        .expect("run dircon");
    assert!(out.status.success(), "{args:?} --help failed");
    String::from_utf8(out.stdout).expect("UTF-8 help")
}

/// The entries of the help's `section:` (e.g. "Options"), each with its
/// wrapped lines joined: (the flag or argument, its description).
fn entries(text: &str, section: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    let header = format!("{section}:");
    let mut lines = text.lines().skip_while(|l| *l != header).skip(1);
    for line in lines.by_ref().take_while(|l| !l.trim().is_empty()) {
        // An entry is indented 2 (6 with no short flag), a wrapped line
        // to the descriptions' column.
        let indent = line.len() - line.trim_start().len();
        let entry = Some(line.trim()).filter(|_| indent <= 6);
        match (entry, out.last_mut()) {
            (Some(entry), _) => {
                let (spec, doc) = entry.split_once("  ").unwrap_or((entry, ""));
                out.push((spec.trim().to_string(), doc.trim().to_string()));
            }
            (None, Some(last)) => {
                last.1.push(' ');
                last.1.push_str(line.trim());
            }
            (None, None) => panic!("a wrapped line before any entry: {line}"),
        }
    }
    out
}

#[test]
fn every_option_with_a_value_shows_its_default() {
    let top = help(&[]);
    let commands: Vec<String> = entries(&top, "Commands")
        .into_iter()
        .map(|(name, _)| name)
        .filter(|name| name != "help")
        .collect();
    for expected in ["plan", "compare", "model", "simulate", "sweep"] {
        assert!(commands.iter().any(|c| c == expected), "{commands:?}");
    }
    for command in &commands {
        let text = help(&[command]);
        let mut listed = entries(&text, "Options");
        assert!(listed.len() > 2, "{command}: no options in\n{text}");
        listed.extend(entries(&text, "Arguments"));
        for (spec, doc) in listed {
            assert!(!doc.is_empty(), "{command} {spec}: no description");
            let takes_value = spec.contains('<') || spec.starts_with('[');
            if takes_value {
                assert!(
                    doc.contains("[default: "),
                    "dircon {command} {spec}: no default in `{doc}`"
                );
            }
        }
    }
}

/// The parser behind the check: wrapped lines belong to their entry.
#[test]
fn wrapped_help_lines_join_their_entry() {
    let text = "Options:\n  --a <A>  first\n           more [default: 1]\n      --b  flag\n\nX:\n";
    assert_eq!(
        entries(text, "Options"),
        [
            ("--a <A>".to_string(), "first more [default: 1]".to_string()),
            ("--b".to_string(), "flag".to_string())
        ]
    );
}
