"""Stage 1a (seed A.2, after PACER): train the humanoid to follow root trajectories with PPO.

Reads   the DeepMimic walk policy shipped in pybullet_data (TensorFlow bundle, read in pure
        Python) for the warm start; the shipped mocap clips for initial states and style.
Writes  <out> (out/locomotion.pt)           the policy + config (what common/rollouts.py loads), atomically,
                                            each iteration (with `ema`: the weights' moving average)
        <out>.resume.pt                     the trained policy + optimiser states, for --resume
        <out>.csv                           one row per iteration: samples/s, episode length,
                                            returns, tracking error, falls
        <out>.config.yaml
        with --recipe R --out-dir D: each phase of R in order as D/<phase>.pt (+ the files above),
        D/recipe.csv (iterations, samples, wall time per phase), D/recipe.yaml (R)

Environment (common/humanoid.py): the PyBullet DeepMimic humanoid, 240 Hz simulation, 30 Hz
control, stable PD; an episode starts from a mocap state h0 (any phase of walk, run, turns) placed
at the origin with a random heading, and follows a generated trajectory tau_f (common/
trajectories.py) whose start direction is the humanoid's heading +- `heading_noise_deg`, for
`horizon` seconds. Reward (PACER's; `reward` in common/humanoid.py, beside its equation)
    r = w_traj exp(-2 d^2) + w_style r_style - w_power power   (0.6, 0.4, 2e-4)
[+ w_vel exp(-2 |v_root - v_path|^2), off by default]; `lead` > 0 shows the policy the path moved
by lead (target now - root) along the path, `lead_cross` the same across it (off by default);
`stand_radius` > 0 hands the paths that stay that close to their start to the stand skill in the
rollouts of common/rollouts.py (training always runs the walk: the stand skill is a fixed controller);
`phase_speed` > 0 runs the phase clock (observation and style reference) faster on paths faster
than the walk clip (off by default: DeepMimic's fixed clock); `fast_from` saves another
checkpoint's policy in the output as its fast skill, which takes the paths of mean speed >=
`fast_speed` in the rollouts (common/rollouts.py) (a walk fine-tuned on fast paths only; it no longer walks at
1 m/s), and `slow_from` one as its slow skill, which takes those of mean speed < `slow_below` (a
walk fine-tuned on slow paths only).

PPO: clipped objective (eps = clip) with early stopping at approx KL > target_kl, GAE(gamma,
lambda), advantages normalised, observations normalised (DeepMimic's fixed state normaliser +
running task/critic normalisers), Gaussian exploration of fixed std `noise` in DeepMimic's
normalised action units, annealed from noise_start to noise_end (with `exp_rate` < 1 only that
share of the control steps explores, the others take the mean action, and the actor learns from
the exploring ones: DeepMimic's exploration rate, which lets a larger noise in without the walk
falling as often); Adam; one environment worker process per core. The critic trains alone for
`critic_warmup` iterations so that the warm-started actor is not pushed by a random critic.
Resume with --resume true: rollouts are seeded by (seed, iteration, worker), so a resumed run
repeats the run it continues.
"""
import csv
import dataclasses
import io
import json
import multiprocessing as mp
import os
import shutil
import time

import numpy as np
import torch
from tqdm import tqdm

from common.cases import role_futures
from common.config import load_config, make_config, read_yaml, save_config
from common.humanoid import (CLIPS, START_PHASE, STATE_SIZE, HumanoidEnv, InitialStates, RewardConfig,
                             heading_yup, place)
from common.io import DataError, atomic_torch_save, atomic_write_text, file_digest, load_torch, seed_everything
from common.policy import LocomotionPolicy, load_policy
from common.tf_bundle import read_tf_bundle
from common.trajectories import FPS, GeneratorConfig, generate, rotate_xy
from common.windows import real_futures

SLOW_SPEED = 0.3       # m/s: the fastest speed of a slow episode's path (p_slow)
V0_FREE_MAX = 1.2      # m/s: the fastest free start speed v_root0 (p_v0_free)
REAL_PATH_STEP = 2     # a real path is turned so that its step to this point (0.8 s) is along the heading ...
MIN_STEP = 1e-3        # m: ... when that step is longer than this (else it is turned by the heading as it is)


