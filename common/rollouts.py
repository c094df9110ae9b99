"""Locomotion rollouts: the frozen humanoid policy on every case of a case file (common/cases.py).

Rollout of a case: the initial state h0 is a mocap frame of the shipped clips, matched
to `pose` when given (nearest clip pose after heading alignment) and otherwise a walk-clip frame,
placed at trajectory[0], facing along `velocity` (or along the path), with its root velocity set
to `velocity` (or to the path's first step). The policy acts deterministically for 4.8 s; a body
part other than the feet touching the ground is a fall and ends the rollout. A checkpoint with a
stand skill (`stand_radius` > 0 in its config, common/humanoid.py) hands a path that stays within
that mean distance of its start to it instead: the humanoid starts standing at h0's place,
heading and root velocity, and holds still. Per case:
    fell, time_to_fall (4.8 when it did not fall), mean_error, final_error  (root-to-target, m;
    over the steps before a fall), success = not fell and mean_error <= SUCCESS_RADIUS, and
    plausibility = (1 / S) sum_{s=1..S} exp(-2 d_s^2), with d_s := inf after a fall,
the bounded measured score in [0, 1] the LocoVal learns (S = 144 control steps), and ours,
    velocity_plausibility = plausibility * (1 / J) sum_{j=1..J} exp(-e_j^2 / (2 sigma_v^2)),
    e_j = |(r_j - r_{j-1}) - (tau_j - tau_{j-1})| * 2.5 Hz  [m/s], sigma_v = VELOCITY_SIGMA,
the mean velocity match over the path's J = 12 steps of 0.4 s (r_j: the root at t_j; a step not
finished before a fall adds 0). The seed's score cannot see jitter: on a path that zig-zags
sideways every 0.4 s the humanoid walks through the middle, close to every point; its velocity
then misses the path's by metres per second.
"""
import multiprocessing as mp
import os

import numpy as np
import torch
from tqdm import tqdm

from common.humanoid import CONTROL_HZ, START_PHASE, HumanoidEnv, InitialStates
from common.policy import frozen_policy, load_policy
from common.trajectories import FPS, HORIZON, mean_speed

SUCCESS_RADIUS = 0.3      # m: a rollout succeeds when it does not fall and its mean error is at most this
CHUNK = 8                 # cases per worker task
VELOCITY_SIGMA = 0.5      # m/s: the velocity error at which a step's velocity match is exp(-1/2)


def rollout(env, policy, state, traj, record=None):
    """One deterministic 4.8 s rollout -> metrics dict; record(env, k), when given, is called after
    each control step k (evaluate.py's film)."""
    steps = int(round(HORIZON * CONTROL_HZ))
    per_point = int(round(CONTROL_HZ / FPS))                      # 12 control steps per 0.4 s
    obs = env.reset(state, traj, FPS)
    dists, fell, roots = [], False, [env.root_xy()]
    for k in range(steps):
        with torch.no_grad():
            a, _, _ = policy.act(torch.from_numpy(obs)[None], deterministic=True)
        obs, _, _, info = env.step(a[0].numpy().astype(np.float64), training=False)
        dists.append(info["dist"])
        if record is not None:
            record(env, k)
        if info["fell"]:
            fell = True
            break
        if (k + 1) % per_point == 0:
            roots.append(env.root_xy())                           # the root at t_j = 0.4 j s
    d = np.array(dists)                 # (steps until the fall or S,) root-to-target distance [m]
    # plausibility p = (1/S) sum_{s=1..S} exp(-2 d_s^2): the steps after a fall (d_s = inf) add 0
    p = float(np.exp(-2 * d ** 2).sum() / steps)
    r = np.array(roots)                 # (j + 1, 2): the steps finished before a fall
    e = np.linalg.norm(np.diff(r, axis=0) - np.diff(traj[:len(r)], axis=0), axis=1) * FPS   # (j,) m/s
    match = float(np.exp(-e ** 2 / (2 * VELOCITY_SIGMA ** 2)).sum() / (len(traj) - 1))
    return {"fell": fell, "time_to_fall": len(d) / CONTROL_HZ if fell else HORIZON,
            "mean_error": float(d.mean()), "final_error": float(d[-1]),
            "plausibility": p, "velocity_plausibility": p * match}


