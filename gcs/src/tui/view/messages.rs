//! The messages panel: the log, newest at the bottom, one line each, coloured by severity. Each
//! line shows the seconds since the session started, the severity's label and the text; the
//! ground station's own lines start with `gcs:`.

use super::chrome;
use super::palette;
use crate::tui::model::App;
use crate::tui::model::log::{LogLine, Source};
use crate::tui::model::ui::Panel;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

/// Draws the messages panel of `app` into `area`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let scrolled = (app.ui.log_scroll > 0).then(|| format!("{} back", app.ui.log_scroll));
    let block = chrome::panel_block(app, Panel::Messages, scrolled.as_deref().unwrap_or(""));
    let inner = block.inner(area);
    let log = app.log.lines();
    if log.is_empty() {
        Paragraph::new(Line::styled("no messages yet", palette::dim())).block(block).render(area, buf);
        return;
    }
    let end = log.len().saturating_sub(app.ui.log_scroll.min(log.len() - 1));
    let start = end.saturating_sub(usize::from(inner.height));
    let lines: Vec<Line> = (start..end).filter_map(|i| log.get(i)).map(|l| line(app, l)).collect();
    Paragraph::new(lines).block(block).render(area, buf);
}

fn line(app: &App, l: &LogLine) -> Line<'static> {
    let t = l.at.saturating_duration_since(app.started).as_secs_f64();
    let style = palette::severity(l.text.severity);
    let who = if l.source == Source::Ground { "gcs: " } else { "" };
    Line::from(vec![
        Span::styled(format!("{t:>7.1} "), palette::dim()),
        Span::styled(format!("{:<9} ", l.text.level), style),
        Span::styled(format!("{who}{}", l.text.text), style),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{self, draw, hovering};
    use ratatui::style::{Color, Modifier};

    #[test]
    fn the_log_is_timed_and_coloured_by_severity() {
        let app = hovering();
        let buf = draw(50, 5, |area, buf| render(&app, area, buf));
        assert_eq!(
            fixture::lines(&buf),
            [
                "┌ 5 Messages ────────────────────────────────────┐",
                "│   12.5 info      mode: hold                    │",
                "│   40.0 warning   position fix rejected         │",
                "│   80.2 critical  controller overrun            │",
                "└────────────────────────────────────────────────┘",
            ]
        );
        let (x, y) = fixture::find(&buf, "controller overrun").unwrap();
        assert_eq!(buf[(x, y)].fg, Color::Red);
        assert!(buf[(x, y)].modifier.contains(Modifier::BOLD));
        let (x, y) = fixture::find(&buf, "position fix").unwrap();
        assert_eq!(buf[(x, y)].fg, Color::Yellow);
    }

    #[test]
    fn the_newest_lines_fit_and_scrolling_goes_back() {
        let mut app = hovering();
        app.log.note(app.now, cyb_protocol::dialect::MavSeverity::MAV_SEVERITY_ERROR, "arm refused: DENIED");
        let buf = draw(50, 4, |area, buf| render(&app, area, buf));
        let l = fixture::lines(&buf);
        assert!(
            l[1].contains("controller overrun") && l[2].contains("error     gcs: arm refused: DENIED"),
            "{l:?}"
        );
        app.ui.log_scroll = 2;
        let buf = draw(50, 4, |area, buf| render(&app, area, buf));
        let l = fixture::lines(&buf);
        assert!(l[0].contains("5 Messages · 2 back"), "{l:?}");
        assert!(l[1].contains("mode: hold") && l[2].contains("position fix rejected"), "{l:?}");
    }
}