@dataclasses.dataclass
class Config:
    out: str = "out/locomotion.pt"   # checkpoint (+ .csv per iteration, .config.yaml, .resume.pt)
    seed: int = 0                    # random seed (episodes are seeded by seed, iteration, worker)
    iterations: int = 300            # PPO iterations (a resumed run continues up to this many)
    workers: int = 0                 # environment worker processes (0 = one per core)
    steps_per_worker: int = 1024     # samples per worker per iteration
    horizon: float = 4.8             # episode length [s]
    gamma: float = 0.99              # discount per control step (30 Hz)
    lam: float = 0.95                # GAE lambda
    clip: float = 0.2                # PPO clip range eps of the probability ratio
    target_kl: float = 0.02          # stop the actor's epochs of an iteration past this KL
    epochs: int = 4                  # passes over an iteration's samples
    minibatch: int = 512             # samples per gradient step
    actor_lr: float = 2e-5           # Adam learning rate of the pretrained actor layers (the seed's;
                                     # 1e-6 keeps KL < target_kl here)
    task_lr: float = 3e-5            # Adam learning rate of the new task-input weights (start at zero)
    critic_lr: float = 1e-3          # Adam learning rate of the critic
    noise_start: float = 0.01        # exploration std in normalised action units (0.03 already
                                     # makes the shipped walk fall within ~1.5 s)
    noise_end: float = 0.005         # ... annealed linearly to this std ...
    noise_anneal_iters: int = 200    # ... over this many iterations
    exp_rate: float = 1.0            # share of control steps that explore (DeepMimic's exploration
                                     # rate); the others take the mean action, and the actor learns
                                     # from the exploring steps only (the critic from all)
    critic_warmup: int = 3           # first iterations that train the critic only
    ema: float = 0.0                 # > 0: <out> holds the exponential moving average of the policy's
                                     # weights, this much per iteration (the trained weights stay in
                                     # <out>.resume.pt): single iterates of a fine-tuning swing
    ema_start: int = 0               # ... the average starts at the weights after this many iterations
    snapshots: tuple = ()            # iterations after which <out> is also kept as <out stem>_it<N>.pt
                                     # (at the run's last iteration when it is shorter: a cut recipe)
    warm_start: bool = True          # False: train from scratch
    init_from: str = ""              # start from this locomotion checkpoint's policy (fresh optimisers)
    pretrained: str = "data/policies/humanoid3d/humanoid3d_walk.ckpt"   # in pybullet_data
    heading_noise_deg: float = 30.0  # tau_f starts within this of the humanoid's heading [deg]
    init_clips: tuple = tuple(CLIPS)  # clips h0 is drawn from (all phases)
    real_paths: tuple = ()           # tracks/poses .npz files or ETH/UCY folders/files: train-split futures
    eth_ucy_train: bool = False      # also the futures of the ETH/UCY training recordings, whole
                                     # (common/cases.py RECORDING_ROLES: crowds_zara03, uni_examples)
    eth_ucy: str = "../shared/data/eth_ucy"   # ... read from this Social-GAN folder
    p_real_paths: float = 0.3        # ... used instead of a generated path with this probability
    w_traj: float = 0.6              # reward weight of the path term exp(-2 d^2)
    w_style: float = 0.4             # reward weight of the style term r_style
    style_clip: str = "humanoid3d_walk.txt"   # the clip the style term imitates and the phase clock
                                     # runs on (saved: the rollouts run with it)
    w_power: float = 2e-4            # reward weight w_p of the power penalty [1/W]
    w_vel: float = 0.0               # optional root-velocity term (common/humanoid.py), not PACER's
    max_dist: float = 2.0            # an episode ends when the root is this far from its target [m]
    lead: float = 0.0                # outer-loop lead of the task input (common/humanoid.py); saved in
                                     # the checkpoint, so the rollouts run with the same
    lead_cross: float = 0.0          # ... and its part across the path
    phase_speed: float = 0.0         # exponent of the speed-set phase clock (common/humanoid.py; 0 =
                                     # the clip's rate, DeepMimic's); saved: the rollouts run with it
    fast_from: str = ""              # the fast skill: this locomotion checkpoint's policy (with its own
                                     # leads and phase clock) is saved in the output and takes the paths
    fast_speed: float = 1.3          # ... whose mean speed is at least this [m/s] in the rollouts
    slow_from: str = ""              # the slow skill: likewise, takes the paths ...
    slow_below: float = 0.5          # ... whose mean speed is below this [m/s] (chosen on validation)
    stand_radius: float = 0.0        # the stand skill (common/humanoid.py) takes the paths whose mean
                                     # distance from their start is <= this in the rollouts;
                                     # saved in the checkpoint, not used in training (nothing to learn)
    speed_min: float = 0.0           # generated tau_f: slowest speed [m/s] ...
    speed_max: float = 3.0           # ... and fastest [m/s]
    p_stop: float = 0.1              # ... probability that a segment of the path stands still
    p_sharp: float = 0.15            # ... probability of one sharp turn (60-150 deg within 1 s)
    p_slow: float = 0.0              # episodes that start slow and stay slow (standing, shuffling):
                                     # their speeds are uniform in [0, SLOW_SPEED] m/s
    p_case_start: float = 0.0        # share of episodes whose h0 is a pose-less case's start (START_PHASE)
    p_v0_free: float = 0.0           # episodes whose v_root0 is not tau_f's first step: a speed uniform in
                                     # [0, V0_FREE_MAX] m/s along the start heading (a real case's v_root0
                                     # is its last observed step: people slowing down or speeding up)
    resume: bool = False             # continue from <out>.resume.pt
    recipe: str = ""                 # a recipe YAML (configs/locomotion_recipe.yaml): train its phases in
                                     # order into out_dir (finished phases are skipped, a cut one resumes);
                                     # the other keys here are then ignored
    out_dir: str = "out/humanoid"    # the recipe's outputs: <out_dir>/<phase>.pt (+ .csv, ...), recipe.csv
    recipe_max_iterations: int = 0   # > 0: every recipe phase cut to at most this many iterations (a
                                     # quick run-through of the recipe)


