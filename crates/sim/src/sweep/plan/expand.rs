//! One run of a plan: its grid point, the values it sets (in runs.csv's cells) and the
//! scenario those values make.

use super::{Assignments, Plan};
use crate::error::{Error, Result};
use crate::key_path::{Target, get, set};
use crate::output::fmt_f64;
use crate::scenario::file::ScenarioFile;
use crate::scenario::{GivenVehicle, Scenario};
use crate::sweep::distribution::Distribution;
use crate::toml_input::{TomlSource, parse_toml};
use std::path::Path;

/// A TOML scalar as a runs.csv cell. A string that a spreadsheet would run as a formula
/// (`=`, `+`, `-`, `@`, tab or CR first) gets a leading `'`; numbers are written as numbers.
pub fn cell(v: &toml::Value, buf: &mut ryu::Buffer) -> String {
    match v {
        toml::Value::Float(f) if f.is_finite() => fmt_f64(*f, buf).to_owned(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::String(s) if s.starts_with(['=', '+', '-', '@', '\t', '\r']) => {
            format!("'{s}")
        }
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// An error of a generated scenario without its (meaningless) location.
pub fn inner(e: &Error) -> String {
    match e {
        Error::Parse { message, .. } => message.clone(),
        Error::Invalid {
            key,
            value,
            message,
            location,
        } => {
            let file = if location.file.starts_with("<vehicle") {
                "vehicle_file."
            } else {
                ""
            };
            format!("key `{file}{key}` = {value}: {message}")
        }
        other => other.to_string(),
    }
}

impl Plan {
    /// Directory the base scenario's relative paths resolve against.
    pub fn base_dir(&self) -> &Path {
        &self.base_dir
    }

    /// The runs.csv columns of the varied values, in order.
    pub fn value_columns(&self) -> Vec<String> {
        let mut cols: Vec<String> = self.axes.iter().map(|a| a.key.full.clone()).collect();
        for d in &self.draws {
            match d.dist {
                Distribution::Horizontal { .. } => {
                    cols.push(d.key.child(0).full);
                    cols.push(d.key.child(1).full);
                }
                _ => cols.push(d.key.full.clone()),
            }
        }
        cols
    }

    /// Grid index of each axis for run `i`.
    pub fn grid_index(&self, i: u64) -> Vec<u64> {
        let mut g = i / self.runs_per_point;
        let mut idx = vec![0; self.axes.len()];
        for (a, axis) in self.axes.iter().enumerate().rev() {
            let n = axis.len();
            idx[a] = g % n;
            g /= n;
        }
        idx
    }

    pub(super) fn grid_assignments(&self, idx: &[u64]) -> Assignments {
        self.axes
            .iter()
            .zip(idx)
            .map(|(a, &j)| (a.key.clone(), a.value(j)))
            .collect()
    }

    /// Everything run `i` sets: grid values, then dispersions.
    pub fn assignments(&self, i: u64) -> Assignments {
        let mut a = self.grid_assignments(&self.grid_index(i));
        a.extend(self.draw_values(i));
        a
    }

    /// The runs.csv cells of run `i`'s varied values (see [`Self::value_columns`]).
    pub fn value_cells(&self, i: u64) -> Vec<String> {
        let mut buf = ryu::Buffer::new();
        let mut cells: Vec<String> = self
            .grid_assignments(&self.grid_index(i))
            .iter()
            .map(|(_, v)| cell(v, &mut buf))
            .collect();
        let draws = self.draw_values(i);
        // Horizontal vectors contribute their first two entries (the third is always 0).
        let mut k = 0;
        for d in &self.draws {
            let n = if matches!(d.dist, Distribution::Horizontal { .. }) {
                cells.push(cell(&draws[k].1, &mut buf));
                cells.push(cell(&draws[k + 1].1, &mut buf));
                3
            } else {
                cells.push(cell(&draws[k].1, &mut buf));
                1
            };
            k += n;
        }
        cells
    }

    /// The scenario of run `i`.
    pub fn scenario(&self, i: u64) -> Result<Scenario> {
        let mut s = self.build(self.assignments(i), &format!("run {i}"))?;
        self.time_table.lend(&self.base, &mut s);
        Ok(s)
    }

    pub(super) fn build(&self, assign: Assignments, label: &str) -> Result<Scenario> {
        let mut scen = self.base_value.clone();
        let mut veh: Option<toml::Value> = None;
        for (k, v) in assign {
            let root = match k.target {
                Target::Scenario => &mut scen,
                Target::Vehicle => veh.get_or_insert_with(|| self.vehicle_value.clone()),
            };
            set(root, &k.parts, v).map_err(|m| Error::Invalid {
                location: self.sweep_src.location(""),
                key: k.full.clone(),
                value: "(varied)".into(),
                message: m,
            })?;
        }
        let vehicle_varied = self.vary_vehicle(&mut scen, veh.is_some())?;
        // A run is read from the values set here; its text is encoded only if an error or the
        // hash asks for it.
        let table = |v: toml::Value| match v {
            toml::Value::Table(t) => t,
            _ => unreachable!("a scenario or vehicle file serializes to a table"),
        };
        let vsrc = veh.map(|v| {
            TomlSource::encoded(
                format!("<vehicle of sweep {} {label}>", self.name),
                table(v),
            )
        });
        let src = TomlSource::encoded(
            format!("<scenario of sweep {} {label}>", self.name),
            table(scen),
        );
        let file: ScenarioFile = parse_toml(&src)?;
        let given = match &vsrc {
            Some(v) => Some(GivenVehicle::Text(v)),
            // A varied vehicle is resolved from its name as `run` does (and validated there).
            None if vehicle_varied => None,
            // The base's vehicle, read once for the whole sweep.
            None => Some(GivenVehicle::Parsed(&self.vehicle_src, &self.vehicle_file)),
        };
        Scenario::from_file_with_vehicle(&src, &self.base_dir, file, given)
    }

    /// Whether the run's `vehicle.builtin` differs from the base's; a new builtin replaces
    /// the base's `vehicle.file`. A varied `vehicle.file` is refused: the sweep directory
    /// stores one vehicle file, and a run must replay from the directory alone. So is a new
    /// vehicle together with `vehicle_file.` keys, which address the base's vehicle.
    fn vary_vehicle(&self, scen: &mut toml::Value, perturbed: bool) -> Result<bool> {
        let key = |k: &str| ["vehicle".to_owned(), k.to_owned()];
        let builtin = get(scen, &key("builtin")).cloned();
        let file = get(scen, &key("file")).cloned();
        let base_file = get(&self.base_value, &key("file"));
        let varied = builtin.as_ref() != get(&self.base_value, &key("builtin"));
        let refuse = |k: &str, v: &toml::Value, m: &str| Error::Invalid {
            location: self.sweep_src.location(""),
            key: format!("vehicle.{k}"),
            value: v.to_string(),
            message: m.into(),
        };
        if let Some(f) = &file
            && Some(f) != base_file
        {
            return Err(refuse(
                "file",
                f,
                "cannot be varied by a sweep (the sweep directory stores one vehicle file); \
                 vary `vehicle.builtin`, or the coefficients with `vehicle_file.` keys",
            ));
        }
        if !varied {
            return Ok(false);
        }
        if let Some(b) = &builtin {
            if perturbed {
                return Err(refuse(
                    "builtin",
                    b,
                    "cannot be varied together with `vehicle_file.` keys (they address the \
                     base scenario's vehicle)",
                ));
            }
            if let Some(toml::Value::Table(v)) = scen.get_mut("vehicle") {
                v.remove("file");
            }
        }
        Ok(true)
    }
}
