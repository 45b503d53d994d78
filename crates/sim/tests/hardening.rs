//! Regression tests of issue 14 (hardening, round 2): each names its item and fails on the code
//! before the fix.

use auvdive_sim::executor::{self, Observer, Outcome, Row, Violation};
use auvdive_sim::recorder::TimeSeries;
use auvdive_sim::scenario::{GivenVehicle, Scenario};
use auvdive_sim::toml_input::TomlSource;
use std::path::Path;

/// The built-in `depth-pid-step` scenario with `edit` applied to its text (and 10 s long).
fn depth_pid(edit: impl Fn(String) -> String) -> String {
    let base = auvdive_sim::scenario::BUILTIN_SCENARIOS
        .iter()
        .find(|(n, _)| *n == "depth-pid-step")
        .unwrap()
        .1
        .replace("t_final = 120.0", "t_final = 10.0")
        .replace("transient = 60.0", "transient = 5.0");
    edit(base)
}

fn load(text: &str) -> auvdive_sim::Result<Scenario> {
    Scenario::from_source(
        &TomlSource::new("hostile.toml", text),
        Path::new(env!("CARGO_MANIFEST_DIR")),
    )
}

/// Observes that every value handed to an observer is finite.
struct AllFinite(TimeSeries, u64);

impl Observer for AllFinite {
    fn observe(&mut self, row: &Row<'_>) {
        self.0.observe(row);
        self.1 += 1;
    }
}

fn run(s: &Scenario) -> (executor::RunReport, TimeSeries) {
    let mut obs = AllFinite(TimeSeries::new(1, s.controller.diagnostic_names()), 0);
    let report = executor::run(s, &mut obs, &mut |_| {});
    obs.0.finish();
    (report, obs.0)
}

/// Sees only a row's fields (no recorded values), as a sweep's metrics do.
struct FieldsOnly;

