//! The node shapes of the centroidal OCPs, registered with the solver so that their Riccati
//! steps run on constant-size kernels (`ocp_solvers::riccati::FixedShape`; same results bit for
//! bit, less time).

use ocp_solvers::riccati::FixedShape;
use ocp_solvers::DdpSolver;

/// Registers the force nodes' shapes: 12 base state directions (the linear and non-linear
/// OCPs), + 8 foothold coordinates (footstep), + Δt (Δt OCP), each with the 12 contact forces,
/// and their steps over the 6 forces of two stance feet (a trot node: the forces of the feet in
/// the air drop out of the step).
pub fn register_force_node_shapes(solver: &mut DdpSolver) {
    for shape in [
        FixedShape::new::<12, 12>(),
        FixedShape::new::<20, 12>(),
        FixedShape::new::<21, 12>(),
        FixedShape::new::<20, 6>(),
        FixedShape::new::<21, 6>(),
    ] {
        solver.add_fixed_shape(shape);
    }
}
