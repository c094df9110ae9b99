"""Benchmark (not a test) of the locomotion stage, side by side in one run:

  1. environment control steps/s (HumanoidEnv.step: 8 substeps of stable PD + observation +
     reward + fall check) vs raw PyBullet stepping with the same substeps and PD re-issue;
  2. PPO samples/s of train_locomotion.py with 1 and with 2 workers.

    python benchmarks/bench_locomotion.py [--steps 3000] [--iterations 3]

Prints a markdown table. Run it on an idle machine: timings of a busy one mean little.
"""
import argparse
import csv
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from common.humanoid import (JOINT_IDS, KD, KP, SUBSTEPS, HumanoidEnv, MotionLibrary,  # noqa: E402
                             pd_targets, place)
from common.policy import LocomotionPolicy  # noqa: E402
import train_locomotion  # noqa: E402


def env_rates(steps, rounds=10):
    lib = MotionLibrary()
    env = HumanoidEnv(library=lib)
    action = np.asarray(LocomotionPolicy().a_mean, float)
    state = place(lib.state("humanoid3d_walk.txt", 0.3), [0, 0], 0.0)
    pb, kw = env.pb, {"physicsClientId": env.cid}
    targets = pd_targets(action)[0]

    def raw(steps):
        env.reset(state, np.zeros((13, 2)))
        t0 = time.perf_counter()
        for _ in range(steps):
            for _ in range(SUBSTEPS):
                pb.setJointMotorControlMultiDofArray(env.body, JOINT_IDS, pb.STABLE_PD_CONTROL,
                                                     targetPositions=targets, targetVelocities=env.zero_vel,
                                                     forces=env.forces, positionGains=KP, velocityGains=KD, **kw)
                pb.stepSimulation(**kw)
        return steps / (time.perf_counter() - t0)

    def full(steps):
        env.reset(state, np.zeros((13, 2)))
        t0 = time.perf_counter()
        for _ in range(steps):
            env.step(action)
        return steps / (time.perf_counter() - t0)

    # interleaved in short blocks, the best block of each: robust to other load on the machine
    r = [(raw(steps // rounds), full(steps // rounds)) for _ in range(rounds)]
    env.close()
    return max(a for a, _ in r), max(b for _, b in r)


def ppo_rate(workers, iterations):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "p.pt")
        train_locomotion.main(["--out", out, "--workers", str(workers), "--iterations", str(iterations),
                               "--steps-per-worker", "512"])
        rows = list(csv.DictReader(open(out + ".csv")))[1:]       # first iteration warms up
        return float(np.mean([float(r["samples_per_s"]) for r in rows]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--iterations", type=int, default=3)
    a = ap.parse_args()
    raw, full = env_rates(a.steps)
    p1, p2 = ppo_rate(1, a.iterations), ppo_rate(2, a.iterations)
    print("| measure | value | ratio |\n| --- | --- | --- |")
    print(f"| raw stepSimulation + PD re-issue, control steps/s | {raw:.0f} | 1.00 |")
    print(f"| HumanoidEnv.step, control steps/s | {full:.0f} | {full / raw:.2f} |")
    print(f"| PPO samples/s, 1 worker | {p1:.0f} | 1.00 |")
    print(f"| PPO samples/s, 2 workers | {p2:.0f} | {p2 / p1:.2f} |")


if __name__ == "__main__":
    main()
