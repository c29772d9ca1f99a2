//! docs/cli.md, the command reference, is the binary's own `--help` texts: this test builds
//! it from them and fails when the checked-in file differs (a flag added or changed and the
//! file not regenerated). `scripts/cli-reference` regenerates it (this test with
//! GAITMAP_BLESS=1). Every command's help also has to show an example.

use std::path::Path;

use crate::common;
use common::gaitmap;

/// The help of `args` (`--help` appended), as the binary prints it.
fn help(args: &[&str]) -> String {
    let mut all = args.to_vec();
    all.push("--help");
    let out = gaitmap(&all);
    assert!(out.status.success(), "{all:?}: {:?}", out.status);
    String::from_utf8(out.stdout).unwrap()
}

/// The commands listed under "Commands:" in the top-level help, without `help`.
fn commands(top: &str) -> Vec<String> {
    top.lines()
        .skip_while(|l| l.trim() != "Commands:")
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .map(String::from)
        .collect()
}

fn reference() -> String {
    let top = help(&[]);
    let commands = commands(&top);
    assert!(commands.len() >= 10, "{commands:?}");
    let mut md = String::from(
        "# Command reference\n\n\
         Every command's `--help`, as `gaitmap` prints it. Generated: run\n\
         `scripts/cli-reference` after changing a command's flags or help\n\
         (`tests/it/cli_reference.rs` fails while this file is stale).\n\n",
    );
    md.push_str("## Contents\n\n");
    for c in &commands {
        md.push_str(&format!("- [`gaitmap {c}`](#gaitmap-{c})\n"));
    }
    md.push_str(&format!("\n## gaitmap\n\n```text\n{}```\n", top));
    for c in &commands {
        md.push_str(&format!("\n## gaitmap {c}\n\n```text\n{}```\n", help(&[c])));
    }
    md
}

#[test]
fn the_command_reference_is_the_binarys_help() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cli.md");
    let wanted = reference();
    if std::env::var_os("GAITMAP_BLESS").is_some() {
        std::fs::write(&path, &wanted).unwrap();
        return;
    }
    let stored = std::fs::read_to_string(&path).unwrap_or_default();
    if stored != wanted {
        let line = stored
            .lines()
            .zip(wanted.lines())
            .position(|(a, b)| a != b)
            .map_or(stored.lines().count().min(wanted.lines().count()), |i| i)
            + 1;
        panic!(
            "docs/cli.md is stale from line {line} on (the binary's help changed): run scripts/cli-reference"
        );
    }
}

/// The README's table of commands has a row for every command the binary has.
#[test]
fn the_readmes_table_lists_every_command() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    for c in commands(&help(&[])) {
        assert!(
            readme.contains(&format!("| `gaitmap {c}")),
            "README.md's table of commands has no row for `gaitmap {c}`"
        );
    }
}

#[test]
fn every_command_shows_an_example() {
    for c in commands(&help(&[])) {
        let text = help(&[&c]);
        assert!(
            text.contains("Examples:") || text.contains("Example:"),
            "`gaitmap {c} --help` shows no example"
        );
    }
}
