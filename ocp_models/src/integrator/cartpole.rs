//! The cart-pole.

use super::{DifferentialActionModel, DifferentialData};
use crate::cost_sum::{StageCosts, StageCostsData};
use crate::util::{check_bounds, check_non_negative, check_positive};
use ocp_core::{workspace, ControlBounds, DVector, Location, Result, StateManifold, VectorState};
use std::sync::Arc;

/// Physical parameters of a [`CartPole`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartPoleParams {
    /// Cart mass `m₁` (kg), `> 0`.
    pub cart_mass: f64,
    /// Pole (point) mass `m₂` (kg), `> 0`.
    pub pole_mass: f64,
    /// Pole length `l` (m), `> 0`.
    pub length: f64,
    /// Gravity `g` (m/s²), `≥ 0`.
    pub gravity: f64,
}

impl Default for CartPoleParams {
    /// `m₁ = 1`, `m₂ = 0.1`, `l = 0.5`, `g = 9.81`.
    fn default() -> Self {
        Self { cart_mass: 1.0, pole_mass: 0.1, length: 0.5, gravity: 9.81 }
    }
}

/// Cart-pole `x = (y, θ, ẏ, θ̇)` (cart position, pole angle from upright), horizontal force `u`
/// on the cart. From the Lagrangian of a point mass `m₂` at distance `l`, with `s = sin θ`,
/// `c = cos θ`, `M = m₁ + m₂` and `μ = m₁ + m₂ s²`:
///
/// ```text
/// ÿ = (u − m₂ g s c + m₂ l s θ̇²) / μ
/// θ̈ = (M g s − c u − m₂ l c s θ̇²) / (l μ)
/// ```
///
/// (upright `θ = 0` is the unstable equilibrium). Derivatives with respect to `y` and `ẏ` are
/// zero; with respect to `θ`, `θ̇` and `u` they follow from the quotient rule with
/// `∂μ/∂θ = 2 m₂ s c`.
///
/// Default costs ([`CartPole::new`]): stabilise the upright pose `x_ref = 0` with cost rate
/// `ℓ = ½[y² + 10 θ² + 0.1 ẏ² + 0.1 θ̇²] + ½·0.01 u²` and terminal
/// `ℓ_T = ½[100 y² + 1000 θ² + 10 ẏ² + 10 θ̇²]`.
pub struct CartPole {
    params: CartPoleParams,
    costs: StageCosts,
    bounds: Option<ControlBounds>,
}

const LOCATION: Location = Location::Item("the cart-pole");

impl CartPole {
    /// A cart-pole with the default stabilisation costs.
    pub fn new(params: CartPoleParams) -> Result<Self> {
        let state: Arc<dyn StateManifold> = Arc::new(VectorState::new(4));
        let costs = StageCosts::tracking(
            state,
            DVector::zeros(4),
            DVector::from_vec(vec![1.0, 10.0, 0.1, 0.1]),
            DVector::from_vec(vec![0.01]),
            DVector::from_vec(vec![100.0, 1000.0, 10.0, 10.0]),
        )?;
        Self::with_costs(params, costs)
    }
    /// A cart-pole with arbitrary stage costs (on `ℝ⁴`, one control).
    pub fn with_costs(params: CartPoleParams, costs: StageCosts) -> Result<Self> {
        check_positive("cart mass", &LOCATION, params.cart_mass)?;
        check_positive("pole mass", &LOCATION, params.pole_mass)?;
        check_positive("length", &LOCATION, params.length)?;
        check_non_negative("gravity", &LOCATION, params.gravity)?;
        costs.check_sizes(&LOCATION, 4, 1)?;
        Ok(Self { params, costs, bounds: None })
    }
    /// Adds force bounds (one entry).
    pub fn with_bounds(mut self, bounds: ControlBounds) -> Result<Self> {
        check_bounds(&bounds, &LOCATION, 1)?;
        self.bounds = Some(bounds);
        Ok(self)
    }
    /// The parameters.
    pub fn params(&self) -> &CartPoleParams {
        &self.params
    }
}

impl DifferentialActionModel for CartPole {
    fn nq(&self) -> usize {
        2
    }
    fn nv(&self) -> usize {
        2
    }
    fn nu(&self) -> usize {
        1
    }
    fn name(&self) -> &str {
        "cart-pole"
    }
    fn control_bounds(&self) -> Option<&ControlBounds> {
        self.bounds.as_ref()
    }
    fn create_data(&self) -> DifferentialData {
        DifferentialData::new(2, 1).with_workspace(self.costs.create_data())
    }
    fn calc(&self, data: &mut DifferentialData, x: &[f64], u: &[f64]) {
        let CartPoleParams { cart_mass: m1, pole_mass: m2, length: l, gravity: g } = self.params;
        let (s, c) = x[1].sin_cos();
        let (w, f) = (x[3], u[0]);
        let mu = m1 + m2 * s * s;
        data.a[0] = (f - m2 * g * s * c + m2 * l * s * w * w) / mu;
        data.a[1] = ((m1 + m2) * g * s - c * f - m2 * l * c * s * w * w) / (l * mu);
        data.cost = self.costs.calc(workspace::<StageCostsData>(&mut data.workspace), x, u);
    }
    fn calc_diff(&self, data: &mut DifferentialData, x: &[f64], u: &[f64]) {
        let CartPoleParams { cart_mass: m1, pole_mass: m2, length: l, gravity: g } = self.params;
        let (s, c) = x[1].sin_cos();
        let (w, f) = (x[3], u[0]);
        let mu = m1 + m2 * s * s;
        let mu_th = 2.0 * m2 * s * c;
        // ÿ = N₁/μ
        let n1 = f - m2 * g * s * c + m2 * l * s * w * w;
        let n1_th = -m2 * g * (c * c - s * s) + m2 * l * c * w * w;
        let yddot = n1 / mu;
        data.ax[(0, 1)] = (n1_th - yddot * mu_th) / mu;
        data.ax[(0, 3)] = 2.0 * m2 * l * s * w / mu;
        data.au[(0, 0)] = 1.0 / mu;
        // θ̈ = N₂/(l μ)
        let n2 = (m1 + m2) * g * s - c * f - m2 * l * c * s * w * w;
        let n2_th = (m1 + m2) * g * c + s * f - m2 * l * (c * c - s * s) * w * w;
        let thddot = n2 / (l * mu);
        data.ax[(1, 1)] = (n2_th / l - thddot * mu_th) / mu;
        data.ax[(1, 3)] = -2.0 * m2 * c * s * w / mu;
        data.au[(1, 0)] = -c / (l * mu);
        self.costs.calc_diff_owned(workspace::<StageCostsData>(&mut data.workspace), x, u, 1.0, &mut data.l);
    }
    fn calc_terminal(&self, data: &mut DifferentialData, x: &[f64]) {
        data.cost = self.costs.calc_terminal(workspace::<StageCostsData>(&mut data.workspace), x);
    }
    fn calc_diff_terminal(&self, data: &mut DifferentialData, x: &[f64]) {
        self.costs.calc_diff_terminal(workspace::<StageCostsData>(&mut data.workspace), x, &mut data.l);
    }
}
