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
import torch

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from common.humanoid import (JOINT_IDS, KD, KP, SUBSTEPS, HumanoidEnv, MotionLibrary,  # noqa: E402
                             pd_targets, place)
from common.policy import LocomotionPolicy  # noqa: E402
import train_locomotion  # noqa: E402


def env_rates(steps, rounds=10):
    """Control steps/s of raw stepping and of HumanoidEnv.step, replaying the same actions from the
    same state: those of the shipped walk (warm-start policy, deterministic) for steps // rounds
    control steps, so both simulate the same walking humanoid with the same contacts."""
    lib = MotionLibrary()
    env = HumanoidEnv(library=lib)
    policy = LocomotionPolicy()
    train_locomotion.warm_start(policy, train_locomotion.pretrained_prefix(train_locomotion.Config()))
    state = place(lib.state("humanoid3d_walk.txt", 0.3), [0, 0], 0.0)
    path = np.outer(np.arange(13) / 2.5, [1.0, 0.0])          # straight ahead at 1 m/s
    block = steps // rounds
    obs, actions = env.reset(state, path), []
    for _ in range(block):
        with torch.no_grad():
            a = policy.act(torch.from_numpy(obs)[None], deterministic=True)[0][0].numpy().astype(np.float64)
        actions.append(a)
        obs = env.step(a)[0]
    targets = [pd_targets(a) for a in actions]
    pb, kw = env.pb, {"physicsClientId": env.cid}

    def raw():
        env.reset(state, path)
        t0 = time.perf_counter()
        for target in targets:
            for _ in range(SUBSTEPS):
                pb.setJointMotorControlMultiDofArray(env.body, JOINT_IDS, pb.STABLE_PD_CONTROL,
                                                     targetPositions=target, targetVelocities=env.zero_vel,
                                                     forces=env.forces, positionGains=KP, velocityGains=KD, **kw)
                pb.stepSimulation(**kw)
        return block / (time.perf_counter() - t0)

    def full(training):
        env.reset(state, path)
        t0 = time.perf_counter()
        for a in actions:
            env.step(a, training)
        return block / (time.perf_counter() - t0)

    # interleaved in short blocks, the best block of each: robust to other load on the machine
    r = np.array([(raw(), full(True), full(False)) for _ in range(rounds)])
    env.close()
    return r.max(0)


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
    raw, full, evaluation = env_rates(a.steps)
    p1, p2 = ppo_rate(1, a.iterations), ppo_rate(2, a.iterations)
    print("| measure | value | ratio |\n| --- | --- | --- |")
    print(f"| raw stepSimulation + PD re-issue, control steps/s | {raw:.0f} | 1.00 |")
    for name, rate in (("HumanoidEnv.step (training: + reward), control steps/s", full),
                       ("HumanoidEnv.step(training=False) (evaluation rollouts), control steps/s", evaluation)):
        print(f"| {name} | {rate:.0f} | {rate / raw:.3f} |")
    print(f"| PPO samples/s, 1 worker | {p1:.0f} | 1.00 |")
    print(f"| PPO samples/s, 2 workers | {p2:.0f} | {p2 / p1:.3f} |")


if __name__ == "__main__":
    main()
