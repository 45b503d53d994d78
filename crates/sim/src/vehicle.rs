//! Vehicle files (`vehicles/*.toml`): what a vehicle is, parsed and validated.

use crate::error::Result;
use crate::toml_input::{TomlSource, parse_toml};
use auvdive_core::actuators::{ActuatorParams, ActuatorSet};
use auvdive_core::math::deg2rad;
use auvdive_core::vehicles::{Fossen, FossenParams, Prestero, PresteroParams};
use serde::{Deserialize, Serialize};

/// The built-in vehicle files, embedded in the binary: (name, file text).
pub const BUILTIN_VEHICLES: &[(&str, &str)] = &[
    ("remus100", include_str!("../../../vehicles/remus100.toml")),
    (
        "remus100-fossen",
        include_str!("../../../vehicles/remus100-fossen.toml"),
    ),
];

/// One fin (stern plane or rudder) as written in a vehicle file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FinFile {
    /// Amplitude limit \[deg\].
    pub limit_deg: f64,
    /// Optional rate limit [deg/s].
    #[serde(default)]
    pub rate_limit_deg_s: Option<f64>,
    /// Optional first-order lag \[s\].
    #[serde(default)]
    pub time_constant_s: Option<f64>,
}

/// The propeller as written in a vehicle file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PropellerFile {
    /// Amplitude limit \[rpm\].
    pub limit_rpm: f64,
    /// Optional rate limit [rpm/s].
    #[serde(default)]
    pub rate_limit_rpm_s: Option<f64>,
    /// Optional first-order lag \[s\].
    #[serde(default)]
    pub time_constant_s: Option<f64>,
}

/// The actuator section of a vehicle file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorsFile {
    /// Stern plane δs.
    pub stern_plane: FinFile,
    /// Rudder δr.
    pub rudder: FinFile,
    /// Propeller n.
    pub propeller: PropellerFile,
}

/// A vehicle file, by model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum VehicleFile {
    /// Prestero-form coefficients.
    Prestero {
        /// Vehicle name.
        name: String,
        /// One line on what it is.
        #[serde(default)]
        description: String,
        /// Coefficients.
        hydrodynamics: PresteroParams,
        /// Actuators.
        actuators: ActuatorsFile,
    },
    /// Fossen's PythonVehicleSimulator REMUS 100 (see docs/fossen-remus100.md).
    Fossen {
        /// Vehicle name.
        name: String,
        /// One line on what it is.
        #[serde(default)]
        description: String,
        /// Physical constants.
        parameters: FossenParams,
        /// Actuators.
        actuators: ActuatorsFile,
    },
}

/// `model` alone, read first so the rest is parsed by the model's own document type.
#[derive(Deserialize)]
struct ModelTag {
    model: String,
}

/// A Prestero vehicle file read directly (not through the `model`-tagged enum, whose
/// buffering loses the position of a wrongly typed value).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PresteroDocument {
    #[allow(dead_code)]
    model: String,
    name: String,
    #[serde(default)]
    description: String,
    hydrodynamics: PresteroParams,
    actuators: ActuatorsFile,
}

/// A Fossen vehicle file read directly (see [`PresteroDocument`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FossenDocument {
    #[allow(dead_code)]
    model: String,
    name: String,
    #[serde(default)]
    description: String,
    parameters: FossenParams,
    actuators: ActuatorsFile,
}

impl VehicleFile {
    /// Parse a vehicle file's text. Errors carry the line and column of the offending value
    /// (a type or length error inside the tagged enum would otherwise have none).
    pub fn parse(src: &TomlSource) -> Result<Self> {
        let tag: ModelTag = parse_toml(src)?;
        match tag.model.as_str() {
            "prestero" => {
                let d: PresteroDocument = parse_toml(src)?;
                Ok(Self::Prestero {
                    name: d.name,
                    description: d.description,
                    hydrodynamics: d.hydrodynamics,
                    actuators: d.actuators,
                })
            }
            "fossen" => {
                let d: FossenDocument = parse_toml(src)?;
                Ok(Self::Fossen {
                    name: d.name,
                    description: d.description,
                    parameters: d.parameters,
                    actuators: d.actuators,
                })
            }
            other => Err(src.invalid(
                "model",
                format!("{other:?}"),
                "must be \"prestero\" or \"fossen\"",
            )),
        }
    }