impl Observer for FieldsOnly {
    fn observe(&mut self, _row: &Row<'_>) {}

    fn wants_values(&self) -> bool {
        false
    }
}

/// `run`'s report, also with an observer that wants no recorded values: the executor then
/// checks the row without forming it, and must end the run the same way.
fn run_checked(s: &Scenario) -> (executor::RunReport, TimeSeries) {
    let (report, series) = run(s);
    assert_eq!(executor::run(s, &mut FieldsOnly, &mut |_| {}), report);
    (report, series)
}

fn assert_all_finite(series: &TimeSeries) {
    for i in 0..series.rows() {
        for (j, v) in series.row(i).iter().enumerate() {
            assert!(v.is_finite(), "row {i} column {} = {v}", series.columns[j]);
        }
    }
}

/// Item 1: the reproducer of the issue (ω = 1e308: ż_d = +inf) is refused at load, naming the
/// term's omega.
#[test]
fn item1_overflowing_sine_reference_is_refused() {
    let text = depth_pid(|t| {
        t.replace(
            r#"depth = { kind = "step", z0 = 10.0, z1 = 20.0, t_step = 10.0 }"#,
            r#"depth = { kind = "sines", offset = 20.0, terms = [{ amplitude = 2.0, omega = 1e308 }] }"#,
        )
    });
    let e = load(&text).expect_err("accepted").to_string();
    assert!(
        e.contains("reference.depth.terms.0.omega") && e.contains("overflow"),
        "{e}"
    );
    // ω³·a overflowing (but not ω·a) is caught too.
    let text = depth_pid(|t| {
        t.replace(
            r#"depth = { kind = "step", z0 = 10.0, z1 = 20.0, t_step = 10.0 }"#,
            r#"depth = { kind = "sines", offset = 20.0, terms = [{ amplitude = 2.0, omega = 1e103 }] }"#,
        )
    });
    let e = load(&text).expect_err("accepted").to_string();
    assert!(e.contains("third derivative"), "{e}");
}

/// Item 1: a non-finite reference that got past validation (set directly) ends the run with a
/// named non-finite outcome before anything is recorded, instead of holding every step and
/// "completing".
#[test]
fn item1_non_finite_reference_ends_the_run_named() {
    let mut s = load(&depth_pid(|t| t)).unwrap();
    s.reference.depth = auvdive_sim::reference::DepthTrajectory::Sines {
        offset: 20.0,
        terms: vec![auvdive_sim::reference::Sine {
            amplitude: 2.0,
            omega: 1e308,
            phase: 0.0,
        }],
    };
    let (report, series) = run_checked(&s);
    assert_eq!(
        report.outcome,
        Outcome::EnvelopeViolated {
            t: 0.0,
            what: Violation::NonFinite {
                variable: "z_d_dot"
            }
        }
    );
    assert_eq!(series.rows(), 0);
}

/// Item 1: a Fossen vehicle with an absurd propeller diameter gives a non-finite thrust in
/// row 0: the vehicle is refused naming the key, or the run ends naming `thrust`; nothing
/// non-finite is recorded either way.
#[test]
fn item1_non_finite_thrust_is_refused_or_ends_the_run_named() {
    let fossen = auvdive_sim::vehicle::BUILTIN_VEHICLES
        .iter()
        .find(|(n, _)| *n == "remus100-fossen")
        .unwrap()
        .1;
    let text = regex_replace_line(fossen, "propeller_diameter", "propeller_diameter = 1e308");
    let vsrc = TomlSource::new("huge-prop.toml", text);
    let scenario_text = depth_pid(|t| t);
    let src = TomlSource::new("hostile.toml", scenario_text.as_str());
    let file = auvdive_sim::toml_input::parse_toml(&src).unwrap();
    match Scenario::from_file_with_vehicle(
        &src,
        Path::new("."),
        file,
        Some(GivenVehicle::Text(&vsrc)),
    ) {
        Err(e) => assert!(e.to_string().contains("propeller_diameter"), "{e}"),
        Ok(s) => {
            let (report, series) = run_checked(&s);
            assert_all_finite(&series);
            assert_eq!(
                report.outcome,
                Outcome::EnvelopeViolated {
                    t: 0.0,
                    what: Violation::NonFinite { variable: "thrust" }
                }
            );
        }
    }
}

/// `text` with its line starting with `key` replaced by `line`.
fn regex_replace_line(text: &str, key: &str, line: &str) -> String {
    let mut found = false;
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with(key) {
                found = true;
                line.to_owned()
            } else {
                l.to_owned()
            }
        })
        .collect();
    assert!(found, "no line {key}");
    out.join("\n") + "\n"
}

/// Item 1: a run whose controller was held on every update does not count as completed.
#[test]
fn item1_controller_held_throughout_is_not_completed() {
    let mut s = load(&depth_pid(|t| t)).unwrap();
    // The depth sensor off from t = 0 to the end: the guard refuses
    // every frame.
    s.faults.push(
        toml::from_str::<auvdive_sim::faults::Fault>(
            "kind = \"sensor-off\"\nsensor = \"depth\"\nt_start = 0.0\n",
        )
        .unwrap(),
    );
    let (report, series) = run(&s);
    assert_all_finite(&series);
    assert_eq!(
        report.outcome,
        Outcome::Held {
            health: "bad-input"
        },
        "{}",
        report.outcome.describe()
    );
    assert_eq!(report.outcome.kind(), "held");
}

/// Item 9: a control period outside the band every controller accepts is refused at load
/// (it would otherwise hold on every update).
#[test]
fn item9_control_period_beyond_the_dt_band_is_refused() {
    let text = depth_pid(|t| {
        t.replace("t_final = 10.0", "t_final = 40.0")
            .replace("ts = 0.01", "ts = 20.0")
    });
    let e = load(&text).expect_err("accepted").to_string();
    assert!(e.contains("timing.ts") && e.contains("<= 10"), "{e}");
}

