//! `[vehicle]`: the built-in or file vehicle, and the scenario's overrides of its fins and
//! buoyancy.

use super::*;
use crate::scenario::file::VehicleSection;

pub(super) fn apply_fin_override(
    src: &TomlSource,
    key: &str,
    fin: &mut FinFile,
    o: &FinOverride,
) -> Result<()> {
    if o.unlimited && o.limit_deg.is_some() {
        return Err(src.invalid(
            &format!("{key}.unlimited"),
            true,
            "cannot be combined with limit_deg",
        ));
    }
    if let Some(l) = o.limit_deg {
        fin.limit_deg = src.in_range(&format!("{key}.limit_deg"), l, 1e-3, 90.0)?;
    }
    if let Some(r) = o.rate_limit_deg_s {
        fin.rate_limit_deg_s = Some(src.positive(&format!("{key}.rate_limit_deg_s"), r)?);
    }
    if let Some(t) = o.time_constant_s {
        fin.time_constant_s = Some(src.positive(&format!("{key}.time_constant_s"), t)?);
    }
    Ok(())
}

/// The vehicle a scenario is given instead of the one its `[vehicle]` section names.
#[derive(Debug, Clone, Copy)]
pub enum GivenVehicle<'a> {
    /// A vehicle file's text (a sweep's perturbed copy, an FMU's resource).
    Text(&'a TomlSource),
    /// A text and its file, already parsed and checked on its own: a sweep's many runs over
    /// one vehicle read it once.
    Parsed(&'a TomlSource, &'a crate::vehicle::VehicleFile),
}

/// The vehicle with the scenario's overrides, and the vehicle file's text (for the hash).
pub(super) fn vehicle(
    src: &TomlSource,
    dir: &Path,
    f: &ScenarioFile,
    given: Option<GivenVehicle<'_>>,
) -> Result<(Vehicle, String)> {
    let v = &f.vehicle;
    let (vsrc, mut vfile) = match given {
        Some(GivenVehicle::Parsed(vsrc, vfile)) => (vsrc.clone(), vfile.clone()),
        given => {
            let text = match given {
                Some(GivenVehicle::Text(t)) => Some(t),
                _ => None,
            };
            let vsrc = vehicle_source(src, dir, v, text)?;
            let vfile = VehicleFile::parse(&vsrc)?;
            // The vehicle file on its own first, so its errors name it rather than an override.
            Vehicle::from_file(&vsrc, vfile.clone())?;
            (vsrc, vfile)
        }
    };
    apply_buoyancy_error(src, &mut vfile, v.buoyancy_error_n)?;
    let actuators = vfile.actuators_mut();
    apply_fin_override(
        src,
        "vehicle.stern_plane",
        &mut actuators.stern_plane,
        &v.stern_plane,
    )?;
    apply_fin_override(src, "vehicle.rudder", &mut actuators.rudder, &v.rudder)?;
    // An unlimited fin is a scenario's choice (the paper states no limit); vehicle files
    // must give finite limits, so validate with the file's limits and then lift them.
    let mut vehicle = Vehicle::from_file(&vsrc, vfile)?;
    let mut set = *auvdive_core::vehicles::RigidBodyModel::actuators(&vehicle.model);
    if v.stern_plane.unlimited {
        set.stern_plane.limit = f64::INFINITY;
    }
    if v.rudder.unlimited {
        set.rudder.limit = f64::INFINITY;
    }
    vehicle.model.set_actuators(set);
    Ok((vehicle, vsrc.text().to_owned()))
}

/// The vehicle text a `[vehicle]` section names: `given` (a sweep's perturbed copy), a
/// built-in by name, or a file relative to the scenario's directory.
fn vehicle_source(
    src: &TomlSource,
    dir: &Path,
    v: &VehicleSection,
    given: Option<&TomlSource>,
) -> Result<TomlSource> {
    Ok(match (&v.builtin, &v.file) {
        _ if let Some(g) = given => g.clone(),
        (Some(name), None) => {
            let Some((n, text)) = crate::vehicle::BUILTIN_VEHICLES
                .iter()
                .find(|(n, _)| n == name)
            else {
                let known: Vec<_> = crate::vehicle::BUILTIN_VEHICLES
                    .iter()
                    .map(|v| v.0)
                    .collect();
                return Err(src.invalid(
                    "vehicle.builtin",
                    format!("{name:?}"),
                    &format!(
                        "is not a built-in vehicle; {}(known: {})",
                        crate::suggest::did_you_mean(name, known.iter().copied()),
                        known.join(", ")
                    ),
                ));
            };
            TomlSource::new(format!("<built-in vehicle {n}>"), *text)
        }
        (None, Some(path)) => {
            let p: PathBuf = dir.join(path);
            if !p.exists() {
                return Err(src.invalid(
                    "vehicle.file",
                    format!("{path:?}"),
                    &format!("no such file ({})", p.display()),
                ));
            }
            TomlSource::read(&p)?
        }
        _ => {
            return Err(src.invalid(
                "vehicle",
                "{..}",
                "needs exactly one of `builtin` or `file`",
            ));
        }
    })
}

/// The scenario's buoyancy error added to the vehicle's buoyancy (Prestero; the Fossen model
/// has W = B by construction and refuses one).
fn apply_buoyancy_error(src: &TomlSource, vfile: &mut VehicleFile, error_n: f64) -> Result<()> {
    let buoyancy_error = src.finite("vehicle.buoyancy_error_n", error_n)?;
    match vfile {
        VehicleFile::Prestero { hydrodynamics, .. } => {
            if buoyancy_error.abs() >= hydrodynamics.weight {
                return Err(src.invalid(
                    "vehicle.buoyancy_error_n",
                    buoyancy_error,
                    &format!(
                        "must be smaller in magnitude than the weight {} N",
                        hydrodynamics.weight
                    ),
                ));
            }
            hydrodynamics.buoyancy += buoyancy_error;
        }
        VehicleFile::Fossen { .. } => {
            if buoyancy_error != 0.0 {
                return Err(src.invalid(
                    "vehicle.buoyancy_error_n",
                    buoyancy_error,
                    "is not supported by the fossen model (it has W = B by construction)",
                ));
            }
        }
    }
    Ok(())
}
