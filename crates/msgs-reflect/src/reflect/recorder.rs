//! The recording serializer behind [`super::record`]: any serialisable value
//! as a [`Value`] tree.

use serde::{Serialize, Serializer, ser};

use super::{ReflectError, Value};

pub(super) struct Recorder;

/// Collects the elements of a sequence, tuple or struct.
pub(super) struct Compound {
    kind: CompoundKind,
    items: Vec<(String, Value)>,
}

pub(super) enum CompoundKind {
    Sequence,
    Array,
    Struct(&'static str),
}

impl Compound {
    fn push<T: Serialize + ?Sized>(&mut self, name: &str, value: &T) -> Result<(), ReflectError> {
        self.items
            .push((name.to_owned(), value.serialize(Recorder)?));
        Ok(())
    }

    fn finish(self) -> Value {
        let values = || self.items.iter().map(|(_, v)| v.clone()).collect();
        match self.kind {
            CompoundKind::Sequence => Value::Sequence(values()),
            CompoundKind::Array => Value::Array(values()),
            CompoundKind::Struct(name) => Value::Struct {
                name: name.to_owned(),
                fields: self.items,
            },
        }
    }
}

macro_rules! record_primitive {
    ($($method:ident($ty:ty) => $variant:ident;)*) => {
        $(fn $method(self, v: $ty) -> Result<Value, ReflectError> {
            Ok(Value::$variant(v.into()))
        })*
    };
}

impl Serializer for Recorder {
    type Ok = Value;
    type Error = ReflectError;
    type SerializeSeq = Compound;
    type SerializeTuple = Compound;
    type SerializeTupleStruct = ser::Impossible<Value, ReflectError>;
    type SerializeTupleVariant = ser::Impossible<Value, ReflectError>;
    type SerializeMap = ser::Impossible<Value, ReflectError>;
    type SerializeStruct = Compound;
    type SerializeStructVariant = ser::Impossible<Value, ReflectError>;

    record_primitive! {
        serialize_bool(bool) => Bool;
        serialize_i8(i8) => Int8;
        serialize_u8(u8) => UInt8;
        serialize_i16(i16) => Int16;
        serialize_u16(u16) => UInt16;
        serialize_i32(i32) => Int32;
        serialize_u32(u32) => UInt32;
        serialize_i64(i64) => Int64;
        serialize_u64(u64) => UInt64;
        serialize_f32(f32) => Float32;
        serialize_f64(f64) => Float64;
        serialize_str(&str) => String;
    }

    fn serialize_char(self, _v: char) -> Result<Value, ReflectError> {
        Err(ReflectError::unsupported("Rust char (ROS char is u8)"))
    }

    fn serialize_bytes(self, _v: &[u8]) -> Result<Value, ReflectError> {
        Err(ReflectError::unsupported("serde bytes"))
    }

    fn serialize_none(self) -> Result<Value, ReflectError> {
        Err(ReflectError::unsupported("Option"))
    }

    fn serialize_some<T: Serialize + ?Sized>(self, _value: &T) -> Result<Value, ReflectError> {
        Err(ReflectError::unsupported("Option"))
    }

    fn serialize_unit(self) -> Result<Value, ReflectError> {
        Err(ReflectError::unsupported("()"))
    }

    fn serialize_unit_struct(self, _name: &'static str) -> Result<Value, ReflectError> {
        Err(ReflectError::unsupported("a unit struct"))
    }

    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<Value, ReflectError> {
        Err(ReflectError::unsupported("an enum"))
    }

    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        value: &T,
    ) -> Result<Value, ReflectError> {
        value.serialize(self)
    }

    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<Value, ReflectError> {
        Err(ReflectError::unsupported("an enum"))
    }

    fn serialize_seq(self, _len: Option<usize>) -> Result<Compound, ReflectError> {
        Ok(Compound {
            kind: CompoundKind::Sequence,
            items: Vec::new(),
        })
    }

    fn serialize_tuple(self, _len: usize) -> Result<Compound, ReflectError> {
        Ok(Compound {
            kind: CompoundKind::Array,
            items: Vec::new(),
        })
    }

    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, ReflectError> {
        Err(ReflectError::unsupported("a tuple struct"))
    }

    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, ReflectError> {
        Err(ReflectError::unsupported("an enum"))
    }

    fn serialize_map(self, _len: Option<usize>) -> Result<Self::SerializeMap, ReflectError> {
        Err(ReflectError::unsupported("a map"))
    }

    fn serialize_struct(self, name: &'static str, _len: usize) -> Result<Compound, ReflectError> {
        Ok(Compound {
            kind: CompoundKind::Struct(name),
            items: Vec::new(),
        })
    }

    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, ReflectError> {
        Err(ReflectError::unsupported("an enum"))
    }
}

impl ser::SerializeSeq for Compound {
    type Ok = Value;
    type Error = ReflectError;

    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), ReflectError> {
        self.push("", value)
    }

    fn end(self) -> Result<Value, ReflectError> {
        Ok(self.finish())
    }
}

impl ser::SerializeTuple for Compound {
    type Ok = Value;
    type Error = ReflectError;

    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), ReflectError> {
        self.push("", value)
    }

    fn end(self) -> Result<Value, ReflectError> {
        Ok(self.finish())
    }
}

impl ser::SerializeStruct for Compound {
    type Ok = Value;
    type Error = ReflectError;

    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), ReflectError> {
        self.push(key, value)
    }

    fn skip_field(&mut self, key: &'static str) -> Result<(), ReflectError> {
        Err(ReflectError(format!(
            "field '{key}' is skipped when serialising: CDR has no optional fields"
        )))
    }

    fn end(self) -> Result<Value, ReflectError> {
        Ok(self.finish())
    }
}
