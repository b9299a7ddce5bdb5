//! Parameter files end to end: render → parse round trips, every kind of problem reported with the
//! file, the line and the parameter, the combination check and the diff.

use cyb_core::vehicle::VehicleParams;
use cyb_params::file::{
    DiffEntry, ParamFile, ParamFileErrors, Problem, check_combination, diff, parse, render,
};
use cyb_params::{COUNT, ParamId as P, ParamId, ParamMeta, ParamTable, ParamType};

fn reference() -> ParamTable {
    ParamTable::new(&VehicleParams::reference())
}

/// Every value of `table`, in index order.
fn all_values(table: &ParamTable) -> Vec<(ParamId, f32)> {
    ParamId::ALL.iter().map(|&id| (id, table.get(id))).collect()
}

fn parse_ok(text: &str) -> ParamFile {
    parse(text, "vehicle.toml").unwrap_or_else(|e| panic!("{e}\n--- in ---\n{text}"))
}

fn parse_err(text: &str) -> ParamFileErrors {
    match parse(text, "tune.toml") {
        Ok(file) => panic!("accepted {file:?}\n--- from ---\n{text}"),
        Err(e) => e,
    }
}

/// Asserts that the file gives back exactly `values`, bit for bit, in index order.
fn assert_same_values(file: &ParamFile, values: &[(ParamId, f32)]) {
    assert_eq!(file.len(), values.len());
    for (entry, &(id, value)) in file.entries().iter().zip(values) {
        assert_eq!(entry.id, id);
        assert_eq!(
            entry.value.to_bits(),
            value.to_bits(),
            "{}: {} read back as {}",
            id.name(),
            value,
            entry.value
        );
    }
}

/// A small deterministic generator (xorshift64*), so a failure reproduces.
struct Xorshift(u64);

impl Xorshift {
    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `lo ..= hi`.
    fn in_range(&mut self, lo: u64, hi: u64) -> u64 {
        lo + self.next_u64() % (hi - lo + 1)
    }
}

/// A random valid value of `m`: for a float, by turns uniform in value, log-uniform, and uniform
/// over the bit patterns of the range (every magnitude, subnormals included when the range
/// starts at 0), so the shortest round-trip text is tried across the whole range. A range below
/// zero (`[min, 0]`, the fence's west and south faces) is drawn as its mirror and negated.
fn random_value(rng: &mut Xorshift, m: &ParamMeta) -> f32 {
    if m.max <= 0.0 && m.min < 0.0 {
        // `-0.0` would sort above every positive bit pattern.
        let min = if m.max == 0.0 { 0.0 } else { -m.max };
        let mirror = ParamMeta { min, max: -m.min, ..*m };
        return -random_value(rng, &mirror);
    }
    if m.ty.is_integer() {
        return rng.in_range(m.min as u64, m.max as u64) as f32;
    }
    let (lo, hi) = (f64::from(m.min), f64::from(m.max));
    let v = match rng.next_u64() % 3 {
        0 => (lo + rng.unit() * (hi - lo)) as f32,
        1 if lo > 0.0 => (lo.ln() + rng.unit() * (hi.ln() - lo.ln())).exp() as f32,
        _ => f32::from_bits(rng.in_range(u64::from(m.min.to_bits()), u64::from(m.max.to_bits())) as u32),
    };
    v.clamp(m.min, m.max)
}

#[test]
fn the_defaults_round_trip_exactly() {
    let values = all_values(&reference());
    let text = render(values.iter().copied(), "reference vehicle\ndefaults");
    assert!(text.starts_with("# reference vehicle\n# defaults\n\n"), "{text}");
    assert_same_values(&parse_ok(&text), &values);
}

#[test]
fn random_in_range_values_round_trip_exactly() {
    assert!(
        ParamMeta::all().iter().all(|m| m.min >= 0.0 || m.max <= 0.0),
        "the generator assumes ranges on one side of zero"
    );
    let mut rng = Xorshift(0x9E37_79B9_7F4A_7C15);
    for round in 0..300 {
        let mut values = all_values(&reference());
        for (id, value) in values.iter_mut() {
            if rng.next_u64().is_multiple_of(2) {
                *value = random_value(&mut rng, id.meta());
            }
        }
        let text = render(values.iter().copied(), &format!("round {round}"));
        assert_same_values(&parse_ok(&text), &values);
    }
}

