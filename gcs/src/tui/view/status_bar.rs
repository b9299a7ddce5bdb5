//! The status bar, one line: in a replay, where it is in the log; the link (vehicle, heartbeat age, message rate, loss since
//! connect), the vehicle (armed, mode, phase), the controllers flying, the battery, telemetry the
//! screen dropped because it fell behind, and the recording flag.

use super::palette;
use crate::tui::model::App;
use crate::tui::model::names;
use crate::tui::model::vehicle::Phase;
use cyb_protocol::dialect::CybFallbackReason;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;
use std::time::Duration;

/// A heartbeat older than this is shown as stale (the vehicle sends one a second).
pub const HEARTBEAT_STALE: Duration = Duration::from_secs(3);
/// Loss since connect above this is shown as a warning [%].
pub const LOSS_WARN_PCT: f64 = 5.0;
/// Loss since connect above this is shown as bad [%].
pub const LOSS_BAD_PCT: f64 = 20.0;

/// Draws the status bar of `app` into `area` (its first line).
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    line(app).render(area, buf);
}

/// The bar's content.
pub fn line(app: &App) -> Line<'static> {
    let sep = || Span::styled(" │ ", palette::dim());
    let mut spans = vec![Span::raw(" ")];
    if let Some(r) = &app.replay {
        spans.extend([Span::styled(r.describe(), palette::warn()), sep()]);
    }
    let l = &app.link;
    if let Some(why) = &l.closed {
        spans.push(Span::styled(format!("link closed: {why}"), palette::bad()));
    } else {
        match l.target {
            Some(t) => spans.push(Span::raw(format!("sys {}", t.system))),
            None => spans.push(Span::styled("no vehicle", palette::warn())),
        }
    }
    if let Some(age) = l.heartbeat_age(app.now) {
        let style = if age > HEARTBEAT_STALE { palette::bad() } else { Style::new() };
        spans.extend([sep(), Span::styled(format!("hb {:.1} s", age.as_secs_f64()), style)]);
    }
    let loss = l.loss_total_pct();
    let loss_style = if loss > LOSS_BAD_PCT {
        palette::bad()
    } else if loss > LOSS_WARN_PCT {
        palette::warn()
    } else {
        Style::new()
    };
    spans.extend([
        sep(),
        Span::raw(format!("{:.0} msg/s", l.msgs_per_s_at(app.now))),
        sep(),
        Span::styled(format!("loss {loss:.1} %"), loss_style),
        sep(),
    ]);
    spans.push(if app.armed() {
        Span::styled("ARMED", palette::bad())
    } else {
        Span::styled("disarmed", palette::good())
    });
    let phase = app.phase();
    let phase_style = if phase == Phase::Failsafe { palette::bad() } else { Style::new() };
    spans.extend([
        sep(),
        Span::raw(format!("mode {}", app.mode_name())),
        sep(),
        Span::styled(format!("phase {}", phase.name()), phase_style),
    ]);
    if let Some(c) = &app.vehicle.controller {
        spans.extend([sep(), Span::raw(format!("{}/{}", names::outer(c.outer), names::inner(c.inner)))]);
        if c.fallback != CybFallbackReason::CYB_FALLBACK_REASON_NONE {
            spans.extend([
                sep(),
                Span::styled(format!("fallback {}", names::fallback(c.fallback)), palette::bad()),
            ]);
        }
    }
    if let Some(b) = app.vehicle.battery {
        let text = match (b.voltage_v, b.remaining_pct) {
            (Some(v), Some(pct)) => format!("batt {v:.1} V {pct} %"),
            (Some(v), None) => format!("batt {v:.1} V"),
            (None, Some(pct)) => format!("batt {pct} %"),
            (None, None) => "batt n/a".to_string(),
        };
        spans.extend([
            sep(),
            Span::styled(text, if b.voltage_v.is_none() { palette::dim() } else { Style::new() }),
        ]);
    }
    if app.telemetry_missed > 0 {
        let text = format!("{} msgs dropped (screen behind)", app.telemetry_missed);
        spans.extend([sep(), Span::styled(text, palette::warn())]);
    }
    if app.recording {
        spans.extend([sep(), Span::styled("● REC", palette::bad())]);
    }
    Line::from(spans)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{self, at, draw, hovering, link};
    use crate::tui::update::{Msg, update};
    use cyb_core::supervisor::FlightMode;
    use cyb_protocol::dialect::CybFallbackReason;
    use ratatui::style::Color;

    #[test]
    fn a_replay_says_where_it_is_first() {
        let mut app = hovering();
        update(&mut app, Msg::Replay(fixture::replay_status(12.34, false)));
        let buf = draw(60, 1, |area, buf| render(&app, area, buf));
        assert_eq!(fixture::lines(&buf)[0], " ▶ replay 12.3 / 60.0 s ×1 │ sys 1 │ hb 0.4 s │ 83 msg/s │ l");
    }

    #[test]
    fn the_bar_shows_link_vehicle_and_controllers() {
        let app = hovering();
        let buf = draw(100, 1, |area, buf| render(&app, area, buf));
        let expected = Buffer::with_lines([
            " sys 1 │ hb 0.4 s │ 83 msg/s │ loss 2.0 % │ ARMED │ mode hold │ phase hover │ mpctc/indi            ",
        ]);
        assert_eq!(fixture::lines(&buf), fixture::lines(&expected));
        let (x, y) = fixture::find(&buf, "ARMED").unwrap();
        assert_eq!(buf[(x, y)].fg, Color::Red, "armed is red");
        let (x, y) = fixture::find(&buf, "loss").unwrap();
        assert_eq!(buf[(x, y)].fg, Color::Reset, "2 % loss is no warning");
    }

    #[test]
    fn stale_heartbeat_loss_fallback_and_recording_stand_out() {
        let mut app = hovering();
        let mut l = link(FlightMode::Hold, at(90.0));
        l.lost = 30;
        l.received = 70;
        update(&mut app, Msg::Link(l));
        if let Some(c) = app.vehicle.controller.as_mut() {
            c.fallback = CybFallbackReason::CYB_FALLBACK_REASON_DIVERGED;
        }
        update(&mut app, Msg::Recording(true));
        update(&mut app, Msg::TelemetryMissed(12));
        let sys = cyb_protocol::dialect::SYS_STATUS_DATA {
            voltage_battery: 15_800,
            battery_remaining: 76,
            ..Default::default()
        };
        update(&mut app, fixture::incoming(cyb_protocol::MavMessage::SYS_STATUS(sys), at(99.0)));
        let buf = draw(180, 1, |area, buf| render(&app, area, buf));
        let text = &fixture::lines(&buf)[0];
        assert!(text.contains("hb 10.0 s │") && text.contains("loss 30.0 %"), "{text}");
        assert!(
            text.contains("fallback diverged │ batt 15.8 V 76 % │ 12 msgs dropped (screen behind) │ ● REC"),
            "{text}"
        );
        for (needle, color) in
            [("hb 10", Color::Red), ("loss 30", Color::Red), ("fallback", Color::Red), ("● REC", Color::Red)]
        {
            let (x, y) = fixture::find(&buf, needle).unwrap();
            assert_eq!(buf[(x, y)].fg, color, "{needle}");
        }
    }

    #[test]
    fn before_a_vehicle_and_after_the_link_closed() {
        let mut app = crate::tui::model::App::new(fixture::t0());
        let buf = draw(80, 1, |area, buf| render(&app, area, buf));
        assert_eq!(
            fixture::lines(&buf)[0].trim_end(),
            " no vehicle │ 0 msg/s │ loss 0.0 % │ disarmed │ mode unknown │ phase unknown"
        );
        app.link.closed = Some("serial port gone".into());
        let buf = draw(80, 1, |area, buf| render(&app, area, buf));
        assert!(fixture::lines(&buf)[0].starts_with(" link closed: serial port gone │"));
    }
}
