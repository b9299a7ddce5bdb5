//! The tuning panel's state: every parameter the vehicle reported, the value it had when the
//! session first heard it (the startup value, what revert and the diff go back to), the value
//! asked for and not yet confirmed, and the panel's view of the table (group, search, the
//! changed-only diff, the selected row).
//!
//! Values come only from the vehicle's `PARAM_VALUE` messages: a set is shown as applied when
//! its echo arrives, never when it is sent. The metadata (group, type, range, unit) is the
//! ground station's copy of the parameter table (`cyb-params`); a name the table does not know
//! is counted and otherwise ignored.

use cyb_core::vehicle::VehicleParams;
use cyb_params::meta::{Group, ParamMeta, ParamType};
use cyb_params::{COUNT, ParamId, ParamTable};

/// How the download of the table is going.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Download {
    /// Not asked for yet.
    #[default]
    NotStarted,
    /// Asked for; values are arriving.
    Running,
    /// Every value is in.
    Done,
    /// It failed, and why.
    Failed(String),
    /// A replay: the values are those the log holds.
    FromLog,
}

/// One parameter as the panel shows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamRow {
    /// Which parameter.
    pub id: ParamId,
    /// The vehicle's value now.
    pub value: f32,
    /// The value it had when the session first heard it.
    pub startup: f32,
    /// A value asked for whose echo has not arrived.
    pub pending: Option<f32>,
}

impl ParamRow {
    /// The value differs from the startup one.
    pub fn changed(&self) -> bool {
        self.value.to_bits() != self.startup.to_bits()
    }
}

/// The tuning panel's state (module docs).
#[derive(Clone, Debug)]
pub struct Tuning {
    values: [Option<f32>; COUNT],
    startup: [Option<f32>; COUNT],
    pending: [Option<f32>; COUNT],
    /// The vehicle's values in a table of the ground station's, for derived figures (the
    /// trajectory limits); a value out of the table's range is not taken.
    table: ParamTable,
    /// How many parameters the vehicle says it has (`PARAM_VALUE.param_count`).
    pub vehicle_count: Option<u16>,
    /// Values heard for names the table does not know.
    pub unknown: u64,
    /// The download.
    pub download: Download,
    /// The group shown; `None` for all.
    pub group: Option<Group>,
    /// Only names containing this (case-insensitive) are shown.
    pub search: String,
    /// Only parameters changed since startup are shown (the diff).
    pub changed_only: bool,
    /// The selected row, an index into [`Tuning::rows`].
    pub selected: usize,
}

impl Default for Tuning {
    fn default() -> Self {
        Self {
            values: [None; COUNT],
            startup: [None; COUNT],
            pending: [None; COUNT],
            table: ParamTable::new(&VehicleParams::reference()),
            vehicle_count: None,
            unknown: 0,
            download: Download::NotStarted,
            group: None,
            search: String::new(),
            changed_only: false,
            selected: 0,
        }
    }
}

/// A step for nudging a value of `meta` whose default is `default`: 1 for a whole-number type,
/// else a round number (1, 2 or 5 × 10ᵏ) near a tenth of the default's magnitude (of the range's
/// width when the default is 0), and never more than the range is wide.
pub fn step_of(meta: &ParamMeta, default: f32) -> f32 {
    if meta.ty.is_integer() {
        return 1.0;
    }
    let width = meta.max - meta.min;
    let base = if default != 0.0 && default.is_finite() { default.abs() / 10.0 } else { width / 100.0 };
    if !(base.is_finite() && base > 0.0) {
        return 1.0;
    }
    let decade = 10f32.powf(base.log10().floor());
    let mantissa = base / decade;
    let nice = if mantissa < 2.0 {
        1.0
    } else if mantissa < 5.0 {
        2.0
    } else {
        5.0
    };
    let step = nice * decade;
    if width.is_finite() && width > 0.0 { step.min(width) } else { step }
}

impl Tuning {
    /// Takes a `PARAM_VALUE`: the vehicle holds `value` for `name`. The first value heard for a
    /// name is its startup value; the echo of a pending set (the value asked for) ends it. Another
    /// value leaves it pending: the set's own answer ends it then ([`Tuning::settled`]).
    pub fn heard(&mut self, name: &str, value: f32, count: u16) {
        self.vehicle_count = Some(count);
        let Some(id) = ParamId::from_name(name) else {
            self.unknown += 1;
            return;
        };
        let i = id.index();
        self.values[i] = Some(value);
        self.startup[i].get_or_insert(value);
        self.settled(id, value);
        let _ = self.table.set(id, value);
    }

