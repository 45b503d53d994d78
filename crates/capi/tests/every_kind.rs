//! Every controller the ABI makes from plain structs (no TOML, no std) steps exactly as the same
//! controller made from the scenario files' `[controller]` TOML, its structs hold every core
//! value, and the C-only encodings (0/1 flags, codes, 0 for "none") refuse other bits.
#![allow(
    clippy::undocumented_unsafe_blocks,
    clippy::result_large_err,
    clippy::indexing_slicing
)]

mod common;

use auvdive_capi::*;
use auvdive_core::controllers::nn_backstepping_robust::PitchLimitSchedule;
use auvdive_core::controllers::{
    BacksteppingGains, NnBacksteppingRobustGains, NnBacksteppingRobustOptions, SlidingModeGains,
};
use common::{destroy, from_toml, step};
use std::ffi::{CStr, CString};
use std::ptr::null;

/// `Ok(handle)` or the create call's error (with `*out` checked NULL).
fn made(
    create: impl FnOnce(*mut *mut AuvdiveController, *mut AuvdiveError) -> i32,
) -> Result<*mut AuvdiveController, AuvdiveError> {
    let mut out = std::ptr::dangling_mut::<AuvdiveController>();
    let mut err = AuvdiveError::default();
    let rc = create(&mut out, &mut err);
    if rc == AUVDIVE_OK {
        Ok(out)
    } else {
        assert!(out.is_null(), "out must be NULL on failure");
        assert_eq!(err.code, rc);
        Err(err)
    }
}

fn robust(
    g: &AuvdiveNnBacksteppingRobustGains,
    o: Option<&AuvdiveNnBacksteppingRobustOptions>,
) -> Result<*mut AuvdiveController, AuvdiveError> {
    let o = o.map_or(null(), |o| o as *const _);
    made(|out, err| unsafe { auvdive_nn_backstepping_robust_create(g, o, out, err) })
}

fn robust_defaults() -> AuvdiveNnBacksteppingRobustGains {
    let mut g = std::mem::MaybeUninit::uninit();
    assert_eq!(
        unsafe { auvdive_nn_backstepping_robust_gains_default(g.as_mut_ptr()) },
        AUVDIVE_OK
    );
    unsafe { g.assume_init() }
}

fn field(e: &AuvdiveError) -> &str {
    unsafe { CStr::from_ptr(e.field.as_ptr()) }
        .to_str()
        .unwrap()
}

/// Two handles give the same commands, health and diagnostics, bit for bit, for 300 steps.
fn assert_same_steps(a: *mut AuvdiveController, b: *mut AuvdiveController) {
    assert_eq!(unsafe { auvdive_kind(a) }, unsafe { auvdive_kind(b) });
    for k in 0..300 {
        let t = f64::from(k) * 0.01;
        let (ha, ca, da) = step(a, t, 0.01);
        let (hb, cb, db) = step(b, t, 0.01);
        assert_eq!((ha, ca), (hb, cb), "step {k}");
        let bits = |d: &AuvdiveDiagnostics| d.values.map(f64::to_bits);
        assert_eq!(bits(&da), bits(&db), "diagnostics at step {k}");
    }
    destroy(a);
    destroy(b);
}

#[test]
fn plain_structs_step_as_the_toml_controllers() {
    let mut g = robust_defaults();
    g.k1 = 0.5;
    g.fin_rate_limit = 0.8;
    g.trim_bias = 0;
    g.pitch_limit_schedule = AUVDIVE_PITCH_LIMIT_SPEED_BAND;
    let toml = "[controller]\nkind = \"nn-backstepping-robust\"\ngains = { k1 = 0.5, \
                fin_rate_limit = 0.8, trim_bias = false, pitch_limit_schedule = \"speed-band\" }\n";
    assert_same_steps(robust(&g, None).unwrap(), from_toml(toml).unwrap());

    let mut s = SlidingModeGains {
        eta: 0.5,
        ..SlidingModeGains::default()
    };
    s.model.inertia = 9.0;
    let s = AuvdiveSlidingModeGains::from(&s);
    let toml =
        "[controller]\nkind = \"sliding-mode\"\ngains = { eta = 0.5, model = { inertia = 9.0 } }\n";
    assert_same_steps(
        made(|out, err| unsafe { auvdive_sliding_mode_create(&s, out, err) }).unwrap(),
        from_toml(toml).unwrap(),
    );

    let mut b = std::mem::MaybeUninit::uninit();
    assert_eq!(
        unsafe { auvdive_backstepping_gains_default(b.as_mut_ptr()) },
        AUVDIVE_OK
    );
    let mut b = unsafe { b.assume_init() };
    b.k3 = 4.0;
    let toml = "[controller]\nkind = \"backstepping\"\ngains = { k3 = 4.0 }\n";
    assert_same_steps(
        made(|out, err| unsafe { auvdive_backstepping_create(&b, out, err) }).unwrap(),
        from_toml(toml).unwrap(),
    );
}

