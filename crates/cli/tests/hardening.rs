//! End-to-end regression tests of issue 14 (hardening, round 2) through the binary.

mod common;
use common::{BASE, SHORT_BASE, auvdive, stderr, stdout};

/// Write `text` as `s.toml` in a fresh directory.
fn scenario_dir(text: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), text).unwrap();
    dir
}

/// Item 1: the issue's reproducer (ω = 1e308) exits 2 naming the key, writes nothing.
#[test]
fn item1_overflowing_reference_exits_2_and_writes_nothing() {
    let dir = scenario_dir(&BASE.replace(
        r#"depth = { kind = "constant", z = 10.0 }"#,
        r#"depth = { kind = "sines", offset = 20.0, terms = [{ amplitude = 2.0, omega = 1e308 }] }"#,
    ));
    let o = auvdive(&["run", "s.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("reference.depth.terms.0.omega"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("out").exists());
}

/// Item 1: a controller held on every update (depth sensor off throughout) ends "held", exit 3;
/// no NaN is printed as a metric.
#[test]
fn item1_controller_held_throughout_exits_3() {
    let text =
        format!("{BASE}\n[[faults]]\nkind = \"sensor-off\"\nsensor = \"depth\"\nt_start = 0.0\n");
    let dir = scenario_dir(&text);
    let o = auvdive(&["run", "s.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(3), "{}\n{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("held"), "{}", stdout(&o));
    assert!(!stdout(&o).contains("NaN"), "{}", stdout(&o));
    let summary = std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap();
    assert!(summary.contains("\"kind\": \"held\""), "{summary}");
}

/// Item 7: a run whose recorded series cannot fit in memory (t_final = 1e7 s at h = 0.01 s,
/// every step recorded) is refused by `check` and `run` up front with its size (exit 2,
/// nothing written) instead of aborting on a failed allocation; recording every 10⁴th step
/// fits.
#[test]
fn item7_a_series_too_large_for_memory_is_refused_up_front() {
    let huge = BASE.replace("t_final = 2.0", "t_final = 1e7");
    assert_ne!(huge, BASE, "the base scenario's t_final changed");
    let dir = scenario_dir(&format!(
        "{huge}
[output]
every = 1
"
    ));
    for args in [
        vec!["check", "s.toml"],
        vec!["run", "s.toml", "--out", "out"],
    ] {
        let o = auvdive(&args, dir.path());
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains("output.every") && e.contains("GB"), "{e}");
    }
    assert!(!dir.path().join("out").exists());
    let sparse = scenario_dir(&format!(
        "{huge}
[output]
every = 10000
"
    ));
    let o = auvdive(&["check", "s.toml"], sparse.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// Item 18: `run --run I` without `--from-sweep` was silently ignored (a plain run), and an
/// initial rate of 1e308 deg/s was accepted and ended the run at t = 0.
#[test]
fn item18_run_index_needs_a_sweep_and_initial_rates_are_bounded() {
    let dir = scenario_dir(BASE);
    let o = auvdive(&["run", "s.toml", "--run", "3", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--from-sweep"), "{}", stderr(&o));
    assert!(!dir.path().join("out").exists());
    let fast = scenario_dir(&BASE.replace("u = 1.5", "u = 1.5\nq_deg_s = 1e308"));
    let o = auvdive(&["check", "s.toml"], fast.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("initial.q_deg_s"), "{}", stderr(&o));
}

/// Item 18: a 100,000-character name failed late (exit 4, the directory name too long); it is
/// refused at load with a short quote of it.
#[test]
fn item18_an_overlong_name_is_refused_at_load() {
    let long = "a".repeat(100_000);
    let dir = scenario_dir(&BASE.replace("name = \"t\"", &format!("name = \"{long}\"")));
    let o = auvdive(&["run", "s.toml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("key `name`") && stderr(&o).len() < 400,
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("out").exists());
}

/// Item 16: a wrongly typed or sized value in a vehicle file had no line, column or token
/// ("invalid type: string, expected f64"): the model-tagged enum buffered it away.
#[test]
fn item16_vehicle_file_type_and_length_errors_have_line_and_column() {
    let remus = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles/remus100.toml"),
    )
    .unwrap();
    let scenario = BASE.replace("builtin = \"remus100\"", "file = \"v.toml\"");
    for (from, to, line, token) in [
        ("weight = ", "weight = \"heavy\" #", "18:10", "\"heavy\""),
        ("r_g = ", "r_g = [0, 0] #", "21:7", "[0, 0]"),
    ] {
        let start = remus.find(&format!("\n{from}")).unwrap() + 1;
        let end = start + remus[start..].find('\n').unwrap();
        let text = format!("{}{}{}", &remus[..start], to, &remus[end..]);
        assert!(
            text.lines()
                .nth(line.split(':').next().unwrap().parse::<usize>().unwrap() - 1)
                .unwrap()
                .starts_with(to)
        );
        let dir = scenario_dir(&scenario);
        std::fs::write(dir.path().join("v.toml"), text).unwrap();
        let o = auvdive(&["check", "s.toml"], dir.path());
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains(&format!("v.toml:{line}")) && e.contains(token),
            "{e}"
        );
    }
}

/// Item 18: `report` on a non-UTF-8 CSV and `merge` on a directory that is not a sweep exited 4
/// (I/O) instead of 2 (bad input).
#[test]
fn item18_report_and_merge_call_foreign_input_bad_input() {
    let dir = scenario_dir(BASE);
    let o = auvdive(&["run", "s.toml", "--out", "r"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::write(dir.path().join("r/timeseries.csv"), b"\xff\xfe\x00bad").unwrap();
    // Without its manifest, which would refuse the changed file before it is read (item 17).
    std::fs::remove_file(dir.path().join("r/manifest.json")).unwrap();
    let o = auvdive(&["report", "r"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("not UTF-8"), "{}", stderr(&o));
    std::fs::create_dir(dir.path().join("plain")).unwrap();
    let o = auvdive(&["merge", "plain", "--out", "m"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("not a sweep directory"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("m").exists());
}

/// Item 18: `envelope.min_z = 1e308` blamed the default `max_z` (no line) and printed 309
/// digits.
#[test]
fn item18_a_huge_min_z_is_blamed_on_min_z_with_its_line() {
    let dir = scenario_dir(&format!("{BASE}\n[envelope]\nmin_z = 1e308\n"));
    let o = auvdive(&["check", "s.toml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("s.toml:") && e.contains("key `envelope.min_z` = 1e308"),
        "{e}"
    );
    assert!(e.len() < 200, "{e}");
}

/// Item 18: 200 current steps of 4 m/s each passed (each within the 5 m/s limit); what the
/// steps can add up to is checked, as is the buoyancy.
#[test]
fn item18_stacked_faults_cannot_exceed_the_current_and_buoyancy_limits() {
    let steps = |kind: &str, n: usize| {
        (0..n)
            .map(|i| format!("\n[[faults]]\n{kind}\nt_start = {i}.0\n"))
            .collect::<String>()
    };
    for (faults, what) in [
        (
            steps("kind = \"current-step\"\ndelta_ned = [4.0, 0.0, 0.0]", 200),
            "5 m/s",
        ),
        (
            steps("kind = \"buoyancy-step\"\ndelta_n = 900.0", 2),
            "1000 N",
        ),
    ] {
        let dir = scenario_dir(&format!("{BASE}{faults}"));
        let o = auvdive(&["check", "s.toml"], dir.path());
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("key `faults`") && stderr(&o).contains(what),
            "{}",
            stderr(&o)
        );
    }
    let one = scenario_dir(&format!(
        "{BASE}{}",
        steps("kind = \"current-step\"\ndelta_ned = [0.3, 0.0, 0.0]", 2)
    ));
    let o = auvdive(&["check", "s.toml"], one.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// Item 10: `run --force` without `--html` removes the previous run's report.html (it would
/// describe the old results); with `--html` it is written anew.
#[test]
fn item10_run_force_drops_the_previous_report() {
    let dir = scenario_dir(BASE);
    let o = auvdive(&["run", "s.toml", "--out", "out", "--html"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let report = dir.path().join("out/report.html");
    assert!(report.exists());
    let o = auvdive(&["run", "s.toml", "--out", "out", "--force"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        !report.exists(),
        "a stale report.html was left beside the new results"
    );
    assert!(dir.path().join("out/summary.json").exists());
}

/// Item 18: `bench --repeat 0` is refused (it printed a median of no runs).
#[test]
fn item18_bench_needs_at_least_one_repetition() {
    let dir = tempfile::tempdir().unwrap();
    let o = auvdive(&["bench", "--repeat", "0"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--repeat"), "{}", stderr(&o));
}

/// A directory with `SHORT_BASE` as base.toml and `sweep` as sweep.toml.
fn sweep_dir(sweep: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("base.toml"), SHORT_BASE).unwrap();
    std::fs::write(dir.path().join("sweep.toml"), sweep).unwrap();
    dir
}

/// A grid over `key` with `values` (TOML text) on base.toml.
fn grid_over(key: &str, values: &str) -> String {
    format!("name = \"g\"\nbase = \"base.toml\"\n[[grid]]\nkey = \"{key}\"\nvalues = {values}\n")
}

/// Item 3: an unknown `vehicle.builtin` in a grid is refused before any run, naming the sweep
/// file, the value's key and the value; nothing is written.
#[test]
fn item3_sweep_refuses_an_unknown_builtin_vehicle() {
    let dir = sweep_dir(&grid_over(
        "vehicle.builtin",
        r#"["remus100", "remus100-fossen", "no-such-vehicle"]"#,
    ));
    let o = auvdive(&["sweep", "sweep.toml", "--out", "out"], dir.path());
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    for want in [
        "sweep.toml:5",
        "grid.0.values.2",
        "vehicle.builtin",
        "no-such-vehicle",
    ] {
        assert!(e.contains(want), "{want:?} missing: {e}");
    }
    assert!(!dir.path().join("out").exists());
}

/// Item 3: each run of a grid over `vehicle.builtin` flies its own vehicle (the Fossen model
/// gives other metrics than Prestero's), and the replay from the sweep directory agrees.
#[test]
fn item3_sweep_applies_the_builtin_vehicle_and_replays_it() {
    let dir = sweep_dir(&grid_over(
        "vehicle.builtin",
        r#"["remus100", "remus100-fossen"]"#,
    ));
    let o = auvdive(&["sweep", "sweep.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("out/runs.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    let metrics = |r: &str| r.split_once(",completed,").map(|m| m.1.to_owned());
    assert_eq!(rows.len(), 2, "{csv}");
    assert!(
        metrics(rows[0]).is_some() && metrics(rows[1]).is_some(),
        "{csv}"
    );
    assert_ne!(
        metrics(rows[0]),
        metrics(rows[1]),
        "both runs flew one vehicle: {csv}"
    );
    for run in ["0", "1"] {
        let o = auvdive(
            &[
                "run",
                "--from-sweep",
                "out",
                "--run",
                run,
                "--out",
                &format!("r{run}"),
            ],
            dir.path(),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(stdout(&o).contains("identical"), "{}", stdout(&o));
    }
}

/// Item 3: `vehicle.file` cannot be varied (the sweep directory stores one vehicle), nor a
/// vehicle together with `vehicle_file.` keys: refused at load, naming key and value.
#[test]
fn item3_sweep_refuses_vehicle_keys_it_cannot_apply() {
    let dir = sweep_dir(&grid_over("vehicle.file", r#"["a.toml", "b.toml"]"#));
    let o = auvdive(&["sweep", "sweep.toml", "--out", "out"], dir.path());
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("sweep.toml") && e.contains("vehicle.file"),
        "{e}"
    );
    assert!(
        e.contains("a.toml") && e.contains("cannot be varied"),
        "{e}"
    );
    let both = format!(
        "{}[[grid]]\nkey = \"vehicle_file.hydrodynamics.m_uw\"\nvalues = [20.0, 24.0]\n",
        grid_over("vehicle.builtin", r#"["remus100", "remus100-fossen"]"#)
    );
    let dir = sweep_dir(&both);
    let o = auvdive(&["sweep", "sweep.toml", "--out", "out"], dir.path());
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("remus100-fossen") && e.contains("vehicle_file."),
        "{e}"
    );
    assert!(!dir.path().join("out").exists());
}

/// Two shards (0/2 and 1/2) of a 4-run grid in `a` and `b`.
fn two_shards() -> tempfile::TempDir {
    let dir = sweep_dir(&grid_over("controller.gains.kp_z", "[0.1, 0.2, 0.3, 0.4]"));
    for (out, shard) in [("a", "0/2"), ("b", "1/2")] {
        let o = auvdive(
            &["sweep", "sweep.toml", "--out", out, "--shard", shard],
            dir.path(),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    dir
}

/// Item 11: a merge refused for a missing shard writes nothing, so the corrected merge into
/// the same `--out` then succeeds.
#[test]
fn item11_a_refused_merge_leaves_nothing_behind() {
    let dir = two_shards();
    let o = auvdive(&["merge", "a", "--out", "m"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("run 1 is missing"), "{}", stderr(&o));
    assert!(!dir.path().join("m").exists(), "the refused merge wrote m/");
    let o = auvdive(&["merge", "a", "b", "--out", "m"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(dir.path().join("m/summary.json").exists());
}

/// Item 11: a shard whose rows the summary cannot read (an unknown outcome) is refused before
/// `--out` is created, naming the shard's file and the cell.
#[test]
fn item11_a_shard_with_a_bad_row_is_refused_before_writing() {
    let dir = two_shards();
    let runs = dir.path().join("b/runs.csv");
    let text = std::fs::read_to_string(&runs).unwrap();
    std::fs::write(&runs, text.replacen(",completed,", ",bogus,", 1)).unwrap();
    std::fs::remove_file(dir.path().join("b/manifest.json")).unwrap();
    let o = auvdive(&["merge", "a", "b", "--out", "m"], dir.path());
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("runs.csv") && e.contains("bogus"), "{e}");
    assert!(!dir.path().join("m").exists(), "the refused merge wrote m/");
}

/// A depth PID on an unlimited stern plane (the paper's setting) 20 m above its reference,
/// its command limited to `fin_limit` rad: beyond π/2 the law commands more than ±90° at once.
fn unlimited_fin(fin_limit: f64) -> String {
    format!(
        r#"
name = "wide"
[vehicle]
builtin = "remus100"
stern_plane = {{ unlimited = true }}
[initial]
z = 10.0
u = 1.5
[controller]
kind = "depth-pid"
gains = {{ kp_theta = 10.0, fin_limit = {fin_limit:?} }}
[reference]
depth = {{ kind = "constant", z = 30.0 }}
[timing]
t_final = 2.0
h = 0.01
"#
    )
}

fn summary_json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Item 19: a stern-plane command beyond ±90° on an unlimited fin is flagged: an event at
/// its time and `feasible: false` in summary.json, with the data kept; within ±90° the run
/// says `feasible: true`.
#[test]
fn item19_a_fin_command_beyond_90_deg_is_flagged_infeasible() {
    let dir = scenario_dir(&unlimited_fin(3.0));
    let o = auvdive(&["run", "s.toml", "--out", "out"], dir.path());
    assert!(stdout(&o).contains("infeasible"), "{}", stdout(&o));
    let s = summary_json(&dir.path().join("out/summary.json"));
    assert_eq!(s["feasible"], serde_json::json!(false), "{s}");
    let events = s["events"].as_array().unwrap();
    let e = events
        .iter()
        .find(|e| {
            e["what"]
                .as_str()
                .unwrap()
                .starts_with("infeasible: stern-plane")
        })
        .unwrap_or_else(|| panic!("no infeasibility event: {events:?}"));
    assert_eq!(e["t"], serde_json::json!(0.0), "{e}");
    assert!(
        dir.path().join("out/timeseries.csv").exists(),
        "the data are kept"
    );

    let dir = scenario_dir(&unlimited_fin(1.0));
    let o = auvdive(&["run", "s.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = summary_json(&dir.path().join("out/summary.json"));
    assert_eq!(s["feasible"], serde_json::json!(true), "{s}");
}

/// Item 19: a sweep counts its infeasible runs (the last runs.csv column, appended after the
/// metrics, and `infeasible_runs` in summary.json); the columns before it keep their order.
#[test]
fn item19_sweeps_count_infeasible_runs_in_a_last_column() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("base.toml"), unlimited_fin(0.5)).unwrap();
    std::fs::write(
        dir.path().join("sweep.toml"),
        grid_over("controller.gains.fin_limit", "[0.5, 2.0, 3.0]"),
    )
    .unwrap();
    let o = auvdive(&["sweep", "sweep.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("out/runs.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "run,controller.gains.fin_limit,outcome,detail,event_t,t_end,rms_depth_error,\
         max_depth_error,max_abs_theta,saturation_fraction,control_effort,\
         delta_s_total_variation,max_abs_delta_s,rms_heading_error,max_heading_error,feasible,\
         iae_depth,ise_depth,itae_depth,iae_heading,ise_heading,itae_heading,step_rise_time,\
         step_settling_time,step_overshoot,no_trim"
    );
    // `feasible`, then the 9 control metrics appended after it (issue 15 item 4) and
    // `no_trim` (issue 13).
    let last: Vec<&str> = lines.map(|l| l.rsplit(',').nth(10).unwrap()).collect();
    assert_eq!(last, ["true", "false", "false"], "{csv}");
    let s = summary_json(&dir.path().join("out/summary.json"));
    assert_eq!(s["infeasible_runs"], serde_json::json!(2), "{s}");
    assert!(stdout(&o).contains("infeasible: 2 runs"), "{}", stdout(&o));
}

/// Issue 13: a run whose vehicle has no steady flight (here a 60 N buoyancy error the fins
/// cannot hold at 1.5 m/s) is marked `no_trim` in runs.csv and counted in summary.json; its
/// replay leaves `scenario.toml` and `vehicle.toml`, which run and trim on their own.
#[test]
fn sweeps_mark_runs_without_trim_and_replays_leave_a_scenario_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("base.toml"),
        unlimited_fin(0.3).replace("stern_plane = { unlimited = true }\n", ""),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("sweep.toml"),
        grid_over("vehicle.buoyancy_error_n", "[0.0, 60.0]"),
    )
    .unwrap();
    let o = auvdive(&["sweep", "sweep.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("out/runs.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with(",no_trim"), "{csv}");
    let last: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap())
        .collect();
    assert_eq!(last, ["false", "true"], "{csv}");
    let s = summary_json(&dir.path().join("out/summary.json"));
    assert_eq!(s["no_trim_runs"], serde_json::json!(1), "{s}");
    assert!(stdout(&o).contains("no trim: 1 runs"), "{}", stdout(&o));

    let o = auvdive(
        &["run", "--from-sweep", "out", "--run", "1", "--out", "r"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let scenario = std::fs::read_to_string(dir.path().join("r/scenario.toml")).unwrap();
    assert!(scenario.contains("file = \"vehicle.toml\""), "{scenario}");
    assert!(scenario.contains("buoyancy_error_n = 60.0"), "{scenario}");
    let o = auvdive(&["run", "r/scenario.toml", "--out", "again"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(dir.path().join("r/timeseries.csv")).unwrap(),
        std::fs::read(dir.path().join("again/timeseries.csv")).unwrap()
    );
    let o = auvdive(&["trim", "r/scenario.toml"], dir.path());
    assert_eq!(o.status.code(), Some(3), "{}", stdout(&o));
}

/// Item 19: `compare` marks an infeasible controller run in compare.md and in a `feasible`
/// column appended to compare.csv, and its page says so.
#[test]
fn item19_compare_marks_an_infeasible_run() {
    let dir = scenario_dir(&unlimited_fin(3.0));
    let o = auvdive(
        &[
            "compare",
            "s.toml",
            "--controllers",
            "depth-pid,sliding-mode",
            "--out",
            "c",
            "--html",
        ],
        dir.path(),
    );
    assert!(o.status.code().is_some(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("c/compare.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(header.contains(",form,feasible,"), "{csv}");
    // Counted from the end: the outcome and form cells are quoted and may hold commas.
    let from_end = header
        .split(',')
        .rev()
        .position(|c| c == "feasible")
        .unwrap();
    let flags: Vec<&str> = lines
        .map(|l| l.rsplit(',').nth(from_end).unwrap())
        .collect();
    assert_eq!(flags, ["false", "true"], "{csv}");
    let md = std::fs::read_to_string(dir.path().join("c/compare.md")).unwrap();
    let row = |c: &str| {
        md.lines()
            .find(|l| l.starts_with(&format!("| {c} |")))
            .unwrap()
    };
    assert!(row("depth-pid").contains("INFEASIBLE"), "{md}");
    assert!(!row("sliding-mode").contains("INFEASIBLE"), "{md}");
    let html = std::fs::read_to_string(dir.path().join("c/report.html")).unwrap();
    assert!(
        html.contains("a fin was commanded beyond"),
        "the page does not mark it"
    );
}

/// Hold `dir`'s output lock as another auvdive would, the holder line saying `holder`.
fn hold_lock(dir: &std::path::Path, holder: &str) -> std::fs::File {
    std::fs::create_dir_all(dir).unwrap();
    let f = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(true)
        .open(dir.join(".auvdive.lock"))
        .unwrap();
    f.try_lock().unwrap();
    std::fs::write(dir.join(".auvdive.lock"), holder).unwrap();
    f
}

/// Item 4: every command that writes into an output directory refuses one another process
/// holds: exit 4, naming the directory and the holder, and nothing written.
#[test]
fn item4_every_writer_refuses_a_locked_output_dir() {
    let dir = two_shards();
    std::fs::write(dir.path().join("s.toml"), BASE).unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["run", "s.toml", "--out", "busy"], "busy"),
        (
            &[
                "compare",
                "s.toml",
                "--controllers",
                "depth-pid",
                "--out",
                "busy",
            ],
            "busy",
        ),
        (&["sweep", "sweep.toml", "--out", "busy"], "busy"),
        (
            &[
                "sweep",
                "sweep.toml",
                "--out",
                "a",
                "--shard",
                "0/2",
                "--resume",
            ],
            "a",
        ),
        (&["merge", "a", "b", "--out", "busy"], "busy"),
        (
            &["run", "--from-sweep", "a", "--run", "0", "--out", "busy"],
            "busy",
        ),
        (&["report", "a"], "a"),
        (&["reproduce", "--out", "busy"], "busy"),
    ];
    for (args, locked) in cases {
        let holder = format!("pid 4242: auvdive test holding {locked}");
        let lock = hold_lock(&dir.path().join(locked), &holder);
        let before = std::fs::read_dir(dir.path().join(locked)).unwrap().count();
        let o = auvdive(args, dir.path());
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(4), "{args:?}: {e}");
        assert!(e.contains(locked) && e.contains(&holder), "{args:?}: {e}");
        let after = std::fs::read_dir(dir.path().join(locked)).unwrap().count();
        assert_eq!(before, after, "{args:?} wrote into the locked directory");
        drop(lock);
    }
}

/// Item 4: the lock lives as long as the command: a second `run` started while the first is
/// still simulating exits 4 naming the first's pid; the first's results are complete.
#[test]
fn item4_a_second_run_during_the_first_is_refused() {
    let long = BASE.replace("t_final = 2.0", "t_final = 20000.0");
    let dir = scenario_dir(&long);
    let mut first = std::process::Command::new(env!("CARGO_BIN_EXE_auvdive"))
        .args(["run", "s.toml", "--out", "out"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Until the first holds the lock (or ends: then the test cannot observe the race).
    let lock_path = dir.path().join("out/.auvdive.lock");
    let held = (0..2000).any(|_| {
        std::thread::sleep(std::time::Duration::from_millis(5));
        std::fs::File::open(&lock_path).is_ok_and(|f| f.try_lock().is_err())
    });
    let second = auvdive(&["run", "s.toml", "--out", "out", "--force"], dir.path());
    let still_running = first.try_wait().unwrap().is_none();
    let _ = first.kill();
    let _ = first.wait();
    assert!(
        held && still_running,
        "the first run never held the lock while running"
    );
    let e = stderr(&second);
    assert_eq!(second.status.code(), Some(4), "{e}");
    assert!(e.contains(&format!("pid {}", first.id())), "{e}");
}

/// Item 4: the lock file left behind does not count as results: a fresh directory holding
/// only it is written without --force, and results are still refused without --force.
#[test]
fn item4_the_lock_file_is_not_a_result() {
    let dir = scenario_dir(BASE);
    drop(hold_lock(&dir.path().join("out"), "pid 1: gone"));
    let o = auvdive(&["run", "s.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = auvdive(&["run", "s.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("already holds results"),
        "{}",
        stderr(&o)
    );
    let o = auvdive(&["report", "out"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// Run auvdive in `cwd` with `AUVDIVE_ITEM6` = `marker` in its environment.
fn auvdive_with_marker(args: &[&str], cwd: &std::path::Path, marker: &str) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_auvdive"))
        .args(args)
        .current_dir(cwd)
        .env("AUVDIVE_ITEM6", marker)
        .output()
        .unwrap()
}

/// Item 6: a `vehicle.file` or a sweep `base` naming a file that is not TOML
/// (/proc/self/environ: the process's environment) is refused as such, its content unquoted.
#[cfg(target_os = "linux")]
#[test]
fn item6_a_file_that_is_not_toml_is_named_not_quoted() {
    let marker = "item6-secret-7f3a";
    let dir =
        scenario_dir(&BASE.replace(r#"builtin = "remus100""#, r#"file = "/proc/self/environ""#));
    std::fs::write(
        dir.path().join("sweep.toml"),
        "name = \"g\"\nbase = \"/proc/self/environ\"\n[[grid]]\nkey = \"timing.h\"\nvalues = [0.01]\n",
    )
    .unwrap();
    for args in [
        &["run", "s.toml", "--out", "out"][..],
        &["sweep", "sweep.toml", "--out", "out"],
    ] {
        let o = auvdive_with_marker(args, dir.path(), marker);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(
            e.contains("/proc/self/environ") && e.contains("is not a TOML file"),
            "{e}"
        );
        assert!(!e.contains(marker), "{args:?} quoted the environment: {e}");
    }
    assert!(!dir.path().join("out").exists());
}

/// Item 6: a text file that is not TOML (here a credentials file) is named with its line and
/// column, its content unquoted; a schema error quotes only the offending token, cut short.
#[test]
fn item6_syntax_errors_quote_nothing_and_schema_errors_only_the_token() {
    let dir = scenario_dir(&BASE.replace(r#"builtin = "remus100""#, r#"file = "cred.txt""#));
    std::fs::write(
        dir.path().join("cred.txt"),
        "user: bob\npassword: hunter2-item6\n",
    )
    .unwrap();
    let o = auvdive(&["check", "s.toml"], dir.path());
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("cred.txt:1:") && e.contains("is not valid TOML"),
        "{e}"
    );
    assert!(!e.contains("bob") && !e.contains("hunter2"), "{e}");

    let long = "x".repeat(400);
    let dir = scenario_dir(&BASE.replace("h = 0.01", &format!("h = \"{long}\"\nkp_zz = 1")));
    let o = auvdive(&["check", "s.toml"], dir.path());
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("expected f64") && !e.contains(&"x".repeat(61)),
        "{e}"
    );
    let dir = scenario_dir(&BASE.replace("h = 0.01", "h = 0.01\nkp_zz = 1"));
    let e = stderr(&auvdive(&["check", "s.toml"], dir.path()));
    assert!(
        e.contains("unknown field `kp_zz`") && e.contains("(at `kp_zz`)"),
        "{e}"
    );
}

/// Item 6: relative paths resolve against the file that names them, not the working
/// directory: a scenario's `vehicle.file`, a sweep's `base` and that base's vehicle.
#[test]
fn item6_relative_paths_resolve_against_the_naming_file() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("inputs");
    std::fs::create_dir(&sub).unwrap();
    let vehicle = concat!(env!("CARGO_MANIFEST_DIR"), "/../../vehicles/remus100.toml");
    std::fs::copy(vehicle, sub.join("v.toml")).unwrap();
    let base = SHORT_BASE.replace(r#"builtin = "remus100""#, r#"file = "v.toml""#);
    std::fs::write(sub.join("base.toml"), base).unwrap();
    std::fs::write(
        sub.join("sweep.toml"),
        grid_over("controller.gains.kp_z", "[0.1, 0.2]"),
    )
    .unwrap();
    let o = auvdive(&["check", "inputs/base.toml"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = auvdive(&["sweep", "inputs/sweep.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!dir.path().join("v.toml").exists());
}

/// Item 17: a finished run ends with a manifest of its files and no incomplete mark; a set
/// left with the mark (as a kill leaves it: `kill.rs` does it for real), or whose files no
/// longer match the manifest, is refused by `report` (exit 2) naming what is wrong.
#[test]
fn item17_report_refuses_an_unfinished_or_changed_result_set() {
    use auvdive_sim::output::{INCOMPLETE_FILE, MANIFEST_FILE};
    let dir = scenario_dir(BASE);
    let out = dir.path().join("out");
    let o = auvdive(&["run", "s.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!out.join(INCOMPLETE_FILE).exists());
    let manifest = summary_json(&out.join(MANIFEST_FILE));
    let names: Vec<&str> = manifest["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    assert!(
        names.contains(&"timeseries.csv") && names.contains(&"summary.json"),
        "{names:?}"
    );
    let o = auvdive(&["report", "out"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    std::fs::write(
        out.join(INCOMPLETE_FILE),
        "pid 99: auvdive run s.toml --out out\n",
    )
    .unwrap();
    let o = auvdive(&["report", "out"], dir.path());
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("incomplete") && e.contains("pid 99") && e.contains("--force"),
        "{e}"
    );
    std::fs::remove_file(out.join(INCOMPLETE_FILE)).unwrap();

    let csv = out.join("timeseries.csv");
    let text = std::fs::read(&csv).unwrap();
    std::fs::write(&csv, &text[..text.len() / 2]).unwrap();
    let o = auvdive(&["report", "out"], dir.path());
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("timeseries.csv") && e.contains("bytes"), "{e}");
    std::fs::remove_file(&csv).unwrap();
    let o = auvdive(&["report", "out"], dir.path());
    assert!(stderr(&o).contains("missing"), "{}", stderr(&o));

    // Run again over it: the new set is complete again.
    let o = auvdive(&["run", "s.toml", "--out", "out", "--force"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = auvdive(&["report", "out"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// Item 17: a sweep stopped by `--max-runs` stays marked incomplete: `report` and `merge`
/// refuse it and point at `--resume`; once resumed to the end it is complete.
#[test]
fn item17_a_sweep_stopped_early_is_refused_until_resumed() {
    let dir = sweep_dir(&grid_over("controller.gains.kp_z", "[0.1, 0.2, 0.3, 0.4]"));
    let o = auvdive(
        &["sweep", "sweep.toml", "--out", "part", "--max-runs", "2"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for args in [vec!["report", "part"], vec!["merge", "part", "--out", "m"]] {
        let o = auvdive(&args, dir.path());
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains("incomplete") && e.contains("--resume"), "{e}");
    }
    assert!(!dir.path().join("m").exists(), "the refused merge wrote m/");
    let o = auvdive(
        &["sweep", "sweep.toml", "--out", "part", "--resume"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = auvdive(&["report", "part"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// Item 17: the temporary files a killed auvdive left (`.NAME.tmp-XXXXXX`, `.NAME.merge-PID`),
/// in the directory and below it, are removed by the next writer; other hidden files stay.
#[test]
fn item17_the_next_writer_removes_stale_temporary_files() {
    let dir = scenario_dir(BASE);
    let out = dir.path().join("out");
    std::fs::create_dir_all(out.join("sub")).unwrap();
    let stale = [
        out.join(".timeseries.csv.tmp-Ab12Cd"),
        out.join(".runs.csv.merge-4242"),
        out.join("sub/.timeseries.csv.tmp-zz99yy"),
    ];
    for p in &stale {
        std::fs::write(p, "half written").unwrap();
    }
    std::fs::write(out.join(".mine"), "kept").unwrap();
    let o = auvdive(&["run", "s.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for p in &stale {
        assert!(!p.exists(), "{} was left", p.display());
    }
    assert_eq!(std::fs::read_to_string(out.join(".mine")).unwrap(), "kept");
}
