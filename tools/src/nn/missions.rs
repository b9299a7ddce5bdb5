//! Randomised training missions: the indoor reference missions' shapes, each turned about its
//! centre by a random angle, flown faster or slower by a random factor, and with every waypoint
//! moved a little, so no training flight repeats a reference mission.

use cyb_missions::Mission;
use rand::Rng;
use std::path::{Path, PathBuf};

/// The missions the policy must fly (the bar): indoor slow and mid, every shape.
pub fn reference_missions(root: &Path) -> Vec<PathBuf> {
    let mut v = Vec::new();
    for speed in ["slow", "mid"] {
        for shape in ["circle", "figure8", "slalom", "splits"] {
            v.push(root.join(format!("missions/data/indoor_{shape}_{speed}.toml")));
        }
    }
    v
}

/// How far a randomised mission departs from its base.
#[derive(Clone, Copy, Debug)]
pub struct Randomisation {
    /// Time scale range: each arrival time is multiplied by a factor drawn from it (below 1 is
    /// faster).
    pub time_scale: (f64, f64),
    /// Largest horizontal waypoint displacement [m].
    pub jitter_xy_m: f64,
    /// Largest vertical waypoint displacement [m].
    pub jitter_z_m: f64,
    /// Lowest waypoint height after the jitter [m].
    pub min_height_m: f64,
}

impl Default for Randomisation {
    fn default() -> Self {
        Self { time_scale: (0.8, 1.2), jitter_xy_m: 0.15, jitter_z_m: 0.1, min_height_m: 0.5 }
    }
}

/// `base` turned about its waypoints' centre by a uniform angle, its times scaled, its waypoints
/// jittered; half the missions also turn the heading with the path (so the policy sees both a
/// heading that follows the scene and one that does not).
pub fn randomised(base: &Mission, r: &Randomisation, rng: &mut impl Rng, name: String) -> Mission {
    let n = base.waypoints.len().max(1) as f64;
    let cx = base.waypoints.iter().map(|w| w.position_m[0]).sum::<f64>() / n;
    let cy = base.waypoints.iter().map(|w| w.position_m[1]).sum::<f64>() / n;
    let angle = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    let scale = rng.random_range(r.time_scale.0..=r.time_scale.1);
    let turn_heading = rng.random_bool(0.5);
    let (s, c) = angle.sin_cos();
    let turn = |p: [f64; 3]| {
        let (x, y) = (p[0] - cx, p[1] - cy);
        [cx + c * x - s * y, cy + s * x + c * y, p[2]]
    };
    let mut m = base.clone();
    m.name = name;
    m.source = None;
    m.start_m = turn(base.start_m);
    for (i, w) in m.waypoints.iter_mut().enumerate() {
        let mut p = turn(w.position_m);
        p[0] += rng.random_range(-r.jitter_xy_m..=r.jitter_xy_m);
        p[1] += rng.random_range(-r.jitter_xy_m..=r.jitter_xy_m);
        p[2] = (p[2] + rng.random_range(-r.jitter_z_m..=r.jitter_z_m)).max(r.min_height_m);
        w.position_m = p;
        w.time_s *= scale;
        if turn_heading && (i == 0 || w.yaw_rad.is_some()) {
            w.yaw_rad = Some(w.yaw_rad.unwrap_or(0.0) + angle);
        }
    }
    m
}
