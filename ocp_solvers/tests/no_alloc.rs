//! No heap allocation inside `solve` once the buffers exist (counting global allocator).
mod common;
use common::*;
use ocp_solvers::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCS.load(Ordering::SeqCst);
    f();
    ALLOCS.load(Ordering::SeqCst) - before
}

#[test]
fn solve_does_not_allocate_after_the_first_call() {
    let probe = allocations_in(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert!(probe > 0, "the counting allocator must see allocations");
    // One test function: the counter is global, so nothing else may run concurrently.
    let cases = [
        (SolverKind::Ddp, lqr_problem(12, 12, 16, 1)),
        (SolverKind::Fddp, lqr_problem(12, 12, 16, 2)),
        (SolverKind::BoxFddp, boxed_lqr_problem(12, 12, 16, 3, 0.05)),
        (SolverKind::BoxDdp, boxed_lqr_problem(12, 12, 16, 4, 0.05)),
    ];
    for (kind, pb) in cases {
        let (xs0, us0) = random_guess(&pb, 8);
        let mut s = DdpSolver::new(kind, pb);
        let first = s.solve(&xs0, &us0, 20, false, None).unwrap();
        assert!(first.converged(), "{kind:?}: {first:?}");
        let mut status = None;
        let n = allocations_in(|| status = Some(s.solve(&xs0, &us0, 20, false, None).unwrap()));
        assert!(status.unwrap().converged());
        assert_eq!(n, 0, "{kind:?} allocated {n} times inside solve");
        // a max-iterations run through the line search and regularisation paths too
        let n = allocations_in(|| {
            s.solve(&xs0, &us0, 1, false, None).unwrap();
        });
        assert_eq!(n, 0, "{kind:?} allocated {n} times in a 1-iteration solve");
    }
}
