//! The time-series recorder: keeps every k-th plant step (and the last one) in memory.

use crate::observer::{Observer, Row};

/// The fixed leading columns of `timeseries.csv` (SI units, radians; see the README).
pub const STATE_COLUMNS: &[&str] = &[
    "t",
    "x",
    "y",
    "z",
    "phi",
    "theta",
    "psi",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
    "delta_s_cmd",
    "delta_s",
    "delta_r_cmd",
    "delta_r",
    "n_cmd",
    "n",
    "thrust",
    "z_d",
    "z_d_dot",
    "health",
    "psi_d",
];

/// A recorded time series: column names and row-major values.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    /// Column names.
    pub columns: Vec<String>,
    /// Row-major values, `columns.len()` per row.
    pub data: Vec<f64>,
    every: u64,
    last_step: Option<u64>,
    pending: Vec<f64>,
}

impl TimeSeries {
    /// A recorder keeping every `every`-th step, with `diagnostic_names` after the state.
    pub fn new(every: u64, diagnostic_names: &[&str]) -> Self {
        let columns = STATE_COLUMNS
            .iter()
            .chain(diagnostic_names)
            .map(|s| (*s).to_owned())
            .collect();
        Self {
            columns,
            data: Vec::new(),
            every: every.max(1),
            last_step: None,
            pending: Vec::new(),
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.data.len() / self.columns.len()
    }

    /// Row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        let n = self.columns.len();
        &self.data[i * n..(i + 1) * n]
    }

    /// Index of a column.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// A column as a vector.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.column_index(name)?;
        Some((0..self.rows()).map(|i| self.row(i)[j]).collect())
    }

    /// Make sure the last observed step is a row (call after the run).
    pub fn finish(&mut self) {
        if !self.pending.is_empty() {
            self.data.append(&mut self.pending);
        }
    }

    /// Append the values of `row` in column order. The executor computes them once per step,
    /// checks every one finite (so a new column is checked by being recorded) and hands them
    /// to the observers as [`Row::values`].
    pub fn values(row: &Row<'_>, out: &mut Vec<f64>) {
        let (s, c, r) = (row.state, row.command, row.reference);
        let (eta, nu) = (&s.eta, &s.nu);
        // One array and one copy: pushed one by one, each value would check the capacity.
        let fixed: [f64; STATE_COLUMNS.len()] = [
            row.t,
            eta[0],
            eta[1],
            eta[2],
            eta[3],
            eta[4],
            eta[5],
            nu[0],
            nu[1],
            nu[2],
            nu[3],
            nu[4],
            nu[5],
            c.delta_s,
            s.actuators.delta_s,
            c.delta_r,
            s.actuators.delta_r,
            c.n,
            s.actuators.n,
            row.thrust(),
            r.z_d[0],
            r.z_d[1],
            row.health.code(),
            r.psi_d,
        ];
        out.extend_from_slice(&fixed);
        out.extend_from_slice(row.diagnostics);
    }
}

impl Observer for TimeSeries {
    fn observe(&mut self, row: &Row<'_>) {
        self.pending.clear();
        if row.step.is_multiple_of(self.every) {
            self.data.extend_from_slice(row.values);
        } else {
            self.pending.extend_from_slice(row.values);
        }
        self.last_step = Some(row.step);
    }
}