#[test]
fn a_partial_file_keeps_file_order_and_lines() {
    let text =
        "# a tune\nMPC_ITER = 2\n\nINDI_RATE_K_X = 100\nCTL_OUTER = \"geometric\"\nINDI_SPIN_UP = false\n";
    let file = parse_ok(text);
    let got: Vec<_> = file.entries().iter().map(|e| (e.id, e.value, e.line)).collect();
    assert_eq!(
        got,
        [(P::MpcIter, 2.0, 2), (P::IndiRateKx, 100.0, 4), (P::CtlOuter, 0.0, 5), (P::IndiSpinUp, 0.0, 6)]
    );
    assert_eq!(file.name(), "vehicle.toml");
    assert_eq!(file.get(P::LoopInnerHz), None);
    // Rendered again it comes back in table order with the same values.
    let again = parse_ok(&render(file.values(), ""));
    let order: Vec<_> = again.entries().iter().map(|e| e.id).collect();
    assert_eq!(order, [P::CtlOuter, P::IndiRateKx, P::IndiSpinUp, P::MpcIter]);
    assert!(again.entries().iter().all(|e| file.get(e.id) == Some(e.value)));
}

/// Parses `text`, expects exactly one problem, and checks that its message names the file, the
/// line and `names` (the parameter, the key); returns the problem.
fn one_problem(text: &str, line: usize, names: &[&str]) -> Problem {
    let errors = parse_err(text);
    assert_eq!(errors.errors().len(), 1, "{errors}");
    let message = errors.to_string();
    assert!(message.starts_with(&format!("tune.toml:{line}: ")), "{message}");
    assert!(!message.contains('\n'), "one line per problem: {message}");
    for name in names {
        assert!(message.contains(name), "{message} does not name {name}");
    }
    let error = &errors.errors()[0];
    assert_eq!((error.file.as_str(), error.line), ("tune.toml", line));
    error.problem.clone()
}

#[test]
fn malformed_toml_is_reported_with_line_and_column() {
    let p = one_problem("INDI_RATE_K_X = 100\nINDI_RATE_K_Y = 1.2.3\n", 2, &["invalid TOML at column 20"]);
    assert!(matches!(p, Problem::Toml { column: 20, .. }), "{p:?}");
    let p = one_problem("INDI_RATE_K_X = 100\n\nINDI_RATE_K_X = 110\n", 3, &["duplicate key"]);
    assert!(matches!(p, Problem::Toml { column: 1, .. }), "{p:?}");
    one_problem("CTL_OUTER = \"geometric\nINDI_RATE_K_X = 100\n", 1, &["invalid TOML", "string"]);
    // An unclosed value swallows what follows: one complaint, not one per symptom.
    one_problem("INDI_RATE_K_X = {\nMPC_ITER = 1\n", 2, &["invalid TOML", "inline table"]);
    one_problem("INDI_RATE_K_X = [1,\nMPC_ITER = 1\n", 2, &["invalid TOML"]);
}

#[test]
fn an_unknown_name_is_reported_with_the_closest_known_one() {
    let p = one_problem("\nINDI_RATE_KX = 100\n", 2, &["INDI_RATE_KX", "did you mean INDI_RATE_K_X?"]);
    assert_eq!(p, Problem::UnknownName { name: "INDI_RATE_KX".into(), suggestion: Some(P::IndiRateKx) });
    let p = one_problem("SERVO_TRIM_PITCH = 4\n", 1, &["no parameter is named 'SERVO_TRIM_PITCH'"]);
    assert_eq!(p, Problem::UnknownName { name: "SERVO_TRIM_PITCH".into(), suggestion: None });
    assert!(!format!("{p}").contains("did you mean"));
}

#[test]
fn a_table_is_refused_naming_it_and_what_it_holds() {
    let text = "INDI_RATE_K_X = 100\n\n[indi]\nINDI_RATE_K_Y = 100\nINDI_RATE_K_Z = 90\n";
    let p = one_problem(text, 3, &["table 'indi'", "INDI_RATE_K_Y, INDI_RATE_K_Z", "top-level"]);
    assert!(matches!(p, Problem::Table { .. }));
    one_problem("indi.INDI_RATE_K_X = 100\n", 1, &["table 'indi'", "INDI_RATE_K_X"]);
    let many = "[gains]\nA = 1\nB = 2\nC = 3\nD = 4\nE = 5\nF = 6\n";
    one_problem(many, 1, &["table 'gains' (holding A, B, C, D and 2 more)"]);
    one_problem("[INDI_RATE_K_X]\nvalue = 100\n", 1, &["INDI_RATE_K_X: a table", "expected a number"]);
}

