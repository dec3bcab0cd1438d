//! What the CLI tells the user on stderr while it works: notes and progress spinners (hidden
//! with `--quiet`, for small inputs, or when stderr is not a terminal).

use crate::args::InputArgs;
use std::io::IsTerminal;
use std::time::Duration;

/// A spinner on stderr for one stage of a long run (hidden when quiet, small or not a terminal).
pub struct Stage {
    bar: Option<indicatif::ProgressBar>,
}

impl Stage {
    /// Starts a spinner with `msg` when `show`.
    pub fn start(show: bool, msg: &str) -> Stage {
        if !show {
            return Stage { bar: None };
        }
        let bar = indicatif::ProgressBar::new_spinner();
        bar.set_message(msg.to_string());
        bar.enable_steady_tick(Duration::from_millis(120));
        Stage { bar: Some(bar) }
    }
    /// Stops and clears the spinner.
    pub fn done(self) {
        if let Some(b) = self.bar {
            b.finish_and_clear();
        }
    }
}

/// Whether progress bars are shown for this input (a large file, stderr a terminal, not quiet).
pub fn show_progress(input: &InputArgs) -> bool {
    let big = std::fs::metadata(&input.input)
        .map(|m| m.len() > 8 << 20)
        .unwrap_or(false);
    !input.quiet && big && std::io::stderr().is_terminal()
}

/// Prints `pitsil: msg` on stderr unless `--quiet`.
pub fn note(input: &InputArgs, msg: &str) {
    if !input.quiet {
        eprintln!("pitsil: {msg}");
    }
}
