//! How [`NnBacksteppingRobustGains`] reads from a file: the six tables
//! (`design = { k1 = 0.4 }`, or `[controller.gains.design]`), and, deprecated, any field
//! directly under the gains (`k1 = 0.4`, the form of earlier releases). Both may be mixed (a
//! sweep setting a flat key over a file with tables); one field given both ways is an error.
//! Unknown keys are errors. Nothing is allocated: keys are matched as they are read.

use super::NnBacksteppingRobustGains;
use core::fmt;
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, Visitor};

// One bit per field in [`Seen`].
const _: () = {
    let tables = NnBacksteppingRobustGains::TABLES;
    let mut t = 0;
    while t < tables.len() {
        assert!(tables[t].1.len() <= 32);
        t += 1;
    }
    assert!(tables.len() <= 8);
};

impl<'de> serde::Deserialize<'de> for NnBacksteppingRobustGains {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut gains = Self::default();
        let mut seen = Seen::default();
        d.deserialize_map(Table {
            within: None,
            gains: &mut gains,
            seen: &mut seen,
        })?;
        Ok(gains)
    }
}

/// Which fields were given so far, one bit per (table, field).
#[derive(Default)]
struct Seen([u32; 8]);

impl Seen {
    /// Mark a field; false if it was given before.
    fn mark(&mut self, table: usize, field: usize) -> bool {
        let bit = 1 << field;
        let fresh = self.0[table] & bit == 0;
        self.0[table] |= bit;
        fresh
    }
}

/// A key of the gains: a table, or a field (of the table being read, or flat).
enum Key {
    Table(usize),
    Field(usize, usize),
}

/// Reads a key in the table `within` (`None`: the top level).
struct KeySeed(Option<usize>);

impl<'de> DeserializeSeed<'de> for KeySeed {
    type Value = Key;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Key, D::Error> {
        d.deserialize_str(self)
    }
}

impl Visitor<'_> for KeySeed {
    type Value = Key;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a gains key")
    }

    fn visit_str<E: de::Error>(self, key: &str) -> Result<Key, E> {
        let tables = NnBacksteppingRobustGains::TABLES;
        let field = tables
            .iter()
            .enumerate()
            .find_map(|(t, (_, fields))| fields.iter().position(|f| *f == key).map(|f| (t, f)));
        match (self.0, field) {
            (Some(within), Some((t, f))) if t == within => Ok(Key::Field(t, f)),
            (Some(within), Some((t, _))) => Err(E::custom(format_args!(
                "unknown key `{key}` in the gains' `{}` table: it belongs in `{}`",
                tables[within].0, tables[t].0
            ))),
            (Some(within), None) => Err(E::unknown_field(key, tables[within].1)),
            (None, _) => {
                if let Some(t) = NnBacksteppingRobustGains::TABLE_NAMES
                    .iter()
                    .position(|n| *n == key)
                {
                    return Ok(Key::Table(t));
                }
                field
                    .map(|(t, f)| Key::Field(t, f))
                    .ok_or_else(|| E::unknown_field(key, NnBacksteppingRobustGains::TABLE_NAMES))
            }
        }
    }
}

/// Reads one table (or the top level) into the gains.
struct Table<'a> {
    within: Option<usize>,
    gains: &'a mut NnBacksteppingRobustGains,
    seen: &'a mut Seen,
}

impl<'de> DeserializeSeed<'de> for Table<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for Table<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a table of gains")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let tables = NnBacksteppingRobustGains::TABLES;
        while let Some(key) = map.next_key_seed(KeySeed(self.within))? {
            match key {
                Key::Table(t) => map.next_value_seed(Table {
                    within: Some(t),
                    gains: self.gains,
                    seen: self.seen,
                })?,
                Key::Field(t, f) => {
                    if !self.seen.mark(t, f) {
                        return Err(de::Error::custom(format_args!(
                            "`{}` is given twice: as a flat key and in the `{}` table (give \
                             it once, in the table)",
                            tables[t].1[f], tables[t].0
                        )));
                    }
                    map.next_value_seed(Field {
                        table: t,
                        field: f,
                        gains: self.gains,
                    })?
                }
            }
        }
        Ok(())
    }
}

/// Reads one field's value into the gains.
struct Field<'a> {
    table: usize,
    field: usize,
    gains: &'a mut NnBacksteppingRobustGains,
}

impl<'de> DeserializeSeed<'de> for Field<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        let (table, fields) = NnBacksteppingRobustGains::TABLES[self.table];
        self.gains
            .set_field(self.table, self.field, d)
            .map_err(|e| {
                de::Error::custom(format_args!("gains `{table}.{}`: {e}", fields[self.field]))
            })
    }
}
