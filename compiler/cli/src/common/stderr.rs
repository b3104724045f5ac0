//! The one error style of `fcl`: what a command says on stderr itself is
//! `fcl <command>: <message>`, one prefixed line per line; what the checker says about a
//! source text is a rendered diagnostic (`error[code]: ...` with file:line:col and a caret,
//! see [`super::diagnostics`]). Never both on one line, never a bare message: a reader, or
//! a script reading a CI log, can tell which command spoke, and a diagnostic is never
//! wrapped in a second prefix.

use std::process::ExitCode;

/// The stderr of one command, naming it on every line it writes.
///
/// Each command module holds one as a constant, so that shared code (loading a file,
/// reporting failed runs) speaks in the name of the command that called it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stderr {
    command: &'static str,
}

impl Stderr {
    /// The stderr of `fcl <command>`.
    pub const fn of(command: &'static str) -> Stderr {
        Stderr { command }
    }

    /// Writes every line of `message` as `fcl <command>: <line>`.
    pub fn say(self, message: &str) {
        eprint!("{}", prefixed(&format!("fcl {}", self.command), message));
    }

    /// Writes `failure` in the command's style.
    pub fn report(self, failure: &Failure) {
        match failure {
            Failure::Message(message) => self.say(message),
            Failure::Diagnostics { rendered, message } => {
                eprint!("{rendered}");
                self.say(message);
            }
            Failure::Reported => {}
        }
    }

    /// Writes `failure` and gives the exit code of a failed command (1).
    pub fn fail(self, failure: &Failure) -> ExitCode {
        self.report(failure);
        ExitCode::FAILURE
    }
}

/// `message` with every non-empty line preceded by `<speaker>: `, ending in a newline;
/// blank lines stay blank. `speaker` is `fcl <command>`, or `fcl` before a command is known.
pub fn prefixed(speaker: &str, message: &str) -> String {
    let mut out = String::new();
    for line in message.trim_end_matches('\n').lines() {
        if !line.trim().is_empty() {
            out.push_str(speaker);
            out.push_str(": ");
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

/// Why a command stopped, in one of the two shapes the style allows.
#[derive(Debug)]
pub enum Failure {
    /// Said as `fcl <command>: <message>`.
    Message(String),
    /// Diagnostics about a source text, already rendered for stderr, and then a closing
    /// message (for example, that an output was not written).
    Diagnostics {
        /// The rendered diagnostic blocks.
        rendered: String,
        /// The closing message, said as `fcl <command>: <message>`.
        message: String,
    },
    /// Already on stderr (the diagnostics of a file and its imports are printed as they
    /// are found): nothing more to say.
    Reported,
}

impl From<String> for Failure {
    fn from(message: String) -> Failure {
        Failure::Message(message)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_line_gets_the_prefix_and_blank_lines_stay_blank() {
        assert_eq!(prefixed("fcl check", "one"), "fcl check: one\n");
        assert_eq!(
            prefixed("fcl", "a\n\n  b\n"),
            "fcl: a\n\nfcl:   b\n",
            "indentation after the prefix is kept"
        );
    }
}
