//! The executor: owns time. Each plant step h it records, lets the controller act every
//! Ts = k·h (zero-order hold between), moves the actuators and integrates the plant; after
//! each step it checks the envelope. A run that leaves its envelope is a result (an
//! [`Outcome`]), not an error, and no non-finite value ever reaches an observer.

use crate::controller::AnyController;
use crate::events::{EventLog, MAX_FEASIBLE_FIN};
use crate::faults;
pub use crate::observer::{Observer, Row};
pub use crate::outcome::{Outcome, Violation};
use crate::scenario::{Scenario, Stepping};
use crate::sensors::Sensors;
use crate::supervisor::Supervisor;
use auvdive_core::controllers::Health;
use auvdive_core::controllers::guard::InputGuard;
use auvdive_core::state::{Actuators, PlantState};
use auvdive_core::vehicles::Plant;

/// What a run returns.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// How it ended.
    pub outcome: Outcome,
    /// Plant steps taken.
    pub steps: u64,
    /// Time of the last observed row \[s\].
    pub t_end: f64,
    /// Fault starts and ends and the controller's fallbacks, with their times.
    pub events: EventLog,
}

/// Column names of the state part of a row, for error reporting.
const ETA_NAMES: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];
const NU_NAMES: [&str; 6] = ["u", "v", "w", "p", "q", "r"];

/// The first non-finite state variable of `x`.
fn first_non_finite_state(x: &PlantState) -> Option<&'static str> {
    for i in 0..6 {
        if !x.eta[i].is_finite() {
            return Some(ETA_NAMES[i]);
        }
        if !x.nu[i].is_finite() {
            return Some(NU_NAMES[i]);
        }
    }
    if !x.actuators.delta_s.is_finite() {
        return Some("delta_s");
    }
    if !x.actuators.delta_r.is_finite() {
        return Some("delta_r");
    }
    if !x.actuators.n.is_finite() {
        return Some("n");
    }
    None
}

