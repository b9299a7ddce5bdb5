//! The motors panel: per rotor, its command (0..1, ACTUATOR_OUTPUT_STATUS) and its speed
//! (ESC_STATUS, on a scale up to the fastest seen, in whole thousands of rpm); then two
//! saturation counts: `allocations saturated`, the allocations the vehicle could not meet since
//! its boot (CYB_CONTROLLER_STATUS), and `at limit`, per rotor, the command samples within
//! [`SATURATION_MARGIN`] of 0 or 1 while a plan was flown this flight.

use super::chrome;
use super::palette;
use crate::tui::model::samples::MAX_ROTORS;
use crate::tui::model::ui::Panel;
use crate::tui::model::{App, SATURATION_MARGIN};
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::text::Line;
use ratatui::widgets::{LineGauge, Widget};

/// The lowest full scale of the speed gauges [rpm].
pub const MIN_FULL_SCALE_RPM: i32 = 1000;

/// The speed gauges' full scale: the fastest in the history, rounded up to a thousand.
pub fn full_scale_rpm(app: &App) -> i32 {
    let fastest = app.history.rpm.iter().flat_map(|s| s.speeds().iter().copied()).max().unwrap_or(0);
    // Whole thousands, rounded up (speeds are non-negative; a negative one counts as 0).
    let thousands = fastest.max(0).saturating_add(999) / 1000;
    thousands.saturating_mul(1000).max(MIN_FULL_SCALE_RPM)
}

/// Draws the motors panel of `app` into `area`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let block = chrome::panel_block(app, Panel::Motors, "");
    let inner = block.inner(area);
    block.render(area, buf);
    let commands = app.history.commands.last();
    let rpm = app.history.rpm.last();
    let rotors = commands.map_or(0, |c| c.count).max(rpm.map_or(0, |r| r.count)).min(MAX_ROTORS);
    if rotors == 0 {
        Line::styled("no ACTUATOR_OUTPUT_STATUS or ESC_STATUS yet", palette::dim()).render(inner, buf);
        return;
    }
    let full_scale = full_scale_rpm(app);
    let rows = Layout::vertical(
        std::iter::repeat_n(Constraint::Length(1), rotors)
            .chain([Constraint::Length(1), Constraint::Length(1)]),
    )
    .split(inner);
    for i in 0..rotors {
        let [label, command, speed] =
            Layout::horizontal([Constraint::Length(3), Constraint::Fill(1), Constraint::Fill(1)])
                .spacing(1)
                .areas(rows[i]);
        Line::from(format!("M{}", i + 1)).render(label, buf);
        if let Some(c) = commands.and_then(|c| c.commands().get(i).copied()) {
            let at_limit = !(SATURATION_MARGIN..=1.0 - SATURATION_MARGIN).contains(&c);
            // Rotors at rest on the ground are not saturated.
            let color = if at_limit && app.flying() { Color::Red } else { Color::Green };
            LineGauge::default()
                .ratio(super::chrome::unit_ratio(f64::from(c)))
                .label(format!("{c:.2}"))
                .filled_symbol("━")
                .filled_style(Style::new().fg(color))
                .unfilled_style(palette::dim())
                .render(command, buf);
        }
        if let Some(r) = rpm.and_then(|r| r.speeds().get(i).copied()) {
            LineGauge::default()
                .ratio((f64::from(r) / f64::from(full_scale)).clamp(0.0, 1.0))
                .label(format!("{r:>5} rpm"))
                .filled_symbol("━")
                .filled_style(Style::new().fg(Color::Cyan))
                .unfilled_style(palette::dim())
                .render(speed, buf);
        }
    }
    let saturated = app.vehicle.controller.as_ref().map(|c| c.saturated_allocations);
    let style = if saturated.unwrap_or(0) > 0 { palette::warn() } else { Style::new() };
    let text =
        saturated.map_or("allocations saturated: –".into(), |n| format!("allocations saturated: {n}"));
    Line::styled(text, style).render(rows[rotors], buf);
    let limits: Vec<String> = app.flight.rotor_at_limit[..rotors]
        .iter()
        .enumerate()
        .map(|(i, n)| format!("M{} {n}", i + 1))
        .collect();
    Line::from(format!("at limit: {}", limits.join(" "))).render(rows[rotors + 1], buf);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{self, draw, hovering};

    #[test]
    fn the_panel_shows_commands_speeds_and_saturation() {
        let app = hovering();
        let buf = draw(50, 8, |area, buf| render(&app, area, buf));
        let lines = fixture::lines(&buf);
        assert_eq!(lines[0], "┌ 4 Motors ──────────────────────────────────────┐");
        for (row, (m, c, r)) in [
            ("M1", "0.62", "13000 rpm"),
            ("M2", "0.58", "12500 rpm"),
            ("M3", "1.00", "21000 rpm"),
            ("M4", "0.60", "12800 rpm"),
        ]
        .into_iter()
        .enumerate()
        {
            let l = &lines[row + 1];
            assert!(l.starts_with(&format!("│{m}  {c} ")) && l.contains(r), "{l}");
        }
        assert_eq!(lines[5], "│allocations saturated: 12                       │");
        assert_eq!(lines[6], "│at limit: M1 0 M2 0 M3 1 M4 0                   │");
        // M3 at full command: a red, full gauge; M1 green and partial.
        let (x, y) = fixture::find(&buf, "1.00").unwrap();
        assert_eq!(buf[(x + 5, y)].fg, Color::Red);
        let (x, y) = fixture::find(&buf, "0.62").unwrap();
        assert_eq!(buf[(x + 6, y)].fg, Color::Green);
        assert_eq!(full_scale_rpm(&app), 21_000);
    }

    #[test]
    fn before_any_rotor_message() {
        let app = crate::tui::model::App::new(fixture::t0());
        let buf = draw(50, 4, |area, buf| render(&app, area, buf));
        fixture::assert_shows(&buf, "no ACTUATOR_OUTPUT_STATUS or ESC_STATUS yet");
        assert_eq!(full_scale_rpm(&app), MIN_FULL_SCALE_RPM);
    }
}
