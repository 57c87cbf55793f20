//! Progress display: a bar per running case on a terminal (several at once when cases run
//! side by side), plain lines (every 10 % of simulated time) otherwise.

use std::io::IsTerminal;

/// How runs show their progress: not at all, as plain lines, or as bars in one shared
/// display (so cases running side by side each keep a line of their own).
#[derive(Clone)]
pub struct Display {
    quiet: bool,
    bars: Option<indicatif::MultiProgress>,
}

impl Display {
    /// Nothing shown when `quiet`; bars when standard error is a terminal, else plain lines.
    pub fn new(quiet: bool) -> Display {
        let bars = (!quiet && std::io::stderr().is_terminal()).then(indicatif::MultiProgress::new);
        Display { quiet, bars }
    }

    /// Whether nothing is shown.
    pub fn is_quiet(&self) -> bool {
        self.quiet
    }

    /// Prints `lines` without tearing the bars of the runs still going.
    pub fn println(&self, lines: &str) {
        match &self.bars {
            Some(m) => m.suspend(|| eprint!("{lines}")),
            None => eprint!("{lines}"),
        }
    }
}

/// The progress of one run.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    next_line: f64,
    end: f64,
    name: String,
}

impl Progress {
    /// For a run named `name` to `end` s, shown as `display` says.
    pub fn new(name: &str, end: f64, display: &Display) -> Progress {
        let bar = display.bars.as_ref().map(|m| {
            let b = m.add(indicatif::ProgressBar::new(1000));
            b.set_style(
                indicatif::ProgressStyle::with_template("{prefix:>24} [{bar:30}] {msg} ETA {eta}")
                    .expect("valid template")
                    .progress_chars("=> "),
            );
            b.set_prefix(name.to_string());
            b
        });
        Progress {
            bar,
            next_line: if display.quiet { f64::INFINITY } else { 0.0 },
            end,
            name: name.to_string(),
        }
    }

    /// Shows the run at time `t` after `steps` steps at `pss` particle-steps/s.
    pub fn update(&mut self, t: f64, steps: u64, pss: f64) {
        let msg = format!(
            "t = {t:.4} / {:.4} s, {steps} steps, {pss:.2e} particle-steps/s",
            self.end
        );
        if let Some(b) = &self.bar {
            b.set_position(((t / self.end).min(1.0) * 1000.0) as u64);
            b.set_message(msg);
        } else if t >= self.next_line {
            eprintln!("  {}: {msg}", self.name);
            self.next_line += 0.1 * self.end;
        }
    }

    /// Clears the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