# ---------------------------------------------------------------- warm start
def warm_start(policy, prefix):
    """Copy DeepMimic's actor and normalisers into the policy; new task inputs start at zero."""
    t = read_tf_bundle(prefix)
    g = lambda k: torch.from_numpy(t["agent/" + k])
    with torch.no_grad():
        policy.s_mean.copy_(g("resource/s_norm/mean")); policy.s_std.copy_(g("resource/s_norm/std"))
        policy.a_mean.copy_(g("resource/a_norm/mean")); policy.a_std.copy_(g("resource/a_norm/std"))
        layers = [m for m in policy.actor if isinstance(m, torch.nn.Linear)]
        for layer, name in zip(layers, ("main/actor/0/dense", "main/actor/1/dense", "main/actor/dense")):
            layer.weight.copy_(g(name + "/kernel").T); layer.bias.copy_(g(name + "/bias"))
        policy.task_in.weight.zero_()


def pretrained_prefix(cfg):
    """The shipped walk policy's TensorFlow bundle (`pretrained`: absolute, or in pybullet_data)."""
    import pybullet_data
    if os.path.isabs(cfg.pretrained):
        return cfg.pretrained
    return os.path.join(pybullet_data.getDataPath(), cfg.pretrained)


# ---------------------------------------------------------------- rollouts
def path_points(cfg):
    """Points of an episode's path tau_f: one per 1 / FPS s of the horizon, and its start."""
    return int(round(cfg.horizon * FPS)) + 1


def load_real_paths(cfg):
    """Real futures (K, 13, 2): train-split ones of real_paths and, with eth_ucy_train, every future
    of the ETH/UCY training recordings; None when neither is configured."""
    paths = [real_futures(cfg.real_paths, path_points(cfg))] if cfg.real_paths else []
    if cfg.eth_ucy_train:
        paths.append(role_futures(cfg.eth_ucy, "train")["trajectory"])
    return np.concatenate(paths) if paths else None