    /// A set of `id` to `value` was sent; it is pending until the echo.
    pub fn asked(&mut self, id: ParamId, value: f32) {
        self.pending[id.index()] = Some(value);
    }

    /// The set of `id` to `asked` was answered with the vehicle's value `echo` (which may come
    /// before or instead of the same echo in telemetry).
    pub fn confirmed(&mut self, id: ParamId, asked: f32, echo: f32) {
        self.settled(id, asked);
        let i = id.index();
        self.values[i] = Some(echo);
        self.startup[i].get_or_insert(echo);
        let _ = self.table.set(id, echo);
    }

    /// The set of `id` to `asked` ended: it is no longer pending, unless a newer set of the same
    /// parameter is.
    pub fn settled(&mut self, id: ParamId, asked: f32) {
        let p = &mut self.pending[id.index()];
        if p.is_some_and(|v| v.to_bits() == asked.to_bits()) {
            *p = None;
        }
    }

    /// Parameters heard so far.
    pub fn heard_count(&self) -> usize {
        self.values.iter().filter(|v| v.is_some()).count()
    }

    /// The row of `id`, once heard.
    pub fn row(&self, id: ParamId) -> Option<ParamRow> {
        let i = id.index();
        Some(ParamRow { id, value: self.values[i]?, startup: self.startup[i]?, pending: self.pending[i] })
    }

    /// The vehicle's value of `id`, once heard.
    pub fn value(&self, id: ParamId) -> Option<f32> {
        self.values[id.index()]
    }

    /// The firmware's default of `id` for the reference vehicle.
    pub fn default_value(&self, id: ParamId) -> f32 {
        self.table.default_value(id)
    }

    /// The nudge step of `id` ([`step_of`]).
    pub fn step(&self, id: ParamId) -> f32 {
        step_of(id.meta(), self.default_value(id))
    }

    /// The vehicle's values as the ground station's table holds them (the defaults where none
    /// was heard).
    pub fn table(&self) -> &ParamTable {
        &self.table
    }

    /// The rows shown: heard, in the group, matching the search and, for the diff, changed; in
    /// table order.
    pub fn rows(&self) -> Vec<ParamRow> {
        let needle = self.search.to_ascii_uppercase();
        ParamMeta::all()
            .iter()
            .filter(|m| self.group.is_none_or(|g| m.group == g))
            .filter(|m| needle.is_empty() || m.name.contains(needle.as_str()))
            .filter_map(|m| self.row(m.id))
            .filter(|r| !self.changed_only || r.changed())
            .collect()
    }

    /// Every parameter changed since startup, in table order.
    pub fn changed(&self) -> Vec<ParamRow> {
        ParamMeta::all().iter().filter_map(|m| self.row(m.id)).filter(ParamRow::changed).collect()
    }

    /// The selected row, clamped to the rows shown.
    pub fn selected_row(&self) -> Option<ParamRow> {
        let rows = self.rows();
        rows.get(self.selected.min(rows.len().saturating_sub(1))).copied()
    }

    /// Moves the selection by `by` rows, within the rows shown.
    pub fn move_selection(&mut self, by: isize) {
        let last = self.rows().len().saturating_sub(1);
        self.selected = self.selected.min(last).saturating_add_signed(by).min(last);
    }

    /// Shows the next (`forward`) or previous group; "all" comes before the first.
    pub fn cycle_group(&mut self, forward: bool) {
        let groups: Vec<Option<Group>> = std::iter::once(None).chain(Group::ALL.map(Some)).collect();
        let at = groups.iter().position(|g| *g == self.group).unwrap_or(0);
        let n = groups.len();
        self.group = groups[if forward { (at + 1) % n } else { (at + n - 1) % n }];
        self.selected = 0;
    }

    /// Every value heard, for a parameter file.
    pub fn values(&self) -> Vec<(ParamId, f32)> {
        ParamMeta::all().iter().filter_map(|m| Some((m.id, self.values[m.id.index()]?))).collect()
    }
}

