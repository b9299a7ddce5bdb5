//! The flight view: the paths from above (XY) and from the side (XZ), side by side.
//!
//! Each canvas draws, bottom to top: the planned path ([`App::plan_ned_m`]), the reference flown
//! (POSITION_TARGET_LOCAL_NED), the executed path (the estimate) coloured by speed, and the
//! vehicle's marker `◆` at the newest estimate. The side view also draws the ground (up = 0).
//! Axes and their directions are in each canvas's title ([`projection`]).

pub mod paths;
pub mod projection;

use super::chrome;
use super::palette;
use crate::tui::model::App;
use crate::tui::model::ui::Panel;
use paths::{PlanPath, ReferencePath, SpeedPath};
use projection::{Extent, Projection, extend, fit};
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;
use ratatui::widgets::canvas::{self, Canvas};

/// The lowest top of the speed ramp [m/s], so hovering noise does not run through every colour.
pub const MIN_FULL_SCALE_MPS: f32 = 0.5;

/// Draws the flight view of `app` into `area`: the canvases, and a legend line under them.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let [canvases, legend] = Layout::vertical([Constraint::Fill(1), Constraint::Length(1)]).areas(area);
    let [top, side] = Layout::horizontal([Constraint::Fill(1), Constraint::Fill(1)]).areas(canvases);
    let full_scale = full_scale_mps(app);
    draw_canvas(app, Projection::TopDown, full_scale, top, buf);
    draw_canvas(app, Projection::Side, full_scale, side, buf);
    legend_line(app, full_scale).render(legend, buf);
}

/// The top of the speed ramp: the highest speed in the history, at least [`MIN_FULL_SCALE_MPS`].
pub fn full_scale_mps(app: &App) -> f32 {
    app.history
        .position
        .iter()
        .map(|s| s.speed_mps())
        .filter(|v| v.is_finite())
        .fold(MIN_FULL_SCALE_MPS, f32::max)
}

/// The box around everything one canvas draws.
fn extent(app: &App, projection: Projection) -> Option<Extent> {
    let h = &app.history;
    let mut e = None;
    extend(&mut e, h.position.iter().map(|s| projection.project(s.position_ned_m)));
    extend(&mut e, h.reference.iter().map(|s| projection.project(s.position_ned_m)));
    extend(&mut e, app.plan_ned_m.iter().map(|&p| projection.project(p)));
    if projection == Projection::Side
        && let Some(x) = e.map(|e| e.min.0)
    {
        extend(&mut e, [(x, 0.0)]);
    }
    e
}

/// Draws one canvas, its bounds fitted to what it shows.
fn draw_canvas(app: &App, projection: Projection, full_scale_mps: f32, area: Rect, buf: &mut Buffer) {
    // " 1 Flight · " and the corners: the full title where it fits, the short one otherwise.
    let fits = usize::from(area.width) >= projection.title().chars().count() + 16;
    let title = if fits { projection.title() } else { projection.short_title() };
    let block = if projection == Projection::TopDown {
        chrome::panel_block(app, Panel::Flight, title)
    } else {
        chrome::focus_block(app, Panel::Flight).title(format!(" {title} "))
    };
    let inner = block.inner(area);
    let (x_bounds, y_bounds) = fit(extent(app, projection), inner.width, inner.height);
    let (right, up) = projection.axes();
    let span =
        format!(" {right} {:.1} m × {up} {:.1} m ", x_bounds[1] - x_bounds[0], y_bounds[1] - y_bounds[0]);
    let block = block.title_bottom(Line::styled(span, palette::dim()).right_aligned());
    let h = &app.history;
    let vehicle = h.position.last().map(|s| projection.project(s.position_ned_m));
    Canvas::default()
        .block(block)
        .marker(Marker::Braille)
        .x_bounds(x_bounds)
        .y_bounds(y_bounds)
        .paint(|ctx| {
            if projection == Projection::Side {
                ctx.draw(&canvas::Line::new(x_bounds[0], 0.0, x_bounds[1], 0.0, palette::PLAN));
                ctx.layer();
            }
            ctx.draw(&PlanPath { points_ned_m: &app.plan_ned_m, projection });
            ctx.layer();
            ctx.draw(&ReferencePath { samples: &h.reference, projection });
            ctx.layer();
            ctx.draw(&SpeedPath { samples: &h.position, projection, full_scale_mps });
            if let Some((x, y)) = vehicle {
                let style = Style::new().fg(palette::VEHICLE).add_modifier(Modifier::BOLD);
                ctx.print(x, y, Span::styled("◆", style));
            }
        })
        .render(area, buf);
}

