//! The C test program `tests/c/paper_replay.c`, compiled with the system `cc` against the
//! static library, replays the paper scenario's 200 s run through the C ABI and must
//! reproduce the Rust run's commands (and diagnostics) bit for bit.
#![allow(clippy::indexing_slicing)]

mod common;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Libraries the Rust standard library needs when linked statically into a C program on
/// Linux (what `rustc --print native-static-libs` lists).
const NATIVE_LIBS: &[&str] = &[
    "-lgcc_s",
    "-lutil",
    "-lrt",
    "-lpthread",
    "-lm",
    "-ldl",
    "-lc",
];

fn compile(dir: &Path) -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let exe = dir.join("paper_replay");
    let out = Command::new("cc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O1",
            "-I",
        ])
        .arg(manifest.join("include"))
        .arg(manifest.join("tests/c/paper_replay.c"))
        .arg(common::staticlib())
        .args(NATIVE_LIBS)
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("the system C compiler `cc` must be installed");
    assert!(
        out.status.success(),
        "cc failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

fn hex(v: f64) -> String {
    format!("{:016x}", v.to_bits())
}

fn write_data(path: &Path, steps: &[common::RecordedStep]) {
    let n_diag = steps[0].diagnostics.len();
    let mut s = format!("auvdive-replay 1 {} {}\n", steps.len(), n_diag);
    for st in steps {
        let inputs = [st.t]
            .iter()
            .chain(&st.eta)
            .chain(&st.nu)
            .chain(&st.reference.z_d)
            .chain(&[st.reference.psi_d, st.reference.n_d, st.dt])
            .chain(&st.command)
            .map(|&v| hex(v))
            .collect::<Vec<_>>()
            .join(" ");
        write!(s, "{inputs} {}", st.health).unwrap();
        for &d in &st.diagnostics {
            write!(s, " {}", hex(d)).unwrap();
        }
        s.push('\n');
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn c_program_reproduces_the_rust_run_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let exe = compile(dir.path());
    let (scenario, mut steps) = common::record_paper();
    // The full 200 s at h = Ts = 0.01 s: 20,001 control steps.
    assert_eq!(steps.len(), 20_001);
    assert_eq!(steps.last().unwrap().t, 200.0);
    assert!(steps.iter().all(|s| s.health == 0));
    let data = dir.path().join("paper.replay");
    write_data(&data, &steps);
    let toml = dir.path().join("paper.toml");
    std::fs::write(
        &toml,
        auvdive_sim::scenario::BUILTIN_SCENARIOS
            .iter()
            .find(|(n, _)| *n == scenario.name())
            .unwrap()
            .1,
    )
    .unwrap();

    let out = Command::new(&exe).arg(&data).arg(&toml).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(
        out.status.code(),
        Some(0),
        "the C commands differ:\n{stdout}"
    );
    assert!(stdout.contains("struct: 20001 rows compared, 0 mismatches"));
    assert!(stdout.contains("toml: 20001 rows compared, 0 mismatches"));

    // Negative control: the comparison sees a one-ulp change in one command.
    let k = 12_345;
    steps[k].command[0] = f64::from_bits(steps[k].command[0].to_bits() ^ 1);
    write_data(&data, &steps);
    let out = Command::new(&exe).arg(&data).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains(&format!("struct: row {k} delta_s")),
        "{stdout}"
    );
    assert!(
        stdout.contains("struct: 20001 rows compared, 1 mismatches"),
        "{stdout}"
    );
}
