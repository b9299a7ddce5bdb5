//! The SITL's parameter storage: the table's two slots side by side in one file, as two flash
//! sectors would be on the board. A save rewrites one slot in place (seek, write, sync); the other
//! keeps the previous table, so a SITL killed mid-write boots on one or the other.
//!
//! Saves are automatic: once the table's version has stood still for [`SAVE_AFTER_US`], it is
//! written (a burst of PARAM_SETs from a tuning session costs one write).

use cyb_params::persist::{SLOT_BYTES, Slot, Storage};
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// How long the table must be unchanged before it is saved [µs of sim time].
pub const SAVE_AFTER_US: u64 = 500_000;

/// Two slots in one file (module docs).
pub struct ParamFile {
    path: PathBuf,
    file: File,
}

impl ParamFile {
    /// Opens `path`, creating it with two erased slots (0xFF, as flash) when missing or short.
    pub fn open(path: &Path) -> Result<Self, String> {
        let fail = |e: std::io::Error| format!("parameter file {}: {e}", path.display());
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(fail)?;
        let len = file.metadata().map_err(fail)?.len();
        if len < 2 * SLOT_BYTES as u64 {
            file.seek(SeekFrom::Start(len)).map_err(fail)?;
            file.write_all(&vec![0xFF; 2 * SLOT_BYTES - len as usize]).map_err(fail)?;
            file.sync_all().map_err(fail)?;
        }
        Ok(Self { path: path.to_path_buf(), file })
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Storage for ParamFile {
    type Error = std::io::Error;

    fn read_slot(&mut self, slot: Slot, buf: &mut [u8; SLOT_BYTES]) -> Result<(), Self::Error> {
        self.file.seek(SeekFrom::Start((slot.index() * SLOT_BYTES) as u64))?;
        self.file.read_exact(buf)
    }

    fn write_slot(&mut self, slot: Slot, image: &[u8; SLOT_BYTES]) -> Result<(), Self::Error> {
        self.file.seek(SeekFrom::Start((slot.index() * SLOT_BYTES) as u64))?;
        self.file.write_all(image)?;
        self.file.sync_data()
    }
}

/// Decides when a changed table is saved (module docs).
#[derive(Clone, Copy, Debug, Default)]
pub struct AutoSave {
    saved_version: u32,
    seen_version: u32,
    changed_at_us: u64,
}

impl AutoSave {
    /// Starts with `version` already saved (just loaded).
    pub fn new(version: u32) -> Self {
        Self { saved_version: version, seen_version: version, changed_at_us: 0 }
    }

    /// True when the table at `version` should be written now.
    pub fn due(&mut self, now_us: u64, version: u32) -> bool {
        if version != self.seen_version {
            self.seen_version = version;
            self.changed_at_us = now_us;
        }
        version != self.saved_version && now_us.saturating_sub(self.changed_at_us) >= SAVE_AFTER_US
    }

    /// Records that `version` was written.
    pub fn saved(&mut self, version: u32) {
        self.saved_version = version;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cyb_core::vehicle::VehicleParams;
    use cyb_params::{ParamId, ParamTable};

    #[test]
    fn a_table_saved_to_the_file_loads_back_in_a_new_process_s_table() {
        let dir = std::env::temp_dir().join(format!("cyb-param-file-{}", std::process::id()));
        let _ = std::fs::remove_file(&dir);
        let v = VehicleParams::reference();
        let mut t = ParamTable::new(&v);
        t.set(ParamId::MisTakeoffAlt, 1.7).unwrap();
        t.save(&mut ParamFile::open(&dir).unwrap()).unwrap();
        let mut fresh = ParamTable::new(&v);
        let report = fresh.load(&mut ParamFile::open(&dir).unwrap());
        assert_eq!(fresh.get(ParamId::MisTakeoffAlt), 1.7, "{report}");
        let _ = std::fs::remove_file(&dir);
    }

    #[test]
    fn autosave_waits_for_the_table_to_settle() {
        let mut a = AutoSave::new(0);
        assert!(!a.due(0, 0));
        assert!(!a.due(100_000, 1));
        assert!(!a.due(400_000, 2), "changed again: the wait restarts");
        assert!(a.due(900_000, 2));
        a.saved(2);
        assert!(!a.due(2_000_000, 2));
    }
}
