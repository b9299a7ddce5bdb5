//! The secret key both ends of a signed link share.

/// Bytes of a key.
pub const KEY_BYTES: usize = 32;

/// A 32-byte MAVLink signing key. Its `Debug` never shows the bytes.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct SecretKey([u8; KEY_BYTES]);

impl SecretKey {
    /// The key with these bytes.
    pub const fn new(bytes: [u8; KEY_BYTES]) -> Self {
        Self(bytes)
    }

    /// The key's bytes (to store it, or to send it in SETUP_SIGNING).
    pub const fn bytes(&self) -> &[u8; KEY_BYTES] {
        &self.0
    }

    /// True for the all-zero key, which SETUP_SIGNING uses to mean "signing off".
    pub fn is_zero(&self) -> bool {
        self.0.iter().all(|b| *b == 0)
    }
}

impl core::fmt::Debug for SecretKey {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("SecretKey(..)")
    }
}
