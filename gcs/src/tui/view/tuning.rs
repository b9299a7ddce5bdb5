//! The tuning panel: the parameter table as the vehicle reported it.
//!
//! ```text
//! ┌ 6 Tuning · MPC outer loops · 22 shown ─────────────────────────────────────────┐
//! │ 113/113 from the vehicle · 1 changed since startup                              │
//! │  MPC_W_CONTOUR      2500.0 1/m²  ● was 3000.0 │ MPC_W_CONTOUR · MPC outer loops  │
//! │  MPC_W_LAG            10.0 1/m²               │ value 2500.0 1/m² · startup …    │
//! │                                               │ range 0.0 … 10000.0 · step 200.0 │
//! │ ←→ group  / search  Enter edit  u revert  U all  v diff  w save  g reload       │
//! └─────────────────────────────────────────────────────────────────────────────────┘
//! ```
//!
//! A changed row has a `●` and its startup value; a set not yet confirmed by the vehicle shows
//! `… → value` until the echo arrives. The selected parameter's range, step, unit, default,
//! whether it needs a reboot, and its description stand beside the list.

use super::chrome;
use super::palette;
use crate::tui::model::App;
use crate::tui::model::tuning::{Download, ParamRow, value_words};
use crate::tui::model::ui::Panel;
use cyb_params::file::value_to_string;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget, Wrap};

/// Width of the detail column.
const DETAIL_WIDTH: u16 = 46;
/// Width of the name column.
const NAME_WIDTH: usize = 17;

/// Draws the tuning panel of `app` into `area`.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let t = &app.tuning;
    let rows = t.rows();
    let group = t.group.map_or("all groups", |g| g.label());
    let mut title = format!("{group} · {} shown", rows.len());
    if !t.search.is_empty() {
        title.push_str(&format!(" · search '{}'", t.search));
    }
    if t.changed_only {
        title.push_str(" · diff");
    }
    let block = chrome::panel_block(app, Panel::Tuning, &title);
    let inner = block.inner(area);
    block.render(area, buf);
    let [head, body, keys] =
        Layout::vertical([Constraint::Length(1), Constraint::Fill(1), Constraint::Length(1)]).areas(inner);
    header(app).render(head, buf);
    Line::styled(
        "←→ group  / search  Enter edit  u revert  U revert all  v diff  w save  g reload",
        palette::dim(),
    )
    .render(keys, buf);
    let detail_width = if body.width >= 2 * DETAIL_WIDTH { DETAIL_WIDTH } else { 0 };
    let [list, detail] =
        Layout::horizontal([Constraint::Fill(1), Constraint::Length(detail_width)]).areas(body);
    if rows.is_empty() {
        let why = if t.heard_count() == 0 {
            "no parameters from the vehicle yet"
        } else {
            "nothing matches (Left/Right: group, /: search, v: diff)"
        };
        Line::styled(why, palette::dim()).render(list, buf);
        return;
    }
    let selected = t.selected.min(rows.len() - 1);
    let height = usize::from(list.height);
    // The window of rows that holds the selection, which sits in the middle when it can.
    let first = selected.saturating_sub(height / 2).min(rows.len().saturating_sub(height));
    let lines: Vec<Line> =
        rows.iter().enumerate().skip(first).take(height).map(|(i, r)| row_line(r, i == selected)).collect();
    Paragraph::new(lines).render(list, buf);
    if detail_width > 0 {
        Paragraph::new(detail_lines(app, &rows[selected]))
            .wrap(Wrap { trim: true })
            .block(ratatui::widgets::Block::new().borders(ratatui::widgets::Borders::LEFT))
            .render(detail, buf);
    }
}

/// The line above the list: the download and the changes.
fn header(app: &App) -> Line<'static> {
    let t = &app.tuning;
    let heard = t.heard_count();
    let of = t.vehicle_count.map_or("?".to_string(), |c| c.to_string());
    let mut spans = match &t.download {
        Download::NotStarted => vec![Span::styled("waiting for the vehicle", palette::dim())],
        Download::Running if t.vehicle_count.is_none() => vec![Span::styled("downloading…", palette::warn())],
        Download::Running => vec![Span::styled(format!("downloading {heard}/{of}…"), palette::warn())],
        Download::Done => vec![Span::raw(format!("{heard}/{of} from the vehicle"))],
        Download::FromLog => vec![Span::raw(format!("{heard}/{of} as the log has them"))],
        Download::Failed(e) => {
            vec![Span::styled(format!("download failed: {e} (g retries)"), palette::bad())]
        }
    };
    let changed = t.changed().len();
    spans.push(Span::styled(format!(" · {changed} changed since startup"), palette::dim()));
    if t.unknown > 0 {
        spans.push(Span::styled(format!(" · {} names unknown here", t.unknown), palette::warn()));
    }
    Line::from(spans)
}

