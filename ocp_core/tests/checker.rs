//! The derivative checker: passes on right derivatives, catches wrong ones, validates input.
mod common;
use common::*;
use ocp_core::*;

#[test]
fn correct_model_passes_at_random_points() {
    let m = Pendulumish::new();
    let mut r = rng(10);
    for _ in 0..20 {
        let (x, u) = (random_vec(&mut r, 2), random_vec(&mut r, 2));
        check_action_model(&m, &x, &u, &CheckOptions::default()).unwrap().assert_passed();
        check_terminal_model(&m, &x, &CheckOptions::default()).unwrap().assert_passed();
    }
}

#[test]
fn planted_wrong_derivative_is_caught_and_located() {
    let mut m = Pendulumish::new();
    m.bug = 1.01; // 1 % error in Fx[0,1]
    let rep = check_action_model(&m, &[0.3, 0.2], &[0.1, -0.4], &CheckOptions::default()).unwrap();
    assert!(!rep.passed());
    let fx = rep.block("Fx").unwrap();
    assert!(!fx.passed());
    assert_eq!(fx.worst, (0, 1));
    assert!(rep.block("Fu").unwrap().passed());
    let failed: Vec<_> = rep.failures().map(|b| b.name.clone()).collect();
    assert_eq!(failed, vec!["Fx".to_string()]);
    let table = rep.to_string();
    assert!(table.contains("FAILED") && table.contains("Fx"), "{table}");
    let caught = std::panic::catch_unwind(|| rep.assert_passed());
    assert!(caught.is_err());
}

#[test]
fn tolerance_follows_the_step() {
    let o = CheckOptions::default();
    let coarse = CheckOptions { step: 1e-3, ..o.clone() };
    // Truncation dominates for a large step: tolerance grows like h².
    assert!(coarse.tolerance(1e-3, 1.0, 1.0) > 100.0 * o.tolerance(o.step, 1.0, 1.0));
    // A 1 % error in a unit-size block is far above the default tolerance.
    assert!(o.tolerance(o.step, 1.0, 1.0) < 1e-5);
}

#[test]
fn checker_validates_its_input() {
    let m = Pendulumish::new();
    let e = check_action_model(&m, &[0.0; 3], &[0.0; 2], &CheckOptions::default()).unwrap_err();
    assert_eq!(e.to_string(), "x of the checked point has size 3, expected 2");
    let e = check_action_model(&m, &[0.0, f64::NAN], &[0.0; 2], &CheckOptions::default()).unwrap_err();
    assert_eq!(e.to_string(), "x of the checked point is not finite (entry 1 = NaN)");
    let e = check_action_model(&m, &[0.0; 2], &[0.0; 1], &CheckOptions::default()).unwrap_err();
    assert!(e.to_string().contains("u of the checked point has size 1, expected 2"));
}

/// A model whose one-call evaluation forgets the cost.
struct StaleCombined(Pendulumish);

impl ActionModel for StaleCombined {
    fn state(&self) -> &std::sync::Arc<dyn StateManifold> {
        self.0.state()
    }
    fn nu(&self) -> usize {
        self.0.nu()
    }
    fn create_data(&self) -> ActionData {
        self.0.create_data()
    }
    fn calc(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        self.0.calc(d, x, u)
    }
    fn calc_diff(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        self.0.calc_diff(d, x, u)
    }
    fn calc_and_diff(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        self.0.calc(d, x, u);
        self.0.calc_diff(d, x, u);
        d.cost += 1e-6;
    }
}

#[test]
fn calc_and_diff_must_reproduce_calc_then_calc_diff() {
    let (x, u) = ([0.3, 0.2], [0.1, -0.4]);
    let rep = check_action_model(&Pendulumish::new(), &x, &u, &CheckOptions::default()).unwrap();
    assert!(rep.block("calc_and_diff").unwrap().passed());
    let rep = check_action_model(&StaleCombined(Pendulumish::new()), &x, &u, &CheckOptions::default()).unwrap();
    let failed: Vec<_> = rep.failures().map(|b| b.name.clone()).collect();
    assert_eq!(failed, vec!["calc_and_diff".to_string()]);
    assert_eq!(rep.block("calc_and_diff").unwrap().worst, (0, 0));
}
