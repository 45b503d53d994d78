//! `--set KEY=VALUE`: one value of a scenario changed on the command line, by the key paths
//! sweeps use, then validated like the file.

use super::{GivenVehicle, Scenario};
use crate::error::{Error, Location, Result};
use crate::key_path::{KeyPath, Target, set};
use crate::toml_input::{TomlSource, parse_toml};
use std::path::Path;

/// One `--set KEY=VALUE`.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// Where the value goes.
    pub key: KeyPath,
    /// The value: TOML (`0.3`, `true`, `"lqr"`, `{ kind = "constant", z = 5.0 }`), or else the
    /// text as a string (`lqr`).
    pub value: toml::Value,
    /// As given.
    pub text: String,
}

fn refused(text: &str, key: &str, message: String) -> Error {
    Error::Invalid {
        location: Location {
            file: "--set".into(),
            line_col: None,
        },
        key: key.into(),
        value: text.chars().take(60).collect(),
        message,
    }
}

impl Override {
    /// Parse `KEY=VALUE`.
    pub fn parse(text: &str) -> Result<Self> {
        let Some((key, value)) = text.split_once('=') else {
            return Err(refused(
                text,
                "--set",
                "must be KEY=VALUE, e.g. controller.gains.k1=0.3".into(),
            ));
        };
        let key = key.trim();
        let path = KeyPath::parse(key).map_err(|m| refused(text, key, m))?;
        if path.target == Target::Vehicle {
            return Err(refused(
                text,
                key,
                "--set changes the scenario; to change the vehicle, set a vehicle builtin or \
                 file (vehicle.builtin=..., vehicle.file=...) or a scenario key under [vehicle]"
                    .into(),
            ));
        }
        let value = value.trim();
        let value = toml::from_str::<toml::Table>(&format!("v = {value}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(value.to_owned()));
        Ok(Self {
            key: path,
            value,
            text: text.to_owned(),
        })
    }
}

impl Scenario {
    /// The scenario `arg` names, as the CLI and Python take it: a path when such a file
    /// exists, else a built-in name; `overrides` applied. Neither gets the closest built-in
    /// name as a suggestion.
    pub fn from_arg(arg: &str, overrides: &[Override]) -> Result<Self> {
        let path = Path::new(arg);
        let (src, dir) = match (path.exists(), Self::builtin_source(arg)) {
            (false, Some(src)) => (src, Path::new(".").to_path_buf()),
            (false, None) => return Err(not_found(arg)),
            (true, _) => (
                TomlSource::read(path)?,
                path.parent().map(Path::to_path_buf).unwrap_or_default(),
            ),
        };
        Self::from_source_with(&src, &dir, overrides)
    }

    /// The scenario of `src` with `overrides` applied in order, validated as a whole like a
    /// file. Its source names the overrides, and its hash covers them.
    pub fn from_source_with(src: &TomlSource, dir: &Path, overrides: &[Override]) -> Result<Self> {
        Self::from_source_with_vehicle(src, dir, overrides, None)
    }

    /// [`Self::from_source_with`] with the vehicle file's text given (an FMU's resources).
    pub fn from_source_with_vehicle(
        src: &TomlSource,
        dir: &Path,
        overrides: &[Override],
        vehicle: Option<&TomlSource>,
    ) -> Result<Self> {
        let load = |src: &TomlSource| {
            let file = parse_toml(src)?;
            Self::from_file_with_vehicle(src, dir, file, vehicle.map(GivenVehicle::Text))
        };
        if overrides.is_empty() {
            return load(src).map(|s| s.with_notes(src));
        }
        let table: toml::Table = parse_toml(src)?;
        let mut root = toml::Value::Table(table);
        for o in overrides {
            let key = o.key.clone().resolve_flat_gains(&root);
            set(&mut root, &key.parts, o.value.clone())
                .map_err(|m| refused(&o.text, &o.key.full, m))?;
        }
        let text = toml::to_string(&root).map_err(|e| {
            refused(
                &overrides[0].text,
                &overrides[0].key.full,
                format!("cannot be encoded: {e}"),
            )
        })?;
        let sets: Vec<&str> = overrides.iter().map(|o| o.text.as_str()).collect();
        let changed = TomlSource::new(format!("{} --set {}", src.name, sets.join(" --set ")), text);
        // A line and column of the re-encoded text would point nowhere the user can look.
        load(&changed).map(|s| s.with_notes(src)).map_err(|mut e| {
            if let Error::Parse { location, .. } | Error::Invalid { location, .. } = &mut e
                && location.file == changed.name
            {
                location.line_col = None;
            }
            e
        })
    }
}

/// Neither a file nor a built-in name: say which built-in name was probably meant.
fn not_found(arg: &str) -> Error {
    let names: Vec<&str> = super::BUILTIN_SCENARIOS.iter().map(|(n, _)| *n).collect();
    let hint = crate::suggest::closest(arg, names.iter().copied()).map_or(String::new(), |n| {
        format!("did you mean the built-in scenario `{n}`? ")
    });
    Error::Parse {
        location: Location {
            file: arg.into(),
            line_col: None,
        },
        message: format!(
            "no such file, and no built-in scenario of that name; {hint}(built-in: {}; \
             `auvdive list` describes them)",
            names.join(", ")
        ),
        quoted: None,
    }
}
