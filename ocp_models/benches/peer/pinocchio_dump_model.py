"""Writes a Pinocchio model built from a URDF as plain text for pinocchio_dynamics.cpp (the pip
wheel ships no urdfdom headers, so the C++ side cannot parse URDF itself). One line per joint:
`parent kind  R(9, row-major) t(3)  mass com(3) Ixx Ixy Ixz Iyy Iyz Izz` (inertia about the CoM),
kind one of FF, RX, RY, RZ. Usage: python pinocchio_dump_model.py solo12.urdf > solo12.txt
"""

import sys

import pinocchio as pin

model = pin.buildModelFromUrdf(sys.argv[1], pin.JointModelFreeFlyer())
for j in range(1, model.njoints):
    kind = {"JointModelFreeFlyer": "FF", "JointModelRX": "RX", "JointModelRY": "RY", "JointModelRZ": "RZ"}[
        model.joints[j].shortname()
    ]
    m, y = model.jointPlacements[j], model.inertias[j]
    i = y.inertia
    fields = [model.parents[j], kind, *m.rotation.flatten(), *m.translation, y.mass, *y.lever,
              i[0, 0], i[0, 1], i[0, 2], i[1, 1], i[1, 2], i[2, 2]]
    print(" ".join(repr(float(f)) if not isinstance(f, str) else f for f in fields))