/// The first non-finite controller diagnostic.
fn first_non_finite_diagnostic(diag: &[f64], diag_names: &[&'static str]) -> Option<&'static str> {
    diag.iter()
        .zip(diag_names)
        .find(|(v, _)| !v.is_finite())
        .map(|(_, n)| *n)
}

fn check_envelope(s: &Scenario, t: f64, x: &PlantState, z_d: f64) -> Option<Outcome> {
    let e = &s.settings.envelope;
    let z = x.eta[2];
    let violated = |what| Some(Outcome::EnvelopeViolated { t, what });
    if x.eta[4].abs() > e.max_pitch {
        return violated(Violation::PitchLimit { theta: x.eta[4] });
    }
    if z < e.min_z {
        return violated(Violation::Surfaced { z });
    }
    if z > e.max_z {
        return violated(Violation::DepthLimit { z });
    }
    let diverged = |variable, value| Some(Outcome::Diverged { t, variable, value });
    if (z - z_d).abs() > e.max_depth_error {
        return diverged("depth_error", z - z_d);
    }
    for i in 0..3 {
        if x.nu[i].abs() > e.max_speed {
            return diverged(NU_NAMES[i], x.nu[i]);
        }
        if x.nu[i + 3].abs() > e.max_rate {
            return diverged(NU_NAMES[i + 3], x.nu[i + 3]);
        }
    }
    None
}

/// Advance the plant of `scenario` one step h from `x` at time `t` under `command` held.
pub fn step_plant(scenario: &Scenario, x: &PlantState, command: &Actuators, t: f64) -> PlantState {
    let (plant, env, h) = (&scenario.plant, &scenario.environment, scenario.settings.h);
    let faults = &scenario.faults;
    match scenario.settings.stepping {
        Stepping::Integrate(integrator) if faults.is_empty() => {
            let mut x0 = *x;
            x0.actuators = plant.actuators().step(&x.actuators, command, h);
            integrator.step(|tt, s| plant.derivative(tt, s, env), t, &x0, h)
        }
        Stepping::Integrate(integrator) => {
            // Faults act on the plant only (the controller sees their effect): on the
            // actuator positions, on the positions the forces see, and on the environment.
            let mut x0 = *x;
            x0.actuators = plant.actuators().step(&x.actuators, command, h);
            faults::apply_actuator_faults(faults, t, h, x, &mut x0, plant.actuators());
            if faults::propeller_lost(faults, t) {
                x0.actuators.n = 0.0;
            }
            let mut stopped = x0;
            stopped.actuators.n = 0.0;
            let env = faults::effective_environment(faults, t, env, plant.thrust(&stopped));
            integrator.step(
                |tt, s| plant.derivative(tt, &faults::effective_actuators(faults, t, s), &env),
                t,
                &x0,
                h,
            )
        }
        // Validated at load: peer stepping only exists for the fossen six-dof plant.
        Stepping::PeerEuler => plant.peer_step(x, command, env, h).unwrap_or(*x),
    }
}

/// Run `scenario` with `controller` (a fresh copy of the scenario's, or another one for
/// comparisons). `progress` is called with the step index every 10,000 steps.
pub fn run_with(
    scenario: &Scenario,
    mut controller: AnyController,
    observer: &mut impl Observer,
    progress: &mut dyn FnMut(u64),
) -> RunReport {
    let st = &scenario.settings;
    let plant = &scenario.plant;
    let mut heading = scenario.heading.for_controller(&controller);
    let mut guidance = scenario.reference.heading.guidance();
    // Only a fin whose limit lies past ±90° can be commanded infeasibly: check those runs.
    let fins = plant.actuators();
    let fin_limits = (fins.stern_plane.limit > MAX_FEASIBLE_FIN
        || fins.rudder.limit > MAX_FEASIBLE_FIN)
        .then_some((fins.stern_plane.limit, fins.rudder.limit));
    let names = scenario.diagnostic_names(&controller);
    let n_depth = controller.diagnostic_names().len();
    let mut diagnostics = vec![0.0; names.len()];
    let mut sensors = Sensors::new(&scenario.sensors, &scenario.faults, scenario.file.seed);
    // Validated at load, so construction cannot fail; a failure would mean no guard at all.
    let mut guard = InputGuard::new(scenario.guard, st.ts).ok();
    let mut events = EventLog::new(&scenario.faults);
    if let Some(note) = scenario.no_trim_note() {
        events.note(0.0, note);
    }
    let mut supervisor = Supervisor::new(scenario.fallbacks, plant.actuators().stern_plane.limit);
    let mut x = scenario.initial;
    let mut command = Actuators::default();
    let mut health = Health::Ok;
    let mut outcome = Outcome::Completed;
    let mut t_end = 0.0;
    let mut k = 0u64;
    let mut recorded = Vec::with_capacity(crate::recorder::STATE_COLUMNS.len() + names.len());
    let mut controlled = false;
    loop {
        let t = k as f64 * st.h;
        let mut reference = scenario.reference.sample(t);
        if let Some(g) = &guidance {
            g.apply(&mut reference);
        }
        // The diagnostics only change at a controller update and are checked right after it.
        if let Some(variable) = first_non_finite_state(&x) {
            outcome = Outcome::EnvelopeViolated {
                t,
                what: Violation::NonFinite { variable },
            };
            break;
        }
        let stop = check_envelope(scenario, t, &x, reference.z_d[0]);
        if stop.is_none() && k.is_multiple_of(st.control_every) {
            let m = sensors.measure(
                t,
                &x,
                &faults::current_at(&scenario.faults, t, &scenario.environment),
            );
            events.note_water_track(t, sensors.water_track_lost());
            if let Some(g) = &mut guidance {
                g.update(&m);
                g.apply(&mut reference);
            }
            // On a refused frame the controller is not called: its adaptation is frozen, the
            // command held (unless a fallback of the supervisor takes over).
            (command, health) = supervisor.control(
                t,
                m,
                &x,
                &reference,
                st.ts,
                guard.as_mut(),
                &mut events,
                (command, health),
                |m| {
                    let (depth, heading_diag) = diagnostics.split_at_mut(n_depth);
                    let (mut command, health) = controller.step(m, &reference, st.ts, depth);
                    let Some(h) = heading.as_mut() else {
                        return (command, health);
                    };
                    let out = h.step(m, &reference, st.ts);
                    command.delta_r = out.delta_r;
                    heading_diag.copy_from_slice(&out.diagnostics.values());
                    (
                        command,
                        if health == Health::Ok {
                            out.health
                        } else {
                            health
                        },
                    )
                },
            );
            if let Some(variable) = first_non_finite_diagnostic(&diagnostics, &names) {
                outcome = Outcome::EnvelopeViolated {
                    t,
                    what: Violation::NonFinite { variable },
                };
                break;
            }
            // As the fins take it: a limited fin clamps the command, whatever the law asked.
            if let Some((s_lim, r_lim)) = fin_limits {
                events.note_fin_command(
                    t,
                    command.delta_s.clamp(-s_lim, s_lim),
                    command.delta_r.clamp(-r_lim, r_lim),
                );
            }
        }
        controlled |= health == Health::Ok;
        let row = Row {
            step: k,
            t,
            state: &x,
            command: &command,
            reference: &reference,
            health,
            diagnostics: &diagnostics,
            controller: &controller,
            plant,
        };
        // Every recorded value (thrust, z_d, ... and any column added later) and the unrecorded
        // reference derivatives, before anything is observed.
        recorded.clear();
        crate::recorder::TimeSeries::values(&row, &mut recorded);
        if let Some(variable) = crate::finite::first_non_finite_column(&recorded, &names)
            .or_else(|| crate::finite::first_non_finite_reference(&reference))
        {
            outcome = Outcome::EnvelopeViolated {
                t,
                what: Violation::NonFinite { variable },
            };
            break;
        }
        events.record(t, health);
        observer.observe(&row);
        t_end = t;
        if let Some(o) = stop {
            outcome = o;
            break;
        }
        if k == st.steps {
            break;
        }
        if k.is_multiple_of(10_000) {
            progress(k);
        }
        x = step_plant(scenario, &x, &command, t);
        k += 1;
    }
    if outcome == Outcome::Completed && !controlled {
        outcome = Outcome::Held {
            health: crate::finite::health_name(health),
        };
    }
    RunReport {
        outcome,
        steps: k,
        t_end,
        events,
    }
}

/// Run `scenario` with its own controller.
pub fn run(
    scenario: &Scenario,
    observer: &mut impl Observer,
    progress: &mut dyn FnMut(u64),
) -> RunReport {
    run_with(scenario, scenario.controller.clone(), observer, progress)
}
