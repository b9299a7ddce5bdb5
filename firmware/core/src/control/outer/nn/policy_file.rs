//! The policy file: a trained network with its input and output normalisation, as bytes.
//!
//! Layout (docs/nn.md has the full description):
//!
//! ```text
//! postcard( PolicyHeader, input_offset, input_scale, output_offset, output_scale,
//!           hidden1.W, hidden1.b, hidden2.W, hidden2.b, output.W, output.b )  ‖  CRC-32 (LE)
//! ```
//!
//! Each tensor is a postcard byte string (varint length, then the values as little-endian `f32`);
//! `W` is row-major, one row per output. The CRC is CRC-32/ISO-HDLC of everything before it.
//!
//! Parsing checks, in order: the length, the CRC, the postcard structure, the magic, the format
//! version, the feature layout ([`FEATURE_SET`]), the layer sizes against the network compiled in
//! ([`PolicyNet`]), every tensor's length, and that every value is finite and every scale positive.
//! The first failure is the [`PolicyError`]; nothing of a refused file is used.
//!
//! [`FEATURE_SET`]: super::features::FEATURE_SET

use super::features::{FEATURE_SET, FEATURES, OUTPUTS};
use crate::control::mlp::{Activation, Mlp};
use core::fmt;
use serde::ser::SerializeSeq;
use serde::{Deserialize, Serialize};

/// The first four bytes of every policy file.
pub const MAGIC: [u8; 4] = *b"CYNN";
/// The version of this layout.
pub const FORMAT_VERSION: u16 = 1;
/// Width of the first hidden layer of the network compiled in.
pub const HIDDEN1: usize = 64;
/// Width of the second hidden layer.
pub const HIDDEN2: usize = 64;
/// The network the `nn` outer controller evaluates: [`FEATURES`] → 64 → 64 → [`OUTPUTS`].
pub type PolicyNet = Mlp<FEATURES, HIDDEN1, HIDDEN2, OUTPUTS>;
/// The layer sizes a file must declare to load into [`PolicyNet`].
pub const LAYER_SIZES: [u16; 4] = [FEATURES as u16, HIDDEN1 as u16, HIDDEN2 as u16, OUTPUTS as u16];
/// Bytes of a policy file for [`PolicyNet`], at most (the header's varints may be shorter).
pub const MAX_FILE_BYTES: usize = 64 + 11 * 3 + 4 * PARAMETERS + 4;
/// Floats in a file for [`PolicyNet`]: normalisation and network.
pub const PARAMETERS: usize =
    2 * FEATURES + 2 * OUTPUTS + (FEATURES + 1) * HIDDEN1 + (HIDDEN1 + 1) * HIDDEN2 + (HIDDEN2 + 1) * OUTPUTS;

const CRC32: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC);

/// CRC-32/ISO-HDLC of `bytes` (the file's trailer covers everything before it).
pub const fn crc32(bytes: &[u8]) -> u32 {
    CRC32.checksum(bytes)
}

/// What the policy's output is added to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Prior {
    /// Nothing: the network's output is the command.
    None,
    /// The geometric controller's command for the same state and reference: the network learns
    /// only how the imitated controller departs from it (a residual policy). The geometric law
    /// keeps the loop stable where the network is unsure, and the residual is smaller and
    /// smoother than the command.
    Geometric,
}

/// What the file says of itself.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolicyHeader {
    /// [`MAGIC`].
    pub magic: [u8; 4],
    /// [`FORMAT_VERSION`].
    pub format_version: u16,
    /// The feature layout the network was trained on ([`FEATURE_SET`]).
    pub feature_set: u16,
    /// `[inputs, hidden 1, hidden 2, outputs]`.
    pub layer_sizes: [u16; 4],
    /// Activation of the hidden layers.
    pub activation: Activation,
    /// What the network's output is added to.
    pub prior: Prior,
    /// The largest distance from the reference the training data reached [m]: beyond it the policy
    /// is outside what it learned, and the controller refuses to fly it.
    pub max_position_error_m: f32,
    /// The training run's seed (provenance: the same seed trains the same file).
    pub training_seed: u64,
}

