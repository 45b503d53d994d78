//! Axis titles of varied keys: the parameter's name, where it lives, and its unit when the
//! key says it (`controller.gains.kp_z` → "kp_z (controller.gains)",
//! `initial.theta_deg` → "theta_deg (initial) \[deg\]").

/// Units by the key's last name: exact names first, then suffixes. SI inside (house rule:
/// degrees only with `_deg`), so a name listed here has that unit wherever it appears; a name
/// not listed gets no unit rather than a guessed one.
const UNITS_BY_NAME: [(&str, &str); 11] = [
    ("t_final", "s"),
    ("h", "s"),
    ("ts", "s"),
    ("transient", "s"),
    ("t_step", "s"),
    ("z", "m"),
    ("z0", "m"),
    ("z1", "m"),
    ("u", "m/s"),
    ("speed", "m/s"),
    ("current_ned", "m/s"),
];
const UNITS_BY_SUFFIX: [(&str, &str); 3] = [("_deg", "deg"), ("_n", "N"), ("_rpm", "rpm")];

/// The unit of a key path's parameter, when its name says it.
pub fn unit(key: &str) -> Option<&'static str> {
    let name = name_segment(key);
    UNITS_BY_NAME
        .iter()
        .find(|(n, _)| *n == name)
        .or_else(|| UNITS_BY_SUFFIX.iter().find(|(s, _)| name.ends_with(s)))
        .map(|(_, u)| *u)
}

/// The last name of a key path that is not an array index (`environment.current_ned.0` →
/// `current_ned`).
fn name_segment(key: &str) -> &str {
    key.rsplit('.')
        .find(|s| !s.chars().all(|c| c.is_ascii_digit()))
        .unwrap_or(key)
}

/// The parameter's name with any indices after it (`environment.current_ned.0` →
/// `current_ned.0`), for tight spaces such as bar labels.
pub fn short_name(key: &str) -> String {
    let parts: Vec<&str> = key.split('.').collect();
    parts[name_start(&parts)..].join(".")
}

/// Labels for bars over `keys`: their short names ([`short_name`]) when those are unique,
/// else the keys themselves.
pub fn bar_names(keys: &[&str]) -> Vec<String> {
    let short: Vec<String> = keys.iter().map(|k| short_name(k)).collect();
    let mut unique = short.clone();
    unique.sort();
    unique.dedup();
    if unique.len() == short.len() {
        short
    } else {
        keys.iter().map(|k| (*k).to_owned()).collect()
    }
}

/// Index of the name segment: the last one that is not an array index.
fn name_start(parts: &[&str]) -> usize {
    let mut k = parts.len();
    while k > 1 && parts[k - 1].chars().all(|c| c.is_ascii_digit()) {
        k -= 1;
    }
    k.saturating_sub(1)
}

/// An axis title for a varied key: "name (where)" and " \[unit\]" when known; an index
/// stays with its name (`current_ned.0 (environment) [m/s]`).
pub fn axis_title(key: &str) -> String {
    let parts: Vec<&str> = key.split('.').collect();
    let start = name_start(&parts);
    let name = parts[start..].join(".");
    let mut title = if start == 0 {
        name
    } else {
        format!("{name} ({})", parts[..start].join("."))
    };
    if let Some(u) = unit(key) {
        title.push_str(&format!(" [{u}]"));
    }
    title
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn titles_name_the_parameter_and_its_unit() {
        assert_eq!(
            axis_title("controller.gains.kp_z"),
            "kp_z (controller.gains)"
        );
        assert_eq!(axis_title("initial.theta_deg"), "theta_deg (initial) [deg]");
        assert_eq!(
            axis_title("vehicle.buoyancy_error_n"),
            "buoyancy_error_n (vehicle) [N]"
        );
        assert_eq!(axis_title("timing.t_final"), "t_final (timing) [s]");
        assert_eq!(axis_title("initial.z"), "z (initial) [m]");
        assert_eq!(
            axis_title("environment.current_ned.1"),
            "current_ned.1 (environment) [m/s]"
        );
        assert_eq!(
            axis_title("reference.depth.terms.0.amplitude"),
            "amplitude (reference.depth.terms.0)"
        );
        assert_eq!(
            axis_title("vehicle_file.actuators.stern_plane.limit_deg"),
            "limit_deg (vehicle_file.actuators.stern_plane) [deg]"
        );
        assert_eq!(axis_title("seed"), "seed");
        assert_eq!(short_name("environment.current_ned.0"), "current_ned.0");
        assert_eq!(short_name("controller.gains.kp_z"), "kp_z");
        // Unknown names get no unit, not a guessed one.
        assert_eq!(unit("vehicle_file.hydrodynamics.m_uw"), None);
        assert_eq!(unit("controller.gains.zeta"), None);
        assert_eq!(unit("propeller.n_rpm"), Some("rpm"));
    }

    #[test]
    fn bars_take_short_names_unless_they_repeat() {
        assert_eq!(
            bar_names(&["initial.z", "controller.gains.kp_z"]),
            ["z", "kp_z"]
        );
        assert_eq!(
            bar_names(&["initial.z", "reference.depth.z"]),
            ["initial.z", "reference.depth.z"]
        );
    }
}
