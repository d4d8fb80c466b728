//! README's command block against clap's own definition of the command line: every command
//! and every flag clap knows is in the block under its command, the block names no flag
//! clap does not know, and every literal value the block shows for a flag with a default is
//! that default. A flag added to the code and not to README fails here.

use clap::CommandFactory;

/// The lines of the fenced block that follows README's "## Command line" heading.
fn readme_block() -> String {
    let readme = include_str!("../README.md");
    let (_, after) = readme
        .split_once("## Command line\n")
        .expect("README has a '## Command line' section");
    let (_, body) = after
        .split_once("\n```")
        .expect("the section has a fenced block");
    let (_, body) = body.split_once('\n').expect("a fence line");
    let (block, _) = body.split_once("```").expect("the block is closed");
    block.to_owned()
}

/// The block's entries: the command path (`["fis", "eval"]`) and its text, continuation lines
/// (indented) included, with the shorthands the block defines (`CONTROLLERS = ...`) written
/// out.
fn entries(block: &str) -> Vec<(Vec<String>, String)> {
    let shorthands: Vec<(String, String)> = block
        .lines()
        .filter_map(|line| {
            let (name, text) = line.split_once(" = ")?;
            let name = name.trim();
            (!name.is_empty() && name.chars().all(|c| c.is_ascii_uppercase()))
                .then(|| (format!("[{name}]"), text.to_owned()))
        })
        .collect();
    let mut out: Vec<(Vec<String>, String)> = Vec::new();
    for line in block.lines() {
        let mut line = line.to_owned();
        for (name, text) in &shorthands {
            line = line.replace(name, text);
        }
        if line.contains(" = ") && shorthands.iter().any(|(_, t)| line.ends_with(t.as_str())) {
            continue;
        }
        if let Some(rest) = line.strip_prefix("fuzzynav") {
            let words: Vec<String> = rest
                .split_whitespace()
                .map(|w| w.trim_start_matches('['))
                .take_while(|w| {
                    !w.is_empty()
                        && !w.starts_with('-')
                        && w.chars().all(|c| c.is_ascii_lowercase() || c == '-')
                })
                .map(str::to_owned)
                .collect();
            out.push((words, rest.to_owned()));
        } else if let Some(last) = out.last_mut() {
            last.1.push('\n');
            last.1.push_str(&line);
        }
    }
    out
}

/// Every leaf command of clap's tree with its path.
fn commands() -> Vec<(Vec<String>, clap::Command)> {
    fn walk(
        prefix: Vec<String>,
        command: &clap::Command,
        out: &mut Vec<(Vec<String>, clap::Command)>,
    ) {
        for sub in command.get_subcommands() {
            if sub.get_name() == "help" {
                continue;
            }
            let mut path = prefix.clone();
            path.push(sub.get_name().to_owned());
            if sub.has_subcommands() {
                walk(path, sub, out);
            } else {
                out.push((path, sub.clone()));
            }
        }
    }
    let mut out = Vec::new();
    walk(Vec::new(), &fuzzynav::cli::Cli::command(), &mut out);
    out
}

/// `--flag` words of `text`, each with the word after it when that is a value.
fn flags_in(text: &str) -> Vec<(String, Option<String>)> {
    let words: Vec<&str> = text
        .split(|c: char| c.is_whitespace() || c == '[' || c == ']' || c == '(' || c == ')')
        .filter(|w| !w.is_empty())
        .collect();
    let mut out = Vec::new();
    for (i, word) in words.iter().enumerate() {
        let Some(name) = word.strip_prefix("--") else {
            continue;
        };
        let name = name.split('=').next().unwrap_or(name);
        let name: String = name
            .chars()
            .take_while(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || *c == '-')
            .collect();
        if name.is_empty() {
            continue;
        }
        let value = words
            .get(i + 1)
            .filter(|v| !v.starts_with('-') && !v.starts_with('|'))
            .map(|v| (*v).to_owned());
        out.push((name, value));
    }
    out
}

