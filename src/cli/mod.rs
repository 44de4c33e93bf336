//! The command line (native only): `rkhs-mrac run`, `sweep`, `app`, `completions` (see
//! `rkhs-mrac --help`; the grammar is [`args`]).
//!
//! Conventions: data on stdout (or `--out`), messages on stderr; `-` names stdin or stdout; exit
//! status 0 when the command completed (also when stdout was closed early), 1 for invalid input
//! (the message names the field) or a file error, 2 for a malformed command line — reported in
//! one line and a hint (`error: unknown option '--foo'`, `see 'rkhs-mrac run --help'`), not the
//! whole help.

pub mod args;
mod merge;
pub mod output;
mod progress;
mod run;
mod stats_table;
mod sweep;

pub use args::{
    AppArgs, Cli, Command, CompletionsArgs, MergeArgs, RunArgs, ShardArg, SweepAction, SweepArgs,
};

use clap::error::{ContextKind, ContextValue, ErrorKind};
use clap::{CommandFactory, Parser};
use output::{Output, note};
use std::ffi::OsString;
use std::io::IsTerminal;

/// Why a command stopped, which sets the exit status.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Failure {
    /// Invalid input or a file that cannot be read or written (status 1); the message names it.
    Invalid(String),
    /// A command line that parses but asks for something impossible (status 2).
    Usage {
        /// What is wrong.
        message: String,
        /// The subcommand whose help to point at.
        command: &'static str,
    },
    /// Standard output was closed by its reader: nothing more to do (status 0, no message).
    Closed,
}

/// Exit status of a completed command (also after a closed stdout).
pub const EXIT_OK: i32 = 0;
/// Exit status of invalid input or a file error.
pub const EXIT_INVALID: i32 = 1;
/// Exit status of a malformed command line.
pub const EXIT_USAGE: i32 = 2;

/// Parses `args` (the program name first) and runs the command; `launch_app` opens the
/// visualiser for `app` and for no command at all. Returns the exit status.
pub fn main<I, T>(args: I, launch_app: impl FnOnce(&AppArgs) -> i32) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let args: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(e) => return clap_exit(&e, &args),
    };
    let outcome = match cli.command {
        None => return launch_app(&AppArgs::default()),
        Some(Command::App(options)) => return launch_app(&options),
        Some(Command::Run(a)) => run::run(&a),
        Some(Command::Sweep(SweepArgs {
            action: Some(SweepAction::Merge(m)),
            ..
        })) => merge::merge(&m),
        Some(Command::Sweep(a)) => sweep::sweep(&a),
        Some(Command::Completions(a)) => completions(&a),
    };
    match outcome {
        Ok(()) | Err(Failure::Closed) => EXIT_OK,
        Err(Failure::Invalid(message)) => {
            note(&format!("error: {message}"));
            EXIT_INVALID
        }
        Err(Failure::Usage { message, command }) => {
            note(&format!("error: {message}\n{}", help_hint(Some(command))));
            EXIT_USAGE
        }
    }
}

/// `rkhs-mrac completions SHELL`: the script on stdout.
fn completions(a: &CompletionsArgs) -> Result<(), Failure> {
    // Generated into memory first: clap_complete panics if its writer fails (a closed pipe).
    let mut script = Vec::new();
    clap_complete::generate(a.shell, &mut Cli::command(), "rkhs-mrac", &mut script);
    let mut out = Output::stdout();
    out.put(&script)?;
    out.finish()
}

/// `--help` and `--version` print to stdout (status 0); every other parse error is one line on
/// stderr and a hint (status 2).
fn clap_exit(e: &clap::Error, args: &[OsString]) -> i32 {
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        let rendered = e.render();
        let text = if std::io::stdout().is_terminal() {
            rendered.ansi().to_string()
        } else {
            rendered.to_string()
        };
        let mut out = Output::stdout();
        // A closed stdout (`--help | head -1`) is fine: the reader saw what it wanted.
        let _ = out.put(text.as_bytes()).and_then(|()| out.finish());
        return EXIT_OK;
    }
    note(&format!(
        "error: {}\n{}",
        usage_problem(e),
        help_hint(subcommand_of(args))
    ));
    EXIT_USAGE
}

