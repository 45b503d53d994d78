//! A scenario as two self-contained TOML texts and back: the scenario with every default
//! written out (and any `--set` applied) and its vehicle. What an FMU carries as resources
//! and what a pickled Python scenario holds.

use super::file::ScenarioFile;
use super::{GivenVehicle, Scenario};
use crate::error::{Error, Location, Result};
use crate::toml_input::{TomlSource, parse_toml};
use std::path::Path;

/// The file names [`Scenario::write_standalone`] writes.
pub const STANDALONE_SCENARIO: &str = "scenario.toml";
/// See [`STANDALONE_SCENARIO`].
pub const STANDALONE_VEHICLE: &str = "vehicle.toml";

fn not_encodable(s: &Scenario, what: &str, e: toml::ser::Error) -> Error {
    Error::Invalid {
        location: Location {
            file: s.source.clone(),
            line_col: None,
        },
        key: what.into(),
        value: "{..}".into(),
        message: format!("cannot be encoded as TOML: {e}"),
    }
}

impl Scenario {
    /// The scenario text (every default written out) and the vehicle file's text as read, which
    /// [`Self::from_texts`] reads back as this scenario (checked: the round trip gives equal
    /// files, else an error).
    pub fn to_texts(&self) -> Result<(String, String)> {
        let scenario =
            toml::to_string(&self.file).map_err(|e| not_encodable(self, "scenario", e))?;
        let vehicle = self.vehicle_text.clone();
        let back = Self::from_texts(
            &TomlSource::new(self.source.clone(), scenario.as_str()),
            &TomlSource::new(self.vehicle.name.clone(), vehicle.as_str()),
        )?;
        if back.file != self.file || back.vehicle.file != self.vehicle.file {
            return Err(Error::Invalid {
                location: Location {
                    file: self.source.clone(),
                    line_col: None,
                },
                key: "scenario".into(),
                value: "{..}".into(),
                message: "does not read back the same from its TOML text (a bug: please \
                          report it)"
                    .into(),
            });
        }
        Ok((scenario, vehicle))
    }

    /// The scenario as two files that run on their own: `scenario.toml` naming `vehicle.toml`
    /// beside it, written into `dir` (what a replayed sweep run leaves, so that one case of a
    /// Monte Carlo can be edited, trimmed and run again).
    pub fn write_standalone(&self, dir: &Path) -> Result<()> {
        let mut file = self.file.clone();
        file.vehicle.builtin = None;
        file.vehicle.file = Some(STANDALONE_VEHICLE.into());
        let scenario = toml::to_string(&file).map_err(|e| not_encodable(self, "scenario", e))?;
        crate::output::write_atomic(&dir.join(STANDALONE_VEHICLE), self.vehicle_text.as_bytes())?;
        crate::output::write_atomic(&dir.join(STANDALONE_SCENARIO), scenario.as_bytes())
    }

    /// The scenario of `scenario` with the vehicle `vehicle` (whatever vehicle the text names).
    pub fn from_texts(scenario: &TomlSource, vehicle: &TomlSource) -> Result<Self> {
        let file: ScenarioFile = parse_toml(scenario)?;
        let vehicle = Some(GivenVehicle::Text(vehicle));
        Self::from_file_with_vehicle(scenario, Path::new("."), file, vehicle)
    }
}
