//! Zero heap allocations per `auvdive_step` (and `auvdive_reset`) after create, for every
//! controller the ABI exposes, counted by a global allocator. Only the test's own thread is
//! counted (the harness's threads may allocate at any time).
#![allow(clippy::indexing_slicing)]

use auvdive_capi::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    static COUNTED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn count() {
    if COUNTED.try_with(|c| c.get()).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.load(Ordering::SeqCst)
}

/// Create with `create`, then count allocations over steps with good and bad inputs.
fn count_steps(name: &str, create: impl FnOnce(*mut *mut AuvdiveController) -> i32) -> u64 {
    let mut ctrl = std::ptr::null_mut();
    let before_create = allocations();
    assert_eq!(create(&mut ctrl), AUVDIVE_OK, "{name}");
    assert!(
        allocations() > before_create,
        "{name}: create must allocate the handle"
    );
    let mut cmd = AuvdiveCommand::default();
    let mut diag = AuvdiveDiagnostics::default();
    let mut name_buf = [0 as std::ffi::c_char; 64];
    let before = allocations();
    for k in 0..2_000u32 {
        let t = f64::from(k) * 0.01;
        let mut m = AuvdiveMeasurement {
            t,
            eta: [
                0.0,
                0.0,
                7.0 + 0.3 * (0.2 * t).sin(),
                0.0,
                0.05 * (0.3 * t).cos(),
                0.1,
            ],
            nu: [1.5, 0.0, 0.01, 0.0, 0.02 * (0.3 * t).sin(), 0.0],
        };
        let r = AuvdiveReference {
            z_d: [7.0 + (0.3 * t).sin(), 0.3 * (0.3 * t).cos(), 0.0, 0.0],
            psi_d: 0.0,
            n_d: 1500.0,
        };
        let mut dt = 0.01;
        match k % 100 {
            17 => m.eta[2] = f64::NAN,
            53 => dt = 0.0,
            71 => m.nu[4] = f64::INFINITY,
            _ => {}
        }
        // SAFETY: valid pointers to live locals and a live handle.
        let h = unsafe { auvdive_step(ctrl, &m, &r, dt, &mut cmd, &mut diag) };
        assert!((0..=4).contains(&h), "{name}: health {h}");
        // SAFETY: as above; NULL diagnostics are allowed.
        let h = unsafe { auvdive_step(ctrl, &m, &r, dt, &mut cmd, std::ptr::null_mut()) };
        assert!((0..=4).contains(&h), "{name}: health {h}");
        if k == 1_000 {
            // SAFETY: a live handle.
            assert_eq!(unsafe { auvdive_reset(ctrl) }, AUVDIVE_OK);
        }
        // SAFETY: a live handle and a writable buffer of the given length.
        unsafe {
            auvdive_diagnostic_name(ctrl, 0, name_buf.as_mut_ptr(), name_buf.len());
            auvdive_kind(ctrl);
        }
    }
    let n = allocations() - before;
    // SAFETY: a live handle, destroyed once.
    unsafe { auvdive_destroy(ctrl) };
    println!("{name}: {n} allocations in 4,000 steps");
    n
}

#[test]
fn steps_never_allocate() {
    COUNTED.with(|c| c.set(true));
    // The counter counts: a Vec allocates.
    let before = allocations();
    let v = std::hint::black_box(vec![1u8; 100]);
    assert!(allocations() > before);
    drop(v);

    let mut results = Vec::with_capacity(16);
    for basis in [
        AUVDIVE_BASIS_PAPER_69,
        AUVDIVE_BASIS_UNIQUE_34,
        AUVDIVE_BASIS_DIVING,
    ] {
        for mode in [AUVDIVE_MODE_PAPER, AUVDIVE_MODE_COMPLETE] {
            let mut g = std::mem::MaybeUninit::uninit();
            // SAFETY: a writable struct.
            let rc = unsafe { auvdive_nn_backstepping_gains_default(g.as_mut_ptr()) };
            assert_eq!(rc, 0);
            // SAFETY: initialized by the call above.
            let g = unsafe { g.assume_init() };
            let o = AuvdiveNnBacksteppingOptions {
                mode,
                basis,
                ..Default::default()
            };
            let n = count_steps(
                &format!("nn-backstepping basis {basis} mode {mode}"),
                |out| {
                    // SAFETY: valid pointers; NULL error is allowed.
                    unsafe { auvdive_nn_backstepping_create(&g, &o, out, std::ptr::null_mut()) }
                },
            );
            results.push(n);
        }
    }
    let mut pid = std::mem::MaybeUninit::uninit();
    let mut pvs = std::mem::MaybeUninit::uninit();
    // SAFETY: writable structs, initialized by the calls.
    let (pid, pvs) = unsafe {
        auvdive_depth_pid_gains_default(pid.as_mut_ptr());
        auvdive_pvs_autopilot_gains_default(pvs.as_mut_ptr());
        (pid.assume_init(), pvs.assume_init())
    };
    results.push(count_steps("depth-pid", |out| {
        // SAFETY: valid pointers.
        unsafe { auvdive_depth_pid_create(&pid, out, std::ptr::null_mut()) }
    }));
    results.push(count_steps("pvs-autopilot", |out| {
        // SAFETY: valid pointers.
        unsafe { auvdive_pvs_autopilot_create(&pvs, out, std::ptr::null_mut()) }
    }));
    for toml in [
        "[controller]\nkind = \"nn-backstepping\"\nbasis = \"unique-34\"\n",
        "[controller]\nkind = \"open-loop\"\nschedule = [{ t = 0.0, delta_s_deg = 2.0 }]\n",
        "[controller]\nkind = \"nn-backstepping-robust\"\n",
        "[controller]\nkind = \"sliding-mode\"\n",
        "[controller]\nkind = \"backstepping\"\n",
    ] {
        let text = std::ffi::CString::new(toml).unwrap();
        results.push(count_steps(toml.lines().nth(1).unwrap(), |out| {
            // SAFETY: a NUL-terminated string and valid pointers.
            unsafe { auvdive_create_from_toml(text.as_ptr(), out, std::ptr::null_mut()) }
        }));
    }
    assert_eq!(results.len(), 13);
    assert!(
        results.iter().all(|&n| n == 0),
        "allocations per run: {results:?}"
    );
}