def new_episode(rng, states, cfg, gen_cfg, paths=None):
    """h0: a random frame of a random clip of `init_clips`, at the origin with a random heading;
    tau_f: a generated path that starts at the clip's speed within +-heading_noise_deg of the body's
    heading (or, with p_real_paths, a real train-split future turned the same way); the root
    velocity is set to tau_f's first step, as common/rollouts.py sets up a case. With p_slow the generated
    path starts and stays below SLOW_SPEED (a walking h0 that has to stop: the standing
    cases). With p_case_start, h0 is instead the rollouts' start of a case without a pose: the walk
    clip at START_PHASE, facing along and moving at tau_f's first step (a generated path then starts
    at its own speed, as the generator cases do). With p_v0_free, v_root0 is instead a random
    speed along the start heading."""
    case_start = cfg.p_case_start > 0 and rng.uniform() < cfg.p_case_start
    if case_start:
        state, speed, heading = None, None, rng.uniform(-np.pi, np.pi)
    else:
        clip = cfg.init_clips[rng.integers(len(cfg.init_clips))]
        state = states.lib.state(clip, rng.uniform(0, states.lib.duration(clip)))
        state = place(state, [0.0, 0.0], rng.uniform(-np.pi, np.pi))
        speed = float(np.hypot(state.base_vel[0], state.base_vel[2]))
        heading = heading_yup(state.base_orn) + np.deg2rad(cfg.heading_noise_deg) * rng.uniform(-1, 1)
    if paths is not None and rng.uniform() < cfg.p_real_paths:
        p = paths[rng.integers(len(paths))]
        step = p[min(REAL_PATH_STEP, len(p) - 1)] - p[0]
        own = np.arctan2(step[1], step[0]) if np.linalg.norm(step) > MIN_STEP else 0.0
        traj = rotate_xy(p, heading - own)
    elif rng.uniform() < cfg.p_slow:
        slow = dataclasses.replace(gen_cfg, speed_min=0.0, speed_max=SLOW_SPEED, p_sharp=0.0)
        traj = generate(rng, slow, v0=rng.uniform(0, SLOW_SPEED), heading0=heading, points=path_points(cfg))
    else:
        traj = generate(rng, gen_cfg, v0=speed, heading0=heading, points=path_points(cfg))
    v_root0 = (traj[1] - traj[0]) * FPS
    if cfg.p_v0_free > 0 and rng.uniform() < cfg.p_v0_free:
        v_root0 = rng.uniform(0, V0_FREE_MAX) * np.array([np.cos(heading), np.sin(heading)])
    if case_start:
        return states.for_case(traj, v_root0, None, rng, phase=START_PHASE), traj
    return place(state, traj[0], heading_yup(state.base_orn), velocity=v_root0), traj


def worker(conn, cfg, parent):
    torch.set_num_threads(1)
    states = InitialStates()
    env = HumanoidEnv(RewardConfig(w_traj=cfg.w_traj, w_style=cfg.w_style, w_power=cfg.w_power,
                                   w_vel=cfg.w_vel, max_dist=cfg.max_dist),
                      style_clip=cfg.style_clip, library=states.lib, lead=cfg.lead, lead_cross=cfg.lead_cross,
                      phase_speed=cfg.phase_speed)
    gen_cfg = GeneratorConfig(speed_min=cfg.speed_min, speed_max=cfg.speed_max, p_stop=cfg.p_stop,
                              p_sharp=cfg.p_sharp)
    paths = load_real_paths(cfg)
    policy = LocomotionPolicy()
    while True:
        if not conn.poll(1.0):
            if os.getppid() != parent:          # the trainer died: do not linger
                break
            continue
        msg = conn.recv()
        if msg is None:
            break
        weights, seed, n = msg
        policy.load_state_dict(weights)
        rng = np.random.default_rng(seed)
        gen = torch.Generator().manual_seed(seed)
        obs = env.reset(*new_episode(rng, states, cfg, gen_cfg, paths))
        buf = {k: [] for k in ("obs", "z", "logp", "explore", "reward", "terminal", "truncated", "next_obs")}
        episodes, ret, errs = [], 0.0, []          # (length s, fell, return, mean error) each
        for k in range(n):
            explore = cfg.exp_rate >= 1 or rng.uniform() < cfg.exp_rate
            with torch.no_grad():
                a, z, logp = policy.act(torch.from_numpy(obs)[None], deterministic=not explore, generator=gen)
            next_obs, r, done, info = env.step(a[0].numpy().astype(np.float64))
            ret += r; errs.append(info["dist"])
            end = done or env.t >= cfg.horizon - 1e-6
            for key, v in (("obs", obs), ("z", z[0].numpy()), ("logp", float(logp[0])), ("explore", explore),
                           ("reward", r), ("terminal", done), ("truncated", end and not done or k == n - 1),
                           ("next_obs", next_obs)):
                buf[key].append(v)
            if end:
                episodes.append((env.t, info["fell"], ret, np.mean(errs)))
                ret, errs = 0.0, []
                obs = env.reset(*new_episode(rng, states, cfg, gen_cfg, paths))
            else:
                obs = next_obs
        batch = {k: np.asarray(v, np.float32) for k, v in buf.items()}
        batch["episodes"] = np.array(episodes, np.float64).reshape(-1, 4)
        conn.send(batch)
    env.close()


