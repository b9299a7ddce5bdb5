//! The reference missions: all 25 upstream YAML files load, and each TOML twin in `data/` holds the same
//! mission and is what the converter writes today.

use cyb_missions::format::to_toml_string;
use cyb_missions::reference_set::{conversion_header, upstream_attribution};
use cyb_missions::{Environment, Mission, load};
use std::path::{Path, PathBuf};

fn crate_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn files(dir: &str, extension: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(crate_dir().join(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == extension))
        .collect();
    files.sort();
    files
}

#[test]
fn all_25_upstream_missions_load() {
    let yaml = files("reference", "yaml");
    assert_eq!(yaml.len(), 25);
    for path in &yaml {
        let mission = load(path).unwrap_or_else(|e| panic!("{e}"));
        let stem = path.file_stem().unwrap().to_str().unwrap();
        assert_eq!(mission.name, stem);
        let env = if stem.starts_with("indoor") { Environment::Indoor } else { Environment::Outdoor };
        assert_eq!(mission.env, env, "{stem}");
        assert!(
            stem.contains(&format!("_{}_", mission.shape)) || stem.contains(&format!("_{}", mission.shape))
        );
        assert!(stem.ends_with(&mission.speed), "{stem}");
        assert!(mission.waypoints.len() >= 6);
    }
    let circle = load(crate_dir().join("reference/indoor_circle_slow.yaml")).unwrap();
    assert!((circle.duration_s() - 11.4).abs() < 1e-9, "ref_duration_s of indoor circle slow");
    let drag = load(crate_dir().join("reference/outdoor_drag_slow.yaml")).unwrap();
    assert!(drag.waypoints.iter().all(|w| w.yaw_rad == Some(0.0)));
}

fn same_mission(toml: &Mission, yaml: &Mission) -> bool {
    toml.name == yaml.name
        && toml.env == yaml.env
        && toml.shape == yaml.shape
        && toml.speed == yaml.speed
        && toml.start_m == yaml.start_m
        && toml.waypoints == yaml.waypoints
}

#[test]
fn every_toml_in_data_equals_its_yaml_twin() {
    let toml = files("data", "toml");
    assert_eq!(toml.len(), 25);
    for path in &toml {
        let stem = path.file_stem().unwrap().to_str().unwrap();
        let from_toml = load(path).unwrap_or_else(|e| panic!("{e}"));
        let from_yaml = load(crate_dir().join(format!("reference/{stem}.yaml"))).unwrap();
        assert!(same_mission(&from_toml, &from_yaml), "{stem}: TOML and YAML differ");
        assert_eq!(from_toml.source, Some(upstream_attribution(&format!("{stem}.yaml"))), "{stem}");
    }
}

#[test]
fn data_files_are_what_the_converter_writes() {
    for path in files("reference", "yaml") {
        let file_name = path.file_name().unwrap().to_str().unwrap();
        let mut mission = load(&path).unwrap();
        mission.source = Some(upstream_attribution(file_name));
        let expected = to_toml_string(&mission, &conversion_header(file_name, true));
        let committed =
            std::fs::read_to_string(crate_dir().join(format!("data/{}.toml", mission.name))).unwrap();
        assert!(
            committed == expected,
            "data/{}.toml is stale: rerun cyb-missions-convert (see its header)",
            mission.name
        );
    }
}