    /// The actuator section, whatever the model.
    pub fn actuators_mut(&mut self) -> &mut ActuatorsFile {
        match self {
            Self::Prestero { actuators, .. } | Self::Fossen { actuators, .. } => actuators,
        }
    }
}

/// The hydrodynamics of a loaded vehicle.
#[derive(Debug, Clone, PartialEq)]
pub enum VehicleModel {
    /// A Prestero-form vehicle.
    Prestero(Prestero),
    /// Fossen's PythonVehicleSimulator REMUS 100.
    Fossen(Fossen),
}

/// A loaded, validated vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// Hydrodynamics.
    pub model: VehicleModel,
    /// The file as parsed (kept so scenarios can override actuators or buoyancy and rebuild).
    pub file: VehicleFile,
}

fn fin(src: &TomlSource, key: &str, f: &FinFile) -> Result<ActuatorParams> {
    // Like the scenario override: a fin past 90 deg is no longer a control surface.
    let limit = src.in_range(&format!("{key}.limit_deg"), f.limit_deg, 1e-3, 90.0)?;
    let rate = f
        .rate_limit_deg_s
        .map(|r| {
            src.positive(&format!("{key}.rate_limit_deg_s"), r)
                .map(deg2rad)
        })
        .transpose()?;
    let tc = f
        .time_constant_s
        .map(|t| src.positive(&format!("{key}.time_constant_s"), t))
        .transpose()?;
    Ok(ActuatorParams {
        limit: deg2rad(limit),
        rate_limit: rate,
        time_constant: tc,
    })
}

/// Build the validated actuator set of `a`; keys are reported under `prefix`.
pub fn actuator_set(src: &TomlSource, prefix: &str, a: &ActuatorsFile) -> Result<ActuatorSet> {
    let p = &a.propeller;
    let propeller = ActuatorParams {
        limit: src.positive(&format!("{prefix}.propeller.limit_rpm"), p.limit_rpm)?,
        rate_limit: p
            .rate_limit_rpm_s
            .map(|r| src.positive(&format!("{prefix}.propeller.rate_limit_rpm_s"), r))
            .transpose()?,
        time_constant: p
            .time_constant_s
            .map(|t| src.positive(&format!("{prefix}.propeller.time_constant_s"), t))
            .transpose()?,
    };
    Ok(ActuatorSet {
        stern_plane: fin(src, &format!("{prefix}.stern_plane"), &a.stern_plane)?,
        rudder: fin(src, &format!("{prefix}.rudder"), &a.rudder)?,
        propeller,
    })
}

impl Vehicle {
    /// Parse and validate a vehicle file's text; `src` names it in errors.
    pub fn from_source(src: &TomlSource) -> Result<Self> {
        Self::from_file(src, VehicleFile::parse(src)?)
    }

    /// Validate an already parsed vehicle file (after a scenario's overrides).
    pub fn from_file(src: &TomlSource, file: VehicleFile) -> Result<Self> {
        match &file {
            VehicleFile::Prestero {
                name,
                description,
                hydrodynamics,
                actuators,
            } => {
                let set = actuator_set(src, "actuators", actuators)?;
                let model = Prestero::new(*hydrodynamics, set)
                    .map_err(|e| src.param_error("hydrodynamics", &e))?;
                Ok(Self {
                    name: name.clone(),
                    description: description.clone(),
                    model: VehicleModel::Prestero(model),
                    file: file.clone(),
                })
            }
            VehicleFile::Fossen {
                name,
                description,
                parameters,
                actuators,
            } => {
                let set = actuator_set(src, "actuators", actuators)?;
                let mut model =
                    Fossen::new(*parameters).map_err(|e| src.param_error("parameters", &e))?;
                model.set_actuators(set);
                Ok(Self {
                    name: name.clone(),
                    description: description.clone(),
                    model: VehicleModel::Fossen(model),
                    file: file.clone(),
                })
            }
        }
    }

    /// A built-in vehicle by name.
    pub fn builtin(name: &str) -> Option<Result<Self>> {
        BUILTIN_VEHICLES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, text)| {
                Self::from_source(&TomlSource::new(format!("<built-in vehicle {n}>"), *text))
            })
    }
}
