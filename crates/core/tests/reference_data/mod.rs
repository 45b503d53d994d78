//! The peer's reference runs (Fossen's PythonVehicleSimulator, see `README.md` here): shipped
//! in this directory gzip-compressed at full precision, so a fresh clone runs the
//! reference-match tests. `AUVDIVE_REFERENCE_DIR` points them at another directory of the same
//! files uncompressed (e.g. regenerated runs). Shared by the core and sim tests (`#[path]`).
#![allow(dead_code)]

use std::io::Read;
use std::path::PathBuf;

/// The text of the reference file `name` (e.g. `pvs_remus100_step.csv`) and where it came from.
pub fn read(name: &str) -> (String, String) {
    if let Some(dir) = std::env::var_os("AUVDIVE_REFERENCE_DIR") {
        let path = PathBuf::from(dir).join(name);
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("cannot read the reference run {}: {e}", path.display()));
        return (text, path.display().to_string());
    }
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../core/tests/reference_data")
        .join(format!("{name}.gz"));
    let file = std::fs::File::open(&path)
        .unwrap_or_else(|e| panic!("cannot open the reference run {}: {e}", path.display()));
    let mut text = String::new();
    flate2::read::GzDecoder::new(file)
        .read_to_string(&mut text)
        .unwrap_or_else(|e| panic!("cannot decompress {}: {e}", path.display()));
    (text, path.display().to_string())
}
