//! Input sizes the parsers must refuse or handle lazily, measured with a counting allocator
//! (`allocation_counter`, per thread). Regression tests for the fuzzer's 22.7 GB run: a text
//! handed over without a file (Python, generated scenarios, the fuzzer) was parsed whatever its
//! size, at about 50 bytes of parser memory per input byte; and a `linspace` axis was expanded
//! into all its values and each validated as a scenario before the first run (10 million
//! points: hundreds of MB and hours).

use auvdive_sim::scenario::Scenario;
use auvdive_sim::sweep::Plan;
use auvdive_sim::toml_input::{MAX_INPUT_BYTES, TomlSource};
use std::path::Path;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The built-in paper scenario after a `padding` array of at least `bytes` bytes (an unknown
/// key, so a parser that reads the text fails only after holding all of it).
fn padded_scenario(bytes: usize) -> String {
    let mut t = String::with_capacity(bytes + 8192);
    t.push_str("padding = [");
    while t.len() < bytes {
        t.push_str("1.0, ");
    }
    t.push_str("1.0]\n");
    t.push_str(auvdive_sim::scenario::BUILTIN_SCENARIOS[0].1);
    t
}

/// At most 300 characters of `e`, for assertion messages.
fn short(e: &str) -> String {
    e.chars().take(300).collect()
}

#[test]
fn text_over_the_input_limit_is_refused_before_parsing() {
    let bytes = MAX_INPUT_BYTES as usize + 1024;
    // Built outside the measurement: only what the parser allocates counts.
    let text = padded_scenario(bytes);
    assert!(text.len() as u64 > MAX_INPUT_BYTES);
    let src = TomlSource::new("huge.toml", text);
    let mut result = None;
    let info = allocation_counter::measure(|| {
        result = Some(Scenario::from_source(&src, Path::new(".")));
    });
    let e = result
        .unwrap()
        .expect_err("a text over the input limit was accepted")
        .to_string();
    assert!(
        e.contains("huge.toml")
            && e.contains("limited to")
            && e.contains(&src.text().len().to_string()),
        "{}",
        short(&e)
    );
    // Parsing it would hold ~50 bytes per byte (~200 MB); refusing it needs almost nothing.
    assert!(
        info.bytes_max < 1 << 20,
        "refusing a {} byte text allocated up to {} bytes",
        src.text().len(),
        info.bytes_max
    );
    // The limit is the same as for files: just under it, the text is parsed (and fails on
    // the unknown key, naming it).
    let under = padded_scenario(MAX_INPUT_BYTES as usize - 8192);
    assert!(under.len() as u64 <= MAX_INPUT_BYTES);
    let e = Scenario::from_source(&TomlSource::new("big.toml", under), Path::new("."))
        .expect_err("unknown key accepted")
        .to_string();
    assert!(
        e.contains("big.toml") && e.contains("padding"),
        "{}",
        short(&e)
    );
    // The quoted line is cut, so the message stays readable.
    assert!(e.len() < 1000, "a {} byte message: {}", e.len(), short(&e));
}

#[test]
fn a_ten_million_point_linspace_is_neither_expanded_nor_validated_point_by_point() {
    const N: u64 = 10_000_000;
    let text = format!(
        "name = \"lin\"\nbase = \"depth-pid-step\"\n[[grid]]\nkey = \"initial.z\"\n\
         linspace = {{ start = 5.0, stop = 6.0, n = {N} }}\n"
    );
    let (tx, rx) = mpsc::channel();
    let start = Instant::now();
    // In a thread, so code that validates every point fails this test instead of hanging it.
    std::thread::spawn(move || {
        let mut plan = None;
        let info = allocation_counter::measure(|| {
            plan = Some(Plan::from_source(
                TomlSource::new("lin.toml", text),
                Path::new("."),
            ));
        });
        let _ = tx.send((plan.unwrap(), info));
    });
    let (plan, info) = rx
        .recv_timeout(Duration::from_secs(120))
        .expect("loading the sweep took more than 120 s");
    let plan = plan.unwrap();
    eprintln!(
        "10M-point linspace: loaded in {:.2} s, {} bytes allocated at most",
        start.elapsed().as_secs_f64(),
        info.bytes_max
    );
    assert_eq!(plan.total, N);
    // 10⁷ values as toml::Value would be ≥ 320 MB.
    assert!(info.bytes_max < 64 << 20, "{} bytes", info.bytes_max);
    let axis = &plan.axes[0];
    assert_eq!(axis.len(), N);
    assert_eq!(axis.value(0), toml::Value::Float(5.0));
    assert_eq!(axis.value(N - 1), toml::Value::Float(6.0));
    assert_eq!(
        axis.value(N / 2 - 1),
        toml::Value::Float(5.0 + 1.0 * (N / 2 - 1) as f64 / (N - 1) as f64)
    );
    let checked: Vec<u64> = axis.checked_indices().collect();
    assert_eq!(checked.len(), 1_000);
    assert_eq!((checked[0], checked[999]), (0, N - 1));
    // Any run is still a pure function of its index.
    assert_eq!(plan.scenario(N - 1).unwrap().initial.eta[2], 6.0);
}

#[test]
fn a_bad_linspace_value_is_found_before_any_run() {
    // Pitch limits must be in [1, 89] deg: the upper part of this axis is out of range, and
    // only sampled points of it are validated up front.
    let text = "name = \"lin\"\nbase = \"depth-pid-step\"\n[[grid]]\n\
                key = \"envelope.max_pitch_deg\"\n\
                linspace = { start = 60.0, stop = 100.0, n = 5000 }\n";
    let e = Plan::from_source(TomlSource::new("lin.toml", text), Path::new("."))
        .expect_err("a pitch limit of 100 deg accepted")
        .to_string();
    assert!(
        e.contains("lin.toml:4") && e.contains("envelope.max_pitch_deg = 8"),
        "{e}"
    );
}
