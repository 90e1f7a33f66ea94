//! A simulation without a trace allocates nothing per step: the allocation count of an impact
//! does not grow with the number of steps (a counting global allocator, one test binary).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use adhfit::contact::{Model, Params};
use adhfit::impact::{integrate, Method, Options, Scene, Start};

struct Counting;

thread_local! {
    // Per thread: the test harness allocates on its own threads while a test runs.
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_and_steps(method: Method) -> (u64, u64) {
    let (scene, start) = (Scene::reference_case(Model::AD2), Start::reference_case());
    let opts = Options::new(method);
    let before = allocations();
    let out = integrate(&scene, &start, &opts, &mut ()).unwrap();
    (allocations() - before, out.effort.steps)
}

#[test]
fn no_allocation_per_step() {
    let t_c = Params::reference_case().hertz_contact_time(1.0);
    for (coarse, fine) in [
        (
            Method::Verlet { dt: t_c / 200.0 },
            Method::Verlet { dt: t_c / 20000.0 },
        ),
        (Method::Dopri5 { tol: 1e-4 }, Method::Dopri5 { tol: 1e-11 }),
    ] {
        let (a_coarse, s_coarse) = allocations_and_steps(coarse);
        let (a_fine, s_fine) = allocations_and_steps(fine);
        assert!(s_fine > 10 * s_coarse, "{s_coarse} vs {s_fine} steps");
        assert_eq!(
            a_coarse, a_fine,
            "allocations grow with the steps: {a_coarse} for {s_coarse} steps, {a_fine} for {s_fine}"
        );
    }
}
