//! The integrator must not touch the heap: counts allocations made by this thread while
//! creating a solver, taking 1000 steps, interpolating, locating roots and running
//! `integrate` with events. Kept in its own test binary because of the global allocator.

use dogfight_core::ode::{integrate, locate_root, Crossing, Dop853, EventFn, Options, StepStatus};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ACTIVE: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn note() {
    // `try_with`: the allocator may run during thread teardown.
    let _ = ACTIVE.try_with(|a| {
        if a.get() {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        }
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Runs `f` and returns the number of allocations it made on this thread.
fn count_allocs<R>(f: impl FnOnce() -> R) -> (usize, R) {
    COUNT.with(|c| c.set(0));
    ACTIVE.with(|a| a.set(true));
    let r = f();
    ACTIVE.with(|a| a.set(false));
    (COUNT.with(|c| c.get()), r)
}

/// 24-dimensional linear system: 12 uncoupled oscillators with distinct frequencies.
fn lin24(_t: f64, y: &[f64; 24], dy: &mut [f64; 24]) {
    for i in 0..12 {
        let w = 1.0 + 0.1 * i as f64;
        dy[2 * i] = w * y[2 * i + 1];
        dy[2 * i + 1] = -w * y[2 * i];
    }
}

struct Falling;
impl EventFn<[f64; 24]> for Falling {
    fn value(&mut self, _t: f64, y: &[f64; 24]) -> f64 {
        y[0] - 0.5
    }
    fn crossing(&self) -> Crossing {
        Crossing::Falling
    }
}

/// Checks the counting allocator itself (so that the zero below means something).
#[test]
fn counting_allocator_sees_a_vec_allocation() {
    let (n, v) = count_allocs(|| vec![1u8; 10]);
    assert_eq!(n, 1, "the counting allocator must see this Vec");
    drop(v);
}

#[test]
fn no_allocation_in_new_step_interpolate_locate_root_integrate() {
    let mut y0 = [0.0; 24];
    for i in 0..12 {
        y0[2 * i + 1] = 1.0;
    }
    let opts = Options {
        rtol: 1e-10,
        atol: 1e-12,
        h_max: 0.05,
        ..Options::default()
    };
    let mut sys = lin24;
    let (n, (steps, roots, acc)) = count_allocs(|| {
        let mut s = Dop853::new(&mut sys, 0.0, y0, -1e9, &opts).unwrap();
        let mut acc = 0.0;
        let mut roots = 0;
        for _ in 0..1000 {
            assert_eq!(s.step(&mut sys).unwrap(), StepStatus::Stepped);
            s.prepare_dense(&mut sys);
            let tm = 0.5 * (s.t() + s.t_prev());
            acc += s.interpolate(tm)[0];
            let (ga, gb) = (s.y_prev()[0], s.y()[0]);
            if ga * gb < 0.0 {
                let (t, y) = locate_root(&s, |_t, y: &[f64; 24]| y[0], s.t_prev(), ga, s.t(), gb);
                acc += t + y[1];
                roots += 1;
            }
        }
        // Error paths must not allocate either (set_t_end, restart).
        let t = s.t();
        let y = *s.y();
        s.set_t_end(t - 1.0).unwrap();
        s.restart(&mut sys, t, y).unwrap();
        // integrate with events (<= 16 events are handled on the stack).
        let mut ev = Falling;
        let mut closure_ev = |t: f64, _y: &[f64; 24]| t + 30.0;
        let mut n_cb = 0usize;
        let out = integrate(
            &mut sys,
            0.0,
            y0,
            -100.0,
            &opts,
            &mut [&mut ev, &mut closure_ev],
            &mut |_s: &mut _| n_cb += 1,
        )
        .unwrap();
        acc += out.t + n_cb as f64;
        (s.stats().n_accepted, roots, acc)
    });
    assert_eq!(n, 0, "allocations in the integrator");
    assert_eq!(steps, 1000);
    assert!(roots > 5, "{roots}");
    assert!(acc.is_finite());
}
