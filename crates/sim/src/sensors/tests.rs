use super::*;
use auvdive_core::nalgebra::Vector6;

/// Cruising north at 1.5 m/s over ground in a 0.3 m/s head current: u_r = 1.8 m/s.
fn cruise(u: f64) -> (PlantState, Vector3<f64>) {
    let x = PlantState {
        eta: Vector6::new(0.0, 0.0, 10.0, 0.0, 0.0, 0.0),
        nu: Vector6::new(u, 0.0, 0.0, 0.0, 0.0, 0.0),
        actuators: Default::default(),
    };
    (x, Vector3::new(-0.3, 0.0, 0.0))
}

fn water_track(spec: SensorSpec) -> SensorsSection {
    SensorsSection {
        water_track: Some(spec),
        ..SensorsSection::default()
    }
}

fn fault(kind: FaultKind, t_start: f64) -> Fault {
    Fault {
        t_start,
        duration: None,
        kind,
    }
}

#[test]
fn water_track_bias_and_noise_change_u_r_and_nothing_else() {
    let (x, c) = cruise(1.5);
    let mut plain = Sensors::new(&SensorsSection::default(), &[], 1);
    assert_eq!(plain.measure(0.0, &x, &c).u_r, 1.8);
    let mut biased = Sensors::new(
        &water_track(SensorSpec {
            bias: 0.05,
            ..SensorSpec::default()
        }),
        &[],
        1,
    );
    let m = biased.measure(0.0, &x, &c);
    assert!((m.u_r - 1.85).abs() < 1e-12, "{}", m.u_r);
    assert_eq!(m.nu[0], 1.5);
    let mut noisy = Sensors::new(
        &water_track(SensorSpec {
            noise_std: 0.02,
            ..SensorSpec::default()
        }),
        &[],
        1,
    );
    let e: Vec<f64> = (0..2000)
        .map(|k| noisy.measure(k as f64 * 0.01, &x, &c).u_r - 1.8)
        .collect();
    let mean = e.iter().sum::<f64>() / e.len() as f64;
    let std = (e.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / e.len() as f64).sqrt();
    assert!(
        mean.abs() < 0.003 && (std - 0.02).abs() < 0.002,
        "{mean} {std}"
    );
    assert!(!noisy.water_track_lost());
}

#[test]
fn a_lost_water_track_gives_u_r_from_the_current_estimate() {
    let (x, c) = cruise(1.5);
    let off = fault(
        FaultKind::SensorOff {
            sensor: Channel::WaterTrack,
        },
        1.0,
    );
    let mut s = Sensors::new(&SensorsSection::default(), &[off], 1);
    for k in 0..100 {
        let m = s.measure(k as f64 * 0.01, &x, &c);
        assert_eq!(m.u_r, 1.8);
        assert!(!s.water_track_lost());
    }
    // Lost: the estimate (−0.3 m/s north, from u − u_r) gives u_r on any later heading.
    let mut turned = x;
    turned.eta[5] = 0.5;
    let m = s.measure(1.0, &turned, &c);
    assert!(s.water_track_lost());
    assert!(
        (m.u_r - (1.5 + 0.3 * 0.5f64.cos())).abs() < 1e-12,
        "{}",
        m.u_r
    );
    assert!(m.is_finite());
}

#[test]
fn a_stuck_water_track_is_lost_once_the_ground_surge_moves() {
    let stuck = fault(
        FaultKind::SensorStuck {
            sensor: Channel::WaterTrack,
        },
        1.0,
    );
    let mut s = Sensors::new(&SensorsSection::default(), &[stuck], 1);
    let c = cruise(1.5).1;
    let mut lost_at = None;
    for k in 0..300 {
        let t = k as f64 * 0.01;
        // Accelerating at 0.1 m/s² from t = 1 s.
        let (x, _) = cruise(1.5 + 0.1 * (t - 1.0).max(0.0));
        let m = s.measure(t, &x, &c);
        if s.water_track_lost() && lost_at.is_none() {
            lost_at = Some(t);
            // The readings taken while the ground surge moved by less than the margin
            // stay in the estimate: its error is below the margin.
            let e = m.u_r - (x.nu[0] + 0.3);
            assert!(e.abs() < WATER_TRACK_FROZEN_MARGIN, "{e}");
        }
    }
    let t = lost_at.expect("a stuck water track must be found");
    assert!((1.2..=1.6).contains(&t), "lost at {t}");
}
