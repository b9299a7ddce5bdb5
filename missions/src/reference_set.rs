//! The reference missions: the 25 upstream schedules in `reference/` and their TOML twins in `data/`.
//!
//! The YAML files are byte-for-byte copies from the cybflight repository (see `reference/NOTICE.md`);
//! `cyb-missions-convert --upstream` writes the TOML twins with this attribution in their `[source]`.

use crate::mission::Attribution;

/// Where the upstream missions come from.
pub const UPSTREAM_REPOSITORY: &str = "github.com/cybird-robotics/cybflight";
/// The upstream commit the 25 mission files were copied at.
pub const UPSTREAM_MISSIONS_COMMIT: &str = "2b0abbf3c008d441182a83fcc257fb683f9d8f9d";
/// Licence of the upstream files (SPDX).
pub const UPSTREAM_LICENSE: &str = "Apache-2.0";
/// Copyright line of the upstream `NOTICE`.
pub const UPSTREAM_COPYRIGHT: &str = "Copyright 2026 The Cybird project contributors";

/// The attribution of upstream `missions/<file_name>`.
pub fn upstream_attribution(file_name: &str) -> Attribution {
    Attribution {
        repository: Some(UPSTREAM_REPOSITORY.to_string()),
        path: Some(format!("missions/{file_name}")),
        commit: Some(UPSTREAM_MISSIONS_COMMIT.to_string()),
        license: UPSTREAM_LICENSE.to_string(),
        copyright: UPSTREAM_COPYRIGHT.to_string(),
    }
}

/// The header comment of a converted file. With `upstream`, it names the reference copy and its notice.
pub fn conversion_header(file_name: &str, upstream: bool) -> String {
    let origin = if upstream {
        format!(
            "Converted by cyb-missions-convert from the upstream schedule missions/{file_name}\n\
             of {UPSTREAM_REPOSITORY} (commit {UPSTREAM_MISSIONS_COMMIT}),\n\
             {UPSTREAM_LICENSE}, {UPSTREAM_COPYRIGHT}.\n\
             Its byte-for-byte copy is reference/{file_name}; see reference/NOTICE.md.\n\
             Regenerate: cargo run -p cyb-missions --bin cyb-missions-convert -- --upstream \\\n\
             \x20   --out-dir missions/data missions/reference/*.yaml"
        )
    } else {
        format!("Converted by cyb-missions-convert from {file_name}.")
    };
    format!(
        "Cybflight mission (format: see missions/README.md).\n{origin}\n\n\
         Frame: world ENU (x east, y north, z up), metres. The vehicle is at rest at start_m at t = 0,\n\
         passes each waypoint at its absolute arrival time t_s [s] and ends at rest at the last one."
    )
}
