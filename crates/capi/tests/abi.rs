//! The C ABI's contract, called as C would: validation with named fields, status codes for
//! null and misaligned pointers, held commands, reset, names, TOML errors, version.
// Test code: unsafe calls are commented where rustfmt lets the comment stay on the line before.
#![allow(
    clippy::indexing_slicing,
    clippy::undocumented_unsafe_blocks,
    clippy::result_large_err
)]

mod common;

use auvdive_capi::*;
use auvdive_core::controllers::nn_backstepping::BasisBlock;
use auvdive_core::controllers::{
    Controller, Diagnostics, Measurement, NnBackstepping, NnBacksteppingDiagnostics,
    NnBacksteppingGains, NnBacksteppingOptions, Reference,
};
use common::{destroy, from_toml, sample, step};
use std::ffi::{CStr, c_char};
use std::ptr::{null, null_mut};

fn nn_gains() -> AuvdiveNnBacksteppingGains {
    let mut g = std::mem::MaybeUninit::uninit();
    // SAFETY: a writable struct.
    assert_eq!(
        unsafe { auvdive_nn_backstepping_gains_default(g.as_mut_ptr()) },
        AUVDIVE_OK
    );
    // SAFETY: initialized above.
    unsafe { g.assume_init() }
}

fn create_nn(
    g: &AuvdiveNnBacksteppingGains,
    o: Option<&AuvdiveNnBacksteppingOptions>,
) -> Result<*mut AuvdiveController, AuvdiveError> {
    let mut out = std::ptr::dangling_mut::<AuvdiveController>(); // must be overwritten, even on failure
    let mut err = AuvdiveError::default();
    let o = o.map_or(null(), |o| o as *const _);
    // SAFETY: valid pointers.
    let rc = unsafe { auvdive_nn_backstepping_create(g, o, &mut out, &mut err) };
    if rc == AUVDIVE_OK {
        assert!(!out.is_null());
        Ok(out)
    } else {
        assert!(out.is_null(), "out must be NULL on failure");
        assert_eq!(err.code, rc);
        Err(err)
    }
}

#[test]
fn version_and_abi_version() {
    // SAFETY: a static NUL-terminated string.
    let v = unsafe { CStr::from_ptr(auvdive_version()) };
    assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
    assert_eq!(auvdive_abi_version(), AUVDIVE_ABI_VERSION);
}

