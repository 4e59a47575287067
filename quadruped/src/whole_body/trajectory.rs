//! A solved gait as time series: base pose, feet positions and joint torques per node.

use super::gaits::{GaitBuilder, GaitNode, LEGS};
use nalgebra::{DVector, UnitQuaternion, Vector3};
use ocp_core::Result;
use std::fmt::Write as _;

/// The series of a solution `(xs, us)`, one entry per state `x_0 … x_T` (an impulse node takes
/// no time: the state after it shares its time).
#[derive(Clone, Debug, Default)]
pub struct Trajectory {
    /// Time of each state (s).
    pub t: Vec<f64>,
    /// The node each state starts (`T` for the last).
    pub node: Vec<usize>,
    /// `"contact"`, `"impulse"` or `"terminal"`.
    pub kind: Vec<&'static str>,
    /// Legs on the ground (`"FL+HR"`, `"-"` in flight; the landing legs of an impulse).
    pub stance: Vec<String>,
    /// Base position (world, m).
    pub base: Vec<Vector3<f64>>,
    /// Base roll, pitch, yaw (rad).
    pub rpy: Vec<Vector3<f64>>,
    /// Feet positions (world, m), in [`LEGS`] order.
    pub feet: Vec<[Vector3<f64>; 4]>,
    /// Joint torques of the node (N·m; empty for impulse and terminal nodes).
    pub torques: Vec<DVector<f64>>,
    /// The states.
    pub xs: Vec<DVector<f64>>,
}

fn legs(list: &[usize]) -> String {
    if list.is_empty() {
        return "-".into();
    }
    list.iter().map(|&l| LEGS[l]).collect::<Vec<_>>().join("+")
}

impl Trajectory {
    /// The series of `(xs, us)` on the nodes `nodes` of a problem built by `builder`.
    pub fn new(builder: &GaitBuilder, nodes: &[GaitNode], xs: &[DVector<f64>], us: &[DVector<f64>]) -> Result<Self> {
        let mut tr = Self::default();
        let mut t = 0.0;
        for (k, x) in xs.iter().enumerate() {
            let (feet, _) = builder.feet_and_com(x)?;
            let q = x.as_slice();
            let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
            let (r, p, y) = rot.euler_angles();
            let last = k + 1 == xs.len();
            let (kind, stance) = match (&nodes[k], last) {
                (GaitNode::Contact { stance, .. }, true) => ("terminal", legs(stance)),
                (GaitNode::Contact { stance, .. }, false) => ("contact", legs(stance)),
                (GaitNode::Impulse { legs: l }, _) => ("impulse", legs(l)),
            };
            tr.t.push(t);
            tr.node.push(k);
            tr.kind.push(kind);
            tr.stance.push(stance);
            tr.base.push(Vector3::new(q[0], q[1], q[2]));
            tr.rpy.push(Vector3::new(r, p, y));
            tr.feet.push(feet);
            tr.torques.push(us.get(k).cloned().unwrap_or_else(|| DVector::zeros(0)));
            tr.xs.push(x.clone());
            if let GaitNode::Contact { dt, .. } = nodes[k] {
                t += dt;
            }
        }
        Ok(tr)
    }

    /// The CSV text: `t, node, kind, stance`, the state `x` (`q`: base position, quaternion
    /// `(x, y, z, w)`, joints; `v`), then the node's torques (empty fields where it has none).
    pub fn to_csv(&self) -> String {
        let nx = self.xs.first().map_or(0, |x| x.len());
        let nu = self.torques.iter().map(|u| u.len()).max().unwrap_or(0);
        let mut s = String::from("t,node,kind,stance");
        for i in 0..nx {
            let _ = write!(s, ",x{i}");
        }
        for i in 0..nu {
            let _ = write!(s, ",u{i}");
        }
        s.push('\n');
        for k in 0..self.t.len() {
            let _ = write!(s, "{:.4},{},{},{}", self.t[k], self.node[k], self.kind[k], self.stance[k]);
            for v in self.xs[k].iter() {
                let _ = write!(s, ",{v:e}");
            }
            for i in 0..nu {
                match self.torques[k].get(i) {
                    Some(v) => {
                        let _ = write!(s, ",{v:e}");
                    }
                    None => s.push(','),
                }
            }
            s.push('\n');
        }
        s
    }
}
