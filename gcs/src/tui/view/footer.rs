//! The bottom line: a prompt while one is open (what it is for, what was typed, and the reason
//! Enter was refused), otherwise the next step ([`guide`](crate::tui::model::guide)) and the most
//! used keys.

use super::palette;
use crate::tui::model::App;
use crate::tui::model::guide::{Tone, next_step};
use crate::tui::model::ui::{Prompt, PromptKind};
use cyb_params::file::value_to_string;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

/// The keys the footer recalls, with their names.
const HINTS: [(&str, &str); 11] = [
    ("?", "help"),
    ("a", "arm"),
    ("t", "takeoff"),
    ("m", "plan"),
    ("f", "fly"),
    ("p", "tune"),
    ("h", "hold"),
    ("l", "land"),
    ("^K^K", "kill"),
    ("Tab", "focus"),
    ("q", "quit"),
];

/// The keys the footer recalls in a replay, where the vehicle keys do nothing.
const REPLAY_HINTS: [(&str, &str); 9] = [
    ("?", "help"),
    ("Space", "pause"),
    ("←→", "seek"),
    ("[]", "speed"),
    ("0", "start"),
    ("m", "plan"),
    ("p", "tune"),
    ("Tab", "focus"),
    ("q", "quit"),
];

/// What a prompt of `kind` is labelled with, and what its keys do.
fn label(app: &App, p: &Prompt) -> (String, &'static str) {
    match p.kind {
        PromptKind::Command => (":".into(), ""),
        PromptKind::ParamSearch => ("search /".into(), "  Enter keeps · Esc clears"),
        PromptKind::TrajectoryFilter => ("filter /".into(), "  Enter keeps · Esc clears"),
        PromptKind::SaveParams => ("save parameters to: ".into(), "  Enter writes · Esc cancels"),
        PromptKind::OpenTrajectory => ("open: ".into(), "  Enter loads and checks · Esc cancels"),
        PromptKind::EditParam(id) => {
            let m = id.meta();
            let v = |x: f32| value_to_string(id, x);
            let labels = m.ty.labels();
            let range =
                if labels.is_empty() { format!("{} … {}", v(m.min), v(m.max)) } else { labels.join("|") };
            let unit = if m.unit.is_empty() { String::new() } else { format!(" {}", m.unit) };
            (
                format!("{} [{range}{unit}, step {}] = ", m.name, v(app.tuning.step(id))),
                "  Up/Down step · Enter applies · Esc cancels",
            )
        }
    }
}

/// Draws the footer of `app` into `area` (its first line).
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let line = match app.ui.prompt() {
        Some(p) => {
            let (head, keys) = label(app, p);
            let mut spans =
                vec![Span::raw(head), Span::raw(p.input.clone()), Span::styled("▏", palette::focused())];
            match &p.error {
                Some(e) => spans.extend([Span::raw("  "), Span::styled(e.clone(), palette::bad())]),
                None => spans.push(Span::styled(keys, palette::dim())),
            }
            Line::from(spans)
        }
        None => {
            let key = Style::new().add_modifier(Modifier::BOLD);
            let (tone, mut step) = next_step(app);
            // The step leaves room for "? help" at least.
            let room = usize::from(area.width).saturating_sub(16).max(8);
            if step.chars().count() > room {
                step = step.chars().take(room.saturating_sub(1)).collect::<String>() + "…";
            }
            let style = match tone {
                Tone::Wait => palette::dim(),
                Tone::Do => palette::good().add_modifier(Modifier::BOLD),
                Tone::Trouble => palette::bad(),
            };
            let mut spans = Vec::new();
            if app.ui.zoomed {
                spans.push(Span::styled(" zoomed: z or Esc │", palette::warn()));
            }
            spans.extend([Span::styled(format!(" ▶ {step} "), style), Span::styled("│ ", palette::dim())]);
            let hints: &[(&str, &str)] = if app.replay.is_some() { &REPLAY_HINTS } else { &HINTS };
            for &(k, what) in hints {
                spans.extend([Span::styled(k, key), Span::styled(format!(" {what}  "), palette::dim())]);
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
    use crate::tui::model::ui::Overlay;

    #[test]
    fn the_footer_recalls_the_keys_or_shows_the_prompt() {
        let mut app = hovering();
        let buf = draw(200, 1, |area, buf| render(&app, area, buf));
        assert_eq!(
            fixture::lines(&buf)[0].trim_end(),
            " ▶ press m, then o opens a trajectory file by its path (or start with --missions DIR) │ ? help  a arm  t takeoff  m plan  f fly  p tune  h hold  l land  ^K^K kill  Tab focus  q quit"
        );
        app.ui.overlay = Some(Overlay::Prompt(Prompt {
            kind: PromptKind::Command,
            input: "set X".into(),
            error: Some("usage: set NAME VALUE".into()),
        }));
        let buf = draw(60, 1, |area, buf| render(&app, area, buf));
        assert_eq!(fixture::lines(&buf)[0].trim_end(), ":set X▏  usage: set NAME VALUE");
        app.ui.overlay = Some(Overlay::Prompt(Prompt::new(
            PromptKind::EditParam(cyb_params::ParamId::MpcWContour),
            "2500",
        )));
        let buf = draw(140, 1, |area, buf| render(&app, area, buf));
        assert_eq!(
            fixture::lines(&buf)[0].trim_end(),
            "MPC_W_CONTOUR [0.0 … 10000.0 1/m², step 200.0] = 2500▏  Up/Down step · Enter applies · Esc cancels"
        );
    }

    #[test]
    fn a_replay_recalls_its_own_keys() {
        let mut app = hovering();
        crate::tui::update::update(
            &mut app,
            crate::tui::update::Msg::Replay(fixture::replay_status(3.0, true)),
        );
        let buf = draw(200, 1, |area, buf| render(&app, area, buf));
        assert_eq!(
            fixture::lines(&buf)[0].trim_end(),
            " ▶ paused: Space plays, Left/Right seek 5 s (Shift: 30 s), [ ] speed, q quits │ ? help  Space pause  ←→ seek  [] speed  0 start  m plan  p tune  Tab focus  q quit"
        );
    }
}
