//! Reading TOML input: schema errors with file, line and column from the parser, and range
//! errors located by looking the offending key up in a span-keeping parse of the same text.

use crate::error::{Error, Location, Result};
use auvdive_core::vehicles::ParamError;
use serde::de::DeserializeOwned;
use std::path::Path;

/// Largest input file accepted [bytes]; scenario and vehicle files are a few kB.
pub const MAX_INPUT_BYTES: u64 = 4 * 1024 * 1024;

/// Most characters of an offending line quoted in a parse error.
const MAX_QUOTED_CHARS: usize = 160;

/// The text of one input file and the name it is reported under.
#[derive(Debug, Clone)]
pub struct TomlSource {
    /// File path or `<built-in …>`.
    pub name: String,
    /// The text.
    pub text: String,
}

impl TomlSource {
    /// A source from text.
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            text: text.into(),
        }
    }

    /// Read a file: missing, unreadable, too large or non-UTF-8 files are errors naming it.
    pub fn read(path: &Path) -> Result<Self> {
        let name = path.display().to_string();
        let meta = std::fs::metadata(path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                // A missing input is bad input (exit 2), not an I/O failure.
                Error::Parse {
                    location: Location {
                        file: name.clone(),
                        line_col: None,
                    },
                    message: "no such file".to_owned(),
                }
            } else {
                Error::io(path, e)
            }
        })?;
        if !meta.is_file() {
            return Err(Error::Parse {
                location: Location {
                    file: name,
                    line_col: None,
                },
                message: "is not a regular file".to_owned(),
            });
        }
        if meta.len() > MAX_INPUT_BYTES {
            return Err(Error::Parse {
                location: Location {
                    file: name,
                    line_col: None,
                },
                message: format!(
                    "file is {} bytes; input files are limited to {MAX_INPUT_BYTES} bytes",
                    meta.len()
                ),
            });
        }
        // Read at most the limit, whatever the file claims to be (it may grow meanwhile).
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(
            &mut std::io::Read::take(
                std::fs::File::open(path).map_err(|e| Error::io(path, e))?,
                MAX_INPUT_BYTES + 1,
            ),
            &mut bytes,
        )
        .map_err(|e| Error::io(path, e))?;
        let text = String::from_utf8(bytes).map_err(|e| Error::Parse {
            location: Location {
                file: name.clone(),
                line_col: None,
            },
            message: format!("not valid UTF-8 (byte {})", e.utf8_error().valid_up_to()),
        })?;
        Ok(Self { name, text })
    }

    fn line_col(&self, offset: usize) -> (usize, usize) {
        let before = &self.text[..offset.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let col = before
            .rfind('\n')
            .map_or(before.len(), |i| before.len() - i - 1)
            + 1;
        (line, col)
    }

    /// Line and column of a dotted key path (`timing.h`, `controller.schedule.2.t`), if the
    /// key is written in the file.
    pub fn locate(&self, key: &str) -> Option<(usize, usize)> {
        let doc: toml_edit::Document<String> = self.text.parse().ok()?;
        let mut node = Node::Item(doc.as_item());
        let mut span = None;
        for part in key.split('.') {
            let (next, s) = node.child(part)?;
            span = s.or(span);
            node = next;
        }
        span.map(|s| self.line_col(s.start))
    }

    /// The location of `key` in this file.
    pub fn location(&self, key: &str) -> Location {
        Location {
            file: self.name.clone(),
            line_col: self.locate(key),
        }
    }

    /// An out-of-range error for `key` = `value`.
    pub fn invalid(&self, key: &str, value: impl std::fmt::Display, message: &str) -> Error {
        Error::Invalid {
            location: self.location(key),
            key: key.to_owned(),
            value: value.to_string(),
            message: message.to_owned(),
        }
    }

    /// A core [`ParamError`] reported under `prefix.name`.
    pub fn param_error(&self, prefix: &str, e: &ParamError) -> Error {
        let key = if prefix.is_empty() {
            e.name.to_owned()
        } else {
            format!("{prefix}.{}", e.name)
        };
        self.invalid(&key, e.value, &format!("must be {}", e.requirement))
    }

    /// Require `v` finite.
    pub fn finite(&self, key: &str, v: f64) -> Result<f64> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(key, v, "must be finite"))
        }
    }

    /// Require `v` finite and > 0.
    pub fn positive(&self, key: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, v, "must be finite and > 0"))
        }
    }

    /// Require `v` finite and ≥ 0.
    pub fn non_negative(&self, key: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, v, "must be finite and >= 0"))
        }
    }

    /// Require `lo <= v <= hi`.
    pub fn in_range(&self, key: &str, v: f64, lo: f64, hi: f64) -> Result<f64> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(self.invalid(key, v, &format!("must be finite and in [{lo}, {hi}]")))
        }
    }
}

