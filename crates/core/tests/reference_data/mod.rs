//! Where the peer's reference runs are: read in place from the workplace's `shared/reference/`
//! (never copied into the repository), or from `AUVDIVE_REFERENCE_DIR`. A clone without them
//! skips the tests that need them, saying so, unless `AUVDIVE_REQUIRE_REFERENCE=1` (CI), which
//! makes their absence a failure. Shared by the core and sim tests (`#[path]`).
#![allow(dead_code)]

use std::path::PathBuf;

/// The reference directory, or `None` (after printing why) when it is absent and not required.
pub fn reference_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("AUVDIVE_REFERENCE_DIR").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/reference"),
        PathBuf::from,
    );
    if dir.is_dir() {
        return Some(dir);
    }
    let required = std::env::var_os("AUVDIVE_REQUIRE_REFERENCE").is_some_and(|v| v == "1");
    assert!(
        !required,
        "AUVDIVE_REQUIRE_REFERENCE=1 but the reference runs are not at {}",
        dir.display()
    );
    println!(
        "skipped: no reference runs at {} (set AUVDIVE_REFERENCE_DIR to the directory of \
         Fossen's PythonVehicleSimulator runs)",
        dir.display()
    );
    None
}
