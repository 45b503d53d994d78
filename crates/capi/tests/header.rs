//! The committed header `include/auvdive.h` is what cbindgen generates from the sources now;
//! regenerate it with `AUVDIVE_BLESS=1 cargo test -p auvdive-capi --test header`.

use std::path::Path;

fn generate() -> String {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).unwrap();
    let mut out = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .unwrap()
        .write(&mut out);
    String::from_utf8(out).unwrap()
}

#[test]
fn header_is_up_to_date() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/auvdive.h");
    let fresh = generate();
    if std::env::var_os("AUVDIVE_BLESS").is_some() {
        std::fs::write(&path, &fresh).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "{} is stale: regenerate it with `AUVDIVE_BLESS=1 cargo test -p auvdive-capi --test header` and commit it",
        path.display()
    );
}

#[test]
fn header_declares_the_whole_abi() {
    let h = generate();
    for name in [
        "auvdive_version",
        "auvdive_abi_version",
        "auvdive_nn_backstepping_gains_default",
        "auvdive_nn_backstepping_options_default",
        "auvdive_depth_pid_gains_default",
        "auvdive_pvs_autopilot_gains_default",
        "auvdive_nn_backstepping_create",
        "auvdive_depth_pid_create",
        "auvdive_pvs_autopilot_create",
        "auvdive_create_from_toml",
        "auvdive_step",
        "auvdive_reset",
        "auvdive_destroy",
        "auvdive_kind",
        "auvdive_diagnostic_count",
        "auvdive_diagnostic_name",
        "typedef struct AuvdiveController AuvdiveController",
        "AUVDIVE_MAX_DIAGNOSTICS",
        "AUVDIVE_ABI_VERSION",
    ] {
        assert!(h.contains(name), "the header lacks {name}");
    }
}