/// A position in a parsed TOML document.
#[derive(Clone, Copy)]
enum Node<'a> {
    Item(&'a toml_edit::Item),
    Table(&'a toml_edit::Table),
    Value(&'a toml_edit::Value),
}

type Span = Option<std::ops::Range<usize>>;

impl<'a> Node<'a> {
    fn child(&self, part: &str) -> Option<(Node<'a>, Span)> {
        use toml_edit::{Item, Value};
        let index = part.parse::<usize>().ok();
        match (*self, index) {
            (Node::Item(Item::Table(t)) | Node::Table(t), None) => t
                .get_key_value(part)
                .map(|(k, v)| (Node::Item(v), k.span())),
            (
                Node::Item(Item::Value(Value::InlineTable(t))) | Node::Value(Value::InlineTable(t)),
                None,
            ) => t
                .get_key_value(part)
                .and_then(|(k, v)| v.as_value().map(|v| (Node::Value(v), k.span()))),
            (Node::Item(Item::ArrayOfTables(a)), Some(i)) => {
                a.get(i).map(|t| (Node::Table(t), t.span()))
            }
            (Node::Item(Item::Value(Value::Array(a))) | Node::Value(Value::Array(a)), Some(i)) => {
                a.get(i).map(|v| (Node::Value(v), v.span()))
            }
            _ => None,
        }
    }
}

/// Deserialize `src` into `T`; schema errors carry the parser's line, column and message.
pub fn parse_toml<T: DeserializeOwned>(src: &TomlSource) -> Result<T> {
    // Text handed over directly (the Python package, a sweep's generated scenarios, the
    // fuzzer) gets the same limit as a file: the TOML parser holds about 50 bytes per input
    // byte, so a 500 MB text would need 25 GB before any schema check could refuse it.
    if src.text.len() as u64 > MAX_INPUT_BYTES {
        return Err(Error::Parse {
            location: Location {
                file: src.name.clone(),
                line_col: None,
            },
            message: format!(
                "text is {} bytes; input files are limited to {MAX_INPUT_BYTES} bytes",
                src.text.len()
            ),
        });
    }
    toml::from_str(&src.text).map_err(|e| {
        let line_col = e.span().map(|s| src.line_col(s.start));
        let mut message = e.message().trim().to_owned();
        // Quote the offending line, so the message shows the key and value as written.
        if let Some((line, _)) = line_col
            && let Some(text) = src.text.lines().nth(line - 1)
            && !text.trim().is_empty()
        {
            let text = text.trim();
            // A data line can be megabytes long; the start shows where it is.
            match text.char_indices().nth(MAX_QUOTED_CHARS) {
                Some((cut, _)) => message.push_str(&format!(" (at `{} …`)", &text[..cut])),
                None => message.push_str(&format!(" (at `{text}`)")),
            }
        }
        Error::Parse {
            location: Location {
                file: src.name.clone(),
                line_col,
            },
            message,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locates_nested_keys_and_array_entries() {
        let src = TomlSource::new(
            "x.toml",
            "name = \"a\"\n[timing]\nh = 0.01\n\n[[controller.schedule]]\nt = 0\n[[controller.schedule]]\nt = 5\n",
        );
        assert_eq!(src.locate("timing.h"), Some((3, 1)));
        assert_eq!(src.locate("name"), Some((1, 1)));
        assert_eq!(src.locate("controller.schedule.1.t"), Some((8, 1)));
        assert_eq!(src.locate("missing.key"), None);
    }

    #[test]
    fn schema_errors_name_the_line() {
        #[derive(serde::Deserialize, Debug)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct T {
            a: f64,
        }
        let src = TomlSource::new("t.toml", "a = 1.0\nbee = 2\n");
        let e = parse_toml::<T>(&src).unwrap_err().to_string();
        assert!(e.starts_with("t.toml:2:"), "{e}");
        assert!(e.contains("bee"), "{e}");
    }
}
