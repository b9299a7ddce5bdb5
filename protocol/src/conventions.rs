//! Encodings and magic numbers of the common message set that the vehicle and the ground station
//! must read the same way.

/// `MAV_CMD_COMPONENT_ARM_DISARM` param 2 that forces a disarm in the air (MAVLink's value).
pub const FORCE_DISARM_MAGIC: f32 = 21196.0;

/// The name in a `param_id` field: NUL-padded, or all 16 bytes when exactly 16 long. Bytes that are
/// not UTF-8 give the empty name (no parameter has it).
pub fn param_name(field: &[u8; 16]) -> &str {
    let end = field.iter().position(|&b| b == 0).unwrap_or(16);
    core::str::from_utf8(&field[..end]).unwrap_or("")
}

/// The `param_id` field of `name` (the first 16 bytes; longer names do not exist on the vehicle).
pub fn param_field(name: &str) -> [u8; 16] {
    let mut f = [0u8; 16];
    let n = name.len().min(16);
    f[..n].copy_from_slice(&name.as_bytes()[..n]);
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_read_up_to_the_first_nul_or_all_sixteen_bytes_and_written_back() {
        let mut f = [0u8; 16];
        f[..5].copy_from_slice(b"ABC_D");
        assert_eq!(param_name(&f), "ABC_D");
        assert_eq!(param_name(b"ABCDEFGHIJKLMNOP"), "ABCDEFGHIJKLMNOP");
        assert_eq!(param_field("ABC_D"), f);
        assert_eq!(param_name(&param_field("INDI_RATE_K_X")), "INDI_RATE_K_X");
    }
}
