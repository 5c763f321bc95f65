//! The tracing deserializer behind [`super::schema_of`]: it answers every
//! request of a `Deserialize` impl with a default value and records what was
//! asked for (field names, primitives, sequences, fixed arrays), in order.

use serde::{
    Deserializer,
    de::{DeserializeSeed, SeqAccess, Visitor},
};

use super::{ReflectError, StructType, WireType};

pub(super) struct Tracer<'a> {
    pub(super) out: &'a mut Option<WireType>,
}

macro_rules! trace_primitive {
    ($($method:ident => $wire:ident, $visit:ident($zero:expr);)*) => {
        $(fn $method<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ReflectError> {
            *self.out = Some(WireType::$wire);
            visitor.$visit($zero)
        })*
    };
}

macro_rules! unsupported_de {
    ($($method:ident($($arg:ident: $ty:ty),*) => $what:literal;)*) => {
        $(fn $method<V: Visitor<'de>>(self, $($arg: $ty,)* _visitor: V) -> Result<V::Value, ReflectError> {
            $(let _ = $arg;)*
            Err(ReflectError::unsupported($what))
        })*
    };
}

impl<'de> Deserializer<'de> for Tracer<'_> {
    type Error = ReflectError;

    trace_primitive! {
        deserialize_bool => Bool, visit_bool(false);
        deserialize_i8 => Int8, visit_i8(0);
        deserialize_u8 => UInt8, visit_u8(0);
        deserialize_i16 => Int16, visit_i16(0);
        deserialize_u16 => UInt16, visit_u16(0);
        deserialize_i32 => Int32, visit_i32(0);
        deserialize_u32 => UInt32, visit_u32(0);
        deserialize_i64 => Int64, visit_i64(0);
        deserialize_u64 => UInt64, visit_u64(0);
        deserialize_f32 => Float32, visit_f32(0.0);
        deserialize_f64 => Float64, visit_f64(0.0);
        deserialize_str => String, visit_string(String::new());
        deserialize_string => String, visit_string(String::new());
    }

    unsupported_de! {
        deserialize_any() => "a self-describing (deserialize_any) type";
        deserialize_char() => "Rust char (ROS char is u8)";
        deserialize_bytes() => "serde bytes";
        deserialize_byte_buf() => "serde bytes";
        deserialize_option() => "Option";
        deserialize_unit() => "()";
        deserialize_unit_struct(_name: &'static str) => "a unit struct";
        deserialize_tuple_struct(_name: &'static str, _len: usize) => "a tuple struct";
        deserialize_map() => "a map";
        deserialize_enum(_name: &'static str, _variants: &'static [&'static str]) => "an enum";
        deserialize_identifier() => "an identifier";
        deserialize_ignored_any() => "an ignored field";
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, ReflectError> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ReflectError> {
        let mut types = Vec::new();
        let value = visitor.visit_seq(TraceSeq {
            len: 1,
            types: &mut types,
        })?;
        let element = types
            .pop()
            .ok_or_else(|| ReflectError::new("a sequence whose element type was not read"))?;
        *self.out = Some(WireType::Sequence(Box::new(element)));
        Ok(value)
    }

    fn deserialize_tuple<V: Visitor<'de>>(
        self,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, ReflectError> {
        let mut types = Vec::new();
        let value = visitor.visit_seq(TraceSeq {
            len,
            types: &mut types,
        })?;
        if types.len() != len {
            return Err(ReflectError(format!(
                "a {len}-element array read {} elements",
                types.len()
            )));
        }
        let element = types
            .first()
            .cloned()
            .ok_or_else(|| ReflectError::new("a zero-length array"))?;
        if types.iter().any(|t| *t != element) {
            return Err(ReflectError::new(
                "a tuple of mixed types (only arrays of one type exist in ROS)",
            ));
        }
        *self.out = Some(WireType::Array(Box::new(element), len));
        Ok(value)
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, ReflectError> {
        let mut types = Vec::new();
        let value = visitor.visit_seq(TraceSeq {
            len: fields.len(),
            types: &mut types,
        })?;
        if types.len() != fields.len() {
            return Err(ReflectError(format!(
                "{name} declares {} fields but its Deserialize read {}",
                fields.len(),
                types.len()
            )));
        }
        *self.out = Some(WireType::Struct(StructType {
            name: name.to_owned(),
            fields: fields.iter().map(|f| (*f).to_owned()).zip(types).collect(),
        }));
        Ok(value)
    }
}

/// Hands out `len` elements, tracing each one's type.
struct TraceSeq<'a> {
    len: usize,
    types: &'a mut Vec<WireType>,
}

impl<'de> SeqAccess<'de> for TraceSeq<'_> {
    type Error = ReflectError;

    fn next_element_seed<S: DeserializeSeed<'de>>(
        &mut self,
        seed: S,
    ) -> Result<Option<S::Value>, ReflectError> {
        if self.types.len() >= self.len {
            return Ok(None);
        }
        let mut slot = None;
        let value = seed.deserialize(Tracer { out: &mut slot })?;
        self.types
            .push(slot.ok_or_else(|| ReflectError::new("an element that read nothing"))?);
        Ok(Some(value))
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.len - self.types.len())
    }
}
