//! No heap allocation inside `solve` once the buffers exist (counting global allocator).
mod common;
use common::*;
use ocp_core::alloc_count::allocations_in;
use ocp_solvers::*;

#[global_allocator]
static GLOBAL: ocp_core::alloc_count::CountingAllocator = ocp_core::alloc_count::CountingAllocator;

#[test]
fn solve_does_not_allocate_after_the_first_call() {
    let probe = allocations_in(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert!(probe > 0, "the counting allocator must see allocations");
    let cases = [
        (SolverKind::Ddp, lqr_problem(12, 12, 16, 1)),
        (SolverKind::Fddp, lqr_problem(12, 12, 16, 2)),
        (SolverKind::BoxFddp, boxed_lqr_problem(12, 12, 16, 3, 0.05)),
        (SolverKind::BoxDdp, boxed_lqr_problem(12, 12, 16, 4, 0.05)),
    ];
    for (kind, pb) in cases {
        let (xs0, us0) = random_guess(&pb, 8);
        let mut s = DdpSolver::new(kind, pb);
        let first = s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(20)).unwrap();
        assert!(first.converged(), "{kind:?}: {first:?}");
        let mut status = None;
        let n = allocations_in(|| status = Some(s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(20)).unwrap()));
        assert!(status.unwrap().converged());
        assert_eq!(n, 0, "{kind:?} allocated {n} times inside solve");
        // a max-iterations run through the line search and regularisation paths too
        let n = allocations_in(|| {
            s.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(1)).unwrap();
        });
        assert_eq!(n, 0, "{kind:?} allocated {n} times in a 1-iteration solve");
    }
}
