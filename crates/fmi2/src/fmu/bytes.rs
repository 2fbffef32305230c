//! The bytes of serialised FMU states: a little-endian writer and a bounds-checked reader. The
//! framing (magic, version, token, FMI state, parameters, times, inputs, checksum) is written by
//! `fmi2/snapshot.rs`; a model writes and reads its own part with these.

/// Why bytes are not a state this FMU can take over.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StateError {
    /// Fewer bytes than the fields need.
    #[error("the state is truncated")]
    Truncated,
    /// A field with a value no instance can have, with what was wrong.
    #[error("{0}")]
    Invalid(String),
}

/// Appends little-endian fields.
#[derive(Default)]
pub struct StateWriter {
    bytes: Vec<u8>,
}

impl StateWriter {
    pub fn new() -> StateWriter {
        StateWriter {
            bytes: Vec::with_capacity(512),
        }
    }
    pub fn bytes(&mut self, b: &[u8]) {
        self.bytes.extend_from_slice(b);
    }
    pub fn u8(&mut self, x: u8) {
        self.bytes.push(x);
    }
    pub fn u16(&mut self, x: u16) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn u32(&mut self, x: u32) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn i32(&mut self, x: i32) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn f64(&mut self, x: f64) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn bool(&mut self, x: bool) {
        self.u8(x as u8);
    }
    /// What was written so far.
    pub fn as_slice(&self) -> &[u8] {
        &self.bytes
    }
    pub fn into_bytes(self) -> Vec<u8> {
        self.bytes
    }
}

/// Reads little-endian fields from `bytes[at..end]`, refusing to read past `end`.
pub struct StateReader<'a> {
    bytes: &'a [u8],
    at: usize,
    end: usize,
}

impl<'a> StateReader<'a> {
    /// A reader of `bytes[at..end]`.
    pub fn new(bytes: &'a [u8], at: usize, end: usize) -> StateReader<'a> {
        StateReader {
            bytes,
            at,
            end: end.min(bytes.len()),
        }
    }
    /// The position of the next field.
    pub fn position(&self) -> usize {
        self.at
    }
    /// Whether every byte up to the end has been read.
    pub fn at_end(&self) -> bool {
        self.at == self.end
    }
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], StateError> {
        let end = self
            .at
            .checked_add(n)
            .filter(|e| *e <= self.end)
            .ok_or(StateError::Truncated)?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], StateError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    pub fn u8(&mut self) -> Result<u8, StateError> {
        Ok(self.take(1)?[0])
    }
    pub fn u16(&mut self) -> Result<u16, StateError> {
        self.array().map(u16::from_le_bytes)
    }
    pub fn u32(&mut self) -> Result<u32, StateError> {
        self.array().map(u32::from_le_bytes)
    }
    pub fn u64(&mut self) -> Result<u64, StateError> {
        self.array().map(u64::from_le_bytes)
    }
    pub fn i32(&mut self) -> Result<i32, StateError> {
        self.array().map(i32::from_le_bytes)
    }
    pub fn f64(&mut self) -> Result<f64, StateError> {
        self.array().map(f64::from_le_bytes)
    }
    /// A flag byte: 0 or 1, anything else refused naming `what`.
    pub fn bool(&mut self, what: &str) -> Result<bool, StateError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(StateError::Invalid(format!("invalid {what} flag {b}"))),
        }
    }
    /// A finite f64, refused naming `what` otherwise.
    pub fn finite(&mut self, what: &str) -> Result<f64, StateError> {
        let x = self.f64()?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(StateError::Invalid(format!(
                "{what} is not finite in the state"
            )))
        }
    }
}

/// FNV-1a 64 of `bytes`: the checksum that ends every serialised state.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_round_trip_and_reading_stops_at_the_end() {
        let mut w = StateWriter::new();
        w.u8(7);
        w.u16(0xbeef);
        w.i32(-5);
        w.f64(1.5);
        w.bool(true);
        let bytes = w.into_bytes();
        let mut r = StateReader::new(&bytes, 0, bytes.len());
        assert_eq!(r.u8(), Ok(7));
        assert_eq!(r.u16(), Ok(0xbeef));
        assert_eq!(r.i32(), Ok(-5));
        assert_eq!(r.finite("x"), Ok(1.5));
        assert_eq!(r.bool("b"), Ok(true));
        assert!(r.at_end());
        assert_eq!(r.u8(), Err(StateError::Truncated));
        let mut short = StateReader::new(&bytes, 0, 2);
        assert_eq!(short.u8(), Ok(7));
        assert_eq!(short.u16(), Err(StateError::Truncated));
    }

    #[test]
    fn fnv1a64_matches_the_published_test_vectors() {
        // The FNV reference values for "" and "a" (Fowler, Noll, Vo: the FNV test suite).
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
    }
}
