//! Bad mission files: one test per error kind, each asserting that the message names the file and the
//! field and says what is allowed.

use cyb_missions::{MAX_MISSION_WAYPOINTS, MissionError, load, parse_toml_str, parse_yaml_str};

const FILE: &str = "missions/x.yaml";
const TOML_FILE: &str = "missions/x.toml";

/// A valid upstream schedule with `body` replacing the waypoint/time part.
fn yaml(body: &str) -> String {
    format!(
        "env: indoor\nvariant: line\nspeed: slow\nstart: [0, 0, 1]\n{body}\nlookahead: false\nflatness_map: tilt_yaw\n"
    )
}

const FIVE_WAYPOINTS: &str =
    "waypoints:\n  - [1, 0, 1]\n  - [2, 0, 1]\n  - [3, 0, 1]\n  - [4, 0, 1]\n  - [5, 0, 1]";

fn yaml_err(text: &str) -> (MissionError, String) {
    let e = parse_yaml_str(text, FILE).expect_err("must be refused");
    let m = e.to_string();
    assert!(m.starts_with(FILE), "message must start with the file: {m}");
    (e, m)
}

fn toml(waypoints: &str) -> String {
    format!(
        "format_version = 1\nname = \"x\"\nenv = \"indoor\"\nshape = \"line\"\nspeed = \"slow\"\nstart_m = [0.0, 0.0, 1.0]\n{waypoints}"
    )
}

fn toml_err(text: &str) -> (MissionError, String) {
    let e = parse_toml_str(text, TOML_FILE).expect_err("must be refused");
    let m = e.to_string();
    assert!(m.starts_with(TOML_FILE), "message must start with the file: {m}");
    (e, m)
}

#[test]
fn valid_yaml_with_timestamps_or_durations_gives_the_same_times() {
    let a = parse_yaml_str(&yaml(&format!("{FIVE_WAYPOINTS}\ntimestamps: [1, 2, 3, 4.5, 5]")), FILE).unwrap();
    let b =
        parse_yaml_str(&yaml(&format!("{FIVE_WAYPOINTS}\ndurations: [1, 1, 1, 1.5, 0.5]")), FILE).unwrap();
    assert_eq!(a.waypoints, b.waypoints);
    assert_eq!(a.name, "x");
}

#[test]
fn missing_file() {
    let m = load("no/such/mission.yaml").unwrap_err().to_string();
    assert!(m.starts_with("no/such/mission.yaml: cannot read"), "{m}");
    let m = load("no/such/mission.json").unwrap_err().to_string();
    assert!(m.contains("mission.json") && m.contains(".yaml") && m.contains(".toml"), "{m}");
}

#[test]
fn malformed_yaml_and_toml_carry_the_parser_message() {
    let (e, m) = yaml_err("start: [0, 0\nwaypoints: [");
    assert!(matches!(e, MissionError::MalformedYaml { .. }) && m.contains("malformed YAML"), "{m}");
    let (_, m) = yaml_err(&yaml(&format!("{FIVE_WAYPOINTS}\ntimestamps: [1, 2, 3, 4, 5]\ntimestamp: [1]")));
    assert!(m.contains("timestamp"), "unknown field is named: {m}");
    let (_, m) =
        yaml_err(&yaml(&format!("{FIVE_WAYPOINTS}\ntimestamps: [1, 2, 3, 4, 5]")).replace("false", "maybe"));
    assert!(m.contains("lookahead") || m.contains("bool"), "type errors are reported: {m}");
    let (e, m) = toml_err("format_version = 1\nname = ");
    assert!(matches!(e, MissionError::MalformedToml { .. }) && m.contains("malformed TOML"), "{m}");
}

#[test]
fn count_mismatch_between_waypoints_and_timestamps() {
    let (e, m) = yaml_err(&yaml(&format!("{FIVE_WAYPOINTS}\ntimestamps: [1, 2, 3, 4]")));
    assert!(matches!(e, MissionError::CountMismatch { expected: 5, got: 4, .. }));
    assert!(m.contains("field 'timestamps'") && m.contains("expected 5"), "{m}");
    let (_, m) = yaml_err(&yaml(&format!("{FIVE_WAYPOINTS}\ntimestamps: [1, 2, 3, 4, 5]\nheadings: [0.0]")));
    assert!(m.contains("field 'headings'"), "{m}");
    let (_, m) = yaml_err(
        &yaml(&format!("{FIVE_WAYPOINTS}\ntimestamps: [1, 2, 3, 4, 5]")).replace("[3, 0, 1]", "[3, 0]"),
    );
    assert!(m.contains("field 'waypoints[2]'") && m.contains("[x, y, z]"), "{m}");
    let (_, m) = toml_err(&toml("[[waypoint]]\nt_s = 1.0\nposition_m = [1.0, 2.0]\n"));
    assert!(m.contains("field 'waypoint[0].position_m'"), "{m}");
}

