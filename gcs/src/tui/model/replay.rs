//! A replay's place in its log, as the status bar and the footer show it. The replay itself
//! (the frames and the clock) lives outside the TUI, in [`crate::replay`]; it reports here with
//! [`Msg::Replay`](crate::tui::Msg::Replay) every tick.

use std::time::Duration;

/// Where a replay is (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayStatus {
    /// The log's name, as given.
    pub file: String,
    /// Where the replay is, since the log's first frame.
    pub position: Duration,
    /// The log's length.
    pub duration: Duration,
    /// 1 is as flown.
    pub speed: f64,
    /// Paused by the user, or at the end.
    pub paused: bool,
}

impl ReplayStatus {
    /// Whether the replay stands at the log's end.
    pub fn at_end(&self) -> bool {
        self.position >= self.duration
    }

    /// `▶ 12.3 / 64.0 s ×2`, `⏸ …` when paused, `■ … end` at the end.
    pub fn describe(&self) -> String {
        let (mark, tail) = match (self.at_end(), self.paused) {
            (true, _) => ("■", " end"),
            (false, true) => ("⏸", " paused"),
            (false, false) => ("▶", ""),
        };
        format!(
            "{mark} replay {:.1} / {:.1} s ×{}{tail}",
            self.position.as_secs_f64(),
            self.duration.as_secs_f64(),
            speed_text(self.speed)
        )
    }
}

/// A speed as `1`, `2`, `0.5`, `0.0625`: no trailing zeros.
pub fn speed_text(speed: f64) -> String {
    let s = format!("{speed:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(position_s: f64, paused: bool, speed: f64) -> ReplayStatus {
        ReplayStatus {
            file: "a.mcap".into(),
            position: Duration::from_secs_f64(position_s),
            duration: Duration::from_secs(64),
            speed,
            paused,
        }
    }

    #[test]
    fn the_status_says_where_how_fast_and_whether_it_plays() {
        assert_eq!(at(12.34, false, 2.0).describe(), "▶ replay 12.3 / 64.0 s ×2");
        assert_eq!(at(12.34, true, 0.0625).describe(), "⏸ replay 12.3 / 64.0 s ×0.0625 paused");
        assert_eq!(at(64.0, true, 1.0).describe(), "■ replay 64.0 / 64.0 s ×1 end");
        assert_eq!(speed_text(0.5), "0.5");
    }
}