impl PolicyHeader {
    /// A header for [`PolicyNet`] with `activation`.
    pub fn for_policy_net(
        activation: Activation,
        prior: Prior,
        max_position_error_m: f32,
        training_seed: u64,
    ) -> Self {
        Self {
            magic: MAGIC,
            format_version: FORMAT_VERSION,
            feature_set: FEATURE_SET,
            layer_sizes: LAYER_SIZES,
            activation,
            prior,
            max_position_error_m,
            training_seed,
        }
    }
}

/// Why a policy file was refused.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PolicyError {
    /// Shorter than a header and a CRC.
    TooShort {
        /// Bytes given.
        len: usize,
    },
    /// The CRC does not match the content (a damaged or truncated file).
    Crc {
        /// The CRC the file ends with.
        stored: u32,
        /// The CRC of its content.
        computed: u32,
    },
    /// The content is not a policy's postcard encoding.
    Malformed,
    /// Not a policy file: the first bytes are not [`MAGIC`].
    Magic {
        /// The first four bytes.
        found: [u8; 4],
    },
    /// A format version this build does not read.
    FormatVersion {
        /// The file's.
        found: u16,
    },
    /// Trained on another feature layout.
    FeatureSet {
        /// The file's.
        found: u16,
    },
    /// Layer sizes other than the network compiled in.
    LayerSizes {
        /// The file's.
        found: [u16; 4],
    },
    /// A tensor of the wrong length.
    TensorLength {
        /// Which.
        tensor: &'static str,
        /// Floats found (bytes / 4, or the byte count if it is not a multiple of 4).
        found: usize,
        /// Floats expected.
        expected: usize,
    },
    /// A NaN or infinity.
    NonFinite {
        /// Which tensor.
        tensor: &'static str,
        /// At which index.
        index: usize,
    },
    /// A normalisation scale that is zero or negative, or a non-positive error bound.
    NotPositive {
        /// Which field.
        field: &'static str,
        /// At which index.
        index: usize,
    },
    /// The output buffer is too small to encode into.
    BufferTooSmall,
}

impl fmt::Display for PolicyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            PolicyError::TooShort { len } => {
                write!(f, "{len} bytes is too short for a policy file (a header and a CRC-32 at least)")
            }
            PolicyError::Crc { stored, computed } => write!(
                f,
                "CRC mismatch: the file says {stored:#010x}, its content has {computed:#010x} \
                 (damaged or truncated)"
            ),
            PolicyError::Malformed => write!(f, "not a policy file's encoding (postcard structure broken)"),
            PolicyError::Magic { found } => {
                write!(f, "not a policy file: starts with {found:02x?}, a policy starts with \"CYNN\"")
            }
            PolicyError::FormatVersion { found } => {
                write!(f, "format version {found}; this build reads version {FORMAT_VERSION}")
            }
            PolicyError::FeatureSet { found } => write!(
                f,
                "trained on feature set {found}; this build computes feature set {FEATURE_SET} \
                 (retrain with cyb-nn train)"
            ),
            PolicyError::LayerSizes { found } => write!(
                f,
                "layer sizes {found:?}; this build's network is {LAYER_SIZES:?} (inputs, hidden, hidden, \
                 outputs)"
            ),
            PolicyError::TensorLength { tensor, found, expected } => {
                write!(f, "tensor {tensor} has {found} values, {expected} expected")
            }
            PolicyError::NonFinite { tensor, index } => write!(f, "tensor {tensor}[{index}] is not finite"),
            PolicyError::NotPositive { field, index } => {
                write!(f, "{field}[{index}] must be positive")
            }
            PolicyError::BufferTooSmall => write!(f, "the buffer is too small for the policy file"),
        }
    }
}

/// The file as postcard reads it: tensors borrowed as bytes.
#[derive(Deserialize)]
struct FileIn<'a> {
    header: PolicyHeader,
    #[serde(borrow)]
    tensors: [&'a [u8]; TENSORS],
}

/// The file as it is written: tensors as postcard byte strings of little-endian floats.
#[derive(Serialize)]
struct FileOut<'a> {
    header: PolicyHeader,
    tensors: [LeF32s<'a>; TENSORS],
}

/// Floats serialised as a byte string: postcard writes a sequence of `u8` exactly as it writes
/// `&[u8]` (varint length, raw bytes), so [`FileIn`] borrows it back.
struct LeF32s<'a>(&'a [f32]);

