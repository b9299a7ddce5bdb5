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

    /// A key written as 64 hexadecimal digits (either case; whitespace around them is ignored),
    /// the format of `cyb`'s key files (docs/signing.md).
    pub fn from_hex(text: &str) -> Result<Self, KeyTextError> {
        let t = text.trim();
        if t.len() != 2 * KEY_BYTES {
            return Err(KeyTextError::Length(t.len()));
        }
        let mut bytes = [0u8; KEY_BYTES];
        for (i, pair) in t.as_bytes().chunks(2).enumerate() {
            let digit = |c: u8| (c as char).to_digit(16).ok_or(KeyTextError::NotHex(i * 2));
            bytes[i] = (digit(pair[0])? << 4 | digit(pair[1])?) as u8;
        }
        Ok(Self(bytes))
    }

    /// The key as 64 lower-case hexadecimal digits.
    pub fn to_hex(&self) -> [u8; 2 * KEY_BYTES] {
        const DIGITS: &[u8; 16] = b"0123456789abcdef";
        let mut out = [0u8; 2 * KEY_BYTES];
        for (i, b) in self.0.iter().enumerate() {
            out[2 * i] = DIGITS[usize::from(b >> 4)];
            out[2 * i + 1] = DIGITS[usize::from(b & 0x0f)];
        }
        out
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

/// Why a key's text is not a key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyTextError {
    /// Not 64 characters (after trimming whitespace): the length found.
    Length(usize),
    /// Not a hexadecimal digit at this character.
    NotHex(usize),
}

impl core::fmt::Display for KeyTextError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            KeyTextError::Length(n) => {
                write!(f, "expected 64 hexadecimal digits (a 32-byte key), found {n} characters")
            }
            KeyTextError::NotHex(i) => write!(f, "character {} is not a hexadecimal digit (0-9, a-f)", i + 1),
        }
    }
}
