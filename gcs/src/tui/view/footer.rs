//! The bottom line: the command prompt while it is open (with the reason a command was refused),
//! otherwise the most used keys.

use super::palette;
use crate::tui::model::App;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

/// The keys the footer recalls, with their names.
const HINTS: [(&str, &str); 9] = [
    ("?", "help"),
    ("a", "arm"),
    ("t", "takeoff"),
    ("f", "fly"),
    ("h", "hold"),
    ("l", "land"),
    ("^K^K", "kill"),
    ("Tab", "focus"),
    ("q", "quit"),
];

/// Draws the footer of `app` into `area` (its first line).
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let line = match app.ui.prompt() {
        Some(p) => {
            let mut spans =
                vec![Span::raw(":"), Span::raw(p.input.clone()), Span::styled("▏", palette::focused())];
            if let Some(e) = &p.error {
                spans.extend([Span::raw("  "), Span::styled(e.clone(), palette::bad())]);
            }
            Line::from(spans)
        }
        None => {
            let key = Style::new().add_modifier(Modifier::BOLD);
            let mut spans = vec![Span::raw(" ")];
            for (k, what) in HINTS {
                spans.extend([Span::styled(k, key), Span::styled(format!(" {what}  "), palette::dim())]);
            }
            if app.ui.zoomed {
                spans.push(Span::styled("zoomed: z or Esc", palette::warn()));
            }
            Line::from(spans)
        }
    };
    line.render(area, buf);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{self, draw, hovering};
    use crate::tui::model::ui::{Overlay, Prompt};

    #[test]
    fn the_footer_recalls_the_keys_or_shows_the_prompt() {
        let mut app = hovering();
        let buf = draw(100, 1, |area, buf| render(&app, area, buf));
        fixture::assert_shows(
            &buf,
            " ? help  a arm  t takeoff  f fly  h hold  l land  ^K^K kill  Tab focus  q quit",
        );
        app.ui.overlay = Some(Overlay::Prompt(Prompt {
            input: "set X".into(),
            error: Some("usage: set NAME VALUE".into()),
        }));
        let buf = draw(60, 1, |area, buf| render(&app, area, buf));
        assert_eq!(fixture::lines(&buf)[0].trim_end(), ":set X▏  usage: set NAME VALUE");
    }
}
