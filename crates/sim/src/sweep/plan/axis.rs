//! Grid axes: a `linspace` or a list of values for one key, and the few checked up front.

use super::*;

/// The values of a grid axis. A `linspace` is kept as its three numbers and each value computed
/// when asked for: a 10-million-point axis would otherwise be 10 million `toml::Value`s
/// (hundreds of MB) before the first run.
#[derive(Debug, Clone, PartialEq)]
pub enum AxisValues {
    /// Written out in the file (TOML scalars).
    List(Vec<toml::Value>),
    /// `n` evenly spaced floats from `start` to `stop`, both included.
    Linspace {
        /// First value.
        start: f64,
        /// Last value.
        stop: f64,
        /// Number of values (≥ 1).
        n: u64,
    },
}

impl serde::Serialize for AxisValues {
    /// A list as its values; a linspace as `{"linspace": {start, stop, n}}` (its values would
    /// be up to 10 million numbers in summary.json).
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        match self {
            Self::List(v) => v.serialize(s),
            Self::Linspace { start, stop, n } => {
                let mut m = s.serialize_map(Some(1))?;
                m.serialize_entry(
                    "linspace",
                    &crate::sweep::file::Linspace {
                        start: *start,
                        stop: *stop,
                        n: *n,
                    },
                )?;
                m.end()
            }
        }
    }
}

/// Most values of one axis validated as scenarios before any run; a longer axis is checked at
/// this many evenly spaced values, both ends included (each run still validates its own
/// scenario, so a value that fails later is an `invalid` row, never a bad run).
pub const MAX_CHECKED_PER_AXIS: u64 = 1_000;

/// One grid axis, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Where it applies.
    pub key: KeyPath,
    /// Its values.
    pub values: AxisValues,
}

impl Axis {
    /// Number of values.
    pub fn len(&self) -> u64 {
        match &self.values {
            AxisValues::List(v) => v.len() as u64,
            AxisValues::Linspace { n, .. } => *n,
        }
    }

    /// Never true for a validated axis (it has at least one value).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Value `j` (< [`Self::len`]).
    pub fn value(&self, j: u64) -> toml::Value {
        match &self.values {
            AxisValues::List(v) => v[j as usize].clone(),
            AxisValues::Linspace { start, stop, n } => toml::Value::Float(if *n == 1 {
                *start
            } else if j + 1 == *n {
                // Exactly the written end, not start + (stop − start)·1 rounded.
                *stop
            } else {
                start + (stop - start) * j as f64 / (n - 1) as f64
            }),
        }
    }

    /// The indices validated before any run: all when there are at most
    /// [`MAX_CHECKED_PER_AXIS`], else that many evenly spaced ones including both ends.
    pub fn checked_indices(&self) -> impl Iterator<Item = u64> + use<> {
        let n = self.len();
        let m = n.min(MAX_CHECKED_PER_AXIS);
        (0..m).map(move |k| if m == n { k } else { k * (n - 1) / (m - 1) })
    }
}

pub(super) fn axis(src: &TomlSource, a: usize, g: &GridAxis) -> Result<Axis> {
    let key = KeyPath::parse(&g.key)
        .map_err(|m| src.invalid(&format!("grid.{a}.key"), format!("{:?}", g.key), &m))?;
    let values = match (&g.values, &g.linspace) {
        (Some(v), None) => {
            if v.is_empty() {
                return Err(src.invalid(&format!("grid.{a}.values"), "[]", "must not be empty"));
            }
            for (j, x) in v.iter().enumerate() {
                let k = format!("grid.{a}.values.{j}");
                match x {
                    toml::Value::Float(f) => {
                        src.finite(&k, *f)?;
                    }
                    // A table replaces a whole section (e.g. `controller` = { kind = ... }).
                    toml::Value::Integer(_)
                    | toml::Value::String(_)
                    | toml::Value::Boolean(_)
                    | toml::Value::Table(_) => {}
                    other => {
                        return Err(src.invalid(
                            &k,
                            other,
                            "must be a float, integer, string, boolean or table",
                        ));
                    }
                }
                if v[..j].contains(x) {
                    return Err(src.invalid(&k, x, "appears twice in this axis"));
                }
            }
            AxisValues::List(v.clone())
        }
        (None, Some(l)) => {
            let k = format!("grid.{a}.linspace");
            src.finite(&format!("{k}.start"), l.start)?;
            src.finite(&format!("{k}.stop"), l.stop)?;
            if l.n == 0 || l.n > MAX_RUNS {
                return Err(src.invalid(
                    &format!("{k}.n"),
                    l.n,
                    &format!("must be in [1, {MAX_RUNS}]"),
                ));
            }
            if l.n > 1 && l.start == l.stop {
                return Err(src.invalid(
                    &format!("{k}.stop"),
                    l.stop,
                    "must differ from start when n > 1",
                ));
            }
            AxisValues::Linspace {
                start: l.start,
                stop: l.stop,
                n: l.n,
            }
        }
        _ => {
            return Err(src.invalid(
                &format!("grid.{a}"),
                format!("{:?}", g.key),
                "needs exactly one of `values` or `linspace`",
            ));
        }
    };
    Ok(Axis { key, values })
}
