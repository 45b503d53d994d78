//! `auvdive fmu`: an FMI 3.0 FMU of a scenario (crate auvdive-fmi, docs/fmi.md).

use auvdive_fmi::package::{default_library, write_fmu};
use auvdive_fmi::variables::FmuKind;
use std::path::PathBuf;

/// Write the FMU; returns the exit code (0, 2 bad input, 4 I/O).
pub fn fmu(
    arg: &str,
    what: &str,
    sets: &[String],
    out: Option<PathBuf>,
    force: bool,
    library: Option<PathBuf>,
) -> i32 {
    let Some(kind) = FmuKind::parse(what) else {
        let kinds = ["controller", "vehicle", "closed-loop"];
        eprintln!(
            "error: --what {what:?}: {}must be controller, vehicle or closed-loop",
            auvdive_sim::suggest::did_you_mean(what, kinds)
        );
        return 2;
    };
    let scenario = match crate::load_scenario(Some(arg), sets) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return e.exit_code();
        }
    };
    let Some(library) = library.or_else(default_library) else {
        eprintln!(
            "error: the FMU library libauvdive_fmi.so is not beside this auvdive executable \
             (nor in its deps/): build it with `cargo build --release` (it is a default \
             workspace member), or pass --library PATH"
        );
        return 4;
    };
    let out = out.unwrap_or_else(|| {
        PathBuf::from("out").join(format!("{}-{}.fmu", scenario.name(), kind.name()))
    });
    if out.exists() && !force {
        eprintln!(
            "error: {}: already exists; pass --force to overwrite",
            out.display()
        );
        return 2;
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty())
        && let Err(e) = std::fs::create_dir_all(dir)
    {
        eprintln!("error: {}: {e}", dir.display());
        return 4;
    }
    match write_fmu(&scenario, kind, &library, &out) {
        Ok(()) => {
            println!(
                "wrote {} ({} FMU of scenario {}, FMI 3.0)",
                out.display(),
                kind.name(),
                scenario.name()
            );
            0
        }
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}