_worker = {}


def policy_env(ck, states):
    """The environment a locomotion checkpoint `ck` is rolled out in (its outer-loop leads, its stand
    skill's radius, its phase clock and the clip it runs on)."""
    cfg = ck.get("config", {})
    return HumanoidEnv(style_clip=cfg.get("style_clip", "humanoid3d_walk.txt"), library=states.lib,
                       lead=cfg.get("lead", 0.0), lead_cross=cfg.get("lead_cross", 0.0),
                       stand_radius=cfg.get("stand_radius", 0.0), phase_speed=cfg.get("phase_speed", 0.0))


def skills(policy, ck, states):
    """[(slowest mean path speed it takes, policy, env)] of a checkpoint: the slow skill when the
    checkpoint has one (train_locomotion.py `slow_from`), the walk (with its stand skill), then the
    fast skill when it has one (`fast_from`)."""
    out = []
    if ck.get("slow") is not None:
        out.append((0.0, frozen_policy(ck["slow"], "slow skill"), policy_env(ck["slow"], states)))
    out.append((ck["config"]["slow_below"] if out else 0.0, policy, policy_env(ck, states)))
    if ck.get("fast") is not None:
        out.append((ck["config"]["fast_speed"], frozen_policy(ck["fast"], "fast skill"), policy_env(ck["fast"], states)))
    return out


def skill_for(skill_list, traj):
    """(env, policy) of the skill that takes path traj (13, 2): the fastest whose speed it reaches."""
    v = mean_speed(traj)
    _, policy, env = [s for s in skill_list if v >= s[0]][-1]
    return env, policy


def _init_worker(checkpoint):
    torch.set_num_threads(1)
    policy, ck = load_policy(checkpoint)
    _worker["states"] = InitialStates()
    _worker["skills"] = skills(policy, ck, _worker["states"])


def case_state(states, traj, vel, pose, i, seed, start_phase):
    """h0 of case i (without a pose and with start_phase None: a random walk-clip phase drawn from
    (seed, i))."""
    return states.for_case(traj[i], None if vel is None else vel[i], None if pose is None else pose[i],
                           np.random.default_rng([seed, int(i)]), phase=start_phase)


def _run_chunk(args):
    idx, traj, vel, pose, seed, start_phase = args
    return [(int(i), rollout(*skill_for(_worker["skills"], traj[i]),
                             case_state(_worker["states"], traj, vel, pose, i, seed, start_phase), traj[i]))
            for i in idx]


def rollout_cases(checkpoint, traj, vel=None, pose=None, workers=0, seed=0, start_phase=START_PHASE):
    """Roll the frozen policy out on every case (arrays of a case file) in worker processes."""
    load_policy(checkpoint)                           # fail early, with a clear message
    n = len(traj)
    chunks = [np.arange(a, min(a + CHUNK, n)) for a in range(0, n, CHUNK)]
    results = [None] * n
    with mp.get_context("fork").Pool(min(workers or os.cpu_count(), len(chunks)), _init_worker,
                                     (checkpoint,)) as pool:
        jobs = [(c, traj, vel, pose, seed, start_phase) for c in chunks]
        for chunk in tqdm(pool.imap_unordered(_run_chunk, jobs), total=len(jobs), desc="rollouts"):
            for i, r in chunk:
                results[i] = r
    out = {k: np.array([r[k] for r in results]) for k in results[0]}
    out["success"] = ~out["fell"] & (out["mean_error"] <= SUCCESS_RADIUS)
    return out


def summary(out):
    """Rates and means of a rollout_cases output."""
    return {"cases": int(len(out["fell"])), "success_rate": float(out["success"].mean()),
            "no_fall_rate": float(1 - out["fell"].mean()), "mean_error_m": float(out["mean_error"].mean()),
            "mean_plausibility": float(out["plausibility"].mean()),
            "mean_velocity_plausibility": float(out["velocity_plausibility"].mean())}
