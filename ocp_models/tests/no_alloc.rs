//! `calc` / `calc_diff` (running and terminal) of every model allocate nothing, counted by a
//! thread-local counting allocator.

mod common;

use common::CostModel;
use ocp_core::ActionModel;
use ocp_models::*;
use std::sync::Arc;

use ocp_core::alloc_count::allocations_in as allocations;

#[global_allocator]
static GLOBAL: ocp_core::alloc_count::CountingAllocator = ocp_core::alloc_count::CountingAllocator;

fn assert_no_alloc(model: &dyn ActionModel) {
    let x = model.state().zero();
    let x = x.map(|v| v + 0.3);
    let u = vec![0.2; model.nu()];
    let mut d = model.create_data();
    let n = allocations(|| {
        for _ in 0..3 {
            model.calc(&mut d, x.as_slice(), &u);
            model.calc_diff(&mut d, x.as_slice(), &u);
            model.calc_terminal(&mut d, x.as_slice());
            model.calc_diff_terminal(&mut d, x.as_slice());
        }
    });
    assert_eq!(n, 0, "{} allocated {n} times", model.name());
}

#[test]
fn no_model_allocates_in_calc_or_calc_diff() {
    let pendulum = Arc::new(Pendulum::new(PendulumParams::default()).unwrap());
    let cartpole = Arc::new(CartPole::new(CartPoleParams::default()).unwrap());
    let models: Vec<Arc<dyn ActionModel>> = vec![
        Arc::new(LqrModel::random(12, 12, 1)),
        Arc::new(LqrModel::from_ab(nalgebra::DMatrix::identity(3, 3), nalgebra::DMatrix::identity(3, 2)).unwrap()),
        Arc::new(Unicycle::new()),
        Arc::new(NumDiffActionModel::new(Arc::new(Unicycle::new()))),
        Arc::new(SemiImplicitEuler::new(pendulum.clone(), 0.1).unwrap()),
        Arc::new(Rk4::new(pendulum, 0.1).unwrap()),
        Arc::new(SemiImplicitEuler::new(cartpole.clone(), 0.1).unwrap()),
        Arc::new(Rk4::new(cartpole, 0.1).unwrap()),
    ];
    assert!(allocations(|| drop(std::hint::black_box(vec![1.0f64; 4]))) > 0, "the counter counts");
    for m in &models {
        assert_no_alloc(m.as_ref());
    }
    // A cost-only model over a sum of every activation.
    let s: Arc<dyn ocp_core::StateManifold> = Arc::new(ocp_core::VectorState::new(3));
    let lin = |nr: usize| {
        Arc::new(
            LinearResidual::new(
                nalgebra::DMatrix::from_element(nr, 3, 0.5),
                nalgebra::DMatrix::from_element(nr, 2, -0.5),
                nalgebra::DVector::zeros(nr),
            )
            .unwrap(),
        )
    };
    let barrier = QuadraticBarrierActivation::new(
        nalgebra::DVector::from_element(2, -0.1),
        nalgebra::DVector::from_element(2, 0.1),
    )
    .unwrap();
    let sum = CostSum::new(s.clone(), 2)
        .with("q", Arc::new(ResidualCost::new(lin(2), Arc::new(QuadraticActivation::new(2))).unwrap()), 1.0)
        .unwrap()
        .with("b", Arc::new(ResidualCost::new(lin(2), Arc::new(barrier)).unwrap()), 1.0)
        .unwrap()
        .with("s", Arc::new(ResidualCost::new(lin(2), Arc::new(SmoothAbsActivation::new(2))).unwrap()), 1.0)
        .unwrap()
        .with(
            "x",
            Arc::new(
                ResidualCost::new(Arc::new(StateResidual::zero(s.clone(), 2)), Arc::new(QuadraticActivation::new(3)))
                    .unwrap(),
            ),
            1.0,
        )
        .unwrap()
        .with(
            "u",
            Arc::new(
                ResidualCost::new(Arc::new(ControlResidual::zero(s, 2)), Arc::new(QuadraticActivation::new(2)))
                    .unwrap(),
            ),
            1.0,
        )
        .unwrap();
    assert_no_alloc(&CostModel { cost: Arc::new(sum) });
}
