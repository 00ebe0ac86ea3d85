#!/usr/bin/env python3
"""Writes tests/fixtures/panda_fk.json: the Panda's forward kinematics by pinocchio, an
implementation independent of the crate's, for tests/spatial.rs to compare against to 1e-9 m.

A dev-time tool, never a runtime or test dependency: the fixture is committed. To regenerate:

    python3 -m venv /tmp/pinvenv && /tmp/pinvenv/bin/pip install pin numpy
    /tmp/pinvenv/bin/python scripts/dev/panda_fk_check.py

It reads the vendored robots/panda/panda_collision.urdf, draws joint vectors uniformly within
the URDF's limits (fingers closed, at 0), and records, for each, the pose of every link frame
from panda_link1 to panda_hand_tcp (position in metres; rotation matrix row-major) and the
tcp's position Jacobian (3 x 7, m/rad, in the base frame).
"""
import json
import os
import sys

import numpy as np
import pinocchio as pin

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
URDF = os.path.join(ROOT, "robots", "panda", "panda_collision.urdf")
OUT = os.path.join(ROOT, "tests", "fixtures", "panda_fk.json")
ARM = [f"panda_joint{i}" for i in range(1, 8)]
FRAMES = [f"panda_link{i}" for i in range(1, 9)] + ["panda_hand", "panda_hand_tcp"]
CASES = 32
SEED = 38


def main():
    with open(URDF, encoding="utf-8") as f:
        model = pin.buildModelFromXML(f.read())
    data = model.createData()
    rng = np.random.default_rng(SEED)
    # Each arm joint's index into q (the fingers' prismatic joints stay at 0).
    idx = [model.joints[model.getJointId(name)].idx_q for name in ARM]
    lower = model.lowerPositionLimit[idx]
    upper = model.upperPositionLimit[idx]
    tcp = model.getFrameId("panda_hand_tcp")
    cases = []
    for case in range(CASES):
        # The first case is the zero pose clamped into the limits (joints 4 and 6 exclude 0).
        theta = np.clip(np.zeros(7), lower, upper) if case == 0 else rng.uniform(lower, upper)
        q = pin.neutral(model)
        q[idx] = theta
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        frames = {}
        for name in FRAMES:
            placement = data.oMf[model.getFrameId(name)]
            frames[name] = {
                "position": placement.translation.tolist(),
                "rotation": placement.rotation.reshape(-1).tolist(),
            }
        jacobian = pin.computeFrameJacobian(model, data, q, tcp, pin.LOCAL_WORLD_ALIGNED)
        cases.append(
            {
                "theta": theta.tolist(),
                "frames": frames,
                "tcp_jacobian": jacobian[:3, idx].tolist(),
            }
        )
    fixture = {
        "about": "Panda FK by pinocchio from robots/panda/panda_collision.urdf "
        "(scripts/dev/panda_fk_check.py); rotations row-major, metres and radians",
        "pinocchio": pin.__version__,
        "seed": SEED,
        "lower": lower.tolist(),
        "upper": upper.tolist(),
        "cases": cases,
    }
    # One case a line: small diffs when regenerated, and short enough to read.
    head = json.dumps({k: v for k, v in fixture.items() if k != "cases"}, indent=1)[:-2]
    rows = ",\n".join("  " + json.dumps(c, separators=(",", ":")) for c in cases)
    with open(OUT, "w", encoding="utf-8") as f:
        f.write(f'{head},\n "cases": [\n{rows}\n ]\n}}\n')
    print(f"wrote {len(cases)} cases to {os.path.relpath(OUT, ROOT)} (pinocchio {pin.__version__})")


if __name__ == "__main__":
    sys.exit(main())
