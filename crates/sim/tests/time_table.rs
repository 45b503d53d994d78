//! A sweep's members share one table of what depends on time only (the reference, Δq's
//! cos ωt): a run that reads it gives the bits of one that computes them, and a run that the
//! table does not fit computes its own.

use auvdive_sim::executor::{self, Observer, Row};
use auvdive_sim::scenario::{Scenario, TimeTable};
use auvdive_sim::sweep::plan::Plan;
use auvdive_sim::toml_input::TomlSource;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The paper scenario, shortened to `t_final` \[s\], with `depth` as its reference.
fn paper(t_final: f64, depth: &str) -> Scenario {
    let text = format!(
        "name = \"t\"\n[vehicle]\nbuiltin = \"remus100\"\nplant = \"diving\"\n\
         diving = {{ surge = \"held\", heave = \"held\", kinematics = \"paper\" }}\n\
         stern_plane = {{ unlimited = true }}\n[initial]\nz = 6.8\nu = 1.5\n\
         [controller]\nkind = \"nn-backstepping\"\nmode = \"paper\"\n\
         [reference]\ndepth = {depth}\n[environment]\n\
         pitch_disturbance = {{ kind = \"q-cos\", gain = 1.0, omega = 10.0 }}\n\
         [timing]\nt_final = {t_final:?}\nh = 0.01\n"
    );
    Scenario::from_source(&TomlSource::new("<test>", text), Path::new(".")).unwrap()
}

/// Every value a run shows its observers, as bits.
#[derive(Default, PartialEq, Debug)]
struct Bits(Vec<u64>);

impl Observer for Bits {
    fn observe(&mut self, row: &Row<'_>) {
        let values = [row.t, row.command.delta_s, row.reference.z_d[3]];
        let state = row.state.eta.iter().chain(row.state.nu.iter());
        self.0
            .extend(values.iter().chain(state).map(|v| v.to_bits()));
    }
}

fn bits(s: &Scenario) -> Bits {
    let mut b = Bits::default();
    executor::run(s, &mut b, &mut |_| {});
    b
}

#[test]
fn a_run_that_reads_the_table_gives_the_bits_of_one_that_computes() {
    let live = paper(20.0, "{ kind = \"paper\" }");
    let mut tabulated = live.clone();
    tabulated.time_table = TimeTable::for_scenario(&live).map(Arc::new);
    assert!(tabulated.time_table.as_ref().unwrap().fits(&tabulated));
    let expected = bits(&live);
    assert_eq!(expected.0.len(), 2001 * 15);
    assert_eq!(bits(&tabulated), expected);
}

#[test]
fn a_table_made_for_another_run_is_not_read() {
    // A table of the paper trajectory lent to a run on a constant depth (or one with another
    // step count): were it read, the run would chase the paper trajectory.
    let table = TimeTable::for_scenario(&paper(20.0, "{ kind = \"paper\" }")).map(Arc::new);
    for other in [
        paper(20.0, "{ kind = \"constant\", z = 6.0 }"),
        paper(10.0, "{ kind = \"paper\" }"),
    ] {
        let mut lent = other.clone();
        lent.time_table = table.clone();
        assert!(!table.as_ref().unwrap().fits(&lent));
        assert_eq!(bits(&lent), bits(&other));
    }
}

#[test]
fn a_sweep_lends_its_members_one_table() {
    let plan = Plan::load(&root().join("scenarios/sweeps/bench-paper-10k.toml")).unwrap();
    let first = plan.scenario(0).unwrap();
    let table = first.time_table.clone().expect("the members share a table");
    for i in 1..4 {
        let s = plan.scenario(i).unwrap();
        assert!(Arc::ptr_eq(s.time_table.as_ref().unwrap(), &table));
        assert_ne!(s.initial.eta[2], first.initial.eta[2]);
    }
    let reference = table.reference(100).unwrap();
    assert_eq!(*reference, first.reference.sample(100.0 * first.settings.h));
    assert!(table.environment_at(0, 0.5 * first.settings.h).is_some());
    assert!(table.environment_at(0, 0.25 * first.settings.h).is_none());
}
