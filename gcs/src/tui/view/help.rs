//! The help overlay: every key of [`KEY_MAP`] and every command of the prompt, in a box in the
//! middle of the screen.

use super::chrome::centred;
use super::palette;
use crate::tui::keys::{KEY_MAP, KeyHelp, REPLAY_KEYS, TRAJECTORY_KEYS, TUNING_KEYS};
use crate::tui::prompt::PROMPT_COMMANDS;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

/// Width of the keys' column.
const KEYS_WIDTH: usize = 27;

/// Draws the help overlay over `area` (the whole screen), scrolled down by `scroll` lines when
/// it does not fit.
pub fn render(scroll: usize, area: Rect, buf: &mut Buffer) {
    let key_style = Style::new().add_modifier(Modifier::BOLD);
    let keys = |list: &'static [KeyHelp]| {
        list.iter().map(move |k| {
            Line::from(vec![Span::styled(format!("{:<KEYS_WIDTH$}", k.keys), key_style), Span::raw(k.what)])
        })
    };
    let mut lines: Vec<Line> = keys(KEY_MAP).collect();
    lines.push(Line::styled("6 Tuning focused (p)", palette::dim()));
    lines.extend(keys(TUNING_KEYS));
    lines.push(Line::styled("7 Trajectory focused (m)", palette::dim()));
    lines.extend(keys(TRAJECTORY_KEYS));
    lines.push(Line::styled("replay of a log (cyb replay FILE)", palette::dim()));
    lines.extend(keys(REPLAY_KEYS));
    lines.push(Line::styled("prompt commands", palette::dim()));
    lines.extend(PROMPT_COMMANDS.iter().map(|(syntax, what)| {
        Line::from(vec![Span::styled(format!("{syntax:<KEYS_WIDTH$}"), key_style), Span::raw(*what)])
    }));
    let width = lines.iter().map(Line::width).max().unwrap_or(0) + 2;
    let height = lines.len() + 2;
    let rect =
        centred(area, u16::try_from(width).unwrap_or(u16::MAX), u16::try_from(height).unwrap_or(u16::MAX));
    Clear.render(rect, buf);
    let visible = usize::from(rect.height.saturating_sub(2));
    let scroll = u16::try_from(scroll.min(lines.len().saturating_sub(visible))).unwrap_or(u16::MAX);
    let title = if usize::from(rect.height) < height {
        " Help · Esc closes · Up Down scroll "
    } else {
        " Help · Esc closes "
    };
    let block = Block::bordered().title(title).border_style(palette::focused());
    Paragraph::new(lines).block(block).scroll((scroll, 0)).render(rect, buf);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{self, draw};

    #[test]
    fn the_help_lists_every_key_and_every_prompt_command() {
        let buf = draw(100, 50, |area, buf| render(0, area, buf));
        for k in KEY_MAP.iter().chain(TUNING_KEYS).chain(TRAJECTORY_KEYS).chain(REPLAY_KEYS) {
            fixture::assert_shows(&buf, &format!("{:<KEYS_WIDTH$}{}", k.keys, k.what));
        }
        for (syntax, what) in PROMPT_COMMANDS {
            fixture::assert_shows(&buf, &format!("{syntax:<KEYS_WIDTH$}{what}"));
        }
        fixture::assert_shows(&buf, "┌ Help · Esc closes ");
        fixture::assert_shows(&buf, "Ctrl-K Ctrl-K");
        // On a small screen it scrolls, and the last line can be reached.
        let buf = draw(100, 20, |area, buf| render(usize::MAX, area, buf));
        fixture::assert_shows(&buf, "Up Down scroll");
        let (syntax, what) = PROMPT_COMMANDS.last().unwrap();
        fixture::assert_shows(&buf, &format!("{syntax:<KEYS_WIDTH$}{what}"));
    }
}
