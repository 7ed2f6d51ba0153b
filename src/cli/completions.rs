//! `framereg completions SHELL`: the shell completion script (clap_complete).

use clap::{Args, CommandFactory};
use clap_complete::Shell;

use super::Cli;
use super::error::CliError;
use super::output::print;

pub const LONG_ABOUT: &str = "\
Print the completion script for SHELL on standard output: subcommands, options \
and their values (methods' names are not completed; `framereg methods` lists them).

Install it where the shell looks, for example:
  bash:        framereg completions bash > ~/.local/share/bash-completion/completions/framereg
  zsh:         framereg completions zsh > ~/.zfunc/_framereg   (with fpath+=~/.zfunc)
  fish:        framereg completions fish > ~/.config/fish/completions/framereg.fish
  powershell:  framereg completions powershell >> $PROFILE";

/// Arguments of `framereg completions`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT)]
pub struct CompletionsArgs {
    /// The shell to complete for.
    #[arg(value_enum, value_name = "SHELL")]
    pub shell: Shell,
}

/// The completion script for `shell`.
pub fn script(shell: Shell) -> String {
    let mut command = Cli::command();
    let mut out = Vec::new();
    clap_complete::generate(shell, &mut command, "framereg", &mut out);
    String::from_utf8_lossy(&out).into_owned()
}

/// Runs `framereg completions`.
///
/// # Errors
/// Only a failure to write standard output.
pub fn run(args: &CompletionsArgs) -> Result<(), CliError> {
    print(&script(args.shell))
}