#[test]
fn a_value_of_the_wrong_type_is_refused_naming_the_parameter() {
    for (text, found) in [
        ("INDI_RATE_K_X = \"fast\"", "a string"),
        ("INDI_RATE_K_X = [100, 110]", "an array"),
        ("INDI_RATE_K_X = { value = 100 }", "a table"),
        ("INDI_RATE_K_X = true", "a boolean"),
        ("LOOP_INNER_HZ = 2024-01-01", "a date-time"),
    ] {
        let p = one_problem(&format!("\n\n{text}\n"), 3, &[text.split(' ').next().unwrap(), found]);
        assert!(matches!(p, Problem::WrongType { .. }), "{p:?}");
    }
    let p =
        one_problem("CTL_OUTER = \"fastest\"\n", 1, &["CTL_OUTER = \"fastest\": no such choice", "1 mpctc"]);
    assert!(matches!(p, Problem::UnknownLabel { id: P::CtlOuter, .. }));
}

#[test]
fn a_fraction_for_an_integer_parameter_is_refused() {
    for text in ["MPC_HORIZON = 2.5", "CTL_INNER = 0.5", "INDI_SPIN_UP = 0.5"] {
        let name = text.split(' ').next().unwrap();
        let p = one_problem(&format!("{text}\n"), 1, &[name, "must be a whole number"]);
        assert!(matches!(p, Problem::NotWhole { .. }), "{p:?}");
    }
    assert_eq!(parse_ok("MPC_HORIZON = 12.0\n").get(P::MpcHorizon), Some(12.0), "a whole float is fine");
}

#[test]
fn a_non_finite_value_is_refused() {
    for value in ["nan", "+inf", "-inf"] {
        let message =
            one_problem(&format!("# x\nINDI_RATE_K_X = {value}\n"), 2, &["INDI_RATE_K_X"]).to_string();
        assert_eq!(message, format!("INDI_RATE_K_X = {value}: not a finite number; allowed 1 … 200 1/s"));
    }
}

#[test]
fn a_value_out_of_range_is_refused_in_the_vehicles_words() {
    let p = one_problem("INDI_RATE_K_X = 900\n", 1, &["INDI_RATE_K_X"]);
    let vehicle = reference().set_by_name("INDI_RATE_K_X", 900.0).unwrap_err().to_string();
    assert_eq!(p.to_string(), vehicle);
    assert_eq!(p.to_string(), "INDI_RATE_K_X = 900: allowed 1 … 200 1/s");
    let p = one_problem("\nLOOP_INNER_HZ = 100\n", 2, &["LOOP_INNER_HZ = 100: allowed 250 … 4000 Hz"]);
    assert_eq!(p, Problem::OutOfRange { id: P::LoopInnerHz, written: "100".into() });
    one_problem("CTL_OUTER = 4\n", 1, &["CTL_OUTER = 4: allowed 0 … 3 (0 geometric"]);
    one_problem("INDI_SPIN_UP = 2\n", 1, &["INDI_SPIN_UP = 2: allowed 0 (off) or 1 (on)"]);
}

#[test]
fn every_problem_of_a_file_is_reported_in_line_order() {
    let text = "\
# two mistakes and a good line
INDI_RATE_K_Z = 90.0
INDI_RATE_KY = 100.0
LOOP_INNER_HZ = 100
MPC_ITER = 3
";
    let errors = parse_err(text);
    let lines: Vec<_> = errors.errors().iter().map(|e| (e.line, e.problem.id())).collect();
    assert_eq!(lines, [(3, None), (4, Some(P::LoopInnerHz))]);
    assert_eq!(
        errors.to_string(),
        "tune.toml:3: no parameter is named 'INDI_RATE_KY'; did you mean INDI_RATE_K_Y?\n\
         tune.toml:4: LOOP_INNER_HZ = 100: allowed 250 … 4000 Hz"
    );
    let kept: Vec<_> = errors.accepted().entries().iter().map(|e| (e.id, e.line)).collect();
    assert_eq!(kept, [(P::IndiRateKz, 2), (P::MpcIter, 5)], "the valid part, for a caller that wants it");
}

#[test]
fn malformed_toml_and_value_problems_are_reported_together() {
    let text = "INDI_RATE_K_X = 900\nINDI_RATE_K_Y = = 3\nMPC_ITER = 2\nCTL_OUTER = \"x\"\n";
    let errors = parse_err(text);
    let lines: Vec<_> = errors.errors().iter().map(|e| e.line).collect();
    assert_eq!(lines, [1, 2, 4], "{errors}");
    assert!(matches!(errors.errors()[1].problem, Problem::Toml { .. }));
    assert!(errors.accepted().is_empty(), "nothing is offered from a malformed file");
}

