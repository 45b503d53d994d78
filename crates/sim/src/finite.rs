//! Finiteness of everything a run records: a non-finite value ends the run with a named
//! outcome before any observer sees it, so no NaN or infinity is ever written in disguise.

use crate::observer::Row;
use crate::recorder::STATE_COLUMNS;
use auvdive_core::controllers::{Health, Reference};

/// Short name of a controller's health (for [`crate::executor::Outcome::Held`]).
pub fn health_name(h: Health) -> &'static str {
    match h {
        Health::Ok => "ok",
        Health::HeldBadInput => "bad-input",
        Health::HeldBadDt => "bad-dt",
        Health::HeldBadOutput => "bad-output",
        Health::HeldStaleInput => "stale-input",
    }
}

/// Names of the reference values that have no column of their own (z̈_d, z⃛_d, ψ̇_d, ψ̈_d).
const UNRECORDED_REFERENCE: [&str; 4] = ["z_d_ddot", "z_d_dddot", "r_d", "r_d_dot"];

/// The first non-finite value of `reference`, by name (a column name where it has one).
pub fn first_non_finite_reference(r: &Reference) -> Option<&'static str> {
    // Every step asks this of a reference that is almost always finite: answer that first.
    if r.is_finite() {
        return None;
    }
    let named = [
        (r.z_d[0], "z_d"),
        (r.z_d[1], "z_d_dot"),
        (r.z_d[2], UNRECORDED_REFERENCE[0]),
        (r.z_d[3], UNRECORDED_REFERENCE[1]),
        (r.psi_d, "psi_d"),
        (r.r_d[0], UNRECORDED_REFERENCE[2]),
        (r.r_d[1], UNRECORDED_REFERENCE[3]),
        (r.n_d, "n_d"),
    ];
    named.iter().find(|(v, _)| !v.is_finite()).map(|(_, n)| *n)
}

/// Whether every value of `row` is finite, given that its state and diagnostics are (the
/// executor has checked them): the rest are the time, the health code, the command, the
/// thrust and the reference.
pub fn row_finite_given_state(row: &Row<'_>) -> bool {
    let c = row.command;
    auvdive_core::math::all_finite_values(&[row.t, c.delta_s, c.delta_r, c.n, row.thrust()])
        && row.reference.is_finite()
}

/// The column name of the first non-finite value of a recorded row (`values` in
/// [`crate::recorder::TimeSeries`] column order: the state columns, then `diagnostic_names`).
pub fn first_non_finite_column(
    values: &[f64],
    diagnostic_names: &[&'static str],
) -> Option<&'static str> {
    if auvdive_core::math::all_finite_values(values) {
        return None;
    }
    let j = values.iter().position(|v| !v.is_finite())?;
    Some(
        STATE_COLUMNS
            .get(j)
            .or_else(|| diagnostic_names.get(j - STATE_COLUMNS.len()))
            .copied()
            .unwrap_or("row"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_offending_reference_value_and_column() {
        let mut r = Reference::default();
        assert_eq!(first_non_finite_reference(&r), None);
        r.z_d[3] = f64::NAN;
        assert_eq!(first_non_finite_reference(&r), Some("z_d_dddot"));
        r.z_d[1] = f64::INFINITY;
        assert_eq!(first_non_finite_reference(&r), Some("z_d_dot"));
        let mut row = vec![0.0; STATE_COLUMNS.len() + 2];
        assert_eq!(first_non_finite_column(&row, &["a", "b"]), None);
        row[STATE_COLUMNS.len() + 1] = f64::NEG_INFINITY;
        assert_eq!(first_non_finite_column(&row, &["a", "b"]), Some("b"));
        let thrust = STATE_COLUMNS.iter().position(|c| *c == "thrust").unwrap();
        row[thrust] = f64::NAN;
        assert_eq!(first_non_finite_column(&row, &["a", "b"]), Some("thrust"));
    }
}
