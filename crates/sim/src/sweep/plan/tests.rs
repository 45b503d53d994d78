//! Unit tests of the plan: expansion, sampling designs, grids, choices.

use super::*;

/// Issue 14 item 18: a user string that a spreadsheet would run as a formula is
/// neutralised in runs.csv; negative numbers stay numbers.
#[test]
fn formula_like_strings_are_neutralised_and_numbers_kept() {
    let mut buf = ryu::Buffer::new();
    let s = |t: &str| cell(&toml::Value::String(t.into()), &mut ryu::Buffer::new());
    assert_eq!(s("=HYPERLINK(\"x\")"), "'=HYPERLINK(\"x\")");
    assert_eq!(s("+1"), "'+1");
    assert_eq!(s("@SUM(A1)"), "'@SUM(A1)");
    assert_eq!(s("-x"), "'-x");
    assert_eq!(s("remus100"), "remus100");
    assert_eq!(cell(&toml::Value::Float(-0.5), &mut buf), "-0.5");
    assert_eq!(cell(&toml::Value::Integer(-3), &mut buf), "-3");
}
use crate::reference::DepthTrajectory;

fn plan(body: &str) -> Plan {
    let text = format!("name = \"u\"\nbase = \"depth-pid-step\"\n{body}");
    Plan::from_source(TomlSource::new("u.toml", text), Path::new(".")).unwrap()
}

#[test]
fn runs_are_pure_functions_of_seed_and_index() {
    let body = "seed = 3\nruns = 50\n\
        [[dispersion]]\nkeys = [\"vehicle_file.hydrodynamics.y_rdot\", \"vehicle_file.hydrodynamics.n_vdot\"]\nrelative = 20\nlinked = true\n\
        [[dispersion]]\nkey = \"environment.current_ned\"\nhorizontal_speed = [0.1, 0.5]\n\
        [[dispersion]]\nkey = \"initial.theta_deg\"\nnormal = { mean = 1.0, std = 2.0 }\n";
    let p = plan(body);
    let q = plan(body);
    let other = plan(&body.replace("seed = 3", "seed = 4"));
    assert_eq!(p.total, 50);
    let mut thetas = Vec::new();
    for i in (0..50).rev() {
        let v = p.value_cells(i);
        assert_eq!(v, q.value_cells(i));
        assert_ne!(v, other.value_cells(i));
        let f: Vec<f64> = v.iter().map(|c| c.parse().unwrap()).collect();
        assert_eq!(f[0], f[1], "linked keys share the draw");
        assert!((1.93 * 0.8..=1.93 * 1.2).contains(&f[0]), "{f:?}");
        let speed = f[2].hypot(f[3]);
        assert!((0.1..=0.5).contains(&speed), "{speed}");
        thetas.push(f[4]);
        // The scenario really carries the values.
        let s = p.scenario(i).unwrap();
        assert_eq!(s.environment.current_ned.x, f[2]);
        assert_eq!(s.initial.eta[4], f[4].to_radians());
    }
    let mean = thetas.iter().sum::<f64>() / 50.0;
    let sd = (thetas.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / 49.0).sqrt();
    assert!(
        (mean - 1.0).abs() < 1.0 && (sd - 2.0).abs() < 0.8,
        "{mean} {sd}"
    );
}

