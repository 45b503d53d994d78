//! `auvdive fmu`: an FMI 3.0 FMU of a scenario (crate auvdive-fmi, docs/fmi.md).

use auvdive_fmi::package::{default_library, write_fmu};
use auvdive_fmi::variables::FmuKind;
use std::path::PathBuf;

/// Write the FMU (exit code 0; errors: 2 bad input, 4 I/O).
pub fn fmu(
    arg: &str,
    what: &str,
    sets: &[String],
    out: Option<PathBuf>,
    force: bool,
    library: Option<PathBuf>,
) -> Result<i32, auvdive_sim::Error> {
    use auvdive_sim::Error;
    let Some(kind) = FmuKind::parse(what) else {
        let kinds = ["controller", "vehicle", "closed-loop"];
        return Err(Error::usage(format!(
            "--what {what:?}: {}must be controller, vehicle or closed-loop",
            auvdive_sim::suggest::did_you_mean(what, kinds)
        )));
    };
    let scenario = crate::load_scenario(Some(arg), sets)?;
    let Some(library) = library.or_else(default_library) else {
        let missing = std::io::Error::new(
            std::io::ErrorKind::NotFound,
            "the FMU library is not beside this auvdive executable (nor in its deps/): build \
             it with `cargo build --release` (it is a default workspace member), or pass \
             --library PATH",
        );
        return Err(Error::io("libauvdive_fmi.so", missing));
    };
    let out = out.unwrap_or_else(|| {
        PathBuf::from("out").join(format!("{}-{}.fmu", scenario.name(), kind.name()))
    });
    if out.exists() && !force {
        return Err(Error::usage(format!(
            "{}: already exists; pass --force to overwrite",
            out.display()
        )));
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    write_fmu(&scenario, kind, &library, &out)?;
    println!(
        "wrote {} ({} FMU of scenario {}, FMI 3.0)",
        out.display(),
        kind.name(),
        scenario.name()
    );
    Ok(0)
}
