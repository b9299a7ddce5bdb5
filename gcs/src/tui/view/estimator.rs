//! The estimator panel: health and sources, the 1σ of position, velocity and attitude, the
//! biases, the last innovation test ratios and the rejection counts (CYB_ESTIMATOR_STATUS).
//! Vectors are shown in the wire's frames: NED for position and velocity, FRD for the body.

use super::chrome;
use super::palette;
use crate::tui::model::App;
use crate::tui::model::samples::EstimatorSample;
use crate::tui::model::ui::Panel;
use cyb_protocol::dialect::CybSourceHealth;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

/// The sources, in the order shown, with their labels.
const SOURCES: [(CybSourceHealth, &str); 5] = [
    (CybSourceHealth::CYB_SOURCE_HEALTH_IMU, "IMU"),
    (CybSourceHealth::CYB_SOURCE_HEALTH_POSITION, "POS"),
    (CybSourceHealth::CYB_SOURCE_HEALTH_BARO, "BARO"),
    (CybSourceHealth::CYB_SOURCE_HEALTH_MAG, "MAG"),
    (CybSourceHealth::CYB_SOURCE_HEALTH_ROTOR_SPEED, "RPM"),
];
/// The updates of the test ratios, in the wire's order.
const GATES: [&str; 4] = ["mocap", "gnss", "baro", "mag"];

/// Draws the estimator panel of `app` into `area`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let name = app.history.estimator.last().map_or("", |_| "ESKF");
    let block = chrome::panel_block(app, Panel::Estimator, name);
    let lines = match app.history.estimator.last() {
        Some(e) => lines(e),
        None => vec![Line::styled("no CYB_ESTIMATOR_STATUS yet", palette::dim())],
    };
    Paragraph::new(lines).block(block).render(area, buf);
}

/// `x` with `digits` decimals, or `–` for NaN.
fn num(x: f32, digits: usize) -> String {
    if x.is_finite() { format!("{x:>8.digits$}") } else { format!("{:>8}", "–") }
}

fn row(label: &str, v: [f32; 3], digits: usize, unit: &str) -> Line<'static> {
    Line::from(vec![
        Span::raw(format!("{label:<6}")),
        Span::raw(format!("{}{}{}", num(v[0], digits), num(v[1], digits), num(v[2], digits))),
        Span::styled(format!(" {unit}"), palette::dim()),
    ])
}

fn lines(e: &EstimatorSample) -> Vec<Line<'static>> {
    let health = if e.healthy {
        Span::styled("healthy", palette::good())
    } else {
        Span::styled("NOT HEALTHY", palette::bad())
    };
    let mut sources = vec![Span::raw("in    ")];
    for (flag, label) in SOURCES {
        let style = if e.sources.contains(flag) { palette::good() } else { palette::dim() };
        sources.extend([Span::styled(label, style), Span::raw(" ")]);
    }
    let deg = |v: [f32; 3]| v.map(f32::to_degrees);
    let mut ratios = vec![Span::raw(format!("{:<6}", "ratio"))];
    for &ratio in &e.test_ratio {
        let (text, style) = match ratio {
            r if !r.is_finite() => ("–".to_string(), palette::dim()),
            r if r > 1.0 => (format!("{r:.2}"), palette::bad()),
            r => (format!("{r:.2}"), Style::new()),
        };
        ratios.push(Span::styled(format!("{text:>7}"), style));
    }
    let gates: String = GATES.iter().map(|g| format!("{g:>7}")).collect();
    let rejected = |n: u32| if n > 0 { palette::warn() } else { Style::new() };
    vec![
        Line::from(vec![Span::raw("state "), health]),
        Line::from(sources),
        Line::styled(format!("{:<6}{:>8}{:>8}{:>8}", "1σ", "N/F", "E/R", "D/D"), palette::dim()),
        row("pos", e.std_position_ned_m, 3, "m"),
        row("vel", e.std_velocity_ned_mps, 3, "m/s"),
        row("att", deg(e.std_attitude_frd_rad), 2, "°"),
        Line::styled(format!("{:<6}{:>8}{:>8}{:>8}", "bias", "F", "R", "D"), palette::dim()),
        row("gyro", e.gyro_bias_frd_radps, 4, "rad/s"),
        row("accel", e.accel_bias_frd_mps2, 3, "m/s²"),
        Line::styled(format!("{:<6}{gates}", "gate"), palette::dim()),
        Line::from(ratios),
        Line::from(vec![
            Span::raw(format!("fixes {} applied, ", e.position_applied)),
            Span::styled(format!("{} rejected", e.position_rejected), rejected(e.position_rejected)),
        ]),
        Line::from(vec![
            Span::raw("rejected "),
            Span::styled(format!("baro {}", e.baro_rejected), rejected(e.baro_rejected)),
            Span::raw(", "),
            Span::styled(format!("mag {}", e.mag_rejected), rejected(e.mag_rejected)),
        ]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{self, draw, hovering};
    use ratatui::style::Color;

    #[test]
    fn the_panel_shows_sigmas_biases_gates_and_rejections() {
        let app = hovering();
        let buf = draw(40, 15, |area, buf| render(&app, area, buf));
        let lines = fixture::lines(&buf);
        assert_eq!(lines[0], "┌ 2 Estimator · ESKF ──────────────────┐");
        let expected = [
            "│state healthy                         │",
            "│in    IMU POS BARO MAG RPM            │",
            "│1σ         N/F     E/R     D/D        │",
            "│pos      0.012   0.013   0.020 m      │",
            "│vel      0.031   0.030   0.045 m/s    │",
            "│att       0.52    0.50    1.90 °      │",
            "│bias         F       R       D        │",
            "│gyro    0.0012 -0.0008  0.0003 rad/s  │",
            "│accel    0.021   0.010  -0.040 m/s²   │",
            "│gate    mocap   gnss   baro    mag    │",
            "│ratio    0.12      –   1.50      –    │",
            "│fixes 1234 applied, 2 rejected        │",
            "│rejected baro 1, mag 0                │",
        ];
        assert_eq!(lines[1..14], expected);
        let (x, y) = fixture::find(&buf, "1.50").unwrap();
        assert_eq!(buf[(x, y)].fg, Color::Red, "a ratio above 1 is a rejection");
        let (x, y) = fixture::find(&buf, "BARO").unwrap();
        assert_eq!(buf[(x, y)].fg, Color::DarkGray, "a source not in use is dim");
        let (x, y) = fixture::find(&buf, "POS").unwrap();
        assert_eq!(buf[(x, y)].fg, Color::Green);
    }

    #[test]
    fn before_the_first_status() {
        let app = crate::tui::model::App::new(fixture::t0());
        let buf = draw(40, 4, |area, buf| render(&app, area, buf));
        fixture::assert_shows(&buf, "no CYB_ESTIMATOR_STATUS yet");
    }
}
