//! Dotted key paths into a scenario (`controller.gains.kp_z`) or its vehicle file
//! (`vehicle_file.hydrodynamics.m_uw`), and reading and writing the TOML value at one: what
//! sweeps vary and `--set` changes.

/// Key paths with this prefix address the scenario's vehicle file.
pub const VEHICLE_PREFIX: &str = "vehicle_file.";

/// Which file a key path addresses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// The scenario file.
    Scenario,
    /// The scenario's vehicle file (`vehicle_file.` prefix).
    Vehicle,
}

/// A dotted key path as written in the sweep file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KeyPath {
    /// As written (the runs.csv column name).
    pub full: String,
    /// The file it addresses.
    pub target: Target,
    /// Its parts below that file's root.
    pub parts: Vec<String>,
}

/// Whether `controller` (a `[controller]` table as TOML) is the robust controller, whose gains
/// are in tables.
pub fn is_robust_table(controller: &toml::Value) -> bool {
    let robust = auvdive_core::controllers::ControllerKind::NnBacksteppingRobust.name();
    controller.get("kind").and_then(toml::Value::as_str) == Some(robust)
}

impl KeyPath {
    /// A flat gains key of the robust controller (`controller.gains.k3`, the form before its
    /// tables, deprecated) as the key of the field in its table (`controller.gains.design.k3`)
    /// when `scenario` (a file's TOML) has that controller; `full` keeps the key as written
    /// (runs.csv's column).
    pub fn resolve_flat_gains(mut self, scenario: &toml::Value) -> Self {
        let robust = scenario.get("controller").is_some_and(is_robust_table);
        if robust
            && matches!(self.target, Target::Scenario)
            && let [c, g, name] = self.parts.as_slice()
            && c == "controller"
            && g == "gains"
            && let Some(table) =
                auvdive_core::controllers::NnBacksteppingRobustGains::table_of(name)
        {
            self.parts.insert(2, table.to_owned());
        }
        self
    }

    /// Parse a dotted key path; the error says what is wrong with it.
    pub fn parse(s: &str) -> std::result::Result<Self, String> {
        let (target, rest) = match s.strip_prefix(VEHICLE_PREFIX) {
            Some(r) => (Target::Vehicle, r),
            None => (Target::Scenario, s),
        };
        let parts: Vec<String> = rest.split('.').map(str::to_owned).collect();
        if rest.is_empty() || parts.iter().any(|p| p.is_empty()) {
            return Err("must be a dotted key path such as `controller.gains.kp_z`".into());
        }
        if let Some(p) = parts.iter().find(|p| {
            !p.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        }) {
            return Err(format!(
                "part `{p}` must be of ASCII letters, digits, '_' or '-'"
            ));
        }
        Ok(Self {
            full: s.to_owned(),
            target,
            parts,
        })
    }

    /// The path of element `i` of the array at this path.
    pub fn child(&self, i: usize) -> Self {
        let mut k = self.clone();
        k.full = format!("{}.{i}", self.full);
        k.parts.push(i.to_string());
        k
    }
}

fn is_scalar(v: &toml::Value) -> bool {
    !matches!(v, toml::Value::Table(_) | toml::Value::Array(_))
}

/// The value at `parts`, if present.
pub fn get<'a>(root: &'a toml::Value, parts: &[String]) -> Option<&'a toml::Value> {
    let mut node = root;
    for p in parts {
        node = match node {
            toml::Value::Table(t) => t.get(p)?,
            toml::Value::Array(a) => a.get(p.parse::<usize>().ok()?)?,
            _ => return None,
        };
    }
    Some(node)
}

/// Set the value at `parts` to `value` (a scalar, or a table or array where one was), creating
/// missing tables; unknown keys are left for the
/// schema (`deny_unknown_fields`) to reject.
pub fn set(
    root: &mut toml::Value,
    parts: &[String],
    value: toml::Value,
) -> std::result::Result<(), String> {
    let mut node = root;
    for (k, part) in parts.iter().enumerate() {
        let last = k + 1 == parts.len();
        let here = || parts[..k].join(".");
        match node {
            toml::Value::Table(t) => {
                if last {
                    // A `choice` may put a whole table (a trajectory) in place of one.
                    if let Some(old) = t.get(part)
                        && !is_scalar(old)
                        && is_scalar(&value)
                    {
                        return Err(format!(
                            "`{}` is a {}, not a scalar",
                            parts.join("."),
                            old.type_str()
                        ));
                    }
                    t.insert(part.clone(), value);
                    return Ok(());
                }
                node = t
                    .entry(part.clone())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            }
            toml::Value::Array(a) => {
                let Ok(i) = part.parse::<usize>() else {
                    return Err(format!(
                        "`{}` is an array: `{part}` is not an index",
                        here()
                    ));
                };
                let len = a.len();
                let Some(n) = a.get_mut(i) else {
                    return Err(format!(
                        "`{}` has {len} entries: index {i} is out of range",
                        here()
                    ));
                };
                if last {
                    if !is_scalar(n) {
                        return Err(format!(
                            "`{}` is a {}, not a scalar",
                            parts.join("."),
                            n.type_str()
                        ));
                    }
                    *n = value;
                    return Ok(());
                }
                node = n;
            }
            other => {
                return Err(format!(
                    "`{}` is a {}, not a table",
                    here(),
                    other.type_str()
                ));
            }
        }
    }
    Err("empty key path".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(text: &str) -> toml::Value {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn set_creates_tables_and_refuses_non_scalars_and_bad_indices() {
        let mut v = value("a = [1.0, 2.0]\n[t]\nx = 1.0\n");
        let p = |s: &str| s.split('.').map(str::to_owned).collect::<Vec<_>>();
        set(&mut v, &p("t.x"), toml::Value::Float(3.0)).unwrap();
        set(&mut v, &p("a.1"), toml::Value::Float(5.0)).unwrap();
        set(&mut v, &p("n.m.k"), toml::Value::Integer(1)).unwrap();
        assert_eq!(get(&v, &p("t.x")), Some(&toml::Value::Float(3.0)));
        assert_eq!(get(&v, &p("a.1")), Some(&toml::Value::Float(5.0)));
        assert_eq!(get(&v, &p("n.m.k")), Some(&toml::Value::Integer(1)));
        assert!(
            set(&mut v, &p("a.2"), toml::Value::Float(0.0))
                .unwrap_err()
                .contains("out of range")
        );
        assert!(
            set(&mut v, &p("t"), toml::Value::Float(0.0))
                .unwrap_err()
                .contains("not a scalar")
        );
        assert!(
            set(&mut v, &p("t.x.y"), toml::Value::Float(0.0))
                .unwrap_err()
                .contains("not a table")
        );
    }

    #[test]
    fn key_paths_parse_their_target() {
        let k = KeyPath::parse("vehicle_file.hydrodynamics.m_uw").unwrap();
        assert_eq!(k.target, Target::Vehicle);
        assert_eq!(k.parts, ["hydrodynamics", "m_uw"]);
        assert_eq!(KeyPath::parse("timing.h").unwrap().target, Target::Scenario);
        assert!(KeyPath::parse("a..b").is_err());
        assert!(KeyPath::parse("").is_err());
        assert!(KeyPath::parse("vehicle_file.").is_err());
        assert!(KeyPath::parse("a.b c").is_err());
    }
}
