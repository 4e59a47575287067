//! Centroidal dynamics of a quadruped with point contacts (paper eqs. 1–6), shared by every OCP.

use super::params::CentroidalParams;
use nalgebra::{Matrix3, Vector3};
use ocp_core::DMatrix;

/// Where the lever arm of the contact forces is measured from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum LeverArm {
    /// The reference CoM `p*` (linear OCP, eq. 5): the dynamics are affine in `(x, u)`.
    Reference,
    /// The predicted CoM `p` (non-linear OCPs): bilinear in `(p, f)`.
    State,
}

/// Time discretisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Integration {
    /// `p⁺ = p + Δt·v`, `Θ⁺ = Θ + Δt·ω`.
    Explicit,
    /// `p⁺ = p + Δt·v⁺`, `Θ⁺ = Θ + Δt·ω⁺` (paper eq. 6: `Δt²` terms in `B`).
    Implicit,
}

/// `[a]×`, the cross-product matrix.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
}

/// The discrete centroidal map of one node, state `x = [p, Θ, v, ω]` (12), forces
/// `u = [f_FL, f_FR, f_HL, f_HR]` (12), contact points `r_i = (c_x,i, c_y,i, 0)`:
///
/// ```text
/// v⁺ = v + Δt·(Σ_stance f_i / m + g)
/// ω⁺ = ω + Δt·I_w⁻¹ Σ_stance (r_i − c) × f_i,     I_w⁻¹ = R_z(ψ*) I_l⁻¹ R_z(ψ*)ᵀ
/// p⁺, Θ⁺: explicit or implicit Euler (see [`Integration`]); c = p* or p (see [`LeverArm`])
/// ```
///
/// Roll/pitch are small (`ω = Θ̇`), the gyroscopic term is dropped (paper eq. 3), swing feet
/// exert no force.
#[derive(Debug, Clone, PartialEq)]
pub struct CentroidalDynamics {
    /// `1/m`.
    pub inv_mass: f64,
    /// Gravity magnitude.
    pub gravity: f64,
    /// `I_w⁻¹` at the node's reference yaw.
    pub iw_inv: Matrix3<f64>,
    /// Stance flags (FL, FR, HL, HR).
    pub contacts: [bool; 4],
    /// Lever-arm origin.
    pub lever: LeverArm,
    /// Reference CoM `p*` (used with [`LeverArm::Reference`]).
    pub c_ref: Vector3<f64>,
    /// Discretisation.
    pub scheme: Integration,
}

/// Jacobians of one centroidal step: `∂x⁺/∂x`, `∂x⁺/∂u`, `∂x⁺/∂(c_x, c_y)` per foot (12 × 8) and
/// `∂x⁺/∂Δt` (12).
pub struct StepJacobians<'a> {
    /// 12 × 12.
    pub fx: &'a mut DMatrix<f64>,
    /// 12 × 12.
    pub fu: &'a mut DMatrix<f64>,
    /// `∂x⁺/∂p` of a parametric node (12 × np), if it has parameters.
    pub fp: Option<&'a mut DMatrix<f64>>,
    /// First column of `fp` of the 8 foot coordinates `(c_x, c_y) × 4`, if the feet are parameters.
    pub feet_col: Option<usize>,
    /// Column of `fp` receiving `∂x⁺/∂Δt`, if Δt is a parameter.
    pub dt_col: Option<usize>,
}

impl CentroidalDynamics {
    /// A node's dynamics for `params` at reference yaw `yaw_ref`.
    pub fn new(
        params: &CentroidalParams,
        yaw_ref: f64,
        contacts: [bool; 4],
        lever: LeverArm,
        c_ref: Vector3<f64>,
        scheme: Integration,
    ) -> Self {
        Self {
            inv_mass: 1.0 / params.mass,
            gravity: params.gravity,
            iw_inv: params.inverse_inertia_at_yaw(yaw_ref),
            contacts,
            lever,
            c_ref,
            scheme,
        }
    }

    fn lever_origin(&self, x: &[f64]) -> Vector3<f64> {
        match self.lever {
            LeverArm::Reference => self.c_ref,
            LeverArm::State => Vector3::new(x[0], x[1], x[2]),
        }
    }

    /// Linear and angular accelerations `(Σ f/m + g, I_w⁻¹ Σ (r − c) × f)`.
    pub fn accelerations(&self, x: &[f64], feet: &[[f64; 2]; 4], u: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let c = self.lever_origin(x);
        let (mut lin, mut tau) = (Vector3::new(0.0, 0.0, -self.gravity), Vector3::zeros());
        for i in 0..4 {
            if self.contacts[i] {
                let f = Vector3::new(u[3 * i], u[3 * i + 1], u[3 * i + 2]);
                lin += f * self.inv_mass;
                let r = Vector3::new(feet[i][0], feet[i][1], 0.0);
                tau += (r - c).cross(&f);
            }
        }
        (lin, self.iw_inv * tau)
    }

