//! What a run computes from time alone, tabulated once for every run that shares it: the
//! reference at each step and the environment's time factors (Δq's cos ωt) at each integrator
//! stage. The members of a sweep usually differ in their vehicle or initial state only, so
//! the 10,000 runs of `bench-paper-10k` would each compute the same 20,001 references and
//! 60,000 cosines; with the table they read them. Every entry is made by the call a run would
//! make, at the time it would make it, so a run reads the bits it would have computed.

use super::{ReferenceSpec, Scenario, Stepping};
use auvdive_core::controllers::Reference;
use auvdive_core::environment::{EnvironmentAt, PitchDisturbance};
use auvdive_core::integrators::Integrator;
use std::sync::{Arc, OnceLock};

/// Longest run (in plant steps) a table is made for: 200,000 steps are ≈ 26 MB of table.
pub const MAX_TABLE_STEPS: u64 = 200_000;

/// Most distinct stage times of a step ([`Integrator::stage_times`]).
const MAX_STAGES: usize = 4;

/// The time-only quantities of runs with one reference, step h, step count, integrator and
/// pitch disturbance.
#[derive(Clone, PartialEq)]
pub struct TimeTable {
    /// What the table was made for: a run that differs in any of these computes its own.
    reference_spec: ReferenceSpec,
    pitch_disturbance: PitchDisturbance,
    integrator: Integrator,
    /// Plant step \[s\].
    h: f64,
    steps: u64,
    /// The reference at t = k·h, k = 0..=steps.
    reference: Vec<Reference>,
    /// The environment at the distinct stage times of step k, k = 0..steps.
    environment: Vec<[EnvironmentAt; MAX_STAGES]>,
}

impl TimeTable {
    /// The table for runs like `s`, or `None` when its runs step otherwise than by an
    /// integrator or are longer than [`MAX_TABLE_STEPS`].
    pub fn for_scenario(s: &Scenario) -> Option<Self> {
        let st = &s.settings;
        let Stepping::Integrate(integrator) = st.stepping else {
            return None;
        };
        if st.steps > MAX_TABLE_STEPS {
            return None;
        }
        let env = &s.environment;
        let reference = (0..=st.steps)
            .map(|k| s.reference.sample(k as f64 * st.h))
            .collect();
        let environment = (0..st.steps)
            .map(|k| {
                let none = EnvironmentAt {
                    t: f64::NAN,
                    pitch_factor: f64::NAN,
                };
                let mut at = [none; MAX_STAGES];
                for (a, tt) in at
                    .iter_mut()
                    .zip(integrator.stage_times(k as f64 * st.h, st.h))
                {
                    *a = env.at(tt);
                }
                at
            })
            .collect();
        Some(Self {
            reference_spec: s.reference.clone(),
            pitch_disturbance: env.pitch_disturbance,
            integrator,
            h: st.h,
            steps: st.steps,
            reference,
            environment,
        })
    }

    /// Whether a run of `s` would compute what this table holds.
    pub fn fits(&self, s: &Scenario) -> bool {
        let st = &s.settings;
        st.stepping == Stepping::Integrate(self.integrator)
            && st.h.to_bits() == self.h.to_bits()
            && st.steps == self.steps
            && s.environment.pitch_disturbance == self.pitch_disturbance
            && s.reference == self.reference_spec
    }

    /// The reference at step `k` (t = k·h).
    pub fn reference(&self, k: u64) -> Option<&Reference> {
        self.reference.get(usize::try_from(k).ok()?)
    }

    /// The environment at stage time `t` of step `k`, if the table holds that time (a step
    /// from another t, as a co-simulation's substeps may take, is computed by the caller).
    pub fn environment_at(&self, k: u64, t: f64) -> Option<EnvironmentAt> {
        let stages = self.environment.get(usize::try_from(k).ok()?)?;
        stages
            .iter()
            .find(|a| a.t.to_bits() == t.to_bits())
            .copied()
    }
}

/// What a run reads from its time table, and computes when it has none or the table lacks the
/// entry: the one place runs (the executor, and the `auvdive-lanes` prototype) look it up.
impl Scenario {
    /// The scenario's time table, if it fits it (a run reads nothing from one that does not).
    pub fn fitting_time_table(&self) -> Option<&TimeTable> {
        self.time_table.as_deref().filter(|t| t.fits(self))
    }

    /// The reference at step `k` (t = k·h): `table`'s entry, else sampled.
    pub fn reference_at(&self, table: Option<&TimeTable>, k: u64) -> Reference {
        match table.and_then(|tab| tab.reference(k)) {
            Some(r) => *r,
            None => self.reference.sample(k as f64 * self.settings.h),
        }
    }

    /// The environment at stage time `t` of step `k`: `table`'s entry, else computed.
    pub fn environment_at(&self, table: Option<&TimeTable>, k: u64, t: f64) -> EnvironmentAt {
        table
            .and_then(|tab| tab.environment_at(k, t))
            .unwrap_or_else(|| self.environment.at(t))
    }
}

impl std::fmt::Debug for TimeTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TimeTable")
            .field("h", &self.h)
            .field("steps", &self.steps)
            .field("integrator", &self.integrator)
            .finish_non_exhaustive()
    }
}

/// A [`TimeTable`] made on first use and lent to every scenario it fits (a sweep's members).
#[derive(Debug, Clone, Default)]
pub struct SharedTimeTable(OnceLock<Option<Arc<TimeTable>>>);

impl SharedTimeTable {
    /// Lend `s` the table made for runs like `model` (made now if this is the first ask), if
    /// it fits `s`.
    pub fn lend(&self, model: &Scenario, s: &mut Scenario) {
        let table = self
            .0
            .get_or_init(|| TimeTable::for_scenario(model).map(Arc::new));
        s.time_table = table.as_ref().filter(|t| t.fits(s)).cloned();
    }
}
