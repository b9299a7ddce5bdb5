//! The frame around panels and dialogs: a bordered block whose title carries the panel's number
//! and whose border shows the focus, and the placing of a dialog in the middle of the screen.

use super::palette;
use crate::tui::model::App;
use crate::tui::model::ui::Panel;
use ratatui::layout::{Constraint, Rect};
use ratatui::text::Line;
use ratatui::widgets::Block;

/// The block of `panel`, titled `N Name` and then `title`, highlighted when focused.
pub fn panel_block<'a>(app: &App, panel: Panel, title: &'a str) -> Block<'a> {
    let head = if title.is_empty() {
        format!(" {} {} ", panel.number(), panel.name())
    } else {
        format!(" {} {} · {title} ", panel.number(), panel.name())
    };
    focus_block(app, panel).title(Line::from(head))
}

/// A bordered block, highlighted while `panel` has the focus.
pub fn focus_block<'a>(app: &App, panel: Panel) -> Block<'a> {
    let block = Block::bordered();
    if app.ui.focus == panel { block.border_style(palette::focused()) } else { block }
}

/// A rectangle of at most `width` × `height` cells in the middle of `area`.
pub fn centred(area: Rect, width: u16, height: u16) -> Rect {
    area.centered(Constraint::Length(width.min(area.width)), Constraint::Length(height.min(area.height)))
}

/// `x` as a gauge's ratio: clamped to 0..1, and 0 when not finite (a gauge asserts its range).
pub fn unit_ratio(x: f64) -> f64 {
    if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 }
}