def gae(values, next_values, batch, gamma, lam):
    """Advantages and returns for one worker's sequential batch."""
    n = len(values)
    adv = np.zeros(n, np.float32)
    last = 0.0
    for t in range(n - 1, -1, -1):
        if batch["terminal"][t]:
            nv, last = 0.0, 0.0
        elif batch["truncated"][t]:
            nv, last = next_values[t], 0.0
        else:
            nv = values[t + 1]
        delta = batch["reward"][t] + gamma * nv - values[t]
        last = delta + gamma * lam * last
        adv[t] = last
    return adv, adv + values


# ---------------------------------------------------------------- main
def main(argv=None):
    cfg = load_config(Config, argv, __doc__.splitlines()[0], "configs/train_locomotion.yaml")
    return run_recipe(cfg) if cfg.recipe else train(cfg)


def train(cfg):
    """One PPO run of `cfg` (one phase of a recipe)."""
    seed_everything(cfg.seed)
    for clip in (cfg.style_clip, *cfg.init_clips):
        if clip not in CLIPS:
            raise DataError(f"unknown clip '{clip}' (the shipped clips: {', '.join(CLIPS)})")
    n_workers = cfg.workers or os.cpu_count()
    policy = LocomotionPolicy()
    if cfg.warm_start:
        warm_start(policy, pretrained_prefix(cfg))
    if cfg.init_from:
        policy.load_state_dict(load_policy(cfg.init_from)[0].state_dict())
    # the fast and slow skills, saved as they are with every checkpoint (not trained here)
    skills = {name: skill_entry(src) for name, src in (("fast", cfg.fast_from), ("slow", cfg.slow_from)) if src}
    actor_opt = torch.optim.Adam([{"params": policy.actor.parameters(), "lr": cfg.actor_lr},
                                  {"params": policy.task_in.parameters(), "lr": cfg.task_lr}])
    critic_opt = torch.optim.Adam(policy.critic.parameters(), lr=cfg.critic_lr)
    start, samples, wall0 = 0, 0, 0.0
    ema = None
    log_path = cfg.out + ".csv"
    resume_path = cfg.out + ".resume.pt" if os.path.exists(cfg.out + ".resume.pt") else cfg.out
    if cfg.resume and os.path.exists(resume_path):
        ck = load_torch(resume_path)
        if ck.get("kind") != "locomotion_policy" or "actor_opt" not in ck:
            raise DataError(f"{resume_path}: not a resumable locomotion checkpoint (no optimiser state)")
        policy.load_state_dict(ck["policy"])
        actor_opt.load_state_dict(ck["actor_opt"]); critic_opt.load_state_dict(ck["critic_opt"])
        for group, lr in zip(actor_opt.param_groups + critic_opt.param_groups,
                             (cfg.actor_lr, cfg.task_lr, cfg.critic_lr)):
            group["lr"] = lr                     # the learning rates are the config's, not the file's
        start, samples, wall0 = ck["iteration"], ck["samples"], ck["wall_s"]
        ema = ck.get("ema") if cfg.ema else None
        if os.path.exists(log_path):            # a row written after the last checkpoint goes
            with open(log_path) as f:
                lines = f.read().splitlines(keepends=True)
            atomic_write_text(log_path, "".join(lines[:1 + start]))
        print(f"train_locomotion: resuming {resume_path} at iteration {start}")
    elif os.path.exists(log_path):
        os.remove(log_path)
    save_config(cfg, cfg.out)

    ctx = mp.get_context("fork")
    pipes, procs = [], []
    for _ in range(n_workers):
        a, b = ctx.Pipe()
        p = ctx.Process(target=worker, args=(b, cfg, os.getpid()), daemon=True)
        p.start(); pipes.append(a); procs.append(p)
    fields = ["iteration", "samples", "samples_per_s", "episodes", "episode_len_s", "return",
              "track_error_m", "fall_rate", "noise", "loss_pi", "approx_kl", "clip_frac", "actor_steps",
              "loss_v", "wall_s"]
    t_start = time.time()
    try:
        bar = tqdm(range(start, cfg.iterations), initial=start, total=cfg.iterations, desc="PPO")
        for it in bar:
            t0 = time.time()
            if cfg.ema and ema is None and it >= cfg.ema_start:     # the average starts here
                ema = {k: v.clone() for k, v in policy.state_dict().items()}
            frac = min(1.0, it / max(cfg.noise_anneal_iters, 1))
            policy.noise.fill_(cfg.noise_start + frac * (cfg.noise_end - cfg.noise_start))
            weights = {k: v.clone() for k, v in policy.state_dict().items()}
            for w, conn in enumerate(pipes):
                conn.send((weights, cfg.seed * 1_000_003 + it * 1009 + w, cfg.steps_per_worker))
            batches = [conn.recv() for conn in pipes]
            t_roll = time.time() - t0

            obs = torch.from_numpy(np.concatenate([b["obs"] for b in batches]))
            advs, rets = [], []
            with torch.no_grad():
                for b in batches:
                    v = policy.value(torch.from_numpy(b["obs"])).numpy()
                    nv = policy.value(torch.from_numpy(b["next_obs"])).numpy()
                    a, r = gae(v, nv, b, cfg.gamma, cfg.lam)
                    advs.append(a); rets.append(r)
            adv = torch.from_numpy(np.concatenate(advs)); ret = torch.from_numpy(np.concatenate(rets))
            adv = (adv - adv.mean()) / (adv.std() + 1e-8)
            z = torch.from_numpy(np.concatenate([b["z"] for b in batches]))
            logp_old = torch.from_numpy(np.concatenate([b["logp"] for b in batches]))
            explore = torch.from_numpy(np.concatenate([b["explore"] for b in batches])) > 0
            gen = torch.Generator().manual_seed(cfg.seed + it)
            lp, lv, kls, clipped = [], [], [], []
            actor_done = it < cfg.critic_warmup
            for _ in range(cfg.epochs):
                for idx in torch.randperm(len(obs), generator=gen).split(cfg.minibatch):
                    v = policy.value(obs[idx])
                    loss_v = ((v - ret[idx]) ** 2).mean()
                    critic_opt.zero_grad(); loss_v.backward(); critic_opt.step()
                    lv.append(loss_v.item())
                    idx = idx[explore[idx]]                             # the actor: exploring steps
                    if actor_done or len(idx) == 0:
                        continue
                    logp = policy.log_prob(policy.mean_norm_action(obs[idx]), z[idx])
                    log_ratio = logp - logp_old[idx]
                    ratio = torch.exp(log_ratio)
                    kl = ((ratio - 1) - log_ratio).mean().item()          # approx KL(old || new)
                    if kl > cfg.target_kl:                              # early stop this iteration
                        actor_done = True
                        continue
                    loss_pi = -torch.min(ratio * adv[idx],
                                         torch.clamp(ratio, 1 - cfg.clip, 1 + cfg.clip) * adv[idx]).mean()
                    actor_opt.zero_grad(); loss_pi.backward(); actor_opt.step()
                    lp.append(loss_pi.item()); kls.append(kl)
                    clipped.append(((ratio - 1).abs() > cfg.clip).float().mean().item())

            # normalisers move after the update: during it, log-probs must be the rollout's
            policy.task_norm.update(obs[:, STATE_SIZE:]); policy.critic_norm.update(obs)
            if ema is not None:
                for k, v in policy.state_dict().items():
                    if v.is_floating_point():
                        ema[k].mul_(cfg.ema).add_((1 - cfg.ema) * v)
                    else:
                        ema[k].copy_(v)
            samples += len(obs)
            eps = np.concatenate([b["episodes"] for b in batches])
            wall = wall0 + time.time() - t_start
            row = {"iteration": it + 1, "samples": samples, "samples_per_s": len(obs) / (time.time() - t0),
                   "episodes": len(eps), "episode_len_s": eps[:, 0].mean() if len(eps) else float("nan"),
                   "return": eps[:, 2].mean() if len(eps) else float("nan"),
                   "track_error_m": eps[:, 3].mean() if len(eps) else float("nan"),
                   "fall_rate": eps[:, 1].mean() if len(eps) else float("nan"),
                   "noise": float(policy.noise), "loss_pi": float(np.mean(lp)) if lp else 0.0,
                   "approx_kl": float(np.mean(kls)) if kls else 0.0,
                   "clip_frac": float(np.mean(clipped)) if clipped else 0.0, "actor_steps": len(lp),
                   "loss_v": float(np.mean(lv)), "wall_s": wall}
            new = not os.path.exists(log_path)
            with open(log_path, "a", newline="") as f:
                w = csv.DictWriter(f, fieldnames=fields)
                if new:
                    w.writeheader()
                w.writerow(row)
            save_checkpoints(cfg, policy, actor_opt, critic_opt, it + 1, samples, wall, skills, ema)
            keep_snapshots(cfg, it + 1)
            bar.set_postfix(sps=f"{row['samples_per_s']:.0f}", err=f"{row['track_error_m']:.2f}",
                            fall=f"{row['fall_rate']:.2f}", rollout=f"{t_roll:.1f}s")
    finally:
        for conn in pipes:
            conn.send(None)
        for p in procs:
            p.join(timeout=10)
    if start >= cfg.iterations:            # nothing to train: still write <out> and <out>.resume.pt
        if cfg.ema and ema is None:
            ema = {k: v.clone() for k, v in policy.state_dict().items()}
        save_checkpoints(cfg, policy, actor_opt, critic_opt, start, samples, wall0, skills, ema)
        keep_snapshots(cfg, start, missing_only=True)
    return policy