impl Serialize for LeF32s<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.0.len() * 4))?;
        for v in self.0 {
            for b in v.to_le_bytes() {
                seq.serialize_element(&b)?;
            }
        }
        seq.end()
    }
}

const TENSORS: usize = 10;
/// The tensors' names, in file order.
pub const TENSOR_NAMES: [&str; TENSORS] = [
    "input_offset",
    "input_scale",
    "output_offset",
    "output_scale",
    "hidden1.weights",
    "hidden1.bias",
    "hidden2.weights",
    "hidden2.bias",
    "output.weights",
    "output.bias",
];

/// A loaded policy: the network and its normalisation,
/// `y = (net((x − input_offset) ⊙ input_scale)) ⊙ output_scale + output_offset`.
#[derive(Clone, Debug, PartialEq)]
pub struct NnPolicy {
    /// What the file said of itself.
    pub header: PolicyHeader,
    /// Subtracted from each feature.
    pub input_offset: [f32; FEATURES],
    /// Then multiplied into it (`1/σ` of the training data).
    pub input_scale: [f32; FEATURES],
    /// Added to each network output.
    pub output_offset: [f32; OUTPUTS],
    /// After multiplying it by this.
    pub output_scale: [f32; OUTPUTS],
    /// The network.
    pub net: PolicyNet,
}

impl NnPolicy {
    /// Reads and checks a policy file (module docs); nothing of a refused file is kept.
    pub fn parse(bytes: &[u8]) -> Result<Self, PolicyError> {
        if bytes.len() < 8 {
            return Err(PolicyError::TooShort { len: bytes.len() });
        }
        let (content, trailer) = bytes.split_at(bytes.len() - 4);
        let stored = u32::from_le_bytes([trailer[0], trailer[1], trailer[2], trailer[3]]);
        let computed = crc32(content);
        if stored != computed {
            return Err(PolicyError::Crc { stored, computed });
        }
        let file: FileIn<'_> = postcard::from_bytes(content).map_err(|_| PolicyError::Malformed)?;
        let h = file.header;
        if h.magic != MAGIC {
            return Err(PolicyError::Magic { found: h.magic });
        }
        if h.format_version != FORMAT_VERSION {
            return Err(PolicyError::FormatVersion { found: h.format_version });
        }
        if h.feature_set != FEATURE_SET {
            return Err(PolicyError::FeatureSet { found: h.feature_set });
        }
        if h.layer_sizes != LAYER_SIZES {
            return Err(PolicyError::LayerSizes { found: h.layer_sizes });
        }
        if !(h.max_position_error_m.is_finite() && h.max_position_error_m > 0.0) {
            return Err(PolicyError::NotPositive { field: "max_position_error_m", index: 0 });
        }
        let mut p = Self::zeros(h);
        let t = &file.tensors;
        read_into(0, t[0], &mut p.input_offset)?;
        read_into(1, t[1], &mut p.input_scale)?;
        read_into(2, t[2], &mut p.output_offset)?;
        read_into(3, t[3], &mut p.output_scale)?;
        read_into(4, t[4], p.net.hidden1.weights.as_flattened_mut())?;
        read_into(5, t[5], &mut p.net.hidden1.bias)?;
        read_into(6, t[6], p.net.hidden2.weights.as_flattened_mut())?;
        read_into(7, t[7], &mut p.net.hidden2.bias)?;
        read_into(8, t[8], p.net.output.weights.as_flattened_mut())?;
        read_into(9, t[9], &mut p.net.output.bias)?;
        for (field, scale) in [("input_scale", &p.input_scale[..]), ("output_scale", &p.output_scale[..])] {
            if let Some(index) = scale.iter().position(|s| *s <= 0.0) {
                return Err(PolicyError::NotPositive { field, index });
            }
        }
        Ok(p)
    }

