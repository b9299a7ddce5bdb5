//! Persistence end to end over RAM slots: round trips, a save cut at every byte, corrupt slots, and
//! records from a firmware whose table differs.

use super::slot_image::{StoredEntry, encode_entries};
use super::*;
use crate::consistency::Conflict;
use crate::table::COUNT;
use crate::{ParamId as P, ParamTable, SetRefused};
use cyb_core::vehicle::VehicleParams;
extern crate std;
use std::string::ToString;

fn table() -> ParamTable {
    ParamTable::new(&VehicleParams::reference())
}

/// RAM slots whose next write stops after `cut` bytes; the rest keeps its old bytes or, as flash
/// erased before programming does, reads `0xFF`.
struct TornStorage {
    ram: RamStorage,
    cut: usize,
    erase_first: bool,
}

impl Storage for TornStorage {
    type Error = core::convert::Infallible;

    fn read_slot(&mut self, slot: Slot, buf: &mut [u8; SLOT_BYTES]) -> Result<(), Self::Error> {
        self.ram.read_slot(slot, buf)
    }

    fn write_slot(&mut self, slot: Slot, image: &[u8; SLOT_BYTES]) -> Result<(), Self::Error> {
        let bytes = &mut self.ram.slots[slot.index()];
        if self.erase_first {
            bytes.fill(0xFF);
        }
        bytes[..self.cut].copy_from_slice(&image[..self.cut]);
        Ok(())
    }
}

/// A slot image holding exactly `entries`, generation `generation`.
fn image_of(generation: u32, entries: &[(&str, f32)]) -> [u8; SLOT_BYTES] {
    let mut image = [0; SLOT_BYTES];
    let entries = entries.iter().map(|&(name, value)| StoredEntry { name, value });
    encode_entries(generation, entries, &mut image).unwrap();
    image
}

#[test]
fn a_saved_table_loads_back_and_saves_alternate() {
    let mut t = table();
    t.set(P::IndiRateKx, 100.0).unwrap();
    t.set(P::CtlInner, 0.0).unwrap();
    t.set(P::EkfNisMag, 12.5).unwrap();
    let mut ram = RamStorage::new();
    let first = t.save(&mut ram).unwrap();
    assert_eq!((first.slot, first.generation), (Slot::A, 1));
    assert!(first.bytes < SLOT_BYTES);

    let mut loaded = table();
    let report = loaded.load(&mut ram);
    assert!(report.is_clean(), "{report}");
    assert_eq!(report.source, LoadSource::Slot { slot: Slot::A, generation: 1 });
    assert_eq!(report.slots, [SlotState::Valid { generation: 1 }, SlotState::Empty]);
    assert_eq!(report.applied as usize, COUNT);
    assert_eq!(loaded.values(), t.values());
    assert_eq!(loaded.version(), 1, "one step for the whole load");

    let second = t.save(&mut ram).unwrap();
    let third = t.save(&mut ram).unwrap();
    assert_eq!((second.slot, second.generation), (Slot::B, 2));
    assert_eq!((third.slot, third.generation), (Slot::A, 3));
    let report = loaded.load(&mut ram);
    assert_eq!(report.source, LoadSource::Slot { slot: Slot::A, generation: 3 });
}

/// Cuts the save of `new` over `storage` at every byte offset and checks that a load returns
/// exactly `old` (whatever was newest before) or `new`, and `new` once the whole image is written.
fn cut_at_every_byte(storage: &RamStorage, old: &ParamTable, new: &ParamTable, erase_first: bool) {
    let bytes = new.save(&mut storage.clone()).unwrap().bytes;
    let (mut saw_old, mut saw_new) = (false, false);
    for cut in 0..=SLOT_BYTES {
        let mut torn = TornStorage { ram: storage.clone(), cut, erase_first };
        // A cut save fails its read-back; the medium is what matters.
        let _ = new.save(&mut torn);
        let mut loaded = table();
        let report = loaded.load(&mut torn.ram);
        let is_old = loaded.values() == old.values();
        let is_new = loaded.values() == new.values();
        assert!(is_old || is_new, "cut at {cut}: garbage loaded ({report})");
        if cut >= bytes {
            assert!(is_new, "cut at {cut} after the image: the new table must load");
        }
        saw_old |= is_old && !is_new;
        saw_new |= is_new;
    }
    assert!(saw_old && saw_new);
}

#[test]
fn a_save_cut_at_every_byte_leaves_the_old_or_the_new_table() {
    let mut older = table();
    older.set(P::PidRatePx, 20.0).unwrap();
    let mut old = older.clone();
    old.set(P::PidRatePx, 25.0).unwrap();
    let mut ram = RamStorage::new();
    older.save(&mut ram).unwrap(); // A, generation 1
    old.save(&mut ram).unwrap(); // B, generation 2: the one a cut save of `new` must fall back to
    let mut new = old.clone();
    new.set(P::PidRatePx, 35.0).unwrap();
    new.set(P::MisTakeoffAlt, 2.0).unwrap();
    for erase_first in [false, true] {
        cut_at_every_byte(&ram, &old, &new, erase_first);
    }
}

#[test]
fn a_first_save_cut_at_every_byte_leaves_the_defaults_or_the_new_table() {
    let mut new = table();
    new.set(P::GeoGainSet, 3.0).unwrap();
    cut_at_every_byte(&RamStorage::new(), &table(), &new, true);
}

