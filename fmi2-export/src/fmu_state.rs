//! Serialised FMU states: a self-checking envelope around the postcard
//! encoding of a `Simulation`, so bytes that are truncated, corrupted or
//! from another model or version are refused rather than misread.
//!
//! Layout: magic (8) | format version (u16 LE) | GUID length (u16 LE) |
//! GUID | payload length (u32 LE) | payload | CRC-32 of all before (u32 LE).

use serde::{de::DeserializeOwned, Serialize};

const MAGIC: &[u8; 8] = b"AFMUSTAT";
// 2: Phase lost StepFailed, which no instance ever reached.
const FORMAT_VERSION: u16 = 2;
/// Far above any model's state; guards against absurd length fields.
const MAX_PAYLOAD: usize = 16 << 20;

pub fn encode<T: Serialize>(model: &str, guid: &str, value: &T) -> Result<Vec<u8>, String> {
    let payload =
        postcard::to_stdvec(value).map_err(|e| format!("cannot encode {model} state: {e}"))?;
    let mut out = Vec::with_capacity(payload.len() + guid.len() + 24);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u16).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    out.extend_from_slice(&payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

pub fn decode<T: DeserializeOwned>(model: &str, guid: &str, bytes: &[u8]) -> Result<T, String> {
    let mut r = Reader { bytes, pos: 0 };
    if r.take(8)? != MAGIC {
        return Err("not a serialised FMU state of this project (bad magic)".into());
    }
    let version = u16::from_le_bytes(r.array()?);
    if version != FORMAT_VERSION {
        return Err(format!(
            "state format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let guid_len = u16::from_le_bytes(r.array()?) as usize;
    let found = r.take(guid_len)?;
    if found != guid.as_bytes() {
        return Err(format!(
            "state belongs to another model or version (GUID {}), this is {model} {guid}",
            String::from_utf8_lossy(found)
        ));
    }
    let len = u32::from_le_bytes(r.array()?) as usize;
    if len > MAX_PAYLOAD {
        return Err(format!("payload length {len} is implausible"));
    }
    let payload = r.take(len)?;
    let body_end = r.pos;
    let crc = u32::from_le_bytes(r.array()?);
    if r.pos != bytes.len() {
        return Err(format!(
            "{} bytes given, the state ends after {}",
            bytes.len(),
            r.pos
        ));
    }
    if crc32fast::hash(&bytes[..body_end]) != crc {
        return Err("checksum mismatch: the state is corrupted".into());
    }
    postcard::from_bytes(payload).map_err(|e| format!("cannot decode {model} state: {e}"))
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len());
        match end {
            Some(end) => {
                let s = &self.bytes[self.pos..end];
                self.pos = end;
                Ok(s)
            }
            None => Err(format!(
                "truncated: {} bytes given, at least {} needed",
                self.bytes.len(),
                self.pos.saturating_add(n)
            )),
        }
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let s = self.take(N)?;
        let mut a = [0u8; N];
        a.copy_from_slice(s);
        Ok(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_every_kind_of_damage_is_refused() {
        let value = (1.5f64, vec![1u8, 2, 3], "x".to_string());
        let bytes = encode("M", "guid-1", &value).unwrap();
        let back: (f64, Vec<u8>, String) = decode("M", "guid-1", &bytes).unwrap();
        assert_eq!(back, value);
        for cut in 0..bytes.len() {
            assert!(decode::<(f64, Vec<u8>, String)>("M", "guid-1", &bytes[..cut]).is_err());
        }
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(decode::<(f64, Vec<u8>, String)>("M", "guid-1", &longer).is_err());
        for i in 0..bytes.len() {
            let mut flipped = bytes.clone();
            flipped[i] ^= 0x40;
            assert!(
                decode::<(f64, Vec<u8>, String)>("M", "guid-1", &flipped).is_err(),
                "byte {i}"
            );
        }
        let err = decode::<(f64, Vec<u8>, String)>("M", "guid-2", &bytes).unwrap_err();
        assert!(err.contains("another model"), "{err}");
    }
}