/// `value` of `id` in words: a choice's label or `on`/`off`, else the number as a parameter file
/// writes it. The edit prompt starts from it and the panels show it.
pub fn value_words(id: ParamId, value: f32) -> String {
    let ty = id.meta().ty;
    let labels = ty.labels();
    if matches!(ty, ParamType::Enum(_) | ParamType::Bool)
        && value >= 0.0
        && value.fract() == 0.0
        && let Some(l) = labels.get(value as usize)
    {
        return (*l).to_string();
    }
    cyb_params::file::value_to_string(id, value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_round_numbers_near_a_tenth_of_the_default() {
        let meta = ParamId::MpcWContour.meta();
        assert_eq!(step_of(meta, 200.0), 20.0);
        assert_eq!(step_of(meta, 450.0), 20.0);
        assert_eq!(step_of(meta, 60.0), 5.0);
        assert_eq!(step_of(meta, 0.0), 100.0, "a hundredth of the 0 … 10000 range");
        assert_eq!(step_of(ParamId::MpcHorizon.meta(), 20.0), 1.0, "an integer steps by one");
        assert!((step_of(meta, 0.003) - 0.0002).abs() < 1e-9);
    }

    #[test]
    fn startup_values_stay_and_echoes_clear_the_pending_set() {
        let mut t = Tuning::default();
        t.heard("MPC_W_CONTOUR", 200.0, 113);
        t.heard("NOT_OURS", 1.0, 113);
        assert_eq!((t.heard_count(), t.unknown, t.vehicle_count), (1, 1, Some(113)));
        t.asked(ParamId::MpcWContour, 2500.0);
        let r = t.row(ParamId::MpcWContour).unwrap();
        assert_eq!((r.value, r.pending, r.changed()), (200.0, Some(2500.0), false));
        t.asked(ParamId::MpcWContour, 2600.0);
        t.settled(ParamId::MpcWContour, 2500.0);
        assert_eq!(t.row(ParamId::MpcWContour).unwrap().pending, Some(2600.0), "a newer set stays pending");
        t.confirmed(ParamId::MpcWContour, 2600.0, 2600.0);
        let r = t.row(ParamId::MpcWContour).unwrap();
        assert_eq!((r.value, r.pending), (2600.0, None), "the reply's echo applies when telemetry lost it");
        t.asked(ParamId::MpcWContour, 2500.0);
        t.heard("MPC_W_CONTOUR", 2500.0, 113);
        let r = t.row(ParamId::MpcWContour).unwrap();
        assert_eq!((r.value, r.startup, r.pending, r.changed()), (2500.0, 200.0, None, true));
        assert_eq!(t.table().get(ParamId::MpcWContour), 2500.0);
        assert_eq!(t.changed().len(), 1);
    }

    #[test]
    fn rows_filter_by_group_search_and_the_diff() {
        let mut t = Tuning::default();
        for m in ParamMeta::all() {
            t.heard(m.name, t.default_value(m.id), COUNT as u16);
        }
        assert_eq!(t.rows().len(), COUNT);
        t.group = Some(Group::Mpc);
        assert!(t.rows().iter().all(|r| r.id.meta().group == Group::Mpc));
        t.search = "w_con".into();
        assert_eq!(t.rows().iter().map(|r| r.id).collect::<Vec<_>>(), [ParamId::MpcWContour]);
        t.search.clear();
        t.group = None;
        t.changed_only = true;
        assert!(t.rows().is_empty());
        t.heard("INDI_RATE_K_X", 90.0, COUNT as u16);
        assert_eq!(t.rows().iter().map(|r| r.id).collect::<Vec<_>>(), [ParamId::IndiRateKx]);
        t.changed_only = false;
        t.move_selection(5);
        t.move_selection(-10);
        assert_eq!(t.selected, 0);
        t.move_selection(isize::MAX);
        assert_eq!(t.selected, COUNT - 1);
        t.cycle_group(false);
        assert_eq!(t.group, Group::ALL.last().copied());
        t.cycle_group(true);
        assert_eq!((t.group, t.selected), (None, 0));
    }

    #[test]
    fn choices_read_as_their_labels() {
        assert_eq!(value_words(ParamId::CtlOuter, 0.0), cyb_params::choices::OUTER_LABELS[0]);
        assert_eq!(value_words(ParamId::MpcWContour, 2500.0), "2500.0");
    }
}
