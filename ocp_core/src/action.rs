//! Discrete action models `x⁺ = f(x, u)`, `ℓ(x, u)` and their data (the model/data split).

use crate::cost_derivatives::CostDerivatives;
use crate::downcast::AsAnyMut;
use crate::error::{check_finite, check_len, Location, OcpError, Result};
use crate::linalg::{DMatrix, DVector};
use crate::state::StateManifold;
use std::any::Any;
use std::sync::Arc;

/// Every numerical buffer of one node, allocated once by [`ActionModel::create_data`].
///
/// After `calc`: `cost = ℓ(x, u)` and `xnext = f(x, u)`. After `calc_diff`: the linearisation
/// `δx⁺ ≈ Fx·δx + Fu·δu` (tangent spaces) and the quadratic model of the cost in `l`
/// (see [`CostDerivatives`]).
#[derive(Debug)]
pub struct ActionData {
    /// `ℓ(x, u)`.
    pub cost: f64,
    /// `f(x, u)`, size `nx`.
    pub xnext: DVector<f64>,
    /// `∂f/∂x`, `ndx × ndx`.
    pub fx: DMatrix<f64>,
    /// `∂f/∂u`, `ndx × nu`.
    pub fu: DMatrix<f64>,
    /// The derivatives of `ℓ`: `Lx`, `Lu`, `Lxx`, `Lxu`, `Luu`.
    pub l: CostDerivatives,
    /// Model-specific workspace (sub-model datas, cached intermediate values); see
    /// [`workspace`].
    pub workspace: Option<Box<dyn Any + Send + Sync>>,
}

/// The sizes an [`ActionData`] is built for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DataShape {
    /// Size of a state point (`x`, `xnext`).
    pub nx: usize,
    /// Size of a state tangent vector (rows of `Fx`, `Fu`, `Lx`, `Lxx`, `Lxu`).
    pub ndx: usize,
    /// Number of controls (columns of `Fu`, `Lxu`; `Lu`, `Luu`).
    pub nu: usize,
}

impl DataShape {
    /// The sizes of `model`'s data.
    pub fn of(model: &dyn ActionModel) -> Self {
        let s = model.state();
        Self { nx: s.nx(), ndx: s.ndx(), nu: model.nu() }
    }
}

impl ActionData {
    /// Zeroed buffers for the sizes `shape`, named so they cannot be swapped (the usual call is
    /// [`Self::for_model`], which takes them from the model).
    pub fn with_shape(shape: DataShape) -> Self {
        let DataShape { nx, ndx, nu } = shape;
        Self {
            cost: 0.0,
            xnext: DVector::zeros(nx),
            fx: DMatrix::zeros(ndx, ndx),
            fu: DMatrix::zeros(ndx, nu),
            l: CostDerivatives::zeros(ndx, nu),
            workspace: None,
        }
    }
    /// Buffers sized for `model`.
    pub fn for_model(model: &dyn ActionModel) -> Self {
        Self::with_shape(DataShape::of(model))
    }
    /// Attaches a model-specific workspace.
    pub fn with_workspace<W: Any + Send + Sync>(mut self, w: W) -> Self {
        self.workspace = Some(Box::new(w));
        self
    }
    /// Number of controls these buffers were sized for.
    pub fn nu(&self) -> usize {
        self.l.nu()
    }
    /// The first block among `xnext`, `Fx` … `Luu` and the cost holding a NaN or an infinity.
    pub fn first_non_finite(&self) -> Option<DataBlock> {
        self.first_non_finite_among(&DataBlock::ALL)
    }
    /// The first of `blocks` holding a NaN or an infinity.
    pub fn first_non_finite_among(&self, blocks: &[DataBlock]) -> Option<DataBlock> {
        blocks.iter().copied().find(|&b| self.block(b).iter().any(|a| !a.is_finite()))
    }
    /// The entries of one block (column-major for the matrices).
    pub fn block(&self, block: DataBlock) -> &[f64] {
        match block {
            DataBlock::Cost => std::slice::from_ref(&self.cost),
            DataBlock::Xnext => self.xnext.as_slice(),
            DataBlock::Fx => self.fx.as_slice(),
            DataBlock::Fu => self.fu.as_slice(),
            DataBlock::Lx => self.l.lx.as_slice(),
            DataBlock::Lu => self.l.lu.as_slice(),
            DataBlock::Lxx => self.l.lxx.as_slice(),
            DataBlock::Lxu => self.l.lxu.as_slice(),
            DataBlock::Luu => self.l.luu.as_slice(),
        }
    }
    /// Checks that every buffer has the shape a model of sizes `shape` needs; the error names the
    /// block, the model and `location`.
    pub fn check_shape(&self, shape: DataShape, model: &str, location: Location) -> Result<()> {
        let DataShape { nx, ndx, nu } = shape;
        let shapes: [(DataBlock, Shape2, Shape2); 3] = [
            (DataBlock::Xnext, (nx, 1), self.xnext.shape()),
            (DataBlock::Fx, (ndx, ndx), self.fx.shape()),
            (DataBlock::Fu, (ndx, nu), self.fu.shape()),
        ];
        for (block, expected, found) in shapes.into_iter().chain(self.l.shapes(ndx, nu)) {
            if expected != found {
                return Err(OcpError::DataShape { model: model.to_string(), location, block, expected, found });
            }
        }
        Ok(())
    }
}

