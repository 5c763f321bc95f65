//! Little-endian byte writer and bounds-checked reader for the state format.

use crate::StateError;

/// Appends little-endian fields.
#[derive(Debug, Default)]
pub(crate) struct Writer {
    pub(crate) buf: Vec<u8>,
}

impl Writer {
    pub(crate) fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }
    pub(crate) fn u32(&mut self, v: u32) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub(crate) fn u64(&mut self, v: u64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub(crate) fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    pub(crate) fn f64s(&mut self, v: &[f64]) {
        self.buf.reserve(v.len() * 8);
        for &x in v {
            self.f64(x);
        }
    }
    pub(crate) fn bytes(&mut self, v: &[u8]) {
        self.u64(v.len() as u64);
        self.buf.extend_from_slice(v);
    }
}

/// Reads fields, never past the end and never allocating more than the
/// bytes present justify.
#[derive(Debug)]
pub(crate) struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    pub(crate) fn new(bytes: &'a [u8]) -> Self {
        Reader { bytes, pos: 0 }
    }

    fn take(&mut self, what: &str, n: usize) -> Result<&'a [u8], StateError> {
        let left = self.bytes.len() - self.pos;
        if n > left {
            return Err(StateError::Truncated {
                what: what.to_owned(),
                at: self.pos,
                needed: n,
                left,
            });
        }
        let s = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], StateError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(what, N)?);
        Ok(a)
    }

    pub(crate) fn u8(&mut self, what: &str) -> Result<u8, StateError> {
        Ok(self.array::<1>(what)?[0])
    }
    pub(crate) fn u32(&mut self, what: &str) -> Result<u32, StateError> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }
    pub(crate) fn u64(&mut self, what: &str) -> Result<u64, StateError> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }
    pub(crate) fn f64(&mut self, what: &str) -> Result<f64, StateError> {
        Ok(f64::from_bits(self.u64(what)?))
    }
    pub(crate) fn f64s(&mut self, what: &str, n: usize) -> Result<Vec<f64>, StateError> {
        let raw = self.take(what, n.saturating_mul(8))?;
        Ok(raw
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("chunk of 8")))
            .collect())
    }
    pub(crate) fn u32s(&mut self, what: &str, n: usize) -> Result<Vec<u32>, StateError> {
        let raw = self.take(what, n.saturating_mul(4))?;
        Ok(raw
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes(c.try_into().expect("chunk of 4")))
            .collect())
    }
    pub(crate) fn raw(&mut self, what: &str, n: usize) -> Result<&'a [u8], StateError> {
        self.take(what, n)
    }
    pub(crate) fn bytes(&mut self, what: &str) -> Result<&'a [u8], StateError> {
        let n = self.u64(what)?;
        let n = usize::try_from(n).unwrap_or(usize::MAX);
        self.take(what, n)
    }
    pub(crate) fn finish(&self) -> Result<(), StateError> {
        match self.bytes.len() - self.pos {
            0 => Ok(()),
            n => Err(StateError::Malformed(format!(
                "{n} unexpected bytes at the end"
            ))),
        }
    }
}
