//! Progress of the long jobs (`chart`, `simulate --shots`, `stability --measure`, `bench`) on
//! stderr: a bar where the total is known, a spinner with the step in hand where it is not, and
//! the time so far. Drawn only when stderr is a terminal: piped or redirected, the jobs say
//! nothing on stderr but their errors.

use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

/// A bar of `total` steps of `what` (shots, integrators).
pub fn bar(total: u64, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template(&format!("{{elapsed:>4}} [{{bar:30}}] {{pos}}/{{len}} {what} {{msg}}"))
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar
}

/// A spinner that shows the step in hand (its message, cut to the terminal's width).
pub fn spinner() -> ProgressBar {
    let spinner = ProgressBar::new_spinner();
    spinner.set_style(ProgressStyle::with_template("{elapsed:>4} {spinner} {wide_msg}").expect("a valid template"));
    spinner.enable_steady_tick(Duration::from_millis(200));
    spinner
}
