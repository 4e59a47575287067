//! Costs that are a diagonal quadratic of a shifted variable,
//! `ℓ(x, u) = ½ Σᵢ wᵢ (zᵢ − cᵢ)²` with `z = x` (on `ℝⁿ`) or `z = u`: the state and control
//! regularisation of most OCPs. Their gradient is `wᵢ (zᵢ − cᵢ)` and their Hessian the constant
//! `diag(w)`, so a [`crate::CostSum`] evaluates them in one flat loop instead of through the
//! residual, activation and Gauss–Newton layers.
//!
//! A residual declares `r = z − c` with [`crate::Residual::as_shifted_identity`], an activation
//! `a(r) = ½ Σ wᵢ rᵢ²` with [`crate::Activation::diagonal_quadratic_weights`], and a
//! [`crate::ResidualCost`] of both is then a [`DiagonalQuadratic`]
//! ([`crate::Cost::as_diagonal_quadratic`]). The cost sum evaluates it with the same
//! operations in the same order as the layered path (`r = z − c`, `a = ½ Σ wᵢ rᵢ rᵢ`,
//! `g += s·(w ⊙ r)`, `Hᵢᵢ += s·wᵢ`), so the two give the same numbers bit for bit.

use ocp_core::CostDerivatives;

/// The variable a shifted-identity residual reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variable {
    /// The state `x` (on a vector space, where `x ⊖ c = x − c`).
    State,
    /// The control `u`.
    Control,
}

/// A residual's declaration that `r(x, u) = z − c` for `z` the state or the control.
#[derive(Debug, Clone, Copy)]
pub struct ShiftedIdentity<'a> {
    /// Which of `x`, `u` is `z`.
    pub of: Variable,
    /// The offset `c` (size `nr`).
    pub offset: &'a [f64],
}

/// An activation's declaration that `a(r) = ½ Σᵢ wᵢ rᵢ²`.
#[derive(Debug, Clone, Copy)]
pub enum DiagonalWeights<'a> {
    /// `wᵢ = 1`: `a = ½‖r‖²`.
    Unit,
    /// The weights `w` (size `nr`).
    Given(&'a [f64]),
}

/// A cost's declaration that `ℓ(x, u) = ½ Σᵢ wᵢ (zᵢ − cᵢ)²`.
#[derive(Debug, Clone, Copy)]
pub struct DiagonalQuadratic<'a> {
    /// `r = z − c`.
    pub residual: ShiftedIdentity<'a>,
    /// `a(r) = ½ Σ wᵢ rᵢ²`.
    pub weights: DiagonalWeights<'a>,
}

/// An owned [`DiagonalQuadratic`], evaluated without the layers.
#[derive(Debug, Clone)]
pub(crate) struct DiagonalQuadraticTerm {
    of: Variable,
    offset: Vec<f64>,
    /// `None` for unit weights.
    weights: Option<Vec<f64>>,
}

impl DiagonalQuadraticTerm {
    /// Copies the declaration; `None` when the offset and weights differ in size.
    pub(crate) fn new(d: DiagonalQuadratic) -> Option<Self> {
        let weights = match d.weights {
            DiagonalWeights::Unit => None,
            DiagonalWeights::Given(w) if w.len() == d.residual.offset.len() => Some(w.to_vec()),
            DiagonalWeights::Given(_) => return None,
        };
        Some(Self { of: d.residual.of, offset: d.residual.offset.to_vec(), weights })
    }

    fn z<'a>(&self, x: &'a [f64], u: &'a [f64]) -> &'a [f64] {
        match self.of {
            Variable::State => x,
            Variable::Control => u,
        }
    }

    /// `ℓ = ½ Σ wᵢ rᵢ rᵢ`, `r = z − c` (the activations' order of operations).
    pub(crate) fn value(&self, x: &[f64], u: &[f64]) -> f64 {
        let r = self.z(x, u).iter().zip(&self.offset).map(|(z, c)| z - c);
        match &self.weights {
            None => 0.5 * r.map(|a| a * a).sum::<f64>(),
            Some(w) => 0.5 * r.zip(w).map(|(a, w)| w * a * a).sum::<f64>(),
        }
    }

    /// `g += s·(w ⊙ r)` and `diag(H) += s·w` into the blocks of `z` (`Lx`, `Lxx` or `Lu`, `Luu`).
    pub(crate) fn add_derivatives(&self, x: &[f64], u: &[f64], s: f64, out: &mut CostDerivatives) {
        self.add_gradient(x, u, s, out);
        let h = match self.of {
            Variable::State => &mut out.lxx,
            Variable::Control => &mut out.luu,
        };
        let n = h.nrows();
        let h = h.as_mut_slice();
        match &self.weights {
            None => (0..self.offset.len()).for_each(|i| h[i * (n + 1)] += s),
            Some(w) => w.iter().enumerate().for_each(|(i, wi)| h[i * (n + 1)] += s * wi),
        }
    }

    /// `g += s·(w ⊙ r)` into the gradient of `z` (`Lx` or `Lu`) alone: the Hessian `s·diag(w)`
    /// does not depend on the point.
    pub(crate) fn add_gradient(&self, x: &[f64], u: &[f64], s: f64, out: &mut CostDerivatives) {
        let g = match self.of {
            Variable::State => out.lx.as_mut_slice(),
            Variable::Control => out.lu.as_mut_slice(),
        };
        let r = self.z(x, u).iter().zip(&self.offset).map(|(z, c)| z - c);
        match &self.weights {
            None => g.iter_mut().zip(r).for_each(|(gi, ri)| *gi += s * ri),
            Some(w) => g.iter_mut().zip(r.zip(w)).for_each(|(gi, (ri, wi))| *gi += s * (wi * ri)),
        }
    }
}