def keep_snapshots(cfg, iteration, missing_only=False):
    """Copy <out> to the snapshot files due after `iteration` (`snapshots`; the last iteration's when
    the run is shorter)."""
    for n in cfg.snapshots:
        path = snapshot_path(cfg.out, n)
        if iteration == min(n, cfg.iterations) and not (missing_only and os.path.exists(path)):
            shutil.copyfile(cfg.out, path + ".tmp")
            os.replace(path + ".tmp", path)


def snapshot_path(out, n):
    """Where `snapshots` keeps <out> after iteration n: <out stem>_it<n>.pt."""
    return f"{os.path.splitext(out)[0]}_it{n}.pt"


# ---------------------------------------------------------------- the recipe
RECIPE_KEYS = ("recipe", "out_dir", "recipe_max_iterations", "out", "resume")   # set by the recipe itself


def recipe_phases(cfg):
    """The recipe's phases as Configs, in order. The YAML holds `defaults` (keys every phase starts
    from) and `phases` (a list of {name, keys}); a path value '@name' is phase `name`'s output
    <out_dir>/<name>.pt (or its snapshot '@name_it<N>'), which must come from an earlier phase."""
    recipe = read_yaml(cfg.recipe)
    if set(recipe) - {"defaults", "phases"} or not isinstance(recipe.get("phases"), list) or not recipe["phases"]:
        raise DataError(f"{cfg.recipe}: a recipe holds 'defaults' (a mapping) and 'phases' (a list)")
    names = [f.name for f in dataclasses.fields(Config) if f.name not in RECIPE_KEYS]
    made, phases = {}, []
    for k, phase in enumerate(recipe["phases"]):
        phase = {**(recipe.get("defaults") or {}), **phase}
        name = phase.pop("name", None)
        where = f"{cfg.recipe}: phase {k + 1} ({name or 'no name'})"
        bad = sorted(set(phase) - set(names))
        if bad:
            raise DataError(f"{where}: keys must be train_locomotion.py Config keys (not {list(RECIPE_KEYS)}); "
                            f"unknown: {bad}")
        if not name or name in made:
            raise DataError(f"{where}: needs a 'name' not used by an earlier phase")
        for key in ("init_from", "fast_from", "slow_from"):
            ref = phase.get(key, "")
            if isinstance(ref, str) and ref.startswith("@"):
                if ref[1:] not in made:
                    raise DataError(f"{where}: {key} {ref} is not an earlier phase's output or snapshot")
                phase[key] = made[ref[1:]]
        p = make_config(Config, {**phase, "out": os.path.join(cfg.out_dir, name + ".pt"), "resume": True}, where)
        if any(not isinstance(n, int) or not 1 <= n <= p.iterations for n in p.snapshots):
            raise DataError(f"{where}: snapshots {list(p.snapshots)} must lie in 1..{p.iterations}")
        if cfg.recipe_max_iterations > 0:                       # a cut run also starts its average within it
            cut = min(p.iterations, cfg.recipe_max_iterations)
            p = dataclasses.replace(p, iterations=cut, ema_start=min(p.ema_start, max(cut - 1, 0)))
        made[name] = p.out
        made.update({f"{name}_it{n}": snapshot_path(p.out, n) for n in p.snapshots})
        phases.append((name, p))
    return phases