/// Rows × columns of a block.
pub(crate) type Shape2 = (usize, usize);

/// The blocks of an [`ActionData`] that a model writes, for error messages and statuses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DataBlock {
    /// `ℓ(x, u)`.
    Cost,
    /// `f(x, u)`.
    Xnext,
    /// `∂f/∂x`.
    Fx,
    /// `∂f/∂u`.
    Fu,
    /// `∂ℓ/∂x`.
    Lx,
    /// `∂ℓ/∂u`.
    Lu,
    /// `∂²ℓ/∂x²`.
    Lxx,
    /// `∂²ℓ/∂x∂u`.
    Lxu,
    /// `∂²ℓ/∂u²`.
    Luu,
}

impl DataBlock {
    /// Every block, values first.
    pub const ALL: [DataBlock; 9] = [
        DataBlock::Xnext,
        DataBlock::Cost,
        DataBlock::Fx,
        DataBlock::Fu,
        DataBlock::Lx,
        DataBlock::Lu,
        DataBlock::Lxx,
        DataBlock::Lxu,
        DataBlock::Luu,
    ];
    /// The values written by `calc` (the others are written by `calc_diff`).
    pub const VALUES: [DataBlock; 2] = [DataBlock::Xnext, DataBlock::Cost];
    /// The block's name as in the docs (`xnext`, `Fx`, …).
    pub fn name(self) -> &'static str {
        match self {
            DataBlock::Cost => "cost",
            DataBlock::Xnext => "xnext",
            DataBlock::Fx => "Fx",
            DataBlock::Fu => "Fu",
            DataBlock::Lx => "Lx",
            DataBlock::Lu => "Lu",
            DataBlock::Lxx => "Lxx",
            DataBlock::Lxu => "Lxu",
            DataBlock::Luu => "Luu",
        }
    }
}

impl std::fmt::Display for DataBlock {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The model-specific workspace of a data, downcast to its concrete type.
///
/// Takes the `workspace` field (not the whole data) so the other buffers stay borrowable:
/// `let ws = workspace::<MyWs>(&mut data.workspace); data.fx[(0, 0)] = ws.a;`.
///
/// # Panics
/// If the data was not created by the model using it (a programming error inside a model,
/// never reachable through [`crate::ShootingProblem`], which pairs every node with its own data).
pub fn workspace<W: Any>(w: &mut Option<Box<dyn Any + Send + Sync>>) -> &mut W {
    w.as_mut()
        .and_then(|b| b.downcast_mut::<W>())
        .expect("action data was not created by this model (workspace type mismatch)")
}

/// Box bounds `u_lb ≤ u ≤ u_ub` on the controls of a node (infinite entries mean unbounded).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlBounds {
    lb: DVector<f64>,
    ub: DVector<f64>,
}

impl ControlBounds {
    /// Validated bounds: same size, no NaN, `lb ≤ ub` componentwise.
    pub fn new(lb: DVector<f64>, ub: DVector<f64>) -> Result<Self> {
        let loc = Location::Item("the control bounds");
        check_len("u_ub", loc.clone(), ub.as_slice(), lb.len())?;
        for i in 0..lb.len() {
            if lb[i].is_nan() || ub[i].is_nan() {
                return Err(OcpError::NonFinite { what: "control bound", location: loc, index: i, value: f64::NAN });
            }
            if lb[i] > ub[i] {
                return Err(OcpError::InfeasibleBounds { location: loc, index: i, lb: lb[i], ub: ub[i] });
            }
        }
        Ok(Self { lb, ub })
    }
    /// `|u_i| ≤ limit` for all `nu` components (`limit ≥ 0`, `+∞` for unbounded).
    pub fn symmetric(nu: usize, limit: f64) -> Result<Self> {
        if limit.is_nan() || limit < 0.0 {
            return Err(OcpError::InvalidArgument(format!(
                "ControlBounds::symmetric needs a limit ≥ 0 (|u_i| ≤ limit), got {limit}"
            )));
        }
        Self::new(DVector::from_element(nu, -limit), DVector::from_element(nu, limit))
    }
    /// Lower bounds.
    pub fn lb(&self) -> &DVector<f64> {
        &self.lb
    }
    /// Upper bounds.
    pub fn ub(&self) -> &DVector<f64> {
        &self.ub
    }
    /// Number of bounded controls.
    pub fn len(&self) -> usize {
        self.lb.len()
    }
    /// True for bounds on zero controls.
    pub fn is_empty(&self) -> bool {
        self.lb.is_empty()
    }
    /// True if any bound is finite.
    pub fn is_active(&self) -> bool {
        self.lb.iter().chain(self.ub.iter()).any(|b| b.is_finite())
    }
    /// `u ← clamp(u, lb, ub)`.
    pub fn clamp(&self, u: &mut [f64]) {
        for (i, ui) in u.iter_mut().enumerate() {
            *ui = ui.clamp(self.lb[i], self.ub[i]);
        }
    }
}

