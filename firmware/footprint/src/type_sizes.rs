//! [`SizeRecord`]: a type's `size_of` on the target, stored in the image for `cyb-footprint` to read
//! back from the ELF, because the images cannot print.
//!
//! The endpoint image holds an array of them under the unmangled symbol `CYB_FOOTPRINT_SIZES`.
//! Layout of one record (`#[repr(C)]`, [`SizeRecord::BYTES`] = 28 bytes, alignment 4): the type's
//! name in [`NAME_BYTES`] bytes of UTF-8, NUL-padded, then its size in bytes as a little-endian
//! `u32`. `cyb-footprint` decodes exactly this; change both together.

/// Room for a type's name in a [`SizeRecord`].
pub const NAME_BYTES: usize = 24;

/// One type's name and `size_of` (module docs).
#[repr(C)]
pub struct SizeRecord {
    name: [u8; NAME_BYTES],
    bytes: u32,
}

impl SizeRecord {
    /// Size of one record in the image.
    pub const BYTES: usize = core::mem::size_of::<Self>();

    /// The record of a type called `name` whose `size_of` is `bytes`.
    ///
    /// Panics (at compile time, in a `static`) when `name` is longer than [`NAME_BYTES`] or `bytes`
    /// does not fit a `u32`.
    pub const fn new(name: &str, bytes: usize) -> Self {
        let src = name.as_bytes();
        assert!(src.len() <= NAME_BYTES, "type name longer than NAME_BYTES");
        assert!(bytes <= u32::MAX as usize, "type size does not fit a u32");
        let mut padded = [0u8; NAME_BYTES];
        let mut i = 0;
        while i < src.len() {
            padded[i] = src[i];
            i += 1;
        }
        Self { name: padded, bytes: bytes as u32 }
    }
}

const _: () = assert!(SizeRecord::BYTES == NAME_BYTES + 4);

/// `size_record!(Type)`: the [`SizeRecord`] of `Type`, named as written.
#[macro_export]
macro_rules! size_record {
    ($ty:ident) => {
        $crate::type_sizes::SizeRecord::new(stringify!($ty), core::mem::size_of::<$ty>())
    };
}
