//! A run whose vehicle has no steady flight within its fin limit says so with an event at
//! t = 0 (issue 13: "where none exists, the run says so instead of drifting silently").

use auvdive_sim::executor::{self, Observer, Row};
use auvdive_sim::scenario::Scenario;
use auvdive_sim::toml_input::TomlSource;
use std::path::Path;

struct Null;

impl Observer for Null {
    fn observe(&mut self, _: &Row<'_>) {}
}

fn events(buoyancy: f64) -> Vec<String> {
    let text = format!(
        "name = \"t\"\n[vehicle]\nbuiltin = \"remus100\"\nbuoyancy_error_n = {buoyancy}\n\
         [initial]\nz = 10.0\nu = 1.5\n[controller]\nkind = \"sliding-mode\"\n\
         [reference]\ndepth = {{ kind = \"constant\", z = 10.0 }}\n[timing]\nt_final = 5.0\nh = 0.01\n"
    );
    let s = Scenario::from_source(&TomlSource::new("<test>", text), Path::new(".")).unwrap();
    let report = executor::run(&s, &mut Null, &mut |_| {});
    report.events.events.into_iter().map(|e| e.what).collect()
}

#[test]
fn no_trim_within_the_fin_limit_is_an_event_and_a_trim_is_not() {
    assert!(events(0.0).is_empty(), "{:?}", events(0.0));
    assert!(events(5.0).is_empty(), "{:?}", events(5.0));
    let e = events(150.0);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].contains("buoyancy error of 150 N"), "{e:?}");
}

#[test]
fn a_dive_the_constant_thrust_vehicle_cannot_keep_its_speed_on_is_an_event() {
    // The paper trajectory's 0.475 m/s dives with 10 N of extra buoyancy need about twice the
    // REMUS thrust (3.86 N). With 5 N they need two fifths more at 1.5 m/s and still more at
    // every lower speed down to the fin limit: no steady flight either (this test once said
    // the vehicle could trade the shortfall for speed; the trim at lower speeds says not).
    // With 3 N it is short at 1.5 m/s but balances slower: no event.
    let run = |b: f64| {
        let text = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../scenarios/robust/remus-paper-20deg.toml"),
        )
        .unwrap()
        .replace(
            "plant = \"six-dof\"",
            &format!("plant = \"six-dof\"\nbuoyancy_error_n = {b}"),
        );
        let s = Scenario::from_source(&TomlSource::new("<test>", text), Path::new(".")).unwrap();
        let report = executor::run(&s, &mut Null, &mut |_| {});
        report
            .events
            .events
            .into_iter()
            .map(|e| e.what)
            .collect::<Vec<_>>()
    };
    let e = run(10.0);
    assert!(
        e.iter().any(|w| w.contains("the propeller gives 3.86 N")),
        "{e:?}"
    );
    let e = run(5.0);
    assert!(
        e.iter()
            .any(|w| w.contains("u = 0.522 to 1.500 m/s")
                && w.contains("the propeller gives 3.86 N")),
        "{e:?}"
    );
    assert!(run(3.0).is_empty(), "{:?}", run(3.0));
}

/// A depth step asks for the rate that reaches the new depth by the start of the metrics'
/// window. At 0.8 m/s the 10 → 30 m step of `remus-step-0p8` (t_step 20 s, window from 80 s)
/// needs 0.333 m/s, which needs more than the 20° stern plane: the event. At 1 m/s
/// (`remus-step-1ms`) the same step has a trim: none.
#[test]
fn a_step_the_vehicle_cannot_make_within_the_window_is_an_event() {
    let load = |name: &str| {
        Scenario::load(
            &Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../scenarios/robust")
                .join(name),
        )
        .unwrap()
    };
    let note = load("remus-step-0p8.toml")
        .no_trim_note()
        .expect("no trim at 0.8 m/s");
    assert!(
        note.contains("dive rate 0.333 m/s") && note.contains("no trim within the fin limit"),
        "{note}"
    );
    assert_eq!(load("remus-step-1ms.toml").no_trim_note(), None);
}