/// The legend: `speed 0 ━━━━━━ 1.3 m/s · plan ━ · reference ━ · ◆ N 1.20 E -0.50 U 1.50 m, 1.26 m/s`,
/// each sample in its colour.
fn legend_line(app: &App, full_scale_mps: f32) -> Line<'static> {
    let sep = || Span::styled(" · ", palette::dim());
    let mut spans = vec![Span::raw(" speed 0 ")];
    spans.extend(palette::SPEED_RAMP.iter().map(|&c| Span::styled("━", Style::new().fg(c))));
    spans.extend([
        Span::raw(format!(" {full_scale_mps:.1} m/s")),
        sep(),
        Span::raw("plan "),
        Span::styled("━", Style::new().fg(palette::PLAN)),
        sep(),
        Span::raw("reference "),
        Span::styled("━", Style::new().fg(palette::REFERENCE)),
        sep(),
    ]);
    match app.history.position.last() {
        Some(s) => {
            let [n, e, d] = s.position_ned_m;
            spans.push(Span::raw(format!("◆ N {n:.2} E {e:.2} U {:.2} m, {:.2} m/s", -d, s.speed_mps())));
        }
        None => spans.push(Span::styled("no position yet", palette::dim())),
    }
    Line::from(spans)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::fixture::{self, at, draw, hovering, incoming, position};
    use crate::tui::update::{Msg, update};
    use ratatui::style::Color;

    /// An app whose estimates are `points` (NED [m]), 33 ms apart, moving at `speed` m/s north.
    fn flown(points: &[([f32; 3], f32)]) -> App {
        let mut app = App::new(fixture::t0());
        for (i, &(p, speed)) in points.iter().enumerate() {
            update(&mut app, incoming(position(1000 + 33 * i as u32, p, [speed, 0.0, 0.0]), at(1.0)));
        }
        app
    }

    /// The marker's cell, in the left (top-down) or right (side) canvas, and that canvas's area.
    fn marker(buf: &Buffer, side: bool) -> (u16, u16, Rect) {
        let half = buf.area.width / 2;
        let area = if side {
            Rect::new(half, 0, buf.area.width - half, buf.area.height - 1)
        } else {
            Rect::new(0, 0, half, buf.area.height - 1)
        };
        let cell = area.positions().find(|p| buf[(p.x, p.y)].symbol() == "◆").expect("a vehicle marker");
        (cell.x, cell.y, area)
    }

    #[test]
    fn titles_name_the_axes_and_their_directions() {
        let app = hovering();
        let buf = draw(120, 20, |area, buf| render(&app, area, buf));
        fixture::assert_shows(&buf, "1 Flight · top XY: east →, north ↑");
        fixture::assert_shows(&buf, "side XZ: north →, up ↑");
        fixture::assert_shows(&buf, "◆ N 1.45 E 0.58 U 1.50 m, 3.12 m/s");
        fixture::assert_shows(&buf, "speed 0 ━━━━━━ 3.1 m/s · plan ━ · reference ━ · ◆");
    }

    #[test]
    fn a_narrow_canvas_keeps_its_axes_in_a_short_title() {
        let app = hovering();
        let buf = draw(60, 12, |area, buf| render(&app, area, buf));
        fixture::assert_shows(&buf, "1 Flight · XY: E→ N↑");
        fixture::assert_shows(&buf, "XZ: N→ U↑");
    }

    #[test]
    fn north_is_up_and_east_is_right_from_above_and_up_is_up_from_the_side() {
        // From the origin 4 m north, 1 m up: the marker at the top of both views.
        let app = flown(&[([0.0, 0.0, 0.0], 0.0), ([4.0, 0.0, -1.0], 1.0)]);
        let buf = draw(80, 20, |area, buf| render(&app, area, buf));
        let (x, y, area) = marker(&buf, false);
        assert!(y < area.y + area.height / 3, "north is up: row {y}");
        assert!(x.abs_diff(area.x + area.width / 2) <= 2, "no east: centred, column {x}");
        let (x, y, area) = marker(&buf, true);
        assert!(x > area.x + area.width / 2, "north is right from the side: column {x}");
        assert!(y < area.y + area.height / 2, "up is up: row {y}");
        // 4 m east: the marker on the right from above.
        let app = flown(&[([0.0, 0.0, -1.0], 0.0), ([0.0, 4.0, -1.0], 1.0)]);
        let buf = draw(80, 20, |area, buf| render(&app, area, buf));
        let (x, _, area) = marker(&buf, false);
        assert!(x > area.x + area.width * 3 / 4, "east is right: column {x}");
    }

    #[test]
    fn the_executed_path_is_coloured_by_speed() {
        let points: Vec<_> = (0..40).map(|i| ([0.1 * i as f32, 0.0, -1.0], 0.1 * i as f32)).collect();
        let app = flown(&points);
        let buf = draw(80, 20, |area, buf| render(&app, area, buf));
        let ramp: std::collections::BTreeSet<String> = buf
            .content
            .iter()
            .filter(|c| c.symbol().chars().all(|ch| ('\u{2801}'..='\u{28ff}').contains(&ch)))
            .filter(|c| palette::SPEED_RAMP.contains(&c.fg))
            .map(|c| format!("{:?}", c.fg))
            .collect();
        assert!(ramp.contains("Blue") && ramp.contains("Magenta") && ramp.len() >= 4, "{ramp:?}");
        assert!(
            !buf.content.iter().any(|c| c.fg == Color::Red && c.symbol() != " "),
            "red is not on the ramp"
        );
    }

    #[test]
    fn the_planned_path_and_the_ground_are_drawn_under_the_paths() {
        let mut app = App::new(fixture::t0());
        update(&mut app, Msg::Plan((0..50).map(|i| [0.0, 0.1 * i as f32 - 2.5, -1.0]).collect()));
        let buf = draw(80, 20, |area, buf| render(&app, area, buf));
        // In the top-down view, which has no ground line.
        let top_down = Rect::new(1, 1, 38, 17);
        let braille = |s: &str| s.chars().all(|c| ('\u{2801}'..='\u{28ff}').contains(&c));
        let plan_cells =
            top_down.positions().filter(|&p| buf[p].fg == palette::PLAN && braille(buf[p].symbol())).count();
        assert!(plan_cells > 20, "{plan_cells}");
        fixture::assert_shows(&buf, "no position yet");
    }
}
