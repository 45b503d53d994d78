//! The peer's autopilot on both REMUS 100 models: its heading loop takes the rudder sign from
//! the vehicle (N_uuδr), so a positive heading step turns the vehicle the right way on both and
//! it holds its heading on Prestero's REMUS (where the peer's own sign runs ψ off to 180°); its
//! depth reference form `none` tracks a moving reference better than the peer's low-pass.

use auvdive_sim::executor::{self, Observer, Row};
use auvdive_sim::scenario::Scenario;
use auvdive_sim::toml_input::TomlSource;
use std::path::Path;

/// ψ [rad] and z − z_d [m] at every recorded step after t ≥ `from`, and ψ(0).
#[derive(Default)]
struct Track {
    from: f64,
    t: Vec<f64>,
    psi: Vec<f64>,
    depth_error: Vec<f64>,
}

impl Observer for Track {
    fn observe(&mut self, row: &Row<'_>) {
        if row.t >= self.from {
            self.t.push(row.t);
            self.psi.push(row.state.eta[5]);
            self.depth_error
                .push(row.state.eta[2] - row.reference.z_d[0]);
        }
    }
}

fn scenario(vehicle: &str, psi_deg: f64, depth: &str, filter: &str, t_final: f64) -> Scenario {
    // Fossen's REMUS is propeller-driven: cruise at the peer's 1525 rpm (1.5 m/s or so).
    let rpm = if vehicle == "remus100-fossen" {
        "n_rpm = 1525.0\n"
    } else {
        ""
    };
    let ref_rpm = rpm.replace("n_rpm", "rpm");
    let text = format!(
        "name = \"pvs-{vehicle}\"\n\
         [vehicle]\nbuiltin = \"{vehicle}\"\nplant = \"six-dof\"\n\
         [initial]\nz = 10.0\nu = 1.5\n{rpm}\
         [controller]\nkind = \"pvs-autopilot\"\nreference_filter = \"{filter}\"\n\
         [reference]\ndepth = {depth}\npsi_deg = {psi_deg}\n{ref_rpm}\
         [timing]\nt_final = {t_final}\nh = 0.02\n\
         [envelope]\nmin_z = -5.0\nmax_depth_error = 100.0\n"
    );
    Scenario::from_source(&TomlSource::new("pvs.toml", text), Path::new(".")).unwrap()
}

fn run(s: &Scenario, from: f64) -> Track {
    let mut track = Track {
        from,
        ..Track::default()
    };
    let report = executor::run(s, &mut track, &mut |_| {});
    assert_eq!(
        report.outcome,
        executor::Outcome::Completed,
        "{}: {}",
        s.name(),
        report.outcome.describe()
    );
    track
}

const HOLD: &str = "{ kind = \"constant\", z = 10.0 }";

#[test]
fn a_positive_heading_step_turns_the_vehicle_to_a_larger_heading_on_both_vehicles() {
    for vehicle in ["remus100", "remus100-fossen"] {
        let track = run(&scenario(vehicle, 30.0, HOLD, "peer", 120.0), 0.0);
        let psi_end = track.psi.last().unwrap().to_degrees();
        // The reference model reaches 30° in about a minute; ψ must follow, not run off.
        assert!(
            (psi_end - 30.0).abs() < 3.0,
            "{vehicle}: psi(120 s) = {psi_end:.2} deg, psi_d = 30 deg"
        );
        let min = track
            .psi
            .iter()
            .cloned()
            .fold(f64::MAX, f64::min)
            .to_degrees();
        assert!(
            min > -2.0,
            "{vehicle}: turned the wrong way first, to {min:.2} deg"
        );
    }
}

#[test]
fn pvs_autopilot_holds_its_heading_on_prestero_remus() {
    // The peer's depth low-pass starts at z = 0: from 10 m it first climbs hard (θ_d = 1 rad),
    // rolling 8° and turning ψ by 2.4° for the first 15 s; after that, and throughout with the
    // reference used as it is, ψ stays within 2° of ψ(0) = ψ_d.
    for (filter, from) in [("none", 0.0), ("peer", 20.0)] {
        let track = run(&scenario("remus100", 0.0, HOLD, filter, 200.0), from);
        let worst = track
            .psi
            .iter()
            .map(|p| p.to_degrees().abs())
            .fold(0.0, f64::max);
        eprintln!("{filter}: max |psi| from {from} s: {worst:.3} deg");
        assert!(
            worst <= 2.0,
            "{filter}: |psi - psi(0)| reached {worst:.3} deg"
        );
    }
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|e| e * e).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn reference_filter_none_tracks_a_moving_reference_better_than_the_peer_form() {
    // A 10 → 30 m ramp at 0.1 m/s (inside REMUS' dive rate) then a hold, on both vehicles,
    // measured from the ramp's start: by then the peer's low-pass (which starts at z = 0) has
    // settled on 10 m to 7 cm, so what is left is its lag of the moving reference.
    let ramp = "{ kind = \"ramp\", z0 = 10.0, z_end = 30.0, rate = 0.1, t_start = 250.0 }";
    for vehicle in ["remus100", "remus100-fossen"] {
        let peer = rms(&run(&scenario(vehicle, 0.0, ramp, "peer", 550.0), 250.0).depth_error);
        let none = rms(&run(&scenario(vehicle, 0.0, ramp, "none", 550.0), 250.0).depth_error);
        eprintln!("{vehicle}: RMS depth error from 250 s, peer {peer:.4} m, none {none:.4} m");
        assert!(
            none < 0.5 * peer,
            "{vehicle}: none {none:.4} m is not better than peer {peer:.4} m"
        );
    }
}
