//! Writing an `.fmu`: the zip of `modelDescription.xml`, this platform's shared library and
//! the scenario as resources (`auvdive fmu`).

use crate::description::{MODEL_IDENTIFIER, model_description};
use crate::variables::{FmuKind, variables};
use auvdive_sim::error::{Error, Location, Result};
use auvdive_sim::scenario::Scenario;
use auvdive_sim::toml_input::TomlSource;
use std::collections::HashSet;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The scenario inside an FMU: `resources/scenario.toml`.
pub const SCENARIO_RESOURCE: &str = "scenario.toml";
/// The vehicle inside an FMU: `resources/vehicle.toml` (the scenario names no file of its
/// own; the library gives this text as the vehicle).
pub const VEHICLE_RESOURCE: &str = "vehicle.toml";

/// The FMI platform tuple of this build (`x86_64-linux`, `aarch64-darwin`, ...).
pub fn platform_tuple() -> String {
    let os = match std::env::consts::OS {
        "macos" => "darwin",
        "windows" => "windows",
        other => other,
    };
    format!("{}-{os}", std::env::consts::ARCH)
}

/// The file name of this platform's shared libraries for `stem` (`libauvdive_fmi.so`).
fn library_file(stem: &str) -> String {
    format!(
        "{}{stem}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

/// Where `auvdive fmu` looks for the FMU library when none is given: beside the running
/// executable (where `cargo build` puts both), then in its `deps/` directory.
pub fn default_library() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    let dir = exe.parent()?;
    let name = library_file("auvdive_fmi");
    [dir.join(&name), dir.join("deps").join(&name)]
        .into_iter()
        .find(|p| p.is_file())
}

/// The instantiation token of a `kind` FMU of a scenario with `hash`: the library reads the
/// kind from it and refuses resources whose hash differs.
pub fn token(kind: FmuKind, hash: &str) -> String {
    format!("auvdive:{}:{hash}", kind.name())
}

/// The kind and scenario hash in a token.
pub fn parse_token(token: &str) -> Option<(FmuKind, &str)> {
    let rest = token.strip_prefix("auvdive:")?;
    let (kind, hash) = rest.split_once(':')?;
    Some((FmuKind::parse(kind)?, hash))
}

/// The scenario of the resources' texts (as the library loads it).
pub fn load_resources(scenario_text: &str, vehicle_text: &str) -> Result<Scenario> {
    Scenario::from_texts(
        &TomlSource::new(format!("resources/{SCENARIO_RESOURCE}"), scenario_text),
        &TomlSource::new(format!("resources/{VEHICLE_RESOURCE}"), vehicle_text),
    )
}

/// Write `resources/` of a `kind` FMU of `scenario` into `dir` and return the instantiation
/// token (for tools that load the library without the zip, such as the step-cost example).
pub fn write_resources(scenario: &Scenario, kind: FmuKind, dir: &Path) -> Result<String> {
    let (scenario_text, vehicle_text) = scenario.to_texts()?;
    for (name, text) in [
        (SCENARIO_RESOURCE, &scenario_text),
        (VEHICLE_RESOURCE, &vehicle_text),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| Error::io(&path, e))?;
    }
    Ok(token(
        kind,
        load_resources(&scenario_text, &vehicle_text)?.hash(),
    ))
}

fn refuse(scenario: &Scenario, key: &str, value: &str, message: &str) -> Error {
    Error::Invalid {
        location: Location {
            file: scenario.source.clone(),
            line_col: None,
        },
        key: key.into(),
        value: value.into(),
        message: message.into(),
    }
}

/// What a `kind` FMU cannot carry of `scenario`.
fn check_kind(scenario: &Scenario, kind: FmuKind) -> Result<()> {
    let fallbacks = scenario.fallbacks;
    let has_fallbacks = fallbacks.depth_dead_reckoning.is_some() || fallbacks.surface.is_some();
    if kind == FmuKind::Controller && has_fallbacks {
        return Err(refuse(
            scenario,
            "fallbacks",
            "{..}",
            "a controller FMU has no plant for the supervisor's fallbacks to watch; remove \
             [fallbacks] or export --what closed-loop",
        ));
    }
    if kind == FmuKind::Vehicle && !scenario.faults.is_empty() {
        return Err(refuse(
            scenario,
            "faults",
            "[..]",
            "a vehicle FMU takes its commands from the master, where faults belong; remove \
             [[faults]] or export --what closed-loop",
        ));
    }
    Ok(())
}

/// Write a `kind` FMU of `scenario` to `out` with the shared library `library`
/// (`libauvdive_fmi.so` of this build). Nothing is left at `out` on failure.
pub fn write_fmu(scenario: &Scenario, kind: FmuKind, library: &Path, out: &Path) -> Result<()> {
    check_kind(scenario, kind)?;
    let (scenario_text, vehicle_text) = scenario.to_texts()?;
    let inside = load_resources(&scenario_text, &vehicle_text)?;
    let vars = variables(kind, &inside);
    let mut names = HashSet::new();
    if let Some(v) = vars.iter().find(|v| !names.insert(v.name.as_str())) {
        return Err(refuse(
            scenario,
            "controller",
            &v.name,
            "gives two FMU variables the same name",
        ));
    }
    let xml = model_description(kind, &inside, &vars, &token(kind, inside.hash()));
    let lib = std::fs::read(library).map_err(|e| Error::io(library, e))?;
    let bytes = zip_fmu(&[
        ("modelDescription.xml", xml.as_bytes()),
        (
            &format!(
                "binaries/{}/{MODEL_IDENTIFIER}{}",
                platform_tuple(),
                std::env::consts::DLL_SUFFIX
            ),
            &lib,
        ),
        (
            &format!("resources/{SCENARIO_RESOURCE}"),
            scenario_text.as_bytes(),
        ),
        (
            &format!("resources/{VEHICLE_RESOURCE}"),
            vehicle_text.as_bytes(),
        ),
    ])
    .map_err(|e| Error::io(out, e))?;
    auvdive_sim::output::write_atomic(out, &bytes)
}

/// The zip of `files` (deflated, fixed timestamps: the same FMU gives the same bytes).
fn zip_fmu(files: &[(&str, &[u8])]) -> std::io::Result<Vec<u8>> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, bytes) in files {
        zip.start_file(*name, options)
            .map_err(std::io::Error::other)?;
        zip.write_all(bytes)?;
    }
    let cursor = zip.finish().map_err(std::io::Error::other)?;
    Ok(cursor.into_inner())
}
