//! The cost of one controller-FMU step (21 inputs set, `fmi3DoStep` of one period, 3 outputs
//! read, through the C functions an importer calls) against one native update of the same
//! control loop, measured in the same run, interleaved, for docs/fmi.md.
//!
//! ```text
//! cargo run --release -p auvdive-fmi --example fmu_step_cost [SCENARIO] [ROUNDS]
//! ```
//!
//! SCENARIO defaults to scenarios/robust/remus-paper-20deg.toml. Its closed loop is run
//! first and every controller update's measurement and reference recorded; both paths then
//! replay those inputs, and the commands they give are checked equal.

use auvdive_core::controllers::{Measurement, Reference};
use auvdive_core::state::PlantState;
use auvdive_fmi::ffi::{
    fmi3DoStep, fmi3EnterInitializationMode, fmi3ExitInitializationMode, fmi3FreeInstance,
    fmi3GetFloat64, fmi3InstantiateCoSimulation, fmi3SetFloat64,
};
use auvdive_fmi::package::write_resources;
use auvdive_fmi::variables::{FmuKind, Slot, variables};
use auvdive_sim::control_loop::ControlLoop;
use auvdive_sim::events::EventLog;
use auvdive_sim::executor::{Observer, Row, run};
use auvdive_sim::scenario::Scenario;
use std::ffi::CString;
use std::hint::black_box;
use std::time::Instant;

/// Every control update's inputs.
struct Inputs {
    every: u64,
    frames: Vec<(Measurement, Reference)>,
}

impl Observer for Inputs {
    fn observe(&mut self, row: &Row<'_>) {
        if row.step.is_multiple_of(self.every) {
            let x = row.state;
            let m = Measurement::still_water(row.t, x.eta, x.nu);
            self.frames.push((m, *row.reference));
        }
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "scenarios/robust/remus-paper-20deg.toml".into());
    let rounds: usize = args
        .next()
        .map_or(5, |r| r.parse().expect("ROUNDS: a number"));
    let s = Scenario::load(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{e}"));
    let mut inputs = Inputs {
        every: s.settings.control_every,
        frames: Vec::new(),
    };
    run(&s, &mut inputs, &mut |_| {});
    let frames = inputs.frames;
    let ts = s.settings.ts;

    // The FMU path: the library's own functions, as an importer calls them.
    let dir = tempfile::tempdir().expect("a temporary directory");
    let token = write_resources(&s, FmuKind::Controller, dir.path()).expect("resources");
    let vars = variables(FmuKind::Controller, &s);
    let vr = |slot: Slot| vars.iter().find(|v| v.slot == slot).expect("a variable").vr;
    let mut in_vrs = Vec::new();
    for i in 0..6 {
        in_vrs.push(vr(Slot::Eta(i)));
    }
    for i in 0..6 {
        in_vrs.push(vr(Slot::Nu(i)));
    }
    in_vrs.push(vr(Slot::SurgeThroughWater));
    for i in 0..4 {
        in_vrs.push(vr(Slot::DepthReference(i)));
    }
    in_vrs.push(vr(Slot::HeadingReference));
    in_vrs.push(vr(Slot::YawRateReference(0)));
    in_vrs.push(vr(Slot::YawRateReference(1)));
    in_vrs.push(vr(Slot::PropellerReference));
    let out_vrs = [
        vr(Slot::SternCommand),
        vr(Slot::RudderCommand),
        vr(Slot::PropellerCommand),
    ];
    let name = CString::new("step_cost").expect("no NUL");
    let token = CString::new(token).expect("no NUL");
    let resources = CString::new(format!("{}/", dir.path().display())).expect("a path without NUL");
    let values = |(m, r): &(Measurement, Reference)| -> [f64; 21] {
        let mut v = [0.0; 21];
        v[..6].copy_from_slice(m.eta.as_slice());
        v[6..12].copy_from_slice(m.nu.as_slice());
        v[12] = m.u_r;
        v[13..17].copy_from_slice(&r.z_d);
        v[17] = r.psi_d;
        v[18..20].copy_from_slice(&r.r_d);
        v[20] = r.n_d;
        v
    };
    let fmu_round = |commands: &mut Vec<[f64; 3]>|
    // SAFETY: valid NUL-terminated strings and arrays of the lengths given, one instance used
    // from this thread only, freed once.
    unsafe {
        let fmu = fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            resources.as_ptr(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            None,
            std::ptr::null_mut(),
        );
        assert!(!fmu.is_null(), "instantiation failed");
        assert_eq!(
            fmi3EnterInitializationMode(fmu, false, 0.0, 0.0, false, 0.0),
            0
        );
        assert_eq!(fmi3ExitInitializationMode(fmu), 0);
        let start = Instant::now();
        for (k, frame) in frames.iter().enumerate() {
            let v = values(frame);
            let mut out = [0.0; 3];
            let (mut a, mut b, mut c, mut d) = (false, false, false, 0.0);
            let t = k as f64 * ts;
            fmi3SetFloat64(fmu, in_vrs.as_ptr(), 21, v.as_ptr(), 21);
            fmi3DoStep(fmu, t, ts, true, &mut a, &mut b, &mut c, &mut d);
            fmi3GetFloat64(fmu, out_vrs.as_ptr(), 3, out.as_mut_ptr(), 3);
            commands.push(black_box(out));
        }
        let elapsed = start.elapsed();
        fmi3FreeInstance(fmu);
        elapsed
    };
    let native_round = |commands: &mut Vec<[f64; 3]>| {
        let mut control = ControlLoop::new(&s, s.controller.clone());
        let mut events = EventLog::new(&[]);
        let start = Instant::now();
        for (k, (m, r)) in frames.iter().enumerate() {
            let t = k as f64 * ts;
            let mut m = *m;
            m.t = t;
            let x = PlantState {
                eta: m.eta,
                nu: m.nu,
                actuators: *control.command(),
            };
            control.update(t, m, &x, r, ts, &mut events);
            let c = control.command();
            commands.push(black_box([c.delta_s, c.delta_r, c.n]));
        }
        start.elapsed()
    };
    let (mut fmu_ns, mut native_ns, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..rounds {
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let native = native_round(&mut a).as_secs_f64();
        let fmu = fmu_round(&mut b).as_secs_f64();
        assert_eq!(a, b, "the FMU and the native loop gave different commands");
        let n = frames.len() as f64;
        native_ns.push(native / n * 1e9);
        fmu_ns.push(fmu / n * 1e9);
        ratios.push(fmu / native);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!(
        "{path}: {} controller updates per round, {rounds} interleaved rounds, commands equal",
        frames.len()
    );
    println!(
        "native ControlLoop::update      {:8.0} ns per update (median)",
        median(&mut native_ns)
    );
    println!(
        "FMU set 21 + doStep + get 3     {:8.0} ns per step (median)",
        median(&mut fmu_ns)
    );
    println!(
        "FMU / native                    {:8.2} (median of per-round ratios)",
        median(&mut ratios)
    );
}