def run_recipe(cfg):
    """Train the recipe's phases in order. A phase whose <out> holds its iterations (and snapshots)
    is skipped; one cut short resumes from <out>.resume.pt; one with more iterations than asked for
    stops the recipe; one whose inputs (init_from, fast_from,
    slow_from) are not the files it was trained from (sha256 in <out>.inputs.json) starts again; one
    made with other settings stops the recipe. Writes <out_dir>/recipe.csv (a row per phase) and prints
    the total wall time."""
    phases = recipe_phases(cfg)
    os.makedirs(cfg.out_dir, exist_ok=True)
    atomic_write_text(os.path.join(cfg.out_dir, "recipe.yaml"), open(cfg.recipe).read())
    t0, rows = time.time(), []
    for k, (name, p) in enumerate(phases):
        done = None                                             # None: nothing of it on disk yet
        path = next((f for f in (p.out + ".resume.pt", p.out) if os.path.exists(f)), None)
        if path:
            ck = load_torch(path)
            if {**ck.get("config", {}), "iterations": p.iterations, "resume": True} != dataclasses.asdict(p):
                raise DataError(f"{path}: made with other settings than phase '{name}' of {cfg.recipe}; "
                                f"delete it or choose another --out-dir")
            done = ck["iteration"] >= p.iterations and all(os.path.exists(snapshot_path(p.out, n)) for n in p.snapshots)
        inputs = json.dumps({src: file_digest(src) for src in (p.init_from, p.fast_from, p.slow_from) if src})
        record = p.out + ".inputs.json"                         # the sha256 of the inputs it was trained from
        if done is not None and (not os.path.exists(record) or open(record).read() != inputs):
            for path in (p.out, p.out + ".resume.pt", *(snapshot_path(p.out, n) for n in p.snapshots)):
                if os.path.exists(path):                        # an input changed: start it again
                    os.remove(path)
            done = False
        elif done is not None and ck["iteration"] > p.iterations:    # never a longer phase than asked for
            raise DataError(f"{path}: {ck['iteration']} iterations, more than the {p.iterations} of phase '{name}' "
                            f"of {cfg.recipe}; delete it (and what follows) to train it to {p.iterations}")
        print(f"recipe: phase {k + 1}/{len(phases)} '{name}': " + ("done, skipped" if done else
              f"{p.iterations} iterations -> {p.out}"))
        if not done:
            atomic_write_text(record, inputs)
            train(p)
        ck = load_torch(p.out)
        rows.append({"phase": name, "iterations": ck["iteration"], "samples": ck["samples"],
                     "wall_s": round(ck["wall_s"], 1), "out": p.out})
    table = io.StringIO()
    w = csv.DictWriter(table, fieldnames=list(rows[0]))
    w.writeheader(); w.writerows(rows)
    atomic_write_text(os.path.join(cfg.out_dir, "recipe.csv"), table.getvalue())
    total = sum(r["wall_s"] for r in rows)
    print(f"recipe: {len(rows)} phases, training wall time {total / 60:.1f} min in all "
          f"(this run {(time.time() - t0) / 60:.1f} min); the humanoid: {rows[-1]['out']}")
    return rows


def skill_entry(path):
    """Another locomotion checkpoint's policy as a skill of this one: {policy, config, iteration,
    samples, wall_s, source}."""
    src = load_policy(path)[1]
    return {**{k: src[k] for k in ("policy", "config", "iteration", "samples", "wall_s")}, "source": path}


def save_checkpoints(cfg, policy, actor_opt, critic_opt, iteration, samples, wall, skills=None, ema=None):
    """<out>.resume.pt: the trained weights, optimisers (and the average); <out>: the policy (the
    average with `ema`) alone."""
    slim = {"kind": "locomotion_policy", "policy": policy.state_dict(), "iteration": iteration,
            "samples": samples, "wall_s": wall, "config": dataclasses.asdict(cfg), **(skills or {})}
    atomic_torch_save({**slim, "actor_opt": actor_opt.state_dict(), "critic_opt": critic_opt.state_dict(),
                       **({"ema": ema} if ema is not None else {})}, cfg.out + ".resume.pt")
    atomic_torch_save({**slim, "policy": ema} if ema is not None else slim, cfg.out)


if __name__ == "__main__":
    try:
        main()
    except DataError as e:
        raise SystemExit(f"train_locomotion: error: {e}")
