//! Integrated differential models: derivative checks and discretisation properties.

mod common;

use common::*;
use nalgebra::DVector;
use ocp_core::{ActionModel, ControlBounds, OcpError};
use ocp_models::*;
use std::sync::Arc;

fn pendulum() -> Arc<Pendulum> {
    Arc::new(Pendulum::new(PendulumParams::default()).unwrap())
}

fn cartpole() -> Arc<CartPole> {
    Arc::new(CartPole::new(CartPoleParams::default()).unwrap())
}

#[test]
fn euler_pendulum_passes_the_checker() {
    check_running(&SemiImplicitEuler::new(pendulum(), 0.05).unwrap(), 1, 3.0, 3.0, &Default::default());
    check_terminal(&SemiImplicitEuler::new(pendulum(), 0.05).unwrap(), 2, 3.0, &Default::default());
}

#[test]
fn rk4_pendulum_passes_the_checker() {
    check_running(&Rk4::new(pendulum(), 0.1).unwrap(), 3, 3.0, 3.0, &Default::default());
    check_terminal(&Rk4::new(pendulum(), 0.1).unwrap(), 4, 3.0, &Default::default());
}

#[test]
fn euler_cartpole_passes_the_checker() {
    check_model(&SemiImplicitEuler::new(cartpole(), 0.02).unwrap(), 5);
    check_running(&SemiImplicitEuler::new(cartpole(), 0.1).unwrap(), 6, 3.0, 5.0, &Default::default());
}

#[test]
fn rk4_cartpole_passes_the_checker() {
    check_model(&Rk4::new(cartpole(), 0.02).unwrap(), 7);
    check_running(&Rk4::new(cartpole(), 0.1).unwrap(), 8, 3.0, 5.0, &Default::default());
}

#[test]
fn euler_is_semi_implicit_and_scales_the_cost_by_dt() {
    let (p, dt) = (pendulum(), 0.05);
    let m = SemiImplicitEuler::new(p.clone(), dt).unwrap();
    let (x, u) = ([0.4, -1.2], [0.7]);
    let mut dd = p.create_data();
    p.calc(&mut dd, &x, &u);
    let d = eval(&m, &x, &u);
    let v = x[1] + dt * dd.a[0];
    assert!(max_diff(d.xnext.as_slice(), &[x[0] + dt * v, v]) < 1e-15);
    assert!((d.cost - dt * dd.cost).abs() < 1e-15);
    // Terminal: ℓ_T without dt.
    let mut t = m.create_data();
    m.calc_terminal(&mut t, &x);
    p.calc_terminal(&mut dd, &x);
    assert_eq!(t.cost, dd.cost);
    let expect = 0.5 * (100.0 * (x[0] - std::f64::consts::PI).powi(2) + 10.0 * x[1] * x[1]);
    assert!((t.cost - expect).abs() < 1e-12);
}

/// One big RK4 step is close to many small steps (fourth order), and much closer than Euler.
#[test]
fn rk4_is_accurate() {
    let p = pendulum();
    let (x0, u, horizon) = ([1.0, 0.5], [0.3], 0.2);
    let flow = |m: &dyn ActionModel, steps: usize| {
        let mut x = DVector::from_row_slice(&x0);
        let mut d = m.create_data();
        for _ in 0..steps {
            m.calc(&mut d, x.as_slice(), &u);
            x.copy_from(&d.xnext);
        }
        x
    };
    let exact = flow(&Rk4::new(p.clone(), horizon / 400.0).unwrap(), 400);
    let rk4 = flow(&Rk4::new(p.clone(), horizon / 2.0).unwrap(), 2);
    let rk4_fine = flow(&Rk4::new(p.clone(), horizon / 4.0).unwrap(), 4);
    let euler = flow(&SemiImplicitEuler::new(p.clone(), horizon / 2.0).unwrap(), 2);
    let (e_rk4, e_fine, e_euler) = ((rk4 - &exact).norm(), (rk4_fine - &exact).norm(), (euler - &exact).norm());
    assert!(e_rk4 < 1e-3, "{e_rk4:e}");
    assert!(e_euler > 100.0 * e_rk4, "{e_euler:e} vs {e_rk4:e}");
    // Halving the step divides the error by about 2⁴ = 16.
    let ratio = e_rk4 / e_fine;
    assert!(ratio > 10.0 && ratio < 24.0, "convergence ratio {ratio}");
}

#[test]
fn cartpole_upright_is_an_equilibrium() {
    let c = cartpole();
    let mut d = c.create_data();
    c.calc(&mut d, &[0.3, 0.0, 0.0, 0.0], &[0.0]);
    assert!(d.a.norm() < 1e-15);
    c.calc(&mut d, &[0.0, 0.1, 0.0, 0.0], &[0.0]);
    assert!(d.a[1] > 0.0, "upright is unstable: the pole falls further");
}

#[test]
fn integrator_and_model_validation() {
    assert!(Rk4::new(pendulum(), -0.1).err().unwrap().to_string().contains("dt of the integrator"));
    assert!(SemiImplicitEuler::new(pendulum(), f64::NAN).is_err());
    let bad = PendulumParams { length: 0.0, ..Default::default() };
    let err = Pendulum::new(bad).err().unwrap();
    assert!(matches!(err, OcpError::InvalidArgument(_)) && err.to_string().contains("length of the pendulum"), "{err}");
    let bad = CartPoleParams { pole_mass: -1.0, ..Default::default() };
    assert!(CartPole::new(bad).err().unwrap().to_string().contains("pole mass of the cart-pole"));
    let p = Pendulum::new(PendulumParams::default())
        .unwrap()
        .with_bounds(ControlBounds::symmetric(1, 2.0).unwrap())
        .unwrap();
    let m = Rk4::new(Arc::new(p), 0.1).unwrap();
    assert_eq!(m.control_bounds().unwrap().ub()[0], 2.0);
    assert_eq!(m.name(), "rk4(pendulum)");
}

#[test]
fn integrated_models_solve_in_a_shooting_problem() {
    let m: Arc<dyn ActionModel> = Arc::new(Rk4::new(cartpole(), 0.05).unwrap());
    let mut p =
        ocp_core::ShootingProblem::new(DVector::from_vec(vec![0.0, 0.2, 0.0, 0.0]), vec![m.clone(); 10], m).unwrap();
    let us = p.zero_controls();
    let xs = p.rollout_vec(&us).unwrap();
    assert!(xs[10][1] > 0.2, "the pole falls");
    p.calc(&xs, &us).unwrap();
    p.calc_diff(&xs, &us).unwrap();
}