#[test]
fn every_bad_gain_is_refused_and_named() {
    type Case = (&'static str, fn(&mut AuvdiveNnBacksteppingGains));
    let cases: [Case; 8] = [
        ("k1", |g| g.k1 = 0.0),
        ("gamma_w", |g| g.gamma_w = -1.0),
        ("sigma_q", |g| g.sigma_q = f64::NAN),
        ("a_w", |g| g.a_w = -1e-3),
        ("u0", |g| g.u0 = f64::INFINITY),
        ("m_uu_delta_s", |g| g.m_uu_delta_s = 0.0),
        ("fin_limit", |g| g.fin_limit = -0.1),
        ("fin_limit", |g| g.fin_limit = f64::NAN),
    ];
    for (field, set) in cases {
        let mut g = nn_gains();
        set(&mut g);
        let e = create_nn(&g, None).unwrap_err();
        assert_eq!(e.code, AUVDIVE_ERR_INVALID_PARAMETER);
        assert_eq!(e.field_str(), field);
        assert!(e.message_str().starts_with(field), "{}", e.message_str());
    }
    // A fin limit > 0 is accepted and clips.
    let mut g = nn_gains();
    g.fin_limit = 1e-6;
    let c = create_nn(&g, None).unwrap();
    let (h, cmd, d) = step(c, 0.0, 0.01);
    assert_eq!(h, AUVDIVE_HEALTH_OK);
    assert!(cmd.delta_s.abs() <= 1e-6);
    assert_eq!(d.values[13], 1.0, "saturated flag");
    destroy(c);

    let mut pid = std::mem::MaybeUninit::uninit();
    // SAFETY: a writable struct, initialized by the call.
    let mut pid = unsafe {
        auvdive_depth_pid_gains_default(pid.as_mut_ptr());
        pid.assume_init()
    };
    pid.theta_max = 0.0;
    let mut out = null_mut();
    let mut err = AuvdiveError::default();
    // SAFETY: valid pointers.
    let rc = unsafe { auvdive_depth_pid_create(&pid, &mut out, &mut err) };
    assert_eq!(
        (rc, err.field_str()),
        (AUVDIVE_ERR_INVALID_PARAMETER, "theta_max")
    );
    let mut pvs = std::mem::MaybeUninit::uninit();
    // SAFETY: a writable struct, initialized by the call.
    let mut pvs = unsafe {
        auvdive_pvs_autopilot_gains_default(pvs.as_mut_ptr());
        pvs.assume_init()
    };
    pvs.phi_b = -1.0;
    // SAFETY: valid pointers.
    let rc = unsafe { auvdive_pvs_autopilot_create(&pvs, &mut out, &mut err) };
    assert_eq!(
        (rc, err.field_str()),
        (AUVDIVE_ERR_INVALID_PARAMETER, "phi_b")
    );
}

#[test]
fn every_bad_option_is_refused_and_named() {
    let g = nn_gains();
    let base = AuvdiveNnBacksteppingOptions::default();
    let cases = [
        (
            "options.mode",
            AuvdiveNnBacksteppingOptions { mode: 2, ..base },
        ),
        (
            "options.bounding",
            AuvdiveNnBacksteppingOptions {
                bounding: 7,
                ..base
            },
        ),
        (
            "options.basis",
            AuvdiveNnBacksteppingOptions { basis: 4, ..base },
        ),
        (
            "options.n_blocks",
            AuvdiveNnBacksteppingOptions {
                n_blocks: 2,
                ..base
            },
        ),
        (
            "options.n_blocks",
            AuvdiveNnBacksteppingOptions {
                basis: AUVDIVE_BASIS_CUSTOM,
                ..base
            },
        ),
        (
            "options.n_blocks",
            AuvdiveNnBacksteppingOptions {
                basis: AUVDIVE_BASIS_CUSTOM,
                n_blocks: 13,
                ..base
            },
        ),
        (
            "options.blocks",
            AuvdiveNnBacksteppingOptions {
                basis: AUVDIVE_BASIS_CUSTOM,
                n_blocks: 2,
                blocks: [0, 15, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                ..base
            },
        ),
        (
            // 3 × 36 = 108 entries > N_MAX = 96.
            "basis",
            AuvdiveNnBacksteppingOptions {
                basis: AUVDIVE_BASIS_CUSTOM,
                n_blocks: 3,
                blocks: [AUVDIVE_BLOCK_V_KRON_V; 12],
                ..base
            },
        ),
    ];
    for (field, o) in cases {
        let e = create_nn(&g, Some(&o)).unwrap_err();
        assert_eq!(
            (e.code, e.field_str()),
            (AUVDIVE_ERR_INVALID_PARAMETER, field),
            "{o:?}"
        );
    }
    // A valid custom basis: [v, v_dot, v_unique, b3] is unique-34.
    let o = AuvdiveNnBacksteppingOptions {
        basis: AUVDIVE_BASIS_CUSTOM,
        n_blocks: 4,
        blocks: [
            AUVDIVE_BLOCK_V,
            AUVDIVE_BLOCK_V_DOT,
            AUVDIVE_BLOCK_V_UNIQUE,
            AUVDIVE_BLOCK_B3,
            0,
            0,
            0,
            0,
            0,
            0,
            0,
            0,
        ],
        ..base
    };
    let custom = create_nn(&g, Some(&o)).unwrap();
    let preset = create_nn(
        &g,
        Some(&AuvdiveNnBacksteppingOptions {
            basis: AUVDIVE_BASIS_UNIQUE_34,
            ..base
        }),
    )
    .unwrap();
    for k in 0..50 {
        let t = f64::from(k) * 0.01;
        assert_eq!(step(custom, t, 0.01).1, step(preset, t, 0.01).1);
    }
    destroy(custom);
    destroy(preset);
}

#[test]
fn block_codes_follow_the_core_order() {
    let codes = [
        (AUVDIVE_BLOCK_V, "v"),
        (AUVDIVE_BLOCK_V_DOT, "v_dot"),
        (AUVDIVE_BLOCK_V_KRON_V, "v_kron_v"),
        (AUVDIVE_BLOCK_V_UNIQUE, "v_unique"),
        (AUVDIVE_BLOCK_G, "g"),
        (AUVDIVE_BLOCK_G_KRON_G, "g_kron_g"),
        (AUVDIVE_BLOCK_B3, "b3"),
        (AUVDIVE_BLOCK_BIAS, "bias"),
        (AUVDIVE_BLOCK_W_ABS_W, "w_abs_w"),
        (AUVDIVE_BLOCK_Q_ABS_Q, "q_abs_q"),
        (AUVDIVE_BLOCK_V_LON, "v_lon"),
        (AUVDIVE_BLOCK_V_DOT_LON, "v_dot_lon"),
        (AUVDIVE_BLOCK_V_LON_KRON_V_LON, "v_lon_kron_v_lon"),
        (AUVDIVE_BLOCK_G_LON, "g_lon"),
        (AUVDIVE_BLOCK_G_LON_KRON_G_LON, "g_lon_kron_g_lon"),
    ];
    assert_eq!(codes.len(), BasisBlock::ALL.len());
    for (code, name) in codes {
        assert_eq!(block_from_code(code).unwrap().name(), name);
    }
    assert!(block_from_code(15).is_none());
}

#[test]
fn null_and_misaligned_pointers_are_codes() {
    let g = nn_gains();
    let mut out = null_mut();
    let mut err = AuvdiveError::default();
    // SAFETY: each call passes NULL or valid pointers only.
    unsafe {
        assert_eq!(
            auvdive_nn_backstepping_create(null(), null(), &mut out, &mut err),
            AUVDIVE_ERR_NULL
        );
        assert_eq!(err.field_str(), "gains");
        assert_eq!(
            auvdive_nn_backstepping_create(&g, null(), null_mut(), null_mut()),
            AUVDIVE_ERR_NULL
        );
        assert_eq!(
            auvdive_nn_backstepping_gains_default(null_mut()),
            AUVDIVE_ERR_NULL
        );
        assert_eq!(
            auvdive_create_from_toml(null(), &mut out, &mut err),
            AUVDIVE_ERR_NULL
        );
        assert_eq!(auvdive_reset(null_mut()), AUVDIVE_ERR_NULL);
        assert_eq!(auvdive_kind(null()), AUVDIVE_ERR_NULL);
        assert_eq!(auvdive_diagnostic_count(null()), AUVDIVE_ERR_NULL);
        auvdive_destroy(null_mut());
    }
    let c = create_nn(&g, None).unwrap();
    let (m, r) = sample(0.0);
    let mut cmd = AuvdiveCommand {
        delta_s: 42.0,
        ..Default::default()
    };
    // SAFETY: NULL or valid pointers only.
    unsafe {
        assert_eq!(
            auvdive_step(null_mut(), &m, &r, 0.01, &mut cmd, null_mut()),
            AUVDIVE_ERR_NULL
        );
        assert_eq!(
            auvdive_step(c, null(), &r, 0.01, &mut cmd, null_mut()),
            AUVDIVE_ERR_NULL
        );
        assert_eq!(
            auvdive_step(c, &m, null(), 0.01, &mut cmd, null_mut()),
            AUVDIVE_ERR_NULL
        );
        assert_eq!(
            auvdive_step(c, &m, &r, 0.01, null_mut(), null_mut()),
            AUVDIVE_ERR_NULL
        );
    }
    assert_eq!(cmd.delta_s, 42.0, "nothing written on a pointer error");
    // A misaligned measurement (inside a byte buffer) is refused, not read.
    let mut buf = vec![0u8; size_of::<AuvdiveMeasurement>() + 8];
    let base = buf.as_mut_ptr();
    let off = (1..8)
        .find(|o| !(base as usize + o).is_multiple_of(8))
        .unwrap();
    // SAFETY: `off` < 8 keeps the pointer inside the buffer.
    let bad = unsafe { base.add(off) }.cast::<AuvdiveMeasurement>();
    // SAFETY: the misaligned pointer is checked before any read.
    let rc = unsafe { auvdive_step(c, bad, &r, 0.01, &mut cmd, null_mut()) };
    assert_eq!(rc, AUVDIVE_ERR_MISALIGNED);
    // The controller was not touched: its first real step equals a fresh one's.
    let fresh = create_nn(&g, None).unwrap();
    assert_eq!(step(c, 0.0, 0.01).1, step(fresh, 0.0, 0.01).1);
    destroy(c);
    destroy(fresh);
}

#[test]
fn the_abi_step_is_the_core_step() {
    let c = create_nn(&nn_gains(), None).unwrap();
    let mut core = NnBackstepping::new(
        NnBacksteppingGains::default(),
        NnBacksteppingOptions::default(),
    )
    .unwrap();
    for k in 0..300 {
        let t = f64::from(k) * 0.01;
        let (m, r) = sample(t);
        let (h, cmd, d) = step(c, t, 0.01);
        let out = core.step(&Measurement::from(&m), &Reference::from(&r), 0.01);
        assert_eq!(h, AUVDIVE_HEALTH_OK);
        assert_eq!(cmd.delta_s.to_bits(), out.command.delta_s.to_bits());
        assert_eq!((cmd.delta_r, cmd.n), (out.command.delta_r, out.command.n));
        assert_eq!(d.kind, AUVDIVE_KIND_NN_BACKSTEPPING);
        assert_eq!(d.count as usize, NnBacksteppingDiagnostics::NAMES.len());
        let mut want = [0.0; AUVDIVE_MAX_DIAGNOSTICS];
        out.diagnostics.write_values(&mut want);
        assert_eq!(d.values, want);
    }
    destroy(c);
}

#[test]
fn bad_inputs_hold_the_last_command_and_reset_restarts() {
    let c = create_nn(&nn_gains(), None).unwrap();
    let first = step(c, 0.0, 0.01).1;
    let good = step(c, 0.01, 0.01).1;
    assert_eq!(step(c, 0.02, 0.0).0, AUVDIVE_HEALTH_HELD_BAD_DT);
    assert_eq!(step(c, 0.02, f64::NAN).1, good);
    // Issue 14 item 9: a huge or tiny dt is refused, not integrated.
    for dt in [1e308, 11.0, 1e-300] {
        assert_eq!(step(c, 0.02, dt), step(c, 0.02, 0.0), "dt = {dt}");
    }
    let (m, r) = sample(0.02);
    let mut cmd = AuvdiveCommand::default();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut mb = m;
        mb.nu[4] = bad;
        // SAFETY: valid pointers and a live handle.
        let h = unsafe { auvdive_step(c, &mb, &r, 0.01, &mut cmd, null_mut()) };
        assert_eq!((h, cmd), (AUVDIVE_HEALTH_HELD_BAD_INPUT, good));
        let mut rb = r;
        rb.z_d[3] = bad;
        // SAFETY: as above.
        let h = unsafe { auvdive_step(c, &m, &rb, 0.01, &mut cmd, null_mut()) };
        assert_eq!((h, cmd), (AUVDIVE_HEALTH_HELD_BAD_INPUT, good));
    }
    // SAFETY: a live handle.
    assert_eq!(unsafe { auvdive_reset(c) }, AUVDIVE_OK);
    assert_eq!(step(c, 0.0, 0.01).1, first);
    destroy(c);
}

#[test]
fn diagnostic_names_are_the_core_names() {
    let c = create_nn(&nn_gains(), None).unwrap();
    // SAFETY: a live handle.
    let n = unsafe { auvdive_diagnostic_count(c) };
    assert_eq!(n as usize, NnBacksteppingDiagnostics::NAMES.len());
    let mut buf = [0 as c_char; 32];
    for (i, want) in NnBacksteppingDiagnostics::NAMES.iter().enumerate() {
        // SAFETY: a writable buffer of the given length.
        let len = unsafe { auvdive_diagnostic_name(c, i as u32, buf.as_mut_ptr(), buf.len()) };
        assert_eq!(len as usize, want.len());
        // SAFETY: NUL-terminated by the call.
        assert_eq!(
            unsafe { CStr::from_ptr(buf.as_ptr()) }.to_str().unwrap(),
            *want
        );
    }
    // SAFETY: as above; the index and sizes are the point.
    unsafe {
        assert_eq!(
            auvdive_diagnostic_name(c, n as u32, buf.as_mut_ptr(), 32),
            AUVDIVE_ERR_INDEX
        );
        // "delta_s_unsat" is 13 bytes: 13 leaves no room for the NUL.
        assert_eq!(
            auvdive_diagnostic_name(c, 17, buf.as_mut_ptr(), 13),
            AUVDIVE_ERR_BUFFER_TOO_SMALL
        );
        assert_eq!(auvdive_diagnostic_name(c, 17, buf.as_mut_ptr(), 14), 13);
        assert_eq!(
            auvdive_diagnostic_name(c, 0, null_mut(), 14),
            AUVDIVE_ERR_NULL
        );
    }
    destroy(c);
}

#[test]
fn toml_creates_the_same_controllers_and_reports_located_errors() {
    let c = from_toml(
        "[controller]\nkind = \"nn-backstepping\"\nmode = \"complete\"\nbasis = \"diving\"\ngains = { k1 = 0.4 }\n",
    )
    .unwrap();
    let mut g = nn_gains();
    g.k1 = 0.4;
    let o = AuvdiveNnBacksteppingOptions {
        mode: AUVDIVE_MODE_COMPLETE,
        basis: AUVDIVE_BASIS_DIVING,
        ..Default::default()
    };
    let s = create_nn(&g, Some(&o)).unwrap();
    for k in 0..100 {
        let t = f64::from(k) * 0.01;
        assert_eq!(step(c, t, 0.01).1, step(s, t, 0.01).1);
    }
    destroy(c);
    destroy(s);
    for (text, kind) in [
        (
            "[controller]\nkind = \"depth-pid\"\n",
            AUVDIVE_KIND_DEPTH_PID,
        ),
        (
            "[controller]\nkind = \"pvs-autopilot\"\n",
            AUVDIVE_KIND_PVS_AUTOPILOT,
        ),
        (
            "name = \"ignored\"\n[controller]\nkind = \"open-loop\"\nschedule = [{ t = 0.0 }]\n",
            AUVDIVE_KIND_OPEN_LOOP,
        ),
        (
            "[controller]\nkind = \"nn-backstepping-robust\"\n",
            AUVDIVE_KIND_NN_BACKSTEPPING_ROBUST,
        ),
        (
            "[controller]\nkind = \"sliding-mode\"\n",
            AUVDIVE_KIND_SLIDING_MODE,
        ),
        (
            "[controller]\nkind = \"backstepping\"\n",
            AUVDIVE_KIND_BACKSTEPPING,
        ),
    ] {
        let c = from_toml(text).unwrap();
        // SAFETY: a live handle.
        assert_eq!(unsafe { auvdive_kind(c) }, kind as i32);
        destroy(c);
    }
    let cases = [
        (
            "[controller]\nkind = \"nn-backstepping\"\ngains = { k1 = -1.0 }\n",
            AUVDIVE_ERR_INVALID_PARAMETER,
            "k1",
        ),
        (
            "[controller]\nkind = \"nn-backstepping\"\ngainz = {}\n",
            AUVDIVE_ERR_PARSE,
            "gainz",
        ),
        (
            "[controller]\nkind = \"warp-drive\"\n",
            AUVDIVE_ERR_PARSE,
            "warp-drive",
        ),
        (
            "[controller]\nkind = \"nn-backstepping\"\nbasis = \"paper-34\"\n",
            AUVDIVE_ERR_INVALID_PARAMETER,
            "paper-34",
        ),
        ("[controller\n", AUVDIVE_ERR_PARSE, ":1:"),
        ("kind = \"depth-pid\"\n", AUVDIVE_ERR_PARSE, "controller"),
        (
            "[controller]\nkind = \"depth-pid\"\ngains = { kp_z = nan }\n",
            AUVDIVE_ERR_INVALID_PARAMETER,
            "kp_z",
        ),
    ];
    for (text, code, needle) in cases {
        let e = from_toml(text).unwrap_err();
        assert_eq!(e.code, code, "{text}: {}", e.message_str());
        assert!(
            e.message_str().contains(needle),
            "{text}: {}",
            e.message_str()
        );
    }
    // Not UTF-8.
    let mut out = null_mut();
    let mut err = AuvdiveError::default();
    let bytes = b"[controller]\nkind = \"\xff\"\n\0";
    // SAFETY: a NUL-terminated byte string.
    let rc = unsafe { auvdive_create_from_toml(bytes.as_ptr().cast(), &mut out, &mut err) };
    assert_eq!(rc, AUVDIVE_ERR_PARSE);
}

#[test]
fn long_error_messages_are_truncated_and_terminated() {
    let long = "é".repeat(400);
    let e = AuvdiveError::new(AUVDIVE_ERR_PARSE, &long, 1.0, &long);
    assert!(e.field_str().len() < AUVDIVE_ERROR_FIELD_LEN);
    assert!(e.message_str().len() < AUVDIVE_ERROR_MESSAGE_LEN);
    assert!(e.message_str().chars().all(|c| c == 'é'));
    assert_eq!(e.message[AUVDIVE_ERROR_MESSAGE_LEN - 1], 0);
}
