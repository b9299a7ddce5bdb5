//! The colours of the screen, in one place: severities, the speed ramp of the executed path,
//! and the states worth a glance (armed, stale, rejected). Only the 16 basic colours, so every
//! terminal shows them.

use ratatui::style::{Color, Modifier, Style};

/// The executed path's colours, slowest first.
pub const SPEED_RAMP: [Color; 6] =
    [Color::Blue, Color::Cyan, Color::Green, Color::Yellow, Color::LightRed, Color::Magenta];
/// The planned path.
pub const PLAN: Color = Color::DarkGray;
/// The reference flown.
pub const REFERENCE: Color = Color::Gray;
/// The vehicle's marker.
pub const VEHICLE: Color = Color::White;

/// The colour of `speed_mps` on a ramp whose top is `full_scale_mps`.
pub fn speed(speed_mps: f32, full_scale_mps: f32) -> Color {
    let top = SPEED_RAMP.len() - 1;
    if !speed_mps.is_finite() || full_scale_mps <= 0.0 {
        return SPEED_RAMP[0];
    }
    let i = (speed_mps / full_scale_mps * SPEED_RAMP.len() as f32).floor();
    SPEED_RAMP[(i.max(0.0) as usize).min(top)]
}

/// A STATUSTEXT's style by its severity (0 emergency … 7 debug).
pub fn severity(severity: u8) -> Style {
    match severity {
        0..=2 => Style::new().fg(Color::Red).add_modifier(Modifier::BOLD),
        3 => Style::new().fg(Color::Red),
        4 => Style::new().fg(Color::Yellow),
        5 => Style::new().fg(Color::Cyan),
        6 => Style::new(),
        _ => Style::new().fg(Color::DarkGray),
    }
}

/// Something good (healthy, disarmed, accepted).
pub fn good() -> Style {
    Style::new().fg(Color::Green)
}

/// Something to watch (a loss, a stale figure).
pub fn warn() -> Style {
    Style::new().fg(Color::Yellow)
}

/// Something wrong, or dangerous (armed, a fallback, a rejection).
pub fn bad() -> Style {
    Style::new().fg(Color::Red).add_modifier(Modifier::BOLD)
}

/// Labels and units.
pub fn dim() -> Style {
    Style::new().fg(Color::DarkGray)
}

/// The border of the focused panel.
pub fn focused() -> Style {
    Style::new().fg(Color::Cyan).add_modifier(Modifier::BOLD)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ramp_runs_from_slow_to_fast_and_clamps() {
        assert_eq!(speed(0.0, 3.0), Color::Blue);
        assert_eq!(speed(2.9, 3.0), Color::Magenta);
        assert_eq!(speed(30.0, 3.0), Color::Magenta);
        assert_eq!(speed(1.25, 3.0), Color::Green);
        assert_eq!(speed(f32::NAN, 3.0), Color::Blue);
        assert_eq!(speed(-1.0, 3.0), Color::Blue);
    }
}
