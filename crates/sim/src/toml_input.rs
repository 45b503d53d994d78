//! Reading TOML input: schema errors with file, line and column from the parser, and range
//! errors located by looking the offending key up in a span-keeping parse of the same text.

use crate::error::{Error, Location, Result};
use auvdive_core::vehicles::ParamError;
use serde::de::DeserializeOwned;
use std::path::Path;
use std::sync::{Arc, OnceLock};

pub mod borrowed;

/// Largest input file accepted \[bytes\]; scenario and vehicle files are a few kB.
pub const MAX_INPUT_BYTES: u64 = 4 * 1024 * 1024;

/// Most characters of an offending token (a key or value) quoted in a schema error.
const MAX_QUOTED_CHARS: usize = 60;

/// The text of one input file and the name it is reported under.
#[derive(Debug, Clone)]
pub struct TomlSource {
    /// File path or `<built-in …>`.
    pub name: String,
    /// Shared by the clones (a scenario keeps its source for its hash).
    content: Arc<Content>,
}

#[derive(Debug)]
struct Content {
    /// The text, encoded from `value` when first read if the source was made from one.
    text: OnceLock<String>,
    /// The parsed form of a generated source (a sweep's run), whose text is only needed for
    /// an error's line or the scenario's hash, which most runs never ask for.
    value: Option<toml::Value>,
}

impl TomlSource {
    /// A source from text.
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> Self {
        Self::of(name, OnceLock::from(text.into()), None)
    }

    /// A source whose text is `table` encoded as TOML, when first read.
    pub fn encoded(name: impl Into<String>, table: toml::Table) -> Self {
        Self::of(name, OnceLock::new(), Some(toml::Value::Table(table)))
    }

    fn of(name: impl Into<String>, text: OnceLock<String>, value: Option<toml::Value>) -> Self {
        Self {
            name: name.into(),
            content: Arc::new(Content { text, value }),
        }
    }

    /// The text.
    pub fn text(&self) -> &str {
        let c = &*self.content;
        c.text.get_or_init(|| {
            // A table encodes whatever it holds (every TOML value has a form, non-finite
            // floats and empty keys included); only a serializer's non-table root can fail.
            c.value.as_ref().map_or_else(String::new, |v| {
                toml::to_string(v).expect("a TOML table always encodes")
            })
        })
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
                    quoted: None,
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
                quoted: None,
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
                quoted: None,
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
            quoted: None,
        })?;
        Ok(Self::new(name, text))
    }

    fn line_col(&self, offset: usize) -> (usize, usize) {
        let text = self.text();
        let before = &text[..offset.min(text.len())];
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
        let doc: toml_edit::Document<String> = self.text().parse().ok()?;
        let mut node = Node::Item(doc.as_item());
        let mut span = None;
        for part in key.split('.') {
            let (next, s) = node.child(part)?;
            span = s.or(span);
            node = next;
        }
        span.map(|s| self.line_col(s.start))
    }

    /// The keys written in the table (or inline table) at the dotted path `table`, in file
    /// order; empty when there is no such table.
    pub fn keys_of(&self, table: &str) -> Vec<String> {
        let Ok(doc) = self.text().parse::<toml_edit::Document<String>>() else {
            return Vec::new();
        };
        let mut node = Node::Item(doc.as_item());
        for part in table.split('.') {
            match node.child(part) {
                Some((next, _)) => node = next,
                None => return Vec::new(),
            }
        }
        use toml_edit::{Item, Value};
        match node {
            Node::Item(Item::Table(t)) | Node::Table(t) => {
                t.iter().map(|(k, _)| k.to_owned()).collect()
            }
            Node::Item(Item::Value(Value::InlineTable(t))) | Node::Value(Value::InlineTable(t)) => {
                t.iter().map(|(k, _)| k.to_owned()).collect()
            }
            _ => Vec::new(),
        }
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
        self.invalid(&key, Shown(e.value), &format!("must be {}", e.requirement))
    }

    /// Require `v` finite.
    pub fn finite(&self, key: &str, v: f64) -> Result<f64> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(key, Shown(v), "must be finite"))
        }
    }

    /// Require `v` finite and > 0.
    pub fn positive(&self, key: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, Shown(v), "must be finite and > 0"))
        }
    }

    /// Require `v` finite and ≥ 0.
    pub fn non_negative(&self, key: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, Shown(v), "must be finite and >= 0"))
        }
    }

    /// Require `lo <= v <= hi`.
    pub fn in_range(&self, key: &str, v: f64, lo: f64, hi: f64) -> Result<f64> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(self.invalid(
                key,
                Shown(v),
                &format!("must be finite and in [{}, {}]", Shown(lo), Shown(hi)),
            ))
        }
    }
}