#[test]
fn the_structs_hold_every_core_value() {
    let core = {
        let mut g = NnBacksteppingRobustGains::default();
        g.design.schedule_speed = false;
        g.design.fin_rate_limit = Some(0.3);
        g.limits.pitch_limit_schedule = PitchLimitSchedule::SpeedBand;
        g.command_filter.saturation_compensation = false;
        g.design.sat_order = 6;
        g
    };
    assert_eq!(
        AuvdiveNnBacksteppingRobustGains::from(&core)
            .to_core()
            .unwrap(),
        core
    );
    let defaults = NnBacksteppingRobustGains::default();
    assert_eq!(robust_defaults().to_core().unwrap(), defaults);
    assert_eq!(
        AuvdiveNnBacksteppingRobustOptions::default()
            .to_core()
            .unwrap(),
        NnBacksteppingRobustOptions::default()
    );
    let b = BacksteppingGains::default();
    assert_eq!(AuvdiveBacksteppingGains::from(&b).to_core().unwrap(), b);
}

#[test]
fn c_only_encodings_refuse_other_bits() {
    type Edit = fn(&mut AuvdiveNnBacksteppingRobustGains);
    let cases: [(&str, Edit); 5] = [
        ("schedule_speed", |g| g.schedule_speed = 2),
        ("trim_bias", |g| g.trim_bias = u32::MAX),
        ("pitch_limit_schedule", |g| g.pitch_limit_schedule = 7),
        ("fin_rate_limit", |g| g.fin_rate_limit = -0.1),
        ("k3", |g| g.k3 = f64::NAN),
    ];
    for (name, edit) in cases {
        let mut g = robust_defaults();
        edit(&mut g);
        let e = robust(&g, None).unwrap_err();
        assert_eq!(e.code, AUVDIVE_ERR_INVALID_PARAMETER, "{name}");
        assert_eq!(field(&e), name);
    }
    let g = robust_defaults();
    let empty = AuvdiveNnBacksteppingRobustOptions {
        n_blocks: 0,
        ..Default::default()
    };
    assert_eq!(
        field(&robust(&g, Some(&empty)).unwrap_err()),
        "options.n_blocks"
    );
    let mut bad = AuvdiveNnBacksteppingRobustOptions::default();
    bad.blocks[0] = 99;
    assert_eq!(
        field(&robust(&g, Some(&bad)).unwrap_err()),
        "options.blocks"
    );
    let e = made(|out, err| unsafe { auvdive_sliding_mode_create(null(), out, err) });
    assert_eq!(e.unwrap_err().code, AUVDIVE_ERR_NULL);
}

/// A whole scenario: `lqr` is designed from its vehicle at the controller period.
const LQR_SCENARIO: &str = "name = \"lqr-c\"\n[vehicle]\nbuiltin = \"remus100\"\n\
plant = \"six-dof\"\n[controller]\nkind = \"lqr\"\n[reference]\n\
depth = { kind = \"constant\", z = 10.0 }\n[timing]\nt_final = 10.0\nh = 0.01\n";

fn lqr_design(text: &str) -> Result<AuvdiveLqrGains, AuvdiveError> {
    let text = CString::new(text).unwrap();
    let mut g = std::mem::MaybeUninit::<AuvdiveLqrGains>::uninit();
    let mut err = AuvdiveError::default();
    let rc = unsafe { auvdive_lqr_gains_from_toml(text.as_ptr(), g.as_mut_ptr(), &mut err) };
    if rc == AUVDIVE_OK {
        Ok(unsafe { g.assume_init() })
    } else {
        assert_eq!(err.code, rc);
        Err(err)
    }
}

#[test]
fn lqr_designed_on_a_host_flies_from_plain_structs() {
    let g = lqr_design(LQR_SCENARIO).unwrap();
    assert!(g.len >= 2, "a schedule of {} speeds", g.len);
    let plain = made(|out, err| unsafe { auvdive_lqr_create(&g, out, err) }).unwrap();
    assert_eq!(unsafe { auvdive_kind(plain) }, AUVDIVE_KIND_LQR as i32);
    assert_same_steps(plain, from_toml(LQR_SCENARIO).unwrap());

    let mut bad = g;
    bad.anti_windup = 2;
    let e = made(|out, err| unsafe { auvdive_lqr_create(&bad, out, err) }).unwrap_err();
    assert_eq!(field(&e), "anti_windup");
    let mut bad = g;
    bad.len = 0;
    let e = made(|out, err| unsafe { auvdive_lqr_create(&bad, out, err) }).unwrap_err();
    assert_eq!(field(&e), "schedule");
    let e = lqr_design("[controller]\nkind = \"depth-pid\"\n").unwrap_err();
    assert_eq!(e.code, AUVDIVE_ERR_PARSE);
}
