//! Where the SITL keeps its signing key across reboots: one small file beside the parameter file
//! (`<param-file>.signing`, or `--signing-store PATH`).
//!
//! Layout (56 bytes): `b"CYBSIGN1"` ‖ key (32) ‖ signing timestamp, u64 little-endian (8) ‖
//! flags, u32 (4, bit 0 = a key is set) ‖ CRC-32/ISO-HDLC of everything before it (4). A change is
//! written to `PATH.tmp`, synced and renamed over `PATH`, so a kill mid-write leaves the old record
//! whole. A file that exists but does not check is an error at boot, naming the file: a vehicle
//! that silently came up without its key would take unsigned commands.

use cyb_protocol::signing::SecretKey;
use std::io::Write;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"CYBSIGN1";
const RECORD_BYTES: usize = 8 + 32 + 8 + 4 + 4;
const CRC: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC);

/// What the store holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stored {
    /// The key, `None` when signing was switched off.
    pub key: Option<SecretKey>,
    /// The signing clock when it was written [10 µs since 2015-01-01].
    pub timestamp_10us: u64,
}

/// The store's file.
#[derive(Debug)]
pub struct SigningStore {
    path: PathBuf,
}

impl SigningStore {
    /// The store at `path` (nothing is read yet).
    pub fn new(path: &Path) -> Self {
        Self { path: path.to_path_buf() }
    }

    /// Where it is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The stored record; `Ok(None)` when there is no file yet.
    pub fn load(&self) -> Result<Option<Stored>, String> {
        let bytes = match std::fs::read(&self.path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(format!("signing store {}: {e}", self.path.display())),
        };
        decode(&bytes).map(Some).map_err(|why| format!("signing store {}: {why}", self.path.display()))
    }

    /// Writes `stored`, atomically (module docs).
    pub fn save(&self, stored: &Stored) -> Result<(), String> {
        let fail = |e: std::io::Error| format!("signing store {}: {e}", self.path.display());
        let mut tmp = self.path.clone().into_os_string();
        tmp.push(".tmp");
        let tmp = PathBuf::from(tmp);
        let mut f = std::fs::File::create(&tmp).map_err(fail)?;
        f.write_all(&encode(stored)).map_err(fail)?;
        f.sync_all().map_err(fail)?;
        std::fs::rename(&tmp, &self.path).map_err(fail)
    }
}

fn encode(s: &Stored) -> [u8; RECORD_BYTES] {
    let mut b = [0u8; RECORD_BYTES];
    b[..8].copy_from_slice(MAGIC);
    if let Some(k) = &s.key {
        b[8..40].copy_from_slice(k.bytes());
    }
    b[40..48].copy_from_slice(&s.timestamp_10us.to_le_bytes());
    b[48..52].copy_from_slice(&u32::from(s.key.is_some()).to_le_bytes());
    let crc = CRC.checksum(&b[..52]);
    b[52..].copy_from_slice(&crc.to_le_bytes());
    b
}

fn decode(b: &[u8]) -> Result<Stored, String> {
    if b.len() != RECORD_BYTES {
        return Err(format!("{} bytes, a record is {RECORD_BYTES}", b.len()));
    }
    if &b[..8] != MAGIC {
        return Err("not a signing store (no CYBSIGN1 header)".into());
    }
    let crc = u32::from_le_bytes([b[52], b[53], b[54], b[55]]);
    if CRC.checksum(&b[..52]) != crc {
        return Err("CRC mismatch: the record is damaged".into());
    }
    let mut key = [0u8; 32];
    key.copy_from_slice(&b[8..40]);
    let mut t = [0u8; 8];
    t.copy_from_slice(&b[40..48]);
    let flags = u32::from_le_bytes([b[48], b[49], b[50], b[51]]);
    let key = (flags & 1 == 1).then_some(SecretKey::new(key));
    Ok(Stored { key, timestamp_10us: u64::from_le_bytes(t) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_round_trips_and_any_damage_is_an_error_naming_the_file() {
        let dir = std::env::temp_dir().join(format!("cyb-signing-store-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let store = SigningStore::new(&dir.join("v.params.signing"));
        assert_eq!(store.load(), Ok(None));
        let s = Stored { key: Some(SecretKey::new([3; 32])), timestamp_10us: 123_456_789 };
        store.save(&s).unwrap();
        assert_eq!(store.load(), Ok(Some(s)));
        let off = Stored { key: None, timestamp_10us: 5 };
        store.save(&off).unwrap();
        assert_eq!(store.load(), Ok(Some(off)));
        let good = encode(&s);
        for i in 0..RECORD_BYTES {
            let mut bad = good;
            bad[i] ^= 0x10;
            assert!(decode(&bad).is_err(), "byte {i}");
        }
        std::fs::write(store.path(), &good[..20]).unwrap();
        let e = store.load().unwrap_err();
        assert!(e.contains("v.params.signing") && e.contains("20 bytes"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