#[test]
fn non_finite_numbers() {
    let (e, m) = yaml_err(
        &yaml(&format!("{FIVE_WAYPOINTS}\ntimestamps: [1, 2, 3, 4, 5]")).replace("[4, 0, 1]", "[4, .nan, 1]"),
    );
    assert!(matches!(e, MissionError::NonFinite { .. }));
    assert!(m.contains("field 'waypoints[3][1]'") && m.contains("finite"), "{m}");
    let (_, m) = yaml_err(&yaml(&format!("{FIVE_WAYPOINTS}\ntimestamps: [1, 2, .inf, 4, 5]")));
    assert!(m.contains("field 'timestamps[2]'"), "{m}");
    let (_, m) = toml_err(&toml("[[waypoint]]\nt_s = 1.0\nposition_m = [1.0, 2.0, 1.0]\nyaw_rad = nan\n"));
    assert!(m.contains("field 'waypoint[0].yaw_rad'"), "{m}");
}

#[test]
fn empty_waypoint_list() {
    let (e, m) = yaml_err(&yaml("waypoints: []\ntimestamps: []"));
    assert!(matches!(e, MissionError::NoWaypoints { .. }) && m.contains("field 'waypoints'"), "{m}");
    let (_, m) = toml_err(&toml(""));
    assert!(m.contains("field 'waypoint'") && m.contains("at least one"), "{m}");
}

#[test]
fn more_waypoints_than_the_core_can_hold() {
    let n = MAX_MISSION_WAYPOINTS + 1;
    let points: String = (0..n).map(|i| format!("  - [{i}, 0, 1]\n")).collect();
    let times: Vec<String> = (1..=n).map(|i| i.to_string()).collect();
    let (e, m) = yaml_err(&yaml(&format!("waypoints:\n{points}timestamps: [{}]", times.join(", "))));
    assert!(
        matches!(e, MissionError::TooManyWaypoints { count, max, .. } if count == n && max == MAX_MISSION_WAYPOINTS)
    );
    assert!(
        m.contains("field 'waypoints'") && m.contains(&format!("at most {MAX_MISSION_WAYPOINTS}")),
        "{m}"
    );
}

#[test]
fn times_must_strictly_increase_and_start_after_zero() {
    let (e, m) = yaml_err(&yaml(&format!("{FIVE_WAYPOINTS}\ntimestamps: [1, 2, 2.5, 3.2, 3.1]")));
    assert!(matches!(e, MissionError::TimeNotIncreasing { .. }));
    assert_eq!(
        m,
        "missions/x.yaml: field 'timestamps[4]': times must strictly increase (got 3.1 s after 3.2 s)"
    );
    let (e, m) = yaml_err(&yaml(&format!("{FIVE_WAYPOINTS}\ntimestamps: [0, 1, 2, 3, 4]")));
    assert!(matches!(e, MissionError::FirstTimeNotPositive { .. }));
    assert!(m.contains("field 'timestamps[0]'") && m.contains("> 0 s"), "{m}");
    let (e, m) = yaml_err(&yaml(&format!("{FIVE_WAYPOINTS}\ndurations: [1, 1, 0, 1, 1]")));
    assert!(matches!(e, MissionError::NonPositiveDuration { .. }));
    assert!(m.contains("field 'durations[2]'") && m.contains("> 0 s"), "{m}");
    let two = "[[waypoint]]\nt_s = 2.0\nposition_m = [1.0, 0.0, 1.0]\n[[waypoint]]\nt_s = 1.0\nposition_m = [2.0, 0.0, 1.0]\n";
    let (_, m) = toml_err(&toml(two));
    assert!(m.contains("field 'waypoint[1].t_s'") && m.contains("got 1 s after 2 s"), "{m}");
}

#[test]
fn timestamps_and_durations_are_alternatives() {
    let (e, m) = yaml_err(&yaml(FIVE_WAYPOINTS));
    assert!(matches!(e, MissionError::Missing { .. }));
    assert!(m.contains("field 'timestamps'") && m.contains("durations"), "{m}");
    let (e, m) = yaml_err(&yaml(&format!(
        "{FIVE_WAYPOINTS}\ntimestamps: [1, 2, 3, 4, 5]\ndurations: [1, 1, 1, 1, 1]"
    )));
    assert!(matches!(e, MissionError::Conflict { .. }) && m.contains("'timestamps' and 'durations'"), "{m}");
}

#[test]
fn values_outside_their_set() {
    let (e, m) = yaml_err(
        &yaml(&format!("{FIVE_WAYPOINTS}\ntimestamps: [1, 2, 3, 4, 5]")).replace("indoor", "inside"),
    );
    assert!(matches!(e, MissionError::InvalidValue { .. }));
    assert!(
        m.contains("field 'env'") && m.contains("'inside'") && m.contains("'indoor' or 'outdoor'"),
        "{m}"
    );
    let (_, m) = toml_err(&toml("").replace("format_version = 1", "format_version = 2"));
    assert!(m.contains("field 'format_version'") && m.contains("allowed: 1"), "{m}");
}