    /// Writes the policy file into `out`; returns its length.
    pub fn encode(&self, out: &mut [u8]) -> Result<usize, PolicyError> {
        let file = FileOut {
            header: self.header,
            tensors: [
                LeF32s(&self.input_offset),
                LeF32s(&self.input_scale),
                LeF32s(&self.output_offset),
                LeF32s(&self.output_scale),
                LeF32s(self.net.hidden1.weights.as_flattened()),
                LeF32s(&self.net.hidden1.bias),
                LeF32s(self.net.hidden2.weights.as_flattened()),
                LeF32s(&self.net.hidden2.bias),
                LeF32s(self.net.output.weights.as_flattened()),
                LeF32s(&self.net.output.bias),
            ],
        };
        let n = postcard::to_slice(&file, out).map_err(|_| PolicyError::BufferTooSmall)?.len();
        let crc = crc32(&out[..n]).to_le_bytes();
        out.get_mut(n..n + 4).ok_or(PolicyError::BufferTooSmall)?.copy_from_slice(&crc);
        Ok(n + 4)
    }

    /// A policy of zeros with unit scales under `header` (to fill in).
    pub fn zeros(header: PolicyHeader) -> Self {
        Self {
            header,
            input_offset: [0.0; FEATURES],
            input_scale: [1.0; FEATURES],
            output_offset: [0.0; OUTPUTS],
            output_scale: [1.0; OUTPUTS],
            net: PolicyNet::zeros(header.activation),
        }
    }

    /// The policy's output for the features `x`: `[T/m, ω_x, ω_y, ω_z]`.
    pub fn infer(&self, x: &[f32; FEATURES]) -> [f32; OUTPUTS] {
        let mut xn = [0.0f32; FEATURES];
        for (((n, x), o), s) in xn.iter_mut().zip(x).zip(&self.input_offset).zip(&self.input_scale) {
            *n = (x - o) * s;
        }
        let mut y = self.net.forward(&xn);
        for ((y, o), s) in y.iter_mut().zip(&self.output_offset).zip(&self.output_scale) {
            *y = *y * s + o;
        }
        y
    }
}