const ZERO_CONTROLS: [f64; 64] = [0.0; 64];

/// A discrete node of an optimal control problem: dynamics `x⁺ = f(x, u)` on a state manifold and
/// a stage cost `ℓ(x, u)`. The model only describes (dimensions, weights, references, bounds);
/// all buffers live in the [`ActionData`] it creates. Object-safe: problems hold
/// `Arc<dyn ActionModel>` and mix model types and control sizes along one horizon.
///
/// Contract: `calc_diff` is called right after `calc` at the same `(x, u)` and may reuse what
/// `calc` cached in the data. Sizes are validated by the caller ([`crate::ShootingProblem`],
/// the derivative checker); models may assume `x.len() == nx` and `u.len() == nu`.
///
/// The supertrait [`AsAnyMut`] holds for every `'static` type, so no model implements it: it
/// lets a problem update a model in place between solves ([`crate::ShootingProblem::update_model`]).
pub trait ActionModel: AsAnyMut + Send + Sync {
    /// The state manifold of `x` (and of `x⁺`).
    fn state(&self) -> &Arc<dyn StateManifold>;
    /// Number of controls.
    fn nu(&self) -> usize;
    /// Control bounds, used by the box solvers; `None` when unbounded.
    fn control_bounds(&self) -> Option<&ControlBounds> {
        None
    }
    /// Short name for reports and error messages.
    fn name(&self) -> &str {
        "action model"
    }
    /// How many trailing tangent coordinates of the state are static parameters `p` (the
    /// augmented state `y = (x, p)` of [`crate::HoldNode`] and [`crate::ParameterUpdateNode`]);
    /// 0 for plain models. The derivative checker reports the parameter blocks (`Fp`, `Lp`,
    /// `Lxp`, `Lpp`, `Lpu`) under their own names.
    fn parameter_count(&self) -> usize {
        0
    }
    /// Allocates every buffer this model needs.
    fn create_data(&self) -> ActionData;
    /// Checks that `data` fits this model: every block sized for `nx`, `ndx`, `nu` (models with
    /// inner datas also check those). Called by [`crate::ShootingProblem`] on every node it
    /// accepts and by the derivative checker, so a wrong `create_data` is an error, not a panic.
    fn validate_data(&self, data: &ActionData, location: Location) -> Result<()> {
        let s = self.state();
        let shape = DataShape { nx: s.nx(), ndx: s.ndx(), nu: self.nu() };
        data.check_shape(shape, self.name(), location)
    }
    /// Evaluates `cost = ℓ(x, u)` and `xnext = f(x, u)`.
    fn calc(&self, data: &mut ActionData, x: &[f64], u: &[f64]);
    /// Evaluates `Fx, Fu, Lx, Lu, Lxx, Lxu, Luu` at `(x, u)`.
    fn calc_diff(&self, data: &mut ActionData, x: &[f64], u: &[f64]);
    /// [`Self::calc`] then [`Self::calc_diff`] at the same `(x, u)`, in one call; models that
    /// share work between the two (one evaluation of the costs, one lock) override it.
    fn calc_and_diff(&self, data: &mut ActionData, x: &[f64], u: &[f64]) {
        self.calc(data, x, u);
        self.calc_diff(data, x, u);
    }
    /// Terminal evaluation `cost = ℓ_T(x)`; the default is the running cost at `u = 0` and
    /// `xnext = x` (a terminal node has no dynamics).
    fn calc_terminal(&self, data: &mut ActionData, x: &[f64]) {
        with_zero_controls(self.nu(), |u| self.calc(data, x, u));
        data.xnext.as_mut_slice().copy_from_slice(x);
    }
    /// Terminal derivatives `Lx, Lxx` (the default: the running ones at `u = 0`).
    fn calc_diff_terminal(&self, data: &mut ActionData, x: &[f64]) {
        with_zero_controls(self.nu(), |u| self.calc_diff(data, x, u));
    }
}

pub(crate) fn with_zero_controls(nu: usize, f: impl FnOnce(&[f64])) {
    if nu <= ZERO_CONTROLS.len() {
        f(&ZERO_CONTROLS[..nu]);
    } else {
        f(&vec![0.0; nu]);
    }
}

/// Validates `(x, u)` against a model: sizes and finiteness, with `location` in the message.
pub fn check_point(model: &dyn ActionModel, location: Location, x: &[f64], u: Option<&[f64]>) -> Result<()> {
    check_len("x", location.clone(), x, model.state().nx())?;
    check_finite("x", location.clone(), x)?;
    if let Some(u) = u {
        check_len("u", location.clone(), u, model.nu())?;
        check_finite("u", location, u)?;
    }
    Ok(())
}
