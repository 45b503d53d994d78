//! What the executor shows of each plant step, and to whom: recorders, metrics and analyses
//! are [`Observer`]s of [`Row`]s. Its own module so that they need not depend on the executor.

use crate::controller::AnyController;
use auvdive_core::controllers::{Health, Reference};
use auvdive_core::state::{Actuators, PlantState};
use auvdive_core::vehicles::Plant;

/// Everything known at one plant step.
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    /// Step index k (t = k·h).
    pub step: u64,
    /// Time \[s\].
    pub t: f64,
    /// Plant state at t.
    pub state: &'a PlantState,
    /// Command held at t.
    pub command: &'a Actuators,
    /// Reference at t.
    pub reference: &'a Reference,
    /// Controller health at its last update.
    pub health: Health,
    /// Controller diagnostics at its last update.
    pub diagnostics: &'a [f64],
    /// The controller after its last update (for analyses that need its internals, such as
    /// the network weights of the paper's Figure 6).
    pub controller: &'a AnyController,
    /// The plant (for derived outputs such as [`Row::thrust`]).
    pub plant: &'a crate::plant::AnyPlant,
    /// Every recorded value of this step in `timeseries.csv` column order, as
    /// [`crate::recorder::TimeSeries::values`] computes them (once per step; observers copy
    /// them instead of computing them again). Empty unless the observer asked for them
    /// ([`Observer::wants_values`]).
    pub values: &'a [f64],
}

impl Row<'_> {
    /// Propeller thrust \[N\], computed on demand: most observers never ask, and the
    /// propeller law costs as much as a tenth of a step.
    pub fn thrust(&self) -> f64 {
        self.plant.thrust(self.state)
    }
}

/// Receives every plant step of a run (recorders and metrics are observers).
pub trait Observer {
    /// Called once per plant step, in order, with finite values only.
    fn observe(&mut self, row: &Row<'_>);

    /// Whether [`Row::values`] must be filled: an observer that reads only the row's fields
    /// says no, and a run seen by no other costs no recorded row between recorded steps.
    fn wants_values(&self) -> bool {
        true
    }
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn observe(&mut self, row: &Row<'_>) {
        self.0.observe(row);
        self.1.observe(row);
    }

    fn wants_values(&self) -> bool {
        self.0.wants_values() || self.1.wants_values()
    }
}
