"""Measurement (not a test): how stiff the humanoid's ankle is under stable PD against a load the PD
does not model, vs the prediction k_eff = kp M / (M + kd dt) (checkpoints/README.md, "Holding
still"). The root is fixed in the air, every joint is held at its rest angle by the environment's
stable PD, and a constant external torque pitches the right foot; the steady bend gives k_eff.

    python benchmarks/ankle_stiffness.py [--torque 5] [--seconds 3]
"""
import argparse
import dataclasses
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from common.humanoid import JOINT_IDS, JOINTS, KD, KP, REST_TARGETS, SIM_HZ, HumanoidEnv  # noqa: E402

ANKLE = JOINTS.index("right_ankle")


def bend(env, state, torque, seconds, kp_scale=1.0, kd_scale=1.0):
    """Ankle angle [rad] after `seconds` under `torque` N m about the foot's pitch axis."""
    pb, kw = env.pb, {"physicsClientId": env.cid}
    env.reset(state, np.zeros((13, 2)))
    kp = [p * (kp_scale if k == ANKLE else 1) for k, p in enumerate(KP)]
    kd = [d * (kd_scale if k == ANKLE else 1) for k, d in enumerate(KD)]
    targets = REST_TARGETS                                        # every joint at its rest angle
    foot = JOINT_IDS[ANKLE]
    for _ in range(int(seconds * SIM_HZ)):
        pb.setJointMotorControlMultiDofArray(env.body, JOINT_IDS, pb.STABLE_PD_CONTROL, targetPositions=targets,
                                             targetVelocities=env.zero_vel, forces=env.forces,
                                             positionGains=kp, velocityGains=kd, **kw)
        pb.applyExternalTorque(env.body, foot, [0, 0, torque], pb.WORLD_FRAME, **kw)
        pb.stepSimulation(**kw)
    q = pb.getJointStateMultiDof(env.body, foot, **kw)[0]
    return 2 * math.acos(min(1.0, abs(q[3])))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--torque", type=float, default=5.0)
    ap.add_argument("--seconds", type=float, default=3.0)
    args = ap.parse_args()
    env = HumanoidEnv()
    pb, kw = env.pb, {"physicsClientId": env.cid}
    state = dataclasses.replace(env.stand_state, base_pos=np.array([0.0, 2.0, 0.0]))   # rest pose, in the air
    env.reset(state, np.zeros((13, 2)))
    pb.createConstraint(env.body, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], list(state.base_pos), **kw)
    mass, _, inertia, com = pb.getDynamicsInfo(env.body, JOINT_IDS[ANKLE], **kw)[:4]
    m_pitch = inertia[2] + mass * (com[0] ** 2 + com[1] ** 2)     # foot inertia about the ankle's pitch axis
    own = bend(env, state, 0.0, args.seconds)
    print(f"foot: {mass:.2f} kg, inertia about the ankle M = {m_pitch:.5f} kg m^2; own weight bends it {own:.4f} rad")
    print("| ankle gains | bend at %.0f N m [rad] | k_eff measured [N m/rad] | kp M / (M + kd dt) |" % args.torque)
    print("| --- | --- | --- | --- |")
    for kp_s, kd_s in [(1, 1), (1, 0.5), (1, 0.25), (1, 0.1), (10, 1)]:
        a = bend(env, state, args.torque, args.seconds, kp_s, kd_s)
        kp, kd = KP[ANKLE] * kp_s, KD[ANKLE] * kd_s
        print(f"| kp {kp:g}, kd {kd:g} | {a:.4f} | {args.torque / a:.1f} | {kp * m_pitch / (m_pitch + kd / SIM_HZ):.1f} |")
    env.close()


if __name__ == "__main__":
    main()
