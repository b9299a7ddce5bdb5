//! The screen's own state: which panel has the focus, and which overlay (help, a confirmation,
//! the command prompt) is open. At most one overlay is open at a time.

use std::time::{Duration, Instant};

/// How long a confirmation waits for its answer before it closes by itself, so that a dialog
/// left open cannot be answered by a stray key much later.
pub const CONFIRM_TIMEOUT: Duration = Duration::from_secs(10);
/// The window of the kill combination: the second Ctrl-K must come within it of the first.
pub const KILL_WINDOW: Duration = Duration::from_secs(1);

/// A panel of the screen, in focus order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Panel {
    /// Top-down and side views of the paths.
    Flight,
    /// The estimator.
    Estimator,
    /// The controllers and the trajectory.
    Control,
    /// Rotor commands and speeds.
    Motors,
    /// The message log.
    Messages,
}

impl Panel {
    /// Every panel, in focus order (its number is its index plus one).
    pub const ALL: [Panel; 5] =
        [Panel::Flight, Panel::Estimator, Panel::Control, Panel::Motors, Panel::Messages];

    /// Its number, 1-based, as shown in its title and typed to focus it.
    pub fn number(self) -> usize {
        Panel::ALL.iter().position(|&p| p == self).map_or(0, |i| i + 1)
    }

    /// The panel numbered `n` (1-based).
    pub fn numbered(n: usize) -> Option<Panel> {
        n.checked_sub(1).and_then(|i| Panel::ALL.get(i)).copied()
    }

    /// The next panel in focus order, wrapping.
    pub fn next(self) -> Panel {
        Panel::ALL[self.number() % Panel::ALL.len()]
    }

    /// The previous panel in focus order, wrapping.
    pub fn previous(self) -> Panel {
        Panel::ALL[(self.number() + Panel::ALL.len() - 2) % Panel::ALL.len()]
    }

    /// Its name in titles.
    pub fn name(self) -> &'static str {
        match self {
            Panel::Flight => "Flight",
            Panel::Estimator => "Estimator",
            Panel::Control => "Control",
            Panel::Motors => "Motors",
            Panel::Messages => "Messages",
        }
    }
}

/// What a confirmation is asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Request {
    /// Arm the motors.
    Arm,
    /// Take off, to this height [m] or the vehicle's default.
    Takeoff {
        /// Height above the vehicle [m]; `None` for the parameter `MIS_TAKEOFF_ALT`.
        altitude_m: Option<f32>,
    },
    /// Fly the loaded trajectory.
    Fly,
    /// Quit while the vehicle is armed.
    Quit,
    /// Stop the motors in any state (the vehicle falls).
    Kill,
}

impl Request {
    /// How long the confirmation stays open.
    pub fn timeout(self) -> Duration {
        match self {
            Request::Kill => KILL_WINDOW,
            _ => CONFIRM_TIMEOUT,
        }
    }
}

/// An open confirmation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Confirm {
    /// What it is for.
    pub request: Request,
    /// When it opened.
    pub opened_at: Instant,
}

impl Confirm {
    /// Whether it is still open at `now`.
    pub fn open_at(&self, now: Instant) -> bool {
        now.saturating_duration_since(self.opened_at) <= self.request.timeout()
    }
}

/// The command prompt (`:`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Prompt {
    /// What was typed.
    pub input: String,
    /// Why the last Enter was refused.
    pub error: Option<String>,
}

/// An overlay over the panels.
#[derive(Clone, Debug, PartialEq)]
pub enum Overlay {
    /// Every key.
    Help,
    /// A confirmation.
    Confirm(Confirm),
    /// The command prompt.
    Prompt(Prompt),
}

/// The screen's state (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Ui {
    /// The panel keys go to.
    pub focus: Panel,
    /// The focused panel fills the screen.
    pub zoomed: bool,
    /// The open overlay.
    pub overlay: Option<Overlay>,
    /// Lines the message log is scrolled back from its newest.
    pub log_scroll: usize,
}

impl Default for Ui {
    fn default() -> Self {
        Self { focus: Panel::Flight, zoomed: false, overlay: None, log_scroll: 0 }
    }
}

impl Ui {
    /// The open confirmation.
    pub fn confirm(&self) -> Option<&Confirm> {
        match &self.overlay {
            Some(Overlay::Confirm(c)) => Some(c),
            _ => None,
        }
    }

    /// The open prompt.
    pub fn prompt(&self) -> Option<&Prompt> {
        match &self.overlay {
            Some(Overlay::Prompt(p)) => Some(p),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_cycle_both_ways_and_are_numbered_from_one() {
        for p in Panel::ALL {
            assert_eq!(p.next().previous(), p);
            assert_eq!(Panel::numbered(p.number()), Some(p));
        }
        assert_eq!(Panel::Messages.next(), Panel::Flight);
        assert_eq!(Panel::Flight.previous(), Panel::Messages);
        assert_eq!((Panel::numbered(0), Panel::numbered(6)), (None, None));
    }

    #[test]
    fn a_confirmation_closes_after_its_timeout() {
        let t0 = Instant::now();
        let kill = Confirm { request: Request::Kill, opened_at: t0 };
        assert!(kill.open_at(t0 + Duration::from_millis(900)));
        assert!(!kill.open_at(t0 + Duration::from_millis(1100)));
        let arm = Confirm { request: Request::Arm, opened_at: t0 };
        assert!(arm.open_at(t0 + Duration::from_secs(5)) && !arm.open_at(t0 + Duration::from_secs(11)));
    }
}