/// One row: name, value and unit, and the change or the pending set.
fn row_line(r: &ParamRow, selected: bool) -> Line<'static> {
    let meta = r.id.meta();
    let base = if selected { palette::focused().add_modifier(Modifier::REVERSED) } else { Style::new() };
    let mut spans = vec![
        Span::styled(format!("{}{:<NAME_WIDTH$}", if selected { '›' } else { ' ' }, meta.name), base),
        Span::styled(format!("{:>12} {:<7}", value_words(r.id, r.value), meta.unit), base),
    ];
    if let Some(p) = r.pending {
        spans.push(Span::styled(format!(" … → {}", value_words(r.id, p)), palette::warn()));
    } else if r.changed() {
        spans.push(Span::styled(format!(" ● was {}", value_words(r.id, r.startup)), palette::warn()));
    }
    Line::from(spans)
}

/// The selected parameter in full.
fn detail_lines(app: &App, r: &ParamRow) -> Vec<Line<'static>> {
    let meta = r.id.meta();
    let t = &app.tuning;
    let bold = Style::new().add_modifier(Modifier::BOLD);
    let v = |x: f32| value_to_string(r.id, x);
    let labels = meta.ty.labels();
    let range = if labels.is_empty() {
        format!("{} … {} {}", v(meta.min), v(meta.max), meta.unit)
    } else {
        labels.iter().enumerate().map(|(i, l)| format!("{i} {l}")).collect::<Vec<_>>().join(", ")
    };
    vec![
        Line::from(vec![
            Span::styled(meta.name, bold),
            Span::styled(format!(" · {}", meta.group.label()), palette::dim()),
        ]),
        Line::from(format!("value   {} {}", value_words(r.id, r.value), meta.unit)),
        Line::from(format!(
            "startup {} · default {}",
            value_words(r.id, r.startup),
            value_words(r.id, t.default_value(r.id))
        )),
        Line::from(format!("range   {range}")),
        Line::from(format!("step    {} · {}", v(t.step(r.id)), meta.ty.name())),
        if meta.reboot_required {
            Line::styled("takes effect at the next boot", palette::warn())
        } else {
            Line::styled("applies in flight", palette::good())
        },
        Line::from(""),
        Line::styled(meta.description.to_string(), palette::dim()),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{self, draw, hovering};
    use cyb_params::ParamId;

    #[test]
    fn the_tuning_panel_from_a_fixed_state() {
        let mut app = fixture::tuned(hovering());
        app.ui.show(Panel::Tuning);
        fixture::heard(&mut app, "MPC_W_CONTOUR", 2500.0);
        app.tuning.group = Some(cyb_params::Group::Mpc);
        app.tuning.asked(ParamId::MpcWLag, 40.0);
        let buf = draw(130, 14, |area, buf| render(&app, area, buf));
        let lines = fixture::lines(&buf);
        assert!(lines[0].starts_with("┌ 6 Tuning · MPC outer loops · "), "{}", lines[0]);
        let n = cyb_params::COUNT;
        assert!(
            lines[1].starts_with(&format!("│{n}/{n} from the vehicle · 1 changed since startup")),
            "{}",
            lines[1]
        );
        fixture::assert_shows(&buf, "›MPC_W_CONTOUR          2500.0 1/m²    ● was 3000.0");
        fixture::assert_shows(&buf, " MPC_W_LAG                20.0 1/m²    … → 40.0");
        fixture::assert_shows(&buf, "│MPC_W_CONTOUR · MPC outer loops");
        fixture::assert_shows(&buf, "│range   0.0 … 10000.0 1/m²");
        fixture::assert_shows(&buf, "│step    200.0 · float");
        fixture::assert_shows(&buf, "│applies in flight");
        fixture::assert_shows(&buf, "←→ group  / search  Enter edit");
    }

    #[test]
    fn before_the_download_and_with_nothing_matching() {
        let app = crate::tui::model::App::new(fixture::t0());
        let buf = draw(100, 8, |area, buf| render(&app, area, buf));
        fixture::assert_shows(&buf, "waiting for the vehicle");
        fixture::assert_shows(&buf, "no parameters from the vehicle yet");
        let mut app = hovering();
        let buf = draw(100, 8, |area, buf| render(&app, area, buf));
        fixture::assert_shows(&buf, "downloading… · 0 changed since startup");
        fixture::heard(&mut app, "MPC_W_LAG", 10.0);
        let buf = draw(100, 8, |area, buf| render(&app, area, buf));
        fixture::assert_shows(&buf, &format!("downloading 1/{}…", cyb_params::COUNT));
        app = fixture::tuned(app);
        app.tuning.search = "NO_SUCH".into();
        let buf = draw(100, 8, |area, buf| render(&app, area, buf));
        fixture::assert_shows(&buf, "nothing matches");
        fixture::assert_shows(&buf, "search 'NO_SUCH'");
    }
}
