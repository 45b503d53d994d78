//! The fixed-rate reference loop (`examples/fixed_rate.rs`): lines piped through it give the
//! same commands as stepping the ABI directly, a bad line is held and flagged, and the
//! real-time mode keeps its period.
#![allow(clippy::indexing_slicing)]

mod common;

use auvdive_capi::*;
use std::io::Write;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn pipe(args: &[&str], input: &str) -> (String, String, Duration) {
    let started = Instant::now();
    let mut child = Command::new(common::example("fixed_rate"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let elapsed = started.elapsed();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
        elapsed,
    )
}

fn lines(n: usize) -> Vec<[f64; 17]> {
    (0..n)
        .map(|k| {
            let t = k as f64 * 0.01;
            let mut v = [0.0; 17];
            v[0] = t;
            v[3] = 7.0 + 0.1 * t;
            v[5] = 0.02;
            v[7] = 1.5;
            v[11] = -0.01 * t;
            v[13] = 7.0;
            v
        })
        .collect()
}

fn csv(rows: &[[f64; 17]]) -> String {
    let mut s = String::from("t,x,y,z,phi,theta,psi,u,v,w,p,q,r,z_d,z_d_dot,z_d_ddot,z_d_dddot\n");
    for r in rows {
        let fields: Vec<String> = r.iter().map(|v| format!("{v:?}")).collect();
        s.push_str(&fields.join(","));
        s.push('\n');
    }
    s
}

#[test]
fn piped_lines_give_the_abi_commands_and_a_bad_line_is_held() {
    let rows = lines(6);
    let mut input = csv(&rows);
    input.push_str("# a comment\n\n0.06,not,a,number\n");
    let (out, err, _) = pipe(&["--no-sleep"], &input);
    let out: Vec<&str> = out.lines().collect();
    assert_eq!(out[0], "t,delta_s,delta_r,n,health");
    assert_eq!(out.len(), 1 + 7, "{out:?}");
    assert!(err.contains("7 ticks"), "{err}");
    assert!(err.contains("1 bad lines"), "{err}");

    // The same steps through the ABI directly.
    let mut g = std::mem::MaybeUninit::uninit();
    let mut ctrl = std::ptr::null_mut();
    // SAFETY: writable structs and valid pointers.
    let g = unsafe {
        auvdive_nn_backstepping_gains_default(g.as_mut_ptr());
        g.assume_init()
    };
    // SAFETY: valid pointers.
    let rc = unsafe {
        auvdive_nn_backstepping_create(&g, std::ptr::null(), &mut ctrl, std::ptr::null_mut())
    };
    assert_eq!(rc, AUVDIVE_OK);
    let mut last = String::new();
    for (row, line) in rows.iter().zip(&out[1..]) {
        let m = AuvdiveMeasurement {
            t: row[0],
            eta: row[1..7].try_into().unwrap(),
            nu: row[7..13].try_into().unwrap(),
        };
        let r = AuvdiveReference {
            z_d: row[13..17].try_into().unwrap(),
            psi_d: 0.0,
            n_d: 1500.0,
        };
        let mut cmd = AuvdiveCommand::default();
        // SAFETY: a live handle and valid pointers.
        let h = unsafe { auvdive_step(ctrl, &m, &r, 0.01, &mut cmd, std::ptr::null_mut()) };
        let want = format!(
            "{:?},{:?},{:?},{:?},{h}",
            row[0], cmd.delta_s, cmd.delta_r, cmd.n
        );
        assert_eq!(*line, want);
        last = format!("{:?},{:?},{:?}", cmd.delta_s, cmd.delta_r, cmd.n);
    }
    assert_ne!(last, "0.0,0.0,1500.0", "the law must have acted");
    // The bad line: the last command held, health 1 (bad input).
    assert_eq!(out[7], format!("NaN,{last},1"));
    // SAFETY: the live handle, destroyed once.
    unsafe { auvdive_destroy(ctrl) };
}

#[test]
fn real_time_mode_keeps_the_period() {
    // 5 ticks at 50 Hz: the fifth is due 80 ms after the first.
    let (out, err, elapsed) = pipe(&["--rate", "50"], &csv(&lines(5)));
    assert_eq!(out.lines().count(), 6, "{out}");
    assert!(elapsed >= Duration::from_millis(80), "{elapsed:?}");
    assert!(err.contains("5 ticks at 50 Hz"), "{err}");
}

#[test]
fn a_toml_config_and_bad_arguments() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("pid.toml");
    std::fs::write(&cfg, "[controller]\nkind = \"depth-pid\"\n").unwrap();
    let (out, _, _) = pipe(
        &["--no-sleep", "--config", cfg.to_str().unwrap()],
        &csv(&lines(2)),
    );
    assert_eq!(out.lines().count(), 3);
    for args in [
        &["--rate", "0"][..],
        &["--bogus"],
        &["--config", "/nonexistent.toml"],
    ] {
        let st = Command::new(common::example("fixed_rate"))
            .args(args)
            .stdin(Stdio::null())
            .output()
            .unwrap();
        assert_eq!(st.status.code(), Some(2), "{args:?}");
    }
}