#[test]
fn every_command_and_flag_is_in_readme_and_readme_names_no_other() {
    let block = readme_block();
    let entries = entries(&block);
    let commands = commands();
    let mut problems = Vec::new();
    for (path, command) in &commands {
        let text: String = entries
            .iter()
            .filter(|(p, _)| p == path)
            .map(|(_, t)| t.as_str())
            .collect::<Vec<_>>()
            .join("\n");
        if text.is_empty() {
            problems.push(format!(
                "`fuzzynav {}` is not in README's command block",
                path.join(" ")
            ));
            continue;
        }
        let in_readme = flags_in(&text);
        for arg in command.get_arguments() {
            let Some(long) = arg.get_long() else {
                continue;
            };
            if long == "help" || long == "version" {
                continue;
            }
            let short = arg.get_short().map(|c| format!("-{c}"));
            let short_shown = short.is_some_and(|short| {
                text.split(|c: char| c.is_whitespace() || c == '[' || c == ']')
                    .any(|w| w == short)
            });
            if !short_shown && !in_readme.iter().any(|(name, _)| name == long) {
                problems.push(format!(
                    "`fuzzynav {}`: --{long} is missing",
                    path.join(" ")
                ));
            }
        }
        for (name, value) in &in_readme {
            let Some(arg) = command
                .get_arguments()
                .find(|a| a.get_long() == Some(name.as_str()))
            else {
                problems.push(format!(
                    "`fuzzynav {}`: README shows --{name}, which the command does not take",
                    path.join(" ")
                ));
                continue;
            };
            // `default_value = "a,b"` with a delimiter is one value; `default_values_t` many.
            let defaults: Vec<String> = arg
                .get_default_values()
                .iter()
                .flat_map(|v| {
                    v.to_string_lossy()
                        .split(',')
                        .map(str::to_owned)
                        .collect::<Vec<_>>()
                })
                .collect();
            let (Some(value), false) = (value, defaults.is_empty()) else {
                continue;
            };
            // Only literal values are checked: numbers, ranges and lists of lower-case
            // words; placeholders (N, FILE, WxH) and alternatives (a|b) are not defaults.
            let literal = value.chars().next().is_some_and(|c| c.is_ascii_digit())
                || (value
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c == ',' || c == '-')
                    && !value.contains('|'));
            if !literal {
                continue;
            }
            let shown: Vec<&str> = value.split(',').collect();
            let same = shown.len() == defaults.len()
                && shown.iter().zip(&defaults).all(|(a, b)| {
                    a == b
                        || matches!((a.parse::<f64>(), b.parse::<f64>()), (Ok(x), Ok(y)) if x == y)
                });
            if !same {
                problems.push(format!(
                    "`fuzzynav {}`: README shows --{name} {value}, the default is {}",
                    path.join(" "),
                    defaults.join(",")
                ));
            }
        }
    }
    for (path, _) in &entries {
        if !path.is_empty() && !commands.iter().any(|(p, _)| p == path) {
            problems.push(format!(
                "README shows `fuzzynav {}`, which is no command",
                path.join(" ")
            ));
        }
    }
    assert!(
        problems.is_empty(),
        "README's command block:\n{}",
        problems.join("\n")
    );
}

#[test]
fn the_checker_sees_a_missing_flag() {
    let entries = entries("fuzzynav run SCENARIO [--json]\n    [--seed N]\n");
    assert_eq!(entries.len(), 1);
    assert_eq!(entries[0].0, vec!["run".to_owned()]);
    let flags: Vec<String> = flags_in(&entries[0].1)
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    assert_eq!(flags, vec!["json".to_owned(), "seed".to_owned()]);
    let run = commands()
        .into_iter()
        .find(|(p, _)| p == &vec!["run".to_owned()])
        .expect("run");
    assert!(run.1.get_arguments().any(|a| a.get_long() == Some("trace")));
    assert!(
        !flags.contains(&"trace".to_owned()),
        "so README without --trace would fail"
    );
}
