//! A `serde` deserializer over a borrowed [`toml::Value`]: a sweep's run is read from the
//! values set in it without copying them. What it accepts, it reads as `toml::from_str` reads
//! the value's text; whatever that reader treats in a way of its own (a datetime, an enum
//! written as a table) it refuses. Its errors are never shown: a value it refuses is read
//! again from its text, whose error (or success) is the text's.

use serde::de::value::{BorrowedStrDeserializer, Error, MapDeserializer, SeqDeserializer};
use serde::de::{self, IntoDeserializer, Visitor};
use serde::forward_to_deserialize_any;

/// A borrowed TOML value, read as its text would be.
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
            // The text writes every NaN as `nan`, which reads back as the one quiet NaN.
            toml::Value::Float(f) if f.is_nan() => visitor.visit_f64(f64::NAN),
            toml::Value::Float(f) => visitor.visit_f64(*f),
            toml::Value::String(s) => visitor.visit_borrowed_str(s),
            // The text's reader offers a datetime as a map of its own, which no field of ours
            // takes: leave it (and its message) to the text.
            toml::Value::Datetime(_) => Err(de::Error::custom("a datetime")),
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
            // The text's reader checks a table variant's keys its own way: leave it the text.
            _ => Err(de::Error::custom("an enum that is not a string")),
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

/// At most how many bytes `v`, a table, takes as TOML text: a bound cheap enough to take
/// before every run, so that a generated source over the input limit is refused as its text
/// would be without writing the text of every run that is not.
pub fn text_bound(v: &toml::Value) -> usize {
    bound(v, 0)
}

/// A string or key written quoted, every byte escaped (`\uXXXX` is the longest escape).
fn quoted(len: usize) -> usize {
    2 + 6 * len
}

/// The bound of `v` under a table path that takes `path` bytes (every nested table and
/// every table of an array repeats it in its header).
fn bound(v: &toml::Value, path: usize) -> usize {
    match v {
        toml::Value::String(s) => quoted(s.len()),
        toml::Value::Array(a) => 2 + a.iter().map(|e| bound(e, path) + 2).sum::<usize>(),
        toml::Value::Table(t) => {
            // A header `[[path]]`, a blank line, or `{ … }` when inline.
            path + 8
                + t.iter()
                    .map(|(k, e)| {
                        let k = quoted(k.len());
                        k + 4 + bound(e, path + k + 1)
                    })
                    .sum::<usize>()
        }
        // The longest float (`-1.7976931348623157e308`), integer or datetime.
        _ => 40,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[test]
    fn what_the_texts_reader_treats_its_own_way_is_left_to_it() {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct S {
            name: String,
        }
        let datetime: toml::Value = toml::from_str("name = 1979-05-27").unwrap();
        assert!(S::deserialize(Borrowed(&datetime)).is_err());
        assert!(toml::from_str::<S>("name = 1979-05-27").is_err());
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        enum E {
            A { x: f64 },
        }
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct T {
            e: E,
        }
        let table: toml::Value = toml::from_str("e = { A = { x = 1.0 } }").unwrap();
        assert!(T::deserialize(Borrowed(&table)).is_err());
    }

    #[test]
    fn a_nan_reads_as_its_text_reads_it() {
        #[derive(Debug, serde::Deserialize)]
        struct S {
            x: f64,
        }
        let odd = f64::from_bits(0xfff8_0000_0000_0001);
        let mut t = toml::Table::new();
        t.insert("x".into(), toml::Value::Float(odd));
        let value = toml::Value::Table(t);
        let text = toml::to_string(&value).unwrap();
        let from_text: S = toml::from_str(&text).unwrap();
        let from_value = S::deserialize(Borrowed(&value)).unwrap();
        assert_eq!(from_value.x.to_bits(), from_text.x.to_bits(), "{text}");
    }
}