/// `sampling`: a Latin hypercube and a Sobol design put one run of a grid point in each of
/// its N strata of every dispersed value (random draws do not); `random` is the default
/// and draws exactly what a sweep without the key draws; a paired grid repeats one design
/// at every point, an unpaired one draws a design per point.
#[test]
fn sampling_designs_stratify_each_grid_point() {
    let body = |sampling: &str| {
        format!(
            "seed = 11\nruns = 64\n{sampling}\n\
             [[grid]]\nkey = \"controller.gains.kp_z\"\nvalues = [0.1, 0.2]\n\
             [[dispersion]]\nkey = \"initial.theta_deg\"\nuniform = [-8.0, 8.0]\n\
             [[dispersion]]\nkey = \"environment.current_ned\"\nhorizontal_speed = [0.0, 0.5]\n"
        )
    };
    // Strata of θ(0) (16 deg over 64 runs) hit by grid point `point`'s runs.
    let strata = |p: &Plan, point: u64| {
        let mut hit = vec![0u32; 64];
        for r in 0..64 {
            let theta: f64 = p.value_cells(point * 64 + r)[1].parse().unwrap();
            hit[((theta + 8.0) / 16.0 * 64.0) as usize] += 1;
        }
        hit
    };
    let random = plan(&body(""));
    assert_eq!(random.sampling, Sampling::Random);
    let explicit = plan(&body("sampling = \"random\""));
    assert!((0..128).all(|i| random.value_cells(i) == explicit.value_cells(i)));
    assert!(strata(&random, 0).iter().any(|&c| c != 1));
    for name in ["lhs", "sobol"] {
        let p = plan(&body(&format!("sampling = \"{name}\"")));
        for point in [0, 1] {
            assert!(strata(&p, point).iter().all(|&c| c == 1), "{name}");
        }
        assert_ne!(p.value_cells(3)[1], p.value_cells(64 + 3)[1], "{name}");
        let paired = plan(&body(&format!("sampling = \"{name}\"\npaired = true")));
        assert_eq!(paired.value_cells(3)[1..], paired.value_cells(64 + 3)[1..]);
        // The run's scenario carries the placed value.
        let theta: f64 = p.value_cells(5)[1].parse().unwrap();
        assert_eq!(p.scenario(5).unwrap().initial.eta[4], theta.to_radians());
    }
    let text = format!(
        "name = \"u\"\nbase = \"depth-pid-step\"\n{}",
        body("sampling = \"sobol\"").replace("runs = 64", "runs = 70000")
    );
    let e = Plan::from_source(TomlSource::new("u.toml", text), Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(e.contains("sampling") && e.contains("65536"), "{e}");
}

/// A Saltelli design: block A_B^j repeats A's row exactly except in factor j, which is B's;
/// A and B differ in every factor; a `choice` option's inner numbers follow their factor;
/// `runs` must be N(k + 2).
#[test]
fn saltelli_blocks_swap_one_factor_at_a_time() {
    let body = "seed = 2\nruns = 40\nsampling = \"saltelli\"\n\
        [[dispersion]]\nkey = \"initial.theta_deg\"\nuniform = [-5.0, 5.0]\n\
        [[dispersion]]\nkey = \"reference.depth\"\nchoice = [{ kind = \"constant\", z = { uniform = [5.0, 9.0] } }, { kind = \"constant\", z = { uniform = [11.0, 15.0] } }]\n\
        [[dispersion]]\nkey = \"environment.current_ned\"\nhorizontal_speed = [0.0, 0.5]\n";
    let p = plan(body);
    // k = 3 factors, N = 40 / 5 = 8; the current is one factor of two columns (north,
    // east).
    let n = 8;
    let cols = |i: u64| p.value_cells(i);
    assert_eq!(cols(0).len(), 4, "{:?}", cols(0));
    let factor_cols: [&[usize]; 3] = [&[0], &[1], &[2, 3]];
    for m in 0..n {
        let (a, b) = (cols(m), cols(n + m));
        assert!(a[0] != b[0] && a[2] != b[2] && a[3] != b[3], "{a:?} {b:?}");
        for (j, f) in factor_cols.iter().enumerate() {
            let ab = cols((2 + j as u64) * n + m);
            for c in 0..4 {
                let want = if f.contains(&c) { &b[c] } else { &a[c] };
                assert_eq!(&ab[c], want, "row {m}, factor {j}, column {c}");
            }
        }
    }
    let e = Plan::from_source(
        TomlSource::new(
            "u.toml",
            format!(
                "name = \"u\"\nbase = \"depth-pid-step\"\n{}",
                body.replace("runs = 40", "runs = 42")
            ),
        ),
        Path::new("."),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("runs") && e.contains("N x (3 + 2)"), "{e}");
}

#[test]
fn grids_expand_last_axis_fastest() {
    let p = plan(
        "[[grid]]\nkey = \"controller.gains.kp_z\"\nvalues = [0.1, 0.2]\n\
         [[grid]]\nkey = \"timing.integrator\"\nvalues = [\"rk4\", \"euler\"]\n",
    );
    assert_eq!(p.total, 4);
    assert_eq!(p.value_cells(3), ["0.2", "euler"]);
    assert_eq!(p.grid_index(2), [1, 0]);
    // "rk4x" is not an integrator: found before any run.
    let text = "name = \"u\"\nbase = \"depth-pid-step\"\n[[grid]]\nkey = \"timing.integrator\"\nvalues = [\"rk4\", \"rk4x\"]\n";
    let e = Plan::from_source(TomlSource::new("u.toml", text), Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(e.contains("u.toml:4:1") && e.contains("rk4x"), "{e}");
}

#[test]
fn choices_draw_whole_tables_linked_and_paired() {
    let body = "seed = 5\nruns = 30\npaired = true\n\
        [[grid]]\nkey = \"controller\"\nvalues = [{ kind = \"depth-pid\" }, { kind = \"sliding-mode\" }]\n\
        [[dispersion]]\nkey = \"reference.depth\"\nchoice = [{ kind = \"constant\", z = 10.0 }, \
          { kind = \"step\", z0 = 10.0, z1 = { uniform = [12.0, 20.0] }, t_step = 5.0 }]\n\
        [[dispersion]]\nkey = \"initial.z\"\nlinked = true\nchoice = [{ uniform = [9.0, 11.0] }, 30.0]\n";
    let p = plan(body);
    assert_eq!(p.total, 60);
    let mut kinds = [0; 2];
    for i in 0..30 {
        let s = p.scenario(i).unwrap();
        let z0 = s.initial.eta[2];
        match s.reference.depth {
            DepthTrajectory::Constant { z } => {
                assert_eq!(z, 10.0);
                assert!((9.0..11.0).contains(&z0), "linked option 0: {z0}");
                kinds[0] += 1;
            }
            DepthTrajectory::Step { z1, .. } => {
                assert!((12.0..20.0).contains(&z1), "template drawn: {z1}");
                assert_eq!(z0, 30.0, "linked option 1");
                kinds[1] += 1;
            }
            ref other => panic!("{other:?}"),
        }
        // Paired: the second controller sees the same case.
        let t = p.scenario(30 + i).unwrap();
        assert_eq!(
            (t.reference.depth.clone(), t.initial),
            (s.reference.depth, s.initial)
        );
        assert_eq!(t.controller.name(), "sliding-mode");
    }
    assert!(kinds[0] > 5 && kinds[1] > 5, "{kinds:?}");
    // An option the scenario rejects, and a bad template, are found before any run.
    for bad in [
        r#"{ kind = "step", z0 = 10.0 }"#,
        r#"{ kind = "constant", z = { uniform = [3.0, 1.0] } }"#,
    ] {
        let text = format!(
            "name = \"u\"\nbase = \"depth-pid-step\"\nruns = 2\n[[dispersion]]\n\
             key = \"reference.depth\"\nchoice = [{{ kind = \"paper\" }}, {bad}]\n"
        );
        let e = Plan::from_source(TomlSource::new("u.toml", text), Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(e.contains("dispersion.0.choice.1"), "{e}");
    }
}

#[test]
fn flat_robust_gains_in_a_sweep_are_noted_once_each() {
    // A grid of controllers (one robust with a flat gain, one in tables, one other kind with
    // the same name) and a flat key on a robust base.
    let p = plan(
        "[[grid]]\nkey = \"controller\"\nvalues = [\
         { kind = \"nn-backstepping-robust\", gains = { q_min = 0.04 } },\
         { kind = \"nn-backstepping-robust\", gains.limits = { q_min = 0.04 } },\
         { kind = \"backstepping\", gains = { k1 = 0.5 } }]\n",
    );
    assert_eq!(p.notes().len(), 1, "{:?}", p.notes());
    assert!(
        p.notes()[0].starts_with("u.toml:")
            && p.notes()[0].contains("grid.0.values.0: gains key `q_min` is deprecated")
            && p.notes()[0].contains("`gains.limits.q_min`"),
        "{}",
        p.notes()[0]
    );
    // Once for the sweep, not again in each run's scenario (nobody prints those).
    assert!(p.scenario(0).unwrap().notes.is_empty());
    let text = "name = \"u\"\nbase = \"../../scenarios/robust/remus-paper-20deg.toml\"\n\
                [[grid]]\nkey = \"controller.gains.k3\"\nvalues = [30.0, 40.0]\n\
                [[grid]]\nkey = \"controller.gains.design.k1\"\nvalues = [0.4]\n";
    let p = Plan::from_source(TomlSource::new("u.toml", text), Path::new(".")).unwrap();
    assert_eq!(p.notes().len(), 1, "{:?}", p.notes());
    assert!(
        p.notes()[0].contains("sweep key `controller.gains.k3` is deprecated")
            && p.notes()[0].contains("`controller.gains.design.k3`"),
        "{}",
        p.notes()[0]
    );
    // The flat key sets the field in its table of the base (which has every table written
    // out), and runs.csv keeps the key as written.
    for (i, k3) in [(0, 30.0), (1, 40.0)] {
        match p.scenario(i).unwrap().controller {
            crate::controller::AnyController::NnBacksteppingRobust(c) => {
                assert_eq!(c.gains().design.k3, k3)
            }
            other => panic!("{}", other.kind()),
        }
    }
    assert_eq!(p.axes[0].key.full, "controller.gains.k3");
}

#[test]
fn runs_over_the_base_vehicle_build_what_its_text_builds() {
    // The base's vehicle is parsed once for the sweep; each run's scenario must be the one
    // its texts read back as (`to_texts` checks the file and the vehicle file equal).
    let p = plan(
        "seed = 3\nruns = 4\n[[dispersion]]\nkey = \"vehicle.buoyancy_error_n\"\n\
         uniform = [-5.0, 5.0]\n",
    );
    for i in 0..4 {
        let s = p.scenario(i).unwrap();
        assert_eq!(s.vehicle_text, p.vehicle_src.text());
        let (text, vehicle) = s.to_texts().unwrap();
        let back = Scenario::from_texts(
            &TomlSource::new("back.toml", text.as_str()),
            &TomlSource::new("vehicle.toml", vehicle.as_str()),
        )
        .unwrap();
        assert_eq!(back.vehicle.file, s.vehicle.file, "run {i}");
        assert_eq!(back.initial, s.initial, "run {i}");
    }
}
