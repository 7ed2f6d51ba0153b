//! End-to-end test of the help and version output: every subcommand has its
//! usage and examples, and a bare `framereg` is a usage error.

mod common;
use common::{assert_success, framereg, stdout};

#[test]
fn help_on_every_subcommand_and_version() {
    for command in ["register", "methods", "convert", "userframe", "ks", "demo"] {
        let output = framereg(&[command, "--help"]);
        assert_success(&output);
        let text = stdout(&output);
        assert!(text.contains("Usage: framereg"), "{command}:\n{text}");
        assert!(text.contains("Examples:"), "{command}:\n{text}");
    }
    let output = framereg(&["--version"]);
    assert_success(&output);
    assert!(stdout(&output).contains(env!("CARGO_PKG_VERSION")));
    let output = framereg(&["--help"]);
    assert_success(&output);
    for command in ["register", "methods", "convert", "userframe", "ks", "demo"] {
        assert!(stdout(&output).contains(command));
    }
    let bare = framereg(&[]);
    assert_eq!(bare.status.code(), Some(2));
}