/// The parse error in one line, with clap's suggestion if it has one.
fn usage_problem(e: &clap::Error) -> String {
    let context = |kind| match e.get(kind) {
        Some(ContextValue::String(s)) => Some(s.clone()),
        Some(ContextValue::Strings(v)) => v.first().cloned(),
        _ => None,
    };
    let problem = match e.kind() {
        ErrorKind::UnknownArgument => context(ContextKind::InvalidArg).map(|arg| {
            if arg.starts_with('-') {
                format!("unknown option '{arg}'")
            } else {
                format!("unexpected argument '{arg}'")
            }
        }),
        ErrorKind::InvalidSubcommand => {
            context(ContextKind::InvalidSubcommand).map(|c| format!("unknown command '{c}'"))
        }
        _ => None,
    };
    let problem = problem.unwrap_or_else(|| first_paragraph(&e.render().to_string()));
    let suggestion = context(ContextKind::SuggestedArg)
        .or_else(|| context(ContextKind::SuggestedSubcommand))
        .map(|s| format!(" (did you mean '{s}'?)"))
        .unwrap_or_default();
    format!("{problem}{suggestion}")
}

/// clap's message up to its first blank line, on one line, without the `error: ` prefix.
fn first_paragraph(rendered: &str) -> String {
    let lines: Vec<&str> = rendered
        .lines()
        .take_while(|l| !l.trim().is_empty())
        .map(str::trim)
        .collect();
    let text = lines.join(" ");
    text.strip_prefix("error: ").unwrap_or(&text).to_owned()
}

/// `see 'rkhs-mrac run --help'` (or the top-level help without a subcommand).
fn help_hint(subcommand: Option<&str>) -> String {
    match subcommand {
        Some(name) => format!("see 'rkhs-mrac {name} --help'"),
        None => "see 'rkhs-mrac --help'".to_owned(),
    }
}

/// The subcommand named on the command line, if any (the first argument that is one).
fn subcommand_of(args: &[OsString]) -> Option<&'static str> {
    const NAMES: [&str; 4] = ["run", "sweep", "app", "completions"];
    args.iter()
        .skip(1)
        .find_map(|a| NAMES.iter().find(|n| a.as_os_str() == **n).copied())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn status(args: &[&str]) -> i32 {
        main(
            std::iter::once("rkhs-mrac").chain(args.iter().copied()),
            |_| 99,
        )
    }

    #[test]
    fn exit_statuses_follow_the_contract() {
        assert_eq!(status(&[]), 99, "no command opens the app");
        assert_eq!(status(&["app", "--fresh"]), 99);
        assert_eq!(status(&["sweep"]), EXIT_USAGE);
        assert_eq!(status(&["sweep", "--bogus", "s.json"]), EXIT_USAGE);
        assert_eq!(status(&["frobnicate"]), EXIT_USAGE);
        assert_eq!(status(&["run", "no/such/file.json"]), EXIT_INVALID);
    }

    #[test]
    fn usage_errors_are_one_line_with_a_suggestion() {
        let args: Vec<OsString> = ["rkhs-mrac", "run", "--seris", "x"]
            .iter()
            .map(OsString::from)
            .collect();
        let e = Cli::try_parse_from(&args).unwrap_err();
        assert_eq!(
            usage_problem(&e),
            "unknown option '--seris' (did you mean '--series'?)"
        );
        assert_eq!(
            help_hint(subcommand_of(&args)),
            "see 'rkhs-mrac run --help'"
        );
        let e = Cli::try_parse_from(["rkhs-mrac", "sweep"]).unwrap_err();
        let problem = usage_problem(&e);
        assert!(!problem.contains('\n'), "{problem}");
        assert!(problem.contains("<SWEEP.json>"), "{problem}");
    }
}