#[test]
fn both_slots_corrupt_give_the_defaults_and_say_so() {
    let mut t = table();
    t.set(P::IndiSyncHz, 60.0).unwrap();
    let mut ram = RamStorage::new();
    t.save(&mut ram).unwrap();
    t.save(&mut ram).unwrap();
    ram.slots[0][30] ^= 0x10;
    ram.slots[1][SLOT_BYTES / 8] ^= 0x01;
    let report = t.load(&mut ram);
    assert_eq!(report.source, LoadSource::Defaults);
    assert_eq!(report.slots, [SlotState::Corrupt(SlotFault::Crc); 2]);
    assert_eq!(t.get(P::IndiSyncHz), t.default_value(P::IndiSyncHz));
    assert_eq!((t.values(), t.version()), (table().values(), 2));
    assert_eq!(report.to_string(), "no valid table (slot A: CRC mismatch, slot B: CRC mismatch): defaults");

    let mut fresh = table();
    let report = fresh.load(&mut RamStorage::new());
    assert_eq!((report.source, report.slots), (LoadSource::Defaults, [SlotState::Empty; 2]));
    assert_eq!(fresh.version(), 0, "nothing changed");
}

#[test]
fn one_corrupt_slot_falls_back_to_the_other() {
    let mut t = table();
    let mut ram = RamStorage::new();
    t.set(P::FsLinkTimeout, 3.0).unwrap();
    t.save(&mut ram).unwrap(); // A, 1
    t.set(P::FsLinkTimeout, 4.0).unwrap();
    t.save(&mut ram).unwrap(); // B, 2
    ram.slots[1][20] ^= 0xFF;
    let mut loaded = table();
    let report = loaded.load(&mut ram);
    assert_eq!(report.source, LoadSource::Slot { slot: Slot::A, generation: 1 });
    assert_eq!(loaded.get(P::FsLinkTimeout), 3.0);
    // The next save overwrites the corrupt slot, not the one holding the newest valid table.
    let s = loaded.save(&mut ram).unwrap();
    assert_eq!((s.slot, s.generation), (Slot::B, 2));
}

#[test]
fn generations_wrap() {
    let mut ram = RamStorage::new();
    ram.slots[0] = image_of(u32::MAX, &[("MPC_ITER", 2.0)]);
    ram.slots[1] = image_of(u32::MAX - 1, &[("MPC_ITER", 3.0)]);
    let mut t = table();
    t.load(&mut ram);
    assert_eq!(t.get(P::MpcIter), 2.0);
    t.set(P::MpcIter, 4.0).unwrap();
    let s = t.save(&mut ram).unwrap();
    assert_eq!((s.slot, s.generation), (Slot::B, 0));
    let mut loaded = table();
    assert_eq!(loaded.load(&mut ram).source, LoadSource::Slot { slot: Slot::B, generation: 0 });
    assert_eq!(loaded.get(P::MpcIter), 4.0);
}

#[test]
fn unknown_names_are_skipped_and_bad_values_rejected_with_a_report() {
    let mut ram = RamStorage::new();
    ram.slots[0] = image_of(
        4,
        &[
            ("INDI_RATE_K_X", 100.0),
            ("OLD_GAIN_GONE", 3.0),
            ("MPC_HORIZON", 99.0),
            ("MPC_ITER", 1.5),
            ("A_NAME_LONGER_THAN_SIXTEEN", 1.0),
            ("EKF_Q_INFLATE", f32::NAN),
        ],
    );
    let mut t = table();
    let report = t.load(&mut ram);
    assert_eq!(report.source, LoadSource::Slot { slot: Slot::A, generation: 4 });
    assert_eq!(report.applied, 1);
    assert_eq!(report.missing as usize, COUNT - 4);
    assert_eq!(report.unknown_count, 2);
    assert_eq!(report.unknown[0].as_str(), "OLD_GAIN_GONE");
    assert_eq!(report.unknown[1].as_str(), "A_NAME_LONGER_TH");
    assert_eq!(report.rejected_count, 3);
    assert_eq!(report.rejected[0], SetRefused::OutOfRange { id: P::MpcHorizon, value: 99.0 });
    assert_eq!(report.rejected[1], SetRefused::NotInteger { id: P::MpcIter, value: 1.5 });
    assert!(matches!(report.rejected[2], SetRefused::NotFinite { id: P::EkfQInflate, .. }));
    assert_eq!(t.get(P::IndiRateKx), 100.0);
    assert_eq!(t.get(P::MpcHorizon), t.default_value(P::MpcHorizon));
    assert_eq!(t.get(P::MpcIter), t.default_value(P::MpcIter));
    assert!(!report.is_clean());
    let text = report.to_string();
    assert!(text.contains("2 unknown skipped: OLD_GAIN_GONE A_NAME_LONGER_TH"), "{text}");
    assert!(text.contains("MPC_HORIZON = 99: allowed 1 … 20 stages"), "{text}");
}

#[test]
fn stored_values_that_conflict_are_rejected_and_the_rest_applied() {
    let mut ram = RamStorage::new();
    ram.slots[1] = image_of(9, &[("INDI_SYNC_HZ", 200.0), ("LOOP_INNER_HZ", 250.0)]);
    let mut t = table();
    let report = t.load(&mut ram);
    assert_eq!(report.applied, 1);
    assert_eq!(report.rejected_count, 1);
    let SetRefused::Conflict { id, value, conflict } = &report.rejected[0] else { panic!("{report}") };
    assert_eq!((*id, *value), (P::IndiSyncHz, 200.0));
    assert!(matches!(conflict, Conflict::Indi(e) if e.field == "sync_cutoff_hz"));
    assert_eq!(t.get(P::LoopInnerHz), 250.0);
    assert_eq!(t.get(P::IndiSyncHz), t.default_value(P::IndiSyncHz));
    assert!(t.snapshot().indi_config().is_ok());
}