    /// `xnext = f(x, u)` with contact points `feet` and step `dt`.
    pub fn step(&self, x: &[f64], feet: &[[f64; 2]; 4], dt: f64, u: &[f64], xnext: &mut [f64]) {
        let (al, aa) = self.accelerations(x, feet, u);
        for k in 0..3 {
            xnext[6 + k] = x[6 + k] + dt * al[k];
            xnext[9 + k] = x[9 + k] + dt * aa[k];
            match self.scheme {
                Integration::Explicit => {
                    xnext[k] = x[k] + dt * x[6 + k];
                    xnext[3 + k] = x[3 + k] + dt * x[9 + k];
                }
                Integration::Implicit => {
                    xnext[k] = x[k] + dt * xnext[6 + k];
                    xnext[3 + k] = x[3 + k] + dt * xnext[9 + k];
                }
            }
        }
    }

    /// Writes the Jacobians of [`Self::step`] (overwriting `fx`, `fu` and the `fp` columns).
    pub fn jacobians(&self, x: &[f64], feet: &[[f64; 2]; 4], dt: f64, u: &[f64], j: StepJacobians<'_>) {
        let c = self.lever_origin(x);
        let implicit = self.scheme == Integration::Implicit;
        // column-major 12 × 12 blocks: entry (r, c) at 12·c + r
        let fx: &mut [f64; 144] = j.fx.as_mut_slice().try_into().expect("centroidal Fx is 12 × 12");
        let fu: &mut [f64; 144] = j.fu.as_mut_slice().try_into().expect("centroidal Fu is 12 × 12");
        fx.fill(0.0);
        fu.fill(0.0);
        for k in 0..12 {
            fx[13 * k] = 1.0;
        }
        for k in 0..3 {
            fx[12 * (6 + k) + k] = dt;
            fx[12 * (9 + k) + 3 + k] = dt;
        }
        let mut sum_fx = Matrix3::zeros();
        let mut fp = j.fp;
        if let Some(fp) = fp.as_mut() {
            fp.as_mut_slice().fill(0.0);
        }
        let feet_fp = j.feet_col;
        let (dtm, dt2m) = (dt * self.inv_mass, dt * dt * self.inv_mass);
        for i in 0..4 {
            if !self.contacts[i] {
                continue;
            }
            let f = Vector3::new(u[3 * i], u[3 * i + 1], u[3 * i + 2]);
            let r = Vector3::new(feet[i][0], feet[i][1], 0.0);
            sum_fx += skew(&f);
            let ang = self.iw_inv * skew(&(r - c));
            for b in 0..3 {
                let col = &mut fu[12 * (3 * i + b)..12 * (3 * i + b + 1)];
                col[6 + b] = dtm;
                if implicit {
                    col[b] = dt2m;
                }
                for a in 0..3 {
                    col[9 + a] = dt * ang[(a, b)];
                    if implicit {
                        col[3 + a] = dt * dt * ang[(a, b)];
                    }
                }
            }
            if let (Some(fp), Some(col)) = (fp.as_mut(), feet_fp) {
                // ∂τ/∂r_i = −[f_i]×, first two columns (c_x, c_y)
                let n = -self.iw_inv * skew(&f);
                for a in 0..3 {
                    for b in 0..2 {
                        fp[(9 + a, col + 2 * i + b)] = dt * n[(a, b)];
                        if implicit {
                            fp[(3 + a, col + 2 * i + b)] = dt * dt * n[(a, b)];
                        }
                    }
                }
            }
        }
        if self.lever == LeverArm::State {
            // ∂τ/∂p = Σ [f_i]×
            let m = self.iw_inv * sum_fx;
            for b in 0..3 {
                for a in 0..3 {
                    fx[12 * b + 9 + a] = dt * m[(a, b)];
                    if implicit {
                        fx[12 * b + 3 + a] += dt * dt * m[(a, b)];
                    }
                }
            }
        }
        if let (Some(col), Some(fp)) = (j.dt_col, fp.as_mut()) {
            let (al, aa) = self.accelerations(x, feet, u);
            for k in 0..3 {
                fp[(6 + k, col)] = al[k];
                fp[(9 + k, col)] = aa[k];
                if implicit {
                    fp[(k, col)] = x[6 + k] + 2.0 * dt * al[k];
                    fp[(3 + k, col)] = x[9 + k] + 2.0 * dt * aa[k];
                } else {
                    fp[(k, col)] = x[6 + k];
                    fp[(3 + k, col)] = x[9 + k];
                }
            }
        }
    }
}
