//! SCIP character encodings and line checksums.
//!
//! Every SCIP value is written 6 bits per character (`c - 0x30`), most significant first, in
//! 2-character (12-bit), 3-character (18-bit) or 4-character (24-bit) groups. Every reply line
//! except the echo carries one checksum character: `(sum of payload bytes & 0x3F) + 0x30`.

use thiserror::Error;

/// Why a run of SCIP-encoded characters could not be decoded.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum EncodingError {
    /// A byte outside the SCIP alphabet `0x30..=0x6F`.
    #[error("byte 0x{byte:02x} at offset {offset} is not a SCIP character (expected 0x30..=0x6f)")]
    BadCharacter {
        /// Offset of the byte in the decoded slice.
        offset: usize,
        /// The byte found.
        byte: u8,
    },
    /// The slice length is not a multiple of the group width.
    #[error("{len} characters cannot be split into groups of {width}")]
    BadLength {
        /// Length of the slice.
        len: usize,
        /// Width of one value in characters.
        width: usize,
    },
}

/// The checksum character of a line payload: `(sum & 0x3F) + 0x30`.
pub fn checksum(payload: &[u8]) -> u8 {
    let sum = payload
        .iter()
        .fold(0u32, |acc, &b| acc.wrapping_add(u32::from(b)));
    (sum & 0x3F) as u8 + 0x30
}

/// Decodes one value of `chars.len()` characters (1 to 4).
pub fn decode(chars: &[u8]) -> Result<u32, EncodingError> {
    let mut value = 0u32;
    for (offset, &byte) in chars.iter().enumerate() {
        if !(0x30..=0x6F).contains(&byte) {
            return Err(EncodingError::BadCharacter { offset, byte });
        }
        value = (value << 6) | u32::from(byte - 0x30);
    }
    Ok(value)
}

/// Checks that every byte is a SCIP character.
fn validate(chars: &[u8]) -> Result<(), EncodingError> {
    match chars.iter().position(|b| !(0x30..=0x6F).contains(b)) {
        Some(offset) => Err(EncodingError::BadCharacter {
            offset,
            byte: chars[offset],
        }),
        None => Ok(()),
    }
}

/// Decodes one group already known to be valid.
#[inline(always)]
fn decode_valid(chars: &[u8]) -> u32 {
    chars.iter().fold(0, |v, &b| (v << 6) | u32::from(b - 0x30))
}

fn check_length(len: usize, width: usize) -> Result<(), EncodingError> {
    if width == 0 || width > 4 || !len.is_multiple_of(width) {
        return Err(EncodingError::BadLength { len, width });
    }
    Ok(())
}

/// Decodes a run of fixed-width values (width 1 to 4) into `out` (cleared first).
pub fn decode_all(chars: &[u8], width: usize, out: &mut Vec<u32>) -> Result<(), EncodingError> {
    out.clear();
    check_length(chars.len(), width)?;
    validate(chars)?;
    out.extend(chars.chunks_exact(width).map(decode_valid));
    Ok(())
}

/// Decodes alternating values `a0 b0 a1 b1 …` of `width` characters into `a` and `b` (cleared
/// first), as in `ME`/`GE` range-intensity data.
pub fn decode_pairs(
    chars: &[u8],
    width: usize,
    a: &mut Vec<u32>,
    b: &mut Vec<u32>,
) -> Result<(), EncodingError> {
    a.clear();
    b.clear();
    check_length(width, width)?;
    if !chars.len().is_multiple_of(2 * width) {
        return Err(EncodingError::BadLength {
            len: chars.len(),
            width: 2 * width,
        });
    }
    validate(chars)?;
    a.extend(
        chars
            .chunks_exact(2 * width)
            .map(|pair| decode_valid(&pair[..width])),
    );
    b.extend(
        chars
            .chunks_exact(2 * width)
            .map(|pair| decode_valid(&pair[width..])),
    );
    Ok(())
}

/// Appends `value` encoded in `width` characters (its low `6 * width` bits) to `out`.
pub fn encode_into(value: u32, width: usize, out: &mut Vec<u8>) {
    for i in (0..width).rev() {
        out.push(((value >> (6 * i)) & 0x3F) as u8 + 0x30);
    }
}

/// `value` encoded in `width` characters.
pub fn encode(value: u32, width: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(width);
    encode_into(value, width, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checksums_from_the_spec() {
        for (line, sum) in [
            ("00", b'P'),
            ("99", b'b'),
            ("Hokuyo", b'o'),
            ("0E", b'e'),
            ("10", b'Q'),
        ] {
            assert_eq!(checksum(line.as_bytes()), sum, "{line}");
        }
        assert_eq!(checksum(b"ARES:1024"), b'\\');
    }

    #[test]
    fn encodings_from_the_spec() {
        assert_eq!(encode(1234, 2), b"CB");
        assert_eq!(encode(5432, 3), b"1Dh");
        assert_eq!(encode(16_000_000, 4), b"m2@0");
        assert_eq!(decode(b"06H").unwrap(), 408);
        assert_eq!(decode(b"?om").unwrap(), 65533);
        assert_eq!(decode(b"G]\\V").unwrap(), 6_216_486);
    }

    #[test]
    fn bad_characters_are_located() {
        let mut out = Vec::new();
        let err = decode_all(b"06H0~H", 3, &mut out).unwrap_err();
        assert_eq!(
            err,
            EncodingError::BadCharacter {
                offset: 4,
                byte: b'~'
            }
        );
        assert_eq!(
            decode_all(b"06H0", 3, &mut out).unwrap_err(),
            EncodingError::BadLength { len: 4, width: 3 }
        );
        decode_all(b"CB1D", 2, &mut out).unwrap();
        assert_eq!(out, [1234, 84]);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        decode_pairs(b"0Id06k0J:06l", 3, &mut a, &mut b).unwrap();
        assert_eq!((a, b), (vec![1652, 1674], vec![443, 444]));
        let err = decode_pairs(b"0Id06k0J:06", 3, &mut Vec::new(), &mut Vec::new()).unwrap_err();
        assert_eq!(err, EncodingError::BadLength { len: 11, width: 6 });
    }
}
