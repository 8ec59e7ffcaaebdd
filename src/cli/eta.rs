//! Long work says how long before it goes on: once its first part has run, a command whose
//! whole would take more than [`LONG_SECONDS`] says so on stderr, with its estimate (a line
//! in a pipe or a CI log too), and shows a progress bar where stderr is a terminal.

use web_time::Instant;

/// Work that would take longer than this says so once its first part has run.
pub const LONG_SECONDS: f64 = 10.0;

/// The first part an estimate is made from: this share of the work, or this long.
const FIRST_SHARE: f64 = 0.02;
const FIRST_SECONDS: f64 = 0.5;

/// A progress bar on stderr for long work, drawn only where stderr is a terminal (never
/// into a pipe, a file or a CI log).
pub(super) fn progress(total: u64, unit: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(total);
    let template = format!("{{bar:40}} {{human_pos}} of {{human_len}} {unit}, {{elapsed}} ({{eta}} left)");
    bar.set_style(
        indicatif::ProgressStyle::with_template(&template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// Seconds as a person reads them: 45 s, 12 min, 3.2 h, 4.1 days.
pub(super) fn human_duration(seconds: f64) -> String {
    match seconds {
        s if s < 120.0 => format!("{s:.0} s"),
        s if s < 7200.0 => format!("{:.0} min", s / 60.0),
        s if s < 172_800.0 => format!("{:.1} h", s / 3600.0),
        s => format!("{:.1} days", s / 86_400.0),
    }
}

/// Bytes as a person reads them: 512 bytes, 3.2 MB, 4.0 GB (powers of 1000).
pub(super) fn human_bytes(bytes: u64) -> String {
    match bytes as f64 {
        b if b < 1e3 => format!("{bytes} bytes"),
        b if b < 1e6 => format!("{:.1} kB", b / 1e3),
        b if b < 1e9 => format!("{:.1} MB", b / 1e6),
        b => format!("{:.1} GB", b / 1e9),
    }
}

/// The estimate of one piece of long work, made from its first part.
pub(super) struct Eta {
    what: String,
    unit: &'static str,
    total: u64,
    started: Instant,
    /// Where the rate is measured from: when, and how much was done then (the start, or
    /// where the total last grew).
    since: (Instant, u64),
    judged: bool,
    bar: Option<indicatif::ProgressBar>,
}

impl Eta {
    /// `total` units of work (samples, cases, slides), said as `what` ("writing 10^9
    /// samples to x.npy").
    pub(super) fn new(what: impl Into<String>, total: u64, unit: &'static str) -> Eta {
        let now = Instant::now();
        Eta {
            what: what.into(),
            unit,
            total: total.max(1),
            started: now,
            since: (now, 0),
            judged: false,
            bar: None,
        }
    }

    /// `done` of the total units are done: once the first part has run, an estimate past
    /// [`LONG_SECONDS`] is said, and the bar shown; the bar follows.
    pub(super) fn update(&mut self, done: u64) {
        self.update_of(done, self.total);
    }

    /// [`Eta::update`] for work whose total is known as it goes (a session sets up its
    /// integrations after its first steps): a larger total is judged anew.
    pub(super) fn update_of(&mut self, done: u64, total: u64) {
        // A larger total is new work: its rate is measured from here, so that what the
        // first steps did (a pipeline's set-up, a view's preparation) does not stand for it.
        if total > self.total {
            self.total = total;
            self.since = (Instant::now(), done);
            self.judged = self.bar.is_some();
            if let Some(bar) = &self.bar {
                bar.set_length(total);
            }
        }
        let (since, from) = self.since;
        let elapsed = since.elapsed().as_secs_f64();
        let share = done.saturating_sub(from) as f64 / self.total.saturating_sub(from).max(1) as f64;
        if !self.judged && share > 0.0 && (share >= FIRST_SHARE || elapsed >= FIRST_SECONDS) {
            self.judged = true;
            let estimate = (since - self.started).as_secs_f64() + elapsed / share.min(1.0);
            if done < self.total && estimate > LONG_SECONDS {
                eprintln!(
                    "{}: {done} of {} {} done, about {} in all at this rate (Ctrl-C stops it)",
                    self.what,
                    self.total,
                    self.unit,
                    human_duration(estimate)
                );
                self.bar = Some(progress(self.total, self.unit));
            }
        }
        if let Some(bar) = &self.bar {
            bar.set_position(done);
        }
    }

    /// A line on stderr, above the bar where there is one.
    pub(super) fn say(&self, line: &str) {
        match &self.bar {
            Some(bar) => bar.suspend(|| eprintln!("{line}")),
            None => eprintln!("{line}"),
        }
    }

    /// The work is done: the bar, if any, is cleared.
    pub(super) fn finish(self) {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_and_sizes_read_as_a_person_says_them() {
        assert_eq!(human_duration(45.0), "45 s");
        assert_eq!(human_duration(720.0), "12 min");
        assert_eq!(human_duration(3.2 * 3600.0), "3.2 h");
        assert_eq!(human_bytes(512), "512 bytes");
        assert_eq!(human_bytes(4_000_000_000), "4.0 GB");
    }
}
