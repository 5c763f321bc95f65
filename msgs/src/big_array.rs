//! Serde helper for fixed-size arrays of any length, encoded as CDR fixed
//! arrays (the elements one after another, no length prefix).
//!
//! serde derives arrays only up to 32 elements; ROS covariances are
//! `float64[36]`. Use on a field as `#[serde(with = "crate::big_array")]`.
//! Both directions go through serde's *tuple* form, which rustdds' CDR
//! (de)serialiser writes and reads without a length, as a fixed array.

use std::{fmt, marker::PhantomData};

use serde::{
    Deserialize, Deserializer, Serialize, Serializer,
    de::{Error, SeqAccess, Visitor},
    ser::SerializeTuple,
};

/// Serialises `array` as a tuple of `N` elements.
pub fn serialize<S, T, const N: usize>(array: &[T; N], serializer: S) -> Result<S::Ok, S::Error>
where
    S: Serializer,
    T: Serialize,
{
    let mut tuple = serializer.serialize_tuple(N)?;
    for element in array {
        tuple.serialize_element(element)?;
    }
    tuple.end()
}

/// Deserialises a tuple of exactly `N` elements.
pub fn deserialize<'de, D, T, const N: usize>(deserializer: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    deserializer.deserialize_tuple(N, ArrayVisitor::<T, N>(PhantomData))
}

struct ArrayVisitor<T, const N: usize>(PhantomData<T>);

impl<'de, T, const N: usize> Visitor<'de> for ArrayVisitor<T, N>
where
    T: Deserialize<'de>,
{
    type Value = [T; N];

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an array of {N} elements")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[T; N], A::Error> {
        let mut elements = Vec::with_capacity(N);
        for i in 0..N {
            match seq.next_element()? {
                Some(element) => elements.push(element),
                None => return Err(A::Error::invalid_length(i, &self)),
            }
        }
        if seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
            return Err(A::Error::invalid_length(N + 1, &self));
        }
        elements
            .try_into()
            .map_err(|_| A::Error::custom("array length mismatch"))
    }
}
