//! The SITL's side of signing: the key at boot (the store, or `--key`), the host's signing clock
//! (the wall clock), every outgoing frame through one [`Signer`], and storing what a SETUP_SIGNING
//! changed.

use super::signing_store::{SigningStore, Stored};
use cyb_endpoint::Endpoint;
use cyb_protocol::MAVLinkV2MessageRaw;
use cyb_protocol::MavMessage;
use cyb_protocol::framing::Encoder;
use cyb_protocol::signing::{SecretKey, Signer, timestamp_of_unix_us};

/// The vehicle's signing link id (one stream for all its links, as they all carry the same frames).
pub const VEHICLE_LINK_ID: u8 = 0;

/// The host's signing clock: the wall clock [10 µs since 2015-01-01].
pub fn wall_clock_10us() -> u64 {
    let unix_us = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_micros() as u64)
        .unwrap_or(0);
    timestamp_of_unix_us(unix_us)
}

/// Reads a key file: 64 hexadecimal digits (docs/signing.md); the error names the file.
pub fn read_key_file(path: &std::path::Path) -> Result<SecretKey, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("key file {}: {e}", path.display()))?;
    SecretKey::from_hex(&text).map_err(|e| format!("key file {}: {e}", path.display()))
}

/// The store and the signer of outgoing frames.
pub struct VehicleSigning {
    store: Option<SigningStore>,
    signer: Signer,
}

impl VehicleSigning {
    /// Loads the store (an error names it when it is damaged); `key`, when given, replaces what is
    /// stored and is written back. Provisions the endpoint. Returns a line for stdout.
    pub fn boot(
        store: Option<SigningStore>,
        key: Option<SecretKey>,
        endpoint: &mut Endpoint,
    ) -> Result<(Self, String), String> {
        let stored = match &store {
            Some(s) => s.load()?,
            None => None,
        };
        let now = wall_clock_10us();
        let timestamp = stored.map_or(0, |s| s.timestamp_10us).max(now);
        let key = key.or(stored.and_then(|s| s.key));
        if let (Some(s), Some(k)) = (&store, key)
            && stored.and_then(|s| s.key) != Some(k)
        {
            s.save(&Stored { key: Some(k), timestamp_10us: timestamp })?;
        }
        endpoint.signing_mut().provision(key, timestamp);
        let mut signer = Signer::new(key, VEHICLE_LINK_ID);
        signer.observe(timestamp);
        let place = store.as_ref().map(|s| s.path().display().to_string());
        let line = match (key.is_some(), place) {
            (true, Some(p)) => format!("signing: on (key in {p})"),
            (true, None) => "signing: on (key from --key, not stored)".to_string(),
            (false, Some(p)) => {
                format!("signing: off (a SETUP_SIGNING on the serial link sets a key, kept in {p})")
            }
            (false, None) => {
                "signing: off (a key set by SETUP_SIGNING is not stored: no --param-file)".to_string()
            }
        };
        Ok((Self { store, signer }, line))
    }

    /// `message` as the next frame, signed while there is a key.
    pub fn encode(
        &mut self,
        encoder: &mut Encoder,
        message: &MavMessage,
        now_10us: u64,
    ) -> MAVLinkV2MessageRaw {
        self.signer.encode(encoder, message, now_10us)
    }

    /// Takes a key change from the endpoint: signs with the new key from now on and stores it.
    /// `Err` is a store failure, for a STATUSTEXT.
    pub fn take_change(&mut self, endpoint: &mut Endpoint) -> Result<bool, String> {
        let Some(change) = endpoint.signing_mut().take_key_change() else {
            return Ok(false);
        };
        self.signer.set_key(change.key);
        self.signer.observe(change.timestamp_10us);
        if let Some(s) = &self.store {
            s.save(&Stored {
                key: change.key,
                timestamp_10us: change.timestamp_10us.max(self.signer.timestamp()),
            })?;
        }
        Ok(true)
    }
}