/// A number as an error message shows it: as written for ordinary magnitudes, in exponent
/// form for the very large and very small (f64's `Display` spells 5e-324 with 323 zeros).
#[derive(Debug, Clone, Copy)]
pub struct Shown(pub f64);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a != 0.0 && a.is_finite() && !(1e-6..1e15).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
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
    // A generated source is read from its value, which is what its text parses to: the text
    // is only written (and parsed) when the value is refused, or its text could exceed the
    // limit below, so that the error is the text's, with its line.
    if let Some(value) = &src.content.value
        && borrowed::text_bound(value) as u64 <= MAX_INPUT_BYTES
        && let Ok(t) = T::deserialize(borrowed::Borrowed(value))
    {
        return Ok(t);
    }
    let text = src.text();
    // Text handed over directly (the Python package, a sweep's generated scenarios, the
    // fuzzer) gets the same limit as a file: the TOML parser holds about 50 bytes per input
    // byte, so a 500 MB text would need 25 GB before any schema check could refuse it.
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Err(Error::Parse {
            location: Location {
                file: src.name.clone(),
                line_col: None,
            },
            message: format!(
                "text is {} bytes; input files are limited to {MAX_INPUT_BYTES} bytes",
                text.len()
            ),
            quoted: None,
        });
    }
    toml::from_str(text).map_err(|e| {
        let span = e.span();
        let line_col = span.as_ref().map(|s| src.line_col(s.start));
        // A file that is not TOML at all (a binary, /proc/self/environ, a credentials file)
        // may be anything: say so, and quote none of it.
        let quoted = span.clone().and_then(|s| text.get(s)).map(token);
        let token = || quoted.clone().filter(|t| !t.is_empty());
        let (message, quoted) = if !looks_like_text(text) {
            (
                "is not a TOML file (it holds control characters); its content is not quoted"
                    .into(),
                None,
            )
        } else if toml::from_str::<toml::Table>(text).is_err() {
            let m = format!(
                "is not valid TOML ({})",
                e.message().trim().replace('\n', "; ")
            );
            // The token only where the lines before it are TOML (a duplicate key, say): a
            // file that is not TOML from its first line on may be anything.
            let start = span.map_or(0, |s| s.start);
            if toml_before(text, start) {
                (m, token())
            } else {
                (format!("{m}; its content is not quoted"), None)
            }
        } else {
            // Valid TOML that does not fit the schema: quote the offending key or value.
            (cut_quoted_string(e.message().trim()), token())
        };
        Error::Parse {
            location: Location {
                file: src.name.clone(),
                line_col,
            },
            message,
            quoted,
        }
    })
}

/// Whether `text` holds only characters a TOML file may: none of the ASCII control
/// characters but tab, line feed and carriage return (TOML allows them nowhere, not even
/// in strings).
fn looks_like_text(text: &str) -> bool {
    !text
        .chars()
        .any(|c| c.is_ascii_control() && !matches!(c, '\t' | '\n' | '\r'))
}

/// Whether the whole lines of `text` before byte `offset` are TOML holding at least one key.
fn toml_before(text: &str, offset: usize) -> bool {
    let end = text.get(..offset).and_then(|t| t.rfind('\n')).unwrap_or(0);
    toml::from_str::<toml::Table>(&text[..end]).is_ok_and(|t| !t.is_empty())
}

/// The first line of an offending span, cut to [`MAX_QUOTED_CHARS`].
fn token(span: &str) -> String {
    let line = span.lines().next().unwrap_or_default().trim();
    match line.char_indices().nth(MAX_QUOTED_CHARS) {
        Some((cut, _)) => format!("{} …", &line[..cut]),
        None => line.to_owned(),
    }
}

/// `message` with a quoted string value (serde's `invalid type: string "…", expected …`)
/// cut to [`MAX_QUOTED_CHARS`]: a value can be megabytes long.
fn cut_quoted_string(message: &str) -> String {
    let (Some(a), Some(b)) = (message.find('"'), message.rfind('"')) else {
        return message.to_owned();
    };
    let inner = &message[a + 1..b.max(a + 1)];
    match inner.char_indices().nth(MAX_QUOTED_CHARS) {
        Some((cut, _)) => format!(
            "{}\"{} …\"{}",
            &message[..a],
            &inner[..cut],
            &message[b + 1..]
        ),
        None => message.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 14 item 18: a subnormal was printed with 300 digits in an error message.
    #[test]
    fn numbers_in_messages_have_a_sane_length() {
        let src = TomlSource::new("x.toml", "v = 5e-324\n");
        let e = src.in_range("v", 5e-324, 1.0, 2.0).unwrap_err().to_string();
        assert!(e.contains("5e-324") && e.len() < 80, "{e}");
        let e = src.in_range("v", 1e308, 0.0, 1.0).unwrap_err().to_string();
        assert!(e.contains("1e308") && e.contains("[0, 1]"), "{e}");
        assert_eq!(Shown(0.25).to_string(), "0.25");
        assert_eq!(Shown(-3.0).to_string(), "-3");
        assert_eq!(Shown(f64::NAN).to_string(), "NaN");
    }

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

    /// Issue 14 item 6: a valid TOML value with a C1 control character (allowed in TOML
    /// strings) is a schema error, not "not a TOML file"; a NUL makes it one.
    #[test]
    fn only_ascii_control_characters_make_a_file_not_toml() {
        #[derive(serde::Deserialize, Debug)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct T {
            a: f64,
        }
        let e = parse_toml::<T>(&TomlSource::new("t.toml", "a = \"\u{85}\"\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("invalid type") && !e.contains("not a TOML file"),
            "{e}"
        );
        let e = parse_toml::<T>(&TomlSource::new("t.toml", "a = 1.0\0\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("is not a TOML file") && !e.contains("1.0"),
            "{e}"
        );
        assert_eq!(
            cut_quoted_string(&format!(
                "invalid type: string \"{}\", expected f64",
                "y".repeat(99)
            )),
            format!(
                "invalid type: string \"{} …\", expected f64",
                "y".repeat(60)
            )
        );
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
