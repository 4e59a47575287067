//! The derivatives of a cost `ℓ(x, u)`: the five blocks of its quadratic model.

use crate::action::{DataBlock, Shape2};
use crate::linalg::{DMatrix, DVector};

/// The gradient and Hessian blocks of a cost `ℓ(x, u)` at one point, in tangent coordinates of the
/// state (size `ndx`) and in the controls (size `nu`):
///
/// `ℓ(x ⊕ δx, u + δu) ≈ ℓ + Lxᵀδx + Luᵀδu + ½δxᵀLxx δx + δxᵀLxu δu + ½δuᵀLuu δu`.
///
/// Every data with a cost holds one as its field `l` ([`crate::ActionData`],
/// [`crate::ParametricData`], the differential datas of `ocp_models`), and the costs of
/// `ocp_models` accumulate into one. Allocated once ([`Self::zeros`]); nothing here allocates
/// afterwards.
#[derive(Debug, Clone, PartialEq)]
pub struct CostDerivatives {
    /// `Lx = ∂ℓ/∂x`, size `ndx`.
    pub lx: DVector<f64>,
    /// `Lu = ∂ℓ/∂u`, size `nu`.
    pub lu: DVector<f64>,
    /// `Lxx = ∂²ℓ/∂x²`, `ndx × ndx`.
    pub lxx: DMatrix<f64>,
    /// `Lxu = ∂²ℓ/∂x∂u`, `ndx × nu`.
    pub lxu: DMatrix<f64>,
    /// `Luu = ∂²ℓ/∂u²`, `nu × nu`.
    pub luu: DMatrix<f64>,
}

impl CostDerivatives {
    /// Zero blocks for `ndx` state tangent directions and `nu` controls.
    pub fn zeros(ndx: usize, nu: usize) -> Self {
        Self {
            lx: DVector::zeros(ndx),
            lu: DVector::zeros(nu),
            lxx: DMatrix::zeros(ndx, ndx),
            lxu: DMatrix::zeros(ndx, nu),
            luu: DMatrix::zeros(nu, nu),
        }
    }
    /// Sets every block to zero (before accumulating several cost terms).
    /// (On the slices: `memset`, where nalgebra's `fill` goes element by element.)
    pub fn set_zero(&mut self) {
        self.lx.as_mut_slice().fill(0.0);
        self.lu.as_mut_slice().fill(0.0);
        self.lxx.as_mut_slice().fill(0.0);
        self.lxu.as_mut_slice().fill(0.0);
        self.luu.as_mut_slice().fill(0.0);
    }
    /// `self ← s · other`, block by block (the same shapes): the derivatives of `s·ℓ`.
    pub fn copy_scaled(&mut self, other: &Self, s: f64) {
        self.lx.copy_from(&other.lx);
        self.lx *= s;
        self.lu.copy_from(&other.lu);
        self.lu *= s;
        self.lxx.copy_from(&other.lxx);
        self.lxx *= s;
        self.lxu.copy_from(&other.lxu);
        self.lxu *= s;
        self.luu.copy_from(&other.luu);
        self.luu *= s;
    }
    /// Number of state tangent directions (the size of `Lx`).
    pub fn ndx(&self) -> usize {
        self.lx.len()
    }
    /// Number of controls (the size of `Lu`).
    pub fn nu(&self) -> usize {
        self.lu.len()
    }
    /// Each block with the shape it needs for `ndx`, `nu` and the shape it has.
    pub(crate) fn shapes(&self, ndx: usize, nu: usize) -> [(DataBlock, Shape2, Shape2); 5] {
        [
            (DataBlock::Lx, (ndx, 1), self.lx.shape()),
            (DataBlock::Lu, (nu, 1), self.lu.shape()),
            (DataBlock::Lxx, (ndx, ndx), self.lxx.shape()),
            (DataBlock::Lxu, (ndx, nu), self.lxu.shape()),
            (DataBlock::Luu, (nu, nu), self.luu.shape()),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeros_has_the_block_shapes_copy_scaled_scales_and_set_zero_clears() {
        let mut l = CostDerivatives::zeros(3, 2);
        assert_eq!((l.ndx(), l.nu()), (3, 2));
        assert!(l.shapes(3, 2).iter().all(|(_, want, found)| want == found));
        l.lx[1] = 1.0;
        l.lu[0] = 2.0;
        l.lxx[(2, 0)] = 3.0;
        l.lxu[(1, 1)] = 4.0;
        l.luu[(0, 1)] = 5.0;
        let mut m = CostDerivatives::zeros(3, 2);
        m.copy_scaled(&l, 0.5);
        assert_eq!((m.lx[1], m.lu[0], m.lxx[(2, 0)], m.lxu[(1, 1)], m.luu[(0, 1)]), (0.5, 1.0, 1.5, 2.0, 2.5));
        l.set_zero();
        assert_eq!(l, CostDerivatives::zeros(3, 2));
    }
}
