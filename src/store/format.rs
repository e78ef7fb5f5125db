//! The model file format: our own fixed header around a bincode 2 payload.
//!
//! ```text
//! offset size
//!  0      8   magic  b"AEROELM\0"
//!  8      4   format version (u32 LE): 1 to 4 (see `record`)
//! 12      4   codec (u32 LE): 1 = bincode 2, serde, standard configuration
//! 16      8   payload length in bytes (u64 LE)
//! 24      4   CRC-32 (IEEE) of the payload (u32 LE)
//! 28      -   payload
//! ```
//! The header lets the codec change later without guessing: a reader knows what it is
//! looking at before decoding a byte of payload, and a truncated or corrupted file is
//! refused by length or checksum instead of decoding into garbage.

use serde::{Serialize, de::DeserializeOwned};
use thiserror::Error;

/// File magic.
pub const MAGIC: [u8; 8] = *b"AEROELM\0";
/// Codec id of bincode 2 (serde, standard config).
pub const CODEC_BINCODE2: u32 = 1;
/// Header length.
pub const HEADER_LEN: usize = 28;

/// Why bytes are not a model file.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum FormatError {
    /// Shorter than the header or than the header says.
    #[error("truncated: {got} bytes, expected {expected}")]
    Truncated {
        /// Bytes present.
        got: usize,
        /// Bytes required.
        expected: usize,
    },
    /// Not our magic.
    #[error("not an aeroelm model file (bad magic)")]
    BadMagic,
    /// A version this build cannot read.
    #[error("unsupported format version {0}")]
    Version(u32),
    /// A codec this build cannot read.
    #[error("unsupported codec {0}")]
    Codec(u32),
    /// Payload checksum mismatch.
    #[error("checksum mismatch: corrupt payload")]
    Checksum,
    /// The payload did not decode.
    #[error("payload does not decode: {0}")]
    Decode(String),
    /// The value did not encode.
    #[error("value does not encode: {0}")]
    Encode(String),
}

/// Serialises `value` into a complete file image of format `version`.
pub fn encode<T: Serialize>(version: u32, value: &T) -> Result<Vec<u8>, FormatError> {
    let payload = bincode::serde::encode_to_vec(value, bincode::config::standard())
        .map_err(|e| FormatError::Encode(e.to_string()))?;
    let mut out = Vec::with_capacity(HEADER_LEN + payload.len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&CODEC_BINCODE2.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    Ok(out)
}

/// Checks a complete file image (magic, codec, length, checksum) and returns its format
/// version and payload; which record the payload holds is the version's business.
pub fn open(bytes: &[u8]) -> Result<(u32, &[u8]), FormatError> {
    if bytes.len() < HEADER_LEN {
        return Err(FormatError::Truncated {
            got: bytes.len(),
            expected: HEADER_LEN,
        });
    }
    if bytes[..8] != MAGIC {
        return Err(FormatError::BadMagic);
    }
    let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().expect("4 bytes"));
    let version = u32_at(8);
    let codec = u32_at(12);
    if codec != CODEC_BINCODE2 {
        return Err(FormatError::Codec(codec));
    }
    let len = u64::from_le_bytes(bytes[16..24].try_into().expect("8 bytes"));
    let expected = usize::try_from(len)
        .ok()
        .and_then(|l| l.checked_add(HEADER_LEN))
        .ok_or(FormatError::Truncated {
            got: bytes.len(),
            expected: usize::MAX,
        })?;
    if bytes.len() != expected {
        return Err(FormatError::Truncated {
            got: bytes.len(),
            expected,
        });
    }
    let payload = &bytes[HEADER_LEN..];
    if crc32fast::hash(payload) != u32_at(24) {
        return Err(FormatError::Checksum);
    }
    Ok((version, payload))
}

/// Decodes a payload returned by [`open`]; every byte must be used.
pub fn decode_payload<T: DeserializeOwned>(payload: &[u8]) -> Result<T, FormatError> {
    let (value, used) = bincode::serde::decode_from_slice(payload, bincode::config::standard())
        .map_err(|e| FormatError::Decode(e.to_string()))?;
    if used != payload.len() {
        return Err(FormatError::Decode(format!(
            "{} trailing bytes",
            payload.len() - used
        )));
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reader of version 2 only, as a record module would be.
    fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, FormatError> {
        match open(bytes)? {
            (2, payload) => decode_payload(payload),
            (v, _) => Err(FormatError::Version(v)),
        }
    }

    #[test]
    fn round_trip_and_every_kind_of_damage_is_refused() {
        let value = (
            String::from("flat-plate"),
            vec![1.5f64, -2.0, f64::MIN_POSITIVE],
            7u64,
        );
        let bytes = encode(2, &value).unwrap();
        assert_eq!(decode::<(String, Vec<f64>, u64)>(&bytes).unwrap(), value);
        for cut in [0, 5, HEADER_LEN, bytes.len() - 1] {
            assert!(matches!(
                decode::<(String, Vec<f64>, u64)>(&bytes[..cut]),
                Err(FormatError::Truncated { .. })
            ));
        }
        let mut bad = bytes.clone();
        bad[0] = b'X';
        assert_eq!(
            decode::<(String, Vec<f64>, u64)>(&bad),
            Err(FormatError::BadMagic)
        );
        let mut bad = bytes.clone();
        bad[8] = 9;
        assert_eq!(
            decode::<(String, Vec<f64>, u64)>(&bad),
            Err(FormatError::Version(9))
        );
        let mut bad = bytes.clone();
        *bad.last_mut().unwrap() ^= 0x40;
        assert_eq!(
            decode::<(String, Vec<f64>, u64)>(&bad),
            Err(FormatError::Checksum)
        );
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(decode::<(String, Vec<f64>, u64)>(&longer).is_err());
    }
}