/// Item 12: unknown keys in the unit variants of internally tagged enums (`paper` depth,
/// `propeller-loss` fault) are refused like everywhere else.
#[test]
fn item12_unknown_keys_in_unit_variants_are_refused() {
    let text = depth_pid(|t| {
        t.replace(
            r#"depth = { kind = "step", z0 = 10.0, z1 = 20.0, t_step = 10.0 }"#,
            r#"depth = { kind = "paper", anything = "goes" }"#,
        )
    });
    let e = load(&text).expect_err("accepted").to_string();
    assert!(e.contains("anything"), "{e}");
    let text = depth_pid(|t| {
        t + "\n[[faults]]\nkind = \"propeller-loss\"\nt_start = 1.0\nangle_deg = 1e308\n"
    });
    let e = load(&text).expect_err("accepted").to_string();
    assert!(e.contains("angle_deg"), "{e}");
    // Without the extra key both still load.
    let ok = depth_pid(|t| t + "\n[[faults]]\nkind = \"propeller-loss\"\nt_start = 1.0\n");
    load(&ok).unwrap();
}

/// Item 13: extra array elements are refused, not dropped.
#[test]
fn item13_extra_array_elements_are_refused() {
    for key in ["current_ned", "force_body", "moment_body"] {
        let text = depth_pid(|t| {
            format!("{t}\n[environment]\n{key} = [0.1, 0.2, 0.3, \"junk\", {{a = 1}}]\n")
        });
        let e = load(&text).expect_err(key).to_string();
        assert!(e.contains("exactly 3"), "{key}: {e}");
    }
    let text = depth_pid(|t| {
        t + "\n[[faults]]\nkind = \"current-step\"\nt_start = 1.0\ndelta_ned = [0.1, 0.0, 0.0, 9.0]\n"
    });
    assert!(load(&text).is_err());
}

/// Item 13: a sweep's `uniform = [8, 9, 10]` is refused (it was read as [8, 9]).
#[test]
fn item13_sweep_uniform_with_three_bounds_is_refused() {
    use auvdive_sim::sweep::file::Dispersion;
    assert!(toml::from_str::<Dispersion>("key = \"initial.z\"\nuniform = [8, 9]\n").is_ok());
    let e = toml::from_str::<Dispersion>("key = \"initial.z\"\nuniform = [8, 9, 10]\n")
        .expect_err("accepted")
        .to_string();
    assert!(e.contains("exactly 2"), "{e}");
}

/// Item 14: initial actuator states outside the fin limit or the rpm range are refused
/// (`delta_s_deg = 1000` was recorded as 17.45 rad with a 20 deg limit; `n_rpm = 1e308` clamped).
#[test]
fn item14_initial_actuator_states_are_checked() {
    for (line, key) in [
        ("delta_s_deg = 1000.0", "initial.delta_s_deg"),
        ("delta_s_deg = 25.0", "initial.delta_s_deg"),
        ("delta_r_deg = -30.0", "initial.delta_r_deg"),
        ("n_rpm = 1e308", "initial.n_rpm"),
    ] {
        let text = depth_pid(|t| t.replace("[initial]\n", &format!("[initial]\n{line}\n")));
        let e = load(&text).expect_err(line).to_string();
        assert!(e.contains(key), "{line}: {e}");
    }
    let ok = depth_pid(|t| {
        t.replace(
            "[initial]\n",
            "[initial]\ndelta_s_deg = 10.0\nn_rpm = 1500.0\n",
        )
    });
    load(&ok).unwrap();
}

/// Item 15: vehicle-file fin limits past 90 deg are refused like the scenario override.
#[test]
fn item15_vehicle_fin_limits_past_90_deg_are_refused() {
    let remus = auvdive_sim::vehicle::BUILTIN_VEHICLES
        .iter()
        .find(|(n, _)| *n == "remus100")
        .unwrap()
        .1;
    let src = TomlSource::new("hostile.toml", depth_pid(|t| t).as_str());
    for limit in ["180.0", "360.0", "1e308"] {
        let text = regex_replace_line(remus, "limit_deg", &format!("limit_deg = {limit}"));
        let vsrc = TomlSource::new("fins.toml", text);
        let file = auvdive_sim::toml_input::parse_toml(&src).unwrap();
        let e = Scenario::from_file_with_vehicle(
            &src,
            Path::new("."),
            file,
            Some(GivenVehicle::Text(&vsrc)),
        )
        .expect_err(limit)
        .to_string();
        assert!(e.contains("limit_deg") && e.contains("90"), "{limit}: {e}");
    }
}
