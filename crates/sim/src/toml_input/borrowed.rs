//! A `serde` deserializer over a borrowed [`toml::Value`]: a sweep's run is read from the
//! values set in it without copying them (toml's own deserializer takes a value by move).
//! Its errors are never shown: a value that does not fit is read again from its text, whose
//! error has a line.

use serde::de::value::{BorrowedStrDeserializer, Error, MapDeserializer, SeqDeserializer};
use serde::de::{self, IntoDeserializer, Visitor};
use serde::forward_to_deserialize_any;

/// A borrowed TOML value, read as toml reads an owned one.
#[derive(Debug, Clone, Copy)]
pub struct Borrowed<'a>(pub &'a toml::Value);

impl<'a> IntoDeserializer<'a, Error> for Borrowed<'a> {
    type Deserializer = Self;

    fn into_deserializer(self) -> Self {
        self
    }
}

fn entries<'a>(
    t: &'a toml::Table,
) -> MapDeserializer<
    'a,
    impl Iterator<Item = (BorrowedStrDeserializer<'a, Error>, Borrowed<'a>)>,
    Error,
> {
    MapDeserializer::new(
        t.iter()
            .map(|(k, v)| (BorrowedStrDeserializer::new(k.as_str()), Borrowed(v))),
    )
}

impl<'de> de::Deserializer<'de> for Borrowed<'de> {
    type Error = Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self.0 {
            toml::Value::Boolean(b) => visitor.visit_bool(*b),
            toml::Value::Integer(i) => visitor.visit_i64(*i),
            toml::Value::Float(f) => visitor.visit_f64(*f),
            toml::Value::String(s) => visitor.visit_borrowed_str(s),
            toml::Value::Datetime(d) => visitor.visit_string(d.to_string()),
            toml::Value::Array(a) => {
                let mut seq = SeqDeserializer::new(a.iter().map(Borrowed));
                let v = visitor.visit_seq(&mut seq)?;
                seq.end().map(|()| v)
            }
            toml::Value::Table(t) => {
                let mut map = entries(t);
                let v = visitor.visit_map(&mut map)?;
                map.end().map(|()| v)
            }
        }
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Error> {
        match self.0 {
            toml::Value::String(s) => visitor.visit_enum(s.as_str().into_deserializer()),
            toml::Value::Table(t) if t.len() == 1 => {
                visitor.visit_enum(de::value::MapAccessDeserializer::new(entries(t)))
            }
            _ => Err(de::Error::custom(
                "an enum is a string or a table of one key",
            )),
        }
    }

    // As toml: a value that is there is `Some` (a missing field is `None`).
    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_some(self)
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, Error> {
        visitor.visit_newtype_struct(self)
    }

    forward_to_deserialize_any! {
        bool u8 u16 u32 u64 i8 i16 i32 i64 f32 f64 char str string unit seq bytes byte_buf map
        unit_struct tuple_struct struct tuple ignored_any identifier
    }
}
