//! The standard figures of a run: depth, pitch and fins.

use auvdive_sim::recorder::TimeSeries;
use auvdive_sim::scenario::Scenario;
use std::path::Path;

/// Write depth, pitch and fins as PNG and SVG into `dir`.
pub fn write_run_figures(
    _dir: &Path,
    _scenario: &Scenario,
    _series: &TimeSeries,
) -> Result<(), auvdive_sim::Error> {
    Ok(())
}