#[test]
fn the_combination_check_finds_an_order_the_vehicle_accepts() {
    let mut base = reference();
    base.set(P::LoopInnerHz, 1000.0).unwrap();
    base.set(P::IndiSyncHz, 200.0).unwrap();
    let before = base.clone();
    // LOOP_INNER_HZ = 250 alone breaks INDI_SYNC_HZ < 0.45 × LOOP_INNER_HZ; it fits once the
    // cut-off, later in the file, is down.
    let file = parse_ok("LOOP_INNER_HZ = 250\nINDI_SYNC_HZ = 100.0\nINDI_RATE_K_X = 120.0\n");
    assert!(base.clone().set(P::LoopInnerHz, 250.0).is_err());
    let applied = check_combination(&file, &base).unwrap();
    assert_eq!(base, before, "the vehicle's table is not touched");
    assert_eq!((applied.table.get(P::LoopInnerHz), applied.table.get(P::IndiSyncHz)), (250.0, 100.0));
    let order: Vec<_> = applied.write_order.iter().map(|e| e.id).collect();
    assert_eq!(order, [P::IndiSyncHz, P::LoopInnerHz], "unchanged values need no write");
    // Writing in that order, one set at a time, the vehicle accepts every one.
    let mut vehicle = base.clone();
    for entry in &applied.write_order {
        vehicle.set(entry.id, entry.value).unwrap();
    }
    assert_eq!(vehicle.values(), applied.table.values());
}

#[test]
fn a_combination_the_table_refuses_is_reported_at_its_lines() {
    let file =
        parse_ok("INDI_RATE_K_X = 100.0\nINDI_SYNC_HZ = 200.0\nLOOP_INNER_HZ = 250\nCTL_OUTER = \"nn\"\n");
    let errors = check_combination(&file, &reference()).unwrap_err();
    let message = errors.to_string();
    let lines: Vec<_> = errors.errors().iter().map(|e| (e.line, e.problem.id())).collect();
    // Whichever of the two INDI values was set first, the other is refused; `nn` is refused where
    // it is not compiled in (this crate's own build; a workspace build unifies it in).
    let nn = cyb_core::variants::OuterKind::Nn.is_compiled();
    assert_eq!(lines.len(), if nn { 1 } else { 2 }, "{message}");
    assert!(lines[0] == (2, Some(P::IndiSyncHz)) || lines[0] == (3, Some(P::LoopInnerHz)), "{message}");
    assert!(message.contains("the INDI configuration would be invalid"), "{message}");
    if !nn {
        assert_eq!(lines[1], (4, Some(P::CtlOuter)), "{message}");
        assert!(
            message.ends_with("vehicle.toml:4: CTL_OUTER = 3: 'nn' is not compiled into this firmware"),
            "{message}"
        );
    }
    assert!(errors.errors().iter().all(|e| matches!(e.problem, Problem::Refused(_))));
    assert!(errors.accepted().get(P::IndiRateKx) == Some(100.0));
}

#[test]
fn the_diff_lists_what_differs_in_table_order() {
    let vehicle = reference();
    let file = parse_ok("MPC_ITER = 1\nINDI_RATE_K_X = 100\nCTL_OUTER = 0\nALLOC_EPS = 1e-6\n");
    let reported = |id| if id == P::AllocEps { None } else { Some(vehicle.get(id)) };
    let changes = diff(&file, reported);
    assert_eq!(
        changes,
        [
            DiffEntry { id: P::IndiRateKx, file_value: 100.0, vehicle_value: Some(120.0) },
            DiffEntry { id: P::AllocEps, file_value: 1e-6, vehicle_value: None },
        ]
    );
    assert_eq!(changes[1].to_string(), "ALLOC_EPS: not on the vehicle → 1e-6");
    let same = parse_ok(&render(all_values(&vehicle), ""));
    assert!(diff(&same, |id| Some(vehicle.get(id))).is_empty());
    let next_up = |v: f32| f32::from_bits(v.to_bits() + 1);
    let one_ulp =
        diff(&same, |id| Some(if id == P::IndiRateKx { next_up(vehicle.get(id)) } else { vehicle.get(id) }));
    assert_eq!(one_ulp.len(), 1, "the comparison is exact");
}

#[test]
fn render_writes_integers_as_integers_and_floats_as_floats() {
    let text = render(all_values(&reference()), "");
    for m in ParamMeta::all() {
        let line = text.lines().find(|l| l.starts_with(&format!("{} = ", m.name))).unwrap();
        let value = line.split(" = ").nth(1).unwrap();
        let is_float = value.contains(['.', 'e']);
        assert_eq!(is_float, m.ty == ParamType::Float, "{line}");
    }
    assert_eq!(text.matches("\n# --- ").count() + usize::from(text.starts_with("# --- ")), 13);
    assert_eq!(COUNT, parse_ok(&text).len());
}