/// Fills `dst` from tensor `index`'s little-endian bytes, checking its length and finiteness.
fn read_into(index: usize, bytes: &[u8], dst: &mut [f32]) -> Result<(), PolicyError> {
    let tensor = TENSOR_NAMES[index];
    if bytes.len() != dst.len() * 4 {
        let found = if bytes.len().is_multiple_of(4) { bytes.len() / 4 } else { bytes.len() };
        return Err(PolicyError::TensorLength { tensor, found, expected: dst.len() });
    }
    for (i, (d, b)) in dst.iter_mut().zip(bytes.chunks_exact(4)).enumerate() {
        let v = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        if !v.is_finite() {
            return Err(PolicyError::NonFinite { tensor, index: i });
        }
        *d = v;
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    extern crate std;
    use super::*;
    use nalgebra::{DMatrix, DVector};
    use std::vec;
    use std::vec::Vec;

    /// A policy with pseudo-random weights (a fixed LCG, so the test is the same every run).
    pub(crate) fn random_policy(seed: u64, activation: Activation) -> NnPolicy {
        let mut s = seed;
        let mut next = move || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 33) as f32 / (1u64 << 31) as f32) * 2.0 - 1.0
        };
        let mut p = NnPolicy::zeros(PolicyHeader::for_policy_net(activation, Prior::None, 2.0, seed));
        p.input_offset.iter_mut().for_each(|v| *v = next());
        p.input_scale.iter_mut().for_each(|v| *v = 0.5 + next().abs());
        p.output_offset.iter_mut().for_each(|v| *v = 3.0 * next());
        p.output_scale.iter_mut().for_each(|v| *v = 1.0 + next().abs());
        let layer_scale = [1.0 / 8.0, 1.0 / 8.0, 1.0 / 8.0];
        p.net.hidden1.weights.as_flattened_mut().iter_mut().for_each(|v| *v = layer_scale[0] * next());
        p.net.hidden1.bias.iter_mut().for_each(|v| *v = 0.1 * next());
        p.net.hidden2.weights.as_flattened_mut().iter_mut().for_each(|v| *v = layer_scale[1] * next());
        p.net.hidden2.bias.iter_mut().for_each(|v| *v = 0.1 * next());
        p.net.output.weights.as_flattened_mut().iter_mut().for_each(|v| *v = layer_scale[2] * next());
        p.net.output.bias.iter_mut().for_each(|v| *v = 0.1 * next());
        p
    }

    fn encoded(p: &NnPolicy) -> Vec<u8> {
        let mut buf = vec![0u8; MAX_FILE_BYTES];
        let n = p.encode(&mut buf).expect("fits");
        buf.truncate(n);
        buf
    }

    /// Rewrites the CRC after a deliberate edit, so the check after the CRC is what refuses.
    fn with_fresh_crc(mut bytes: Vec<u8>) -> Vec<u8> {
        let n = bytes.len() - 4;
        let crc = crc32(&bytes[..n]).to_le_bytes();
        bytes[n..].copy_from_slice(&crc);
        bytes
    }

    /// The same forward pass in f64 with nalgebra's dense matrices, written from the equation.
    fn reference_forward(p: &NnPolicy, x: &[f32; FEATURES]) -> [f64; OUTPUTS] {
        let mat = |rows: usize, cols: usize, w: &[f32]| {
            DMatrix::from_row_slice(rows, cols, &w.iter().map(|v| *v as f64).collect::<Vec<_>>())
        };
        let vecd = |v: &[f32]| DVector::from_iterator(v.len(), v.iter().map(|v| *v as f64));
        let act = |v: DVector<f64>| match p.net.activation {
            Activation::Tanh => v.map(f64::tanh),
            Activation::Relu => v.map(|a| a.max(0.0)),
        };
        let xn = (vecd(x) - vecd(&p.input_offset)).component_mul(&vecd(&p.input_scale));
        let w1 = mat(HIDDEN1, FEATURES, p.net.hidden1.weights.as_flattened());
        let w2 = mat(HIDDEN2, HIDDEN1, p.net.hidden2.weights.as_flattened());
        let w3 = mat(OUTPUTS, HIDDEN2, p.net.output.weights.as_flattened());
        let h1 = act(w1 * xn + vecd(&p.net.hidden1.bias));
        let h2 = act(w2 * h1 + vecd(&p.net.hidden2.bias));
        let y = (w3 * h2 + vecd(&p.net.output.bias)).component_mul(&vecd(&p.output_scale))
            + vecd(&p.output_offset);
        [y[0], y[1], y[2], y[3]]
    }

    #[test]
    fn inference_matches_a_dense_nalgebra_forward_pass_to_1e_5() {
        for (seed, activation) in [(1, Activation::Tanh), (2, Activation::Relu), (3, Activation::Tanh)] {
            let p = random_policy(seed, activation);
            for case in 0..50u32 {
                let x: [f32; FEATURES] =
                    core::array::from_fn(|i| libm::sinf(0.37 * i as f32 + 1.3 * case as f32) * 3.0);
                let got = p.infer(&x);
                let want = reference_forward(&p, &x);
                for k in 0..OUTPUTS {
                    let err = (got[k] as f64 - want[k]).abs();
                    assert!(
                        err <= 1e-5 * want[k].abs().max(1.0),
                        "seed {seed} case {case} output {k}: {} vs {}",
                        got[k],
                        want[k]
                    );
                }
            }
        }
    }

    #[test]
    fn a_policy_survives_encoding_and_parsing_bit_for_bit() {
        let p = random_policy(7, Activation::Tanh);
        let bytes = encoded(&p);
        assert_eq!(&bytes[..4], b"CYNN");
        assert!(bytes.len() <= MAX_FILE_BYTES);
        assert_eq!(NnPolicy::parse(&bytes).expect("parses"), p);
    }

    #[test]
    fn a_damaged_or_truncated_file_fails_its_crc() {
        let bytes = encoded(&random_policy(3, Activation::Relu));
        for at in [0, 5, 100, bytes.len() / 2, bytes.len() - 5, bytes.len() - 1] {
            let mut bad = bytes.clone();
            bad[at] ^= 0x10;
            assert!(matches!(NnPolicy::parse(&bad), Err(PolicyError::Crc { .. })), "byte {at}");
        }
        assert!(matches!(NnPolicy::parse(&bytes[..bytes.len() - 100]), Err(PolicyError::Crc { .. })));
        assert_eq!(NnPolicy::parse(&bytes[..3]), Err(PolicyError::TooShort { len: 3 }));
        let e = NnPolicy::parse(&bytes[..bytes.len() - 1]).unwrap_err();
        assert!(std::format!("{e}").contains("CRC mismatch"), "{e}");
    }

    #[test]
    fn a_file_for_another_network_or_layout_is_refused_with_what_it_has() {
        let p = random_policy(4, Activation::Tanh);
        let magic = |mut h: PolicyHeader| {
            h.magic = *b"ONNX";
            h
        };
        let version = |mut h: PolicyHeader| {
            h.format_version = 2;
            h
        };
        let features = |mut h: PolicyHeader| {
            h.feature_set = FEATURE_SET + 1;
            h
        };
        let sizes = |mut h: PolicyHeader| {
            h.layer_sizes = [62, 32, 32, 4];
            h
        };
        let bound = |mut h: PolicyHeader| {
            h.max_position_error_m = 0.0;
            h
        };
        type Edit = fn(PolicyHeader) -> PolicyHeader;
        let cases: [(Edit, PolicyError, &str); 5] = [
            (magic, PolicyError::Magic { found: *b"ONNX" }, "not a policy file"),
            (version, PolicyError::FormatVersion { found: 2 }, "format version 2"),
            (features, PolicyError::FeatureSet { found: FEATURE_SET + 1 }, "feature set"),
            (sizes, PolicyError::LayerSizes { found: [62, 32, 32, 4] }, "[62, 32, 32, 4]"),
            (
                bound,
                PolicyError::NotPositive { field: "max_position_error_m", index: 0 },
                "max_position_error_m",
            ),
        ];
        for (edit, want, text) in cases {
            let mut q = p.clone();
            q.header = edit(q.header);
            let got = NnPolicy::parse(&encoded(&q)).unwrap_err();
            assert_eq!(got, want);
            assert!(std::format!("{got}").contains(text), "{got}");
        }
    }

    #[test]
    fn bad_tensors_are_refused_by_name() {
        let mut p = random_policy(5, Activation::Tanh);
        p.net.hidden2.bias[17] = f32::NAN;
        assert_eq!(
            NnPolicy::parse(&encoded(&p)),
            Err(PolicyError::NonFinite { tensor: "hidden2.bias", index: 17 })
        );
        let mut p = random_policy(5, Activation::Tanh);
        p.input_scale[9] = 0.0;
        assert_eq!(
            NnPolicy::parse(&encoded(&p)),
            Err(PolicyError::NotPositive { field: "input_scale", index: 9 })
        );
        // A tensor cut short inside a file whose CRC is right: the structure no longer parses or
        // the last tensor is short.
        let bytes = encoded(&random_policy(6, Activation::Tanh));
        let cut = with_fresh_crc([&bytes[..bytes.len() - 12], &bytes[bytes.len() - 4..]].concat());
        assert!(matches!(
            NnPolicy::parse(&cut),
            Err(PolicyError::Malformed | PolicyError::TensorLength { .. })
        ));
    }

    #[test]
    fn no_truncation_or_rewritten_byte_parses_or_panics() {
        // With the CRC redone after each edit, the checks behind the CRC must refuse it too (or,
        // for an edit inside a tensor's values, parse to a finite policy): never a panic.
        let bytes = encoded(&random_policy(8, Activation::Tanh));
        for cut in (0..bytes.len() - 4).step_by(97) {
            assert!(NnPolicy::parse(&bytes[..cut]).is_err(), "cut at {cut}");
            let fresh = with_fresh_crc([&bytes[..cut], &[0, 0, 0, 0][..]].concat());
            assert!(NnPolicy::parse(&fresh).is_err(), "cut at {cut}, CRC redone");
        }
        for at in (0..bytes.len() - 4).step_by(89) {
            for v in [0x00, 0x7f, 0x80, 0xff] {
                let mut edit = bytes.clone();
                edit[at] = v;
                if let Ok(p) = NnPolicy::parse(&with_fresh_crc(edit)) {
                    assert!(p.net.is_finite(), "byte {at} = {v:#x}");
                }
            }
        }
    }

    #[test]
    fn an_encode_into_a_short_buffer_says_so() {
        let mut small = [0u8; 1000];
        assert_eq!(random_policy(1, Activation::Tanh).encode(&mut small), Err(PolicyError::BufferTooSmall));
    }
}
