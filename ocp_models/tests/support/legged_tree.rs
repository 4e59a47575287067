//! A floating base with four three-joint legs and a foot frame each, shared by the multibody
//! tests.

use nalgebra::{Matrix3, Vector3};
use ocp_models::multibody::{JointLimits, JointSpec, JointType, Model, ModelBuilder, Se3, SpatialInertia};

pub fn inertia(m: f64, com: [f64; 3]) -> SpatialInertia {
    SpatialInertia::new(m, Vector3::from(com), Matrix3::new(3.0, 0.1, 0.0, 0.1, 2.0, 0.05, 0.0, 0.05, 2.5) * (m * 1e-3))
        .unwrap()
}

/// A base and four three-joint legs (x, y, y axes) with a foot frame each.
pub fn quadruped_tree() -> Model {
    let mut b = ModelBuilder::new("q", "base", inertia(2.0, [0.0, 0.0, 0.0]));
    for (i, (sx, sy)) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)].into_iter().enumerate() {
        let names = [format!("hip{i}"), format!("thigh{i}"), format!("shank{i}")];
        let parents = ["base".to_string(), names[0].clone(), names[1].clone()];
        let places =
            [Vector3::new(0.2 * sx, 0.1 * sy, 0.0), Vector3::new(0.0, 0.02 * sy, 0.0), Vector3::new(0.0, 0.0, -0.16)];
        let axes = [Vector3::x(), Vector3::y(), Vector3::y()];
        for k in 0..3 {
            b.add_joint(JointSpec {
                joint_name: &format!("{}_joint", names[k]),
                body_name: &names[k],
                parent: &parents[k],
                placement: Se3::from_translation(places[k]),
                joint: JointType::Revolute { axis: axes[k] },
                inertia: inertia(0.2, [0.0, 0.01, -0.05]),
                limits: JointLimits::UNBOUNDED,
            })
            .unwrap();
        }
        b.add_frame(&format!("foot{i}"), &names[2], Se3::from_translation(Vector3::new(0.0, 0.0, -0.16))).unwrap();
    }
    b.build()
}
