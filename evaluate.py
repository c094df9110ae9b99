"""Evaluation. Subcommands (each with its own Config; `python evaluate.py SUB --help`):

  cases       build a case file: 4.8 s futures from ETH/UCY (or any tracks) windows, or from the
              trajectory generator (speed / turn ranges, x `scale` for impossible paths)
  locomotion  roll the frozen humanoid policy out on every case of a case file
  score       score every case of a case file with a LocoVal checkpoint (train_locoval.py)
  table       markdown table of metrics JSON files (per scene + mean; with the filter per lambda_)
  htp         predictions file of a train_htp.py checkpoint on a split of its data
  metrics     ADE/FDE over heads, minADE/minFDE, per-step error, chi-square of motion
              primitives, and with a LocoVal: plausibility, ADE per score bin, the LocoVal filter
              (lambda_ sweep) of a predictions file: pred (N, K, T, 2), gt (N, T, 2),
              obs (N, To, 2), optional obs_pose (N, To, 24, 3), fps, optional ids (N,)

Case file (npz): `trajectory` (N, 13, 2) future root positions at 2.5 fps over 4.8 s, point 0 =
the current position, metres, any world yaw; optional `velocity` (N, 2) root velocity at t = 0
[m/s]; optional `pose` (N, 24, 3) SMPL-24 joints relative to the pelvis, z up.

Locomotion rollout of a case: the initial state h0 is a mocap frame of the shipped clips, matched
to `pose` when given (nearest clip pose after heading alignment) and otherwise a walk-clip frame,
placed at trajectory[0], facing along `velocity` (or along the path), with its root velocity set
to `velocity` (or to the path's first step). The policy acts deterministically for 4.8 s; a body
part other than the feet touching the ground is a fall and ends the rollout. A checkpoint with a
stand skill (`stand_radius` > 0 in its config, common/humanoid.py) hands a path that stays within
that mean distance of its start to it instead: the humanoid starts standing at h0's place,
heading and root velocity, and holds still. Per case:
    fell, time_to_fall (4.8 when it did not fall), mean_error, final_error  (root-to-target, m;
    over the steps before a fall), success = not fell and mean_error <= 0.3, and
    plausibility = (1 / S) sum_{s=1..S} exp(-2 d_s^2), with d_s := inf after a fall,
the bounded measured score in [0, 1] the LocoVal learns (S = 144 control steps).
"""
import dataclasses
import json
import multiprocessing as mp
import os
import sys
import warnings

import numpy as np
import torch
from tqdm import tqdm

from common.config import load_config, save_config
from common.io import DataError, atomic_save_npz, atomic_write_text, read_npz, seed_everything
from common.humanoid import CONTROL_HZ, START_PHASE, HumanoidEnv, InitialStates
from common.trajectories import FPS, HORIZON, POINTS, GeneratorConfig, generate, heading_change, mean_speed


# ---------------------------------------------------------------- case files
def check_cases(data, path):
    t = data.get("trajectory")
    if t is None:
        raise DataError(f"{path}: missing key 'trajectory'; found {sorted(data)}")
    if t.ndim != 3 or t.shape[1:] != (POINTS, 2) or len(t) == 0:
        raise DataError(f"{path}: 'trajectory' has shape {t.shape}, expected (N, {POINTS}, 2)")
    shapes = {"velocity": (len(t), 2), "pose": (len(t), 24, 3)}
    for k, shape in shapes.items():
        if k in data and data[k].shape != shape:
            raise DataError(f"{path}: '{k}' has shape {data[k].shape}, expected {shape}")
    for k in ("trajectory", *shapes):
        if k in data and not np.isfinite(data[k]).all():
            raise DataError(f"{path}: '{k}' holds NaN or inf")
    return data


@dataclasses.dataclass
class CasesConfig:
    source: str = "generator"        # generator | eth_ucy | tracks | predictions
    data: str = ""                   # eth_ucy root folder, a tracks/poses .npz, or a predictions .npz
    scenes: tuple = ("hotel", "univ", "zara1", "zara2")
    split: str = "test"
    max_per_scene: int = 500         # random subset of each scene's windows (0 = all)
    n: int = 200                     # generator cases; predictions: random heads (0 = all)
    speed_min: float = 0.3           # generator: accepted mean speed range [m/s]
    speed_max: float = 2.0
    max_turn_deg: float = 90.0       # generator: accepted heading change over 4.8 s
    scale: float = 1.0               # multiply every displacement (4 = four times faster)
    out: str = "out/cases.npz"
    seed: int = 0


def build_cases(cfg):
    rng = np.random.default_rng(cfg.seed)
    if cfg.source == "generator":
        gen = GeneratorConfig(speed_min=cfg.speed_min, speed_max=cfg.speed_max, p_stop=0.0)
        trajs = []
        while len(trajs) < cfg.n:
            t = generate(rng, gen)
            if (cfg.speed_min <= mean_speed(t) <= cfg.speed_max
                    and np.rad2deg(heading_change(t)) <= cfg.max_turn_deg):
                trajs.append(t)
        traj = np.array(trajs)
        vel = (traj[:, 1] - traj[:, 0]) * FPS
        out = {"trajectory": traj, "velocity": vel}
    elif cfg.source in ("eth_ucy", "tracks"):
        from common.readers import read_eth_ucy, read_source
        from common.windows import build_windows
        parts = []
        if cfg.source == "eth_ucy":
            seen = set()     # train / val folders of the leave-one-out splits repeat the other scenes' files
            for scene in cfg.scenes:
                folder = os.path.join(cfg.data, scene, cfg.split)
                w = build_windows(read_eth_ucy(folder, cfg.split), 8, 12, FPS, path=folder)
                keep = np.flatnonzero(~np.isin(w["scene"], list(seen)))
                seen.update(np.unique(w["scene"]).tolist())
                if cfg.max_per_scene and len(keep) > cfg.max_per_scene:
                    keep = np.sort(rng.choice(keep, cfg.max_per_scene, replace=False))
                parts.append({k: w[k][keep] for k in ("obs", "pred", "scene")})
        else:
            w = build_windows(read_source(cfg.data), 9, 12, FPS, split=cfg.split, path=cfg.data)
            parts.append({k: w[k] for k in ("obs", "pred", "scene", "obs_pose", "obs_pose_valid") if k in w})
        cat = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
        traj = np.concatenate([cat["obs"][:, -1:], cat["pred"]], 1).astype(np.float64)
        out = {"trajectory": traj, "velocity": (cat["obs"][:, -1] - cat["obs"][:, -2]) * FPS,
               "scene": cat["scene"]}
        if "obs_pose" in cat and cat["obs_pose_valid"][:, -1].all():
            out["pose"] = cat["obs_pose"][:, -1]
    elif cfg.source == "predictions":        # a predictor's heads as cases (hard negatives, train_locoval)
        from common.locoval import inputs_from_predictions
        d = check_predictions(read_npz(cfg.data), cfg.data)
        t = lambda k: torch.as_tensor(d[k], dtype=torch.float32) if k in d else None
        tau, vel, j0 = inputs_from_predictions(t("obs"), t("pred"), float(d["fps"]), t("obs_pose"))
        out = {"trajectory": tau.flatten(0, 1).numpy().astype(np.float64), "velocity": vel.flatten(0, 1).numpy()}
        keep = np.arange(len(out["trajectory"]))
        if j0 is not None:
            out["pose"] = j0.flatten(0, 1).numpy()
            keep = keep[np.abs(out["pose"]).sum((1, 2)) > 0]        # heads of samples with a last pose
        if cfg.n and len(keep) > cfg.n:
            keep = np.sort(rng.choice(keep, cfg.n, replace=False))
        out = {k: v[keep] for k, v in out.items()}
    else:
        raise DataError(f"unknown case source '{cfg.source}' (generator, eth_ucy, tracks, predictions)")
    out["trajectory"] = out["trajectory"][:, :1] + cfg.scale * (out["trajectory"] - out["trajectory"][:, :1])
    out["velocity"] = cfg.scale * out["velocity"]
    return check_cases(out, cfg.out)


# ---------------------------------------------------------------- locomotion rollouts
@dataclasses.dataclass
class LocomotionConfig:
    checkpoint: str = "checkpoints/locomotion.pt"
    cases: str = "out/cases.npz"
    out: str = "out/locomotion_eval.npz"
    workers: int = 0                 # 0 = one per core
    film: int = 0                    # render this case to <out>.film.png (-1 = none)
    seed: int = 0
    start_phase: float = START_PHASE  # null: a random phase per case, drawn from (seed, case)


def rollout(env, policy, state, traj, record=None):
    """One deterministic 4.8 s rollout -> metrics dict (and root path / frames when recording)."""
    steps = int(round(HORIZON * CONTROL_HZ))
    obs = env.reset(state, traj, FPS)
    dists, fell = [], False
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
    d = np.array(dists)
    return {"fell": fell, "time_to_fall": len(d) / CONTROL_HZ if fell else HORIZON,
            "mean_error": float(d.mean()), "final_error": float(d[-1]),
            "plausibility": float(np.exp(-2 * d ** 2).sum() / steps)}


_worker = {}


def policy_env(ck, states):
    """The environment a locomotion checkpoint `ck` is rolled out in (its outer-loop leads, its stand
    skill's radius, its phase clock and the clip it runs on)."""
    cfg = ck.get("config", {})
    return HumanoidEnv(style_clip=cfg.get("style_clip", "humanoid3d_walk.txt"), library=states.lib,
                       lead=cfg.get("lead", 0.0), lead_cross=cfg.get("lead_cross", 0.0),
                       stand_radius=cfg.get("stand_radius", 0.0), phase_speed=cfg.get("phase_speed", 0.0),
                       phase_min=cfg.get("phase_min", 1.0))


def skills(policy, ck, states):
    """[(slowest mean path speed it takes, policy, env)] of a checkpoint: the slow skill when the
    checkpoint has one (train_locomotion.py `slow_from`), the walk (with its stand skill), then the
    fast skill when it has one (`fast_from`)."""
    from common.policy import frozen_policy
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
    from common.policy import load_policy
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
    from common.policy import load_policy
    load_policy(checkpoint)                           # fail early, with a clear message
    n = len(traj)
    chunks = [np.arange(a, min(a + 8, n)) for a in range(0, n, 8)]
    results = [None] * n
    with mp.get_context("fork").Pool(min(workers or os.cpu_count(), len(chunks)), _init_worker,
                                     (checkpoint,)) as pool:
        jobs = [(c, traj, vel, pose, seed, start_phase) for c in chunks]
        for chunk in tqdm(pool.imap_unordered(_run_chunk, jobs), total=len(jobs), desc="rollouts"):
            for i, r in chunk:
                results[i] = r
    out = {k: np.array([r[k] for r in results]) for k in results[0]}
    out["success"] = ~out["fell"] & (out["mean_error"] <= 0.3)
    return out


def evaluate_locomotion(cfg):
    cases = check_cases(read_npz(cfg.cases), cfg.cases)
    return rollout_cases(cfg.checkpoint, cases["trajectory"], cases.get("velocity"), cases.get("pose"),
                         cfg.workers, cfg.seed, cfg.start_phase)


def film(cfg, path, frames=6):
    """Render case `cfg.film` with PyBullet's TinyRenderer to a PNG filmstrip."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from common.policy import load_policy
    policy, ck = load_policy(cfg.checkpoint)
    cases = check_cases(read_npz(cfg.cases), cfg.cases)
    i = cfg.film
    states = InitialStates()
    traj = cases["trajectory"]
    skill_list = skills(policy, ck, states)
    env, policy = skill_for(skill_list, traj[i])
    state = case_state(states, traj, cases.get("velocity"), cases.get("pose"), i, cfg.seed, cfg.start_phase)
    shots, path_xy = [], []
    at = set(np.linspace(0, round(HORIZON * CONTROL_HZ) - 1, frames).astype(int))

    def record(e, k):
        path_xy.append(e.root_xy())
        if k in at:
            pos, _ = e.root()
            view = e.pb.computeViewMatrixFromYawPitchRoll(pos, 3.0, 90, -15, 0, 1, physicsClientId=e.cid)
            proj = e.pb.computeProjectionMatrixFOV(50, 1.0, 0.1, 20, physicsClientId=e.cid)
            img = e.pb.getCameraImage(240, 240, view, proj, renderer=e.pb.ER_TINY_RENDERER,
                                      physicsClientId=e.cid)[2]
            shots.append((k, np.reshape(img, (240, 240, 4))[..., :3]))
    r = rollout(env, policy, state, traj[i], record)
    for _, _, e in skill_list:
        e.close()
    fig, axes = plt.subplots(1, len(shots) + 1, figsize=(2.6 * len(shots) + 4, 3.2),
                             gridspec_kw={"width_ratios": [1] * len(shots) + [1.6]})
    for ax, (k, img) in zip(axes, shots):
        ax.imshow(img); ax.set_title(f"t = {(k + 1) / CONTROL_HZ:.1f} s", fontsize=9); ax.axis("off")
    ax = axes[-1]
    ax.plot(*traj[i].T, "o-", c="tab:blue", ms=3, label="target")
    ax.plot(*np.array(path_xy).T, c="tab:red", label="humanoid root")
    ax.set_aspect("equal", adjustable="datalim"); ax.legend(fontsize=7, loc="best")
    ax.set_title("top view [m]", fontsize=9)
    fig.suptitle(f"case {i}: fell={r['fell']}, mean error {r['mean_error']:.2f} m, "
                 f"plausibility {r['plausibility']:.2f}", fontsize=10)
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=100); plt.close(fig); os.replace(tmp, path)


# ---------------------------------------------------------------- predictions and metrics
def check_predictions(data, path):
    """A predictions file: pred (N, K, T, 2), gt (N, T, 2), obs (N, To, 2), optional obs_pose
    (N, To, 24, 3), fps, optional ids (N,)."""
    missing = [k for k in ("pred", "gt", "obs", "fps") if k not in data]
    if missing:
        raise DataError(f"{path}: missing key(s) {missing}; found {sorted(data)}")
    pred, obs = data["pred"], data["obs"]
    if pred.ndim != 4 or pred.shape[-1] != 2 or len(pred) == 0:
        raise DataError(f"{path}: 'pred' has shape {pred.shape}, expected (N, K, T, 2)")
    n, _, T, _ = pred.shape
    for k, shape in (("gt", (n, T, 2)), ("obs", (n, obs.shape[1] if obs.ndim == 3 else -1, 2))):
        if data[k].shape != shape:
            raise DataError(f"{path}: '{k}' has shape {data[k].shape}, expected {shape}")
    if obs.shape[1] < 2:
        raise DataError(f"{path}: 'obs' needs at least 2 observed frames, has {obs.shape[1]}")
    if "obs_pose" in data and data["obs_pose"].shape != (n, obs.shape[1], 24, 3):
        raise DataError(f"{path}: 'obs_pose' has shape {data['obs_pose'].shape}, expected {(n, obs.shape[1], 24, 3)}")
    for k in ("pred", "gt", "obs", "obs_pose"):
        if k in data and not np.isfinite(data[k]).all():
            raise DataError(f"{path}: '{k}' holds NaN or inf")
    return data


def displacement(pred, gt):
    """Per-head errors: ade (N, K), fde (N, K), and per-step error (N, K, T)."""
    err = np.linalg.norm(pred - gt[:, None], axis=-1)
    return err.mean(-1), err[..., -1], err


def trajectory_metrics(pred, gt, keep=None):
    """ADE/FDE averaged over (kept) heads, as the seed reports them, and minADE/minFDE over them.
    keep (N, K) bool: heads that count (default all)."""
    ade, fde, _ = displacement(pred, gt)
    keep = np.ones(ade.shape, bool) if keep is None else keep
    n = keep.sum(1)
    return {"ADE": float(((ade * keep).sum(1) / n).mean()), "FDE": float(((fde * keep).sum(1) / n).mean()),
            "minADE": float(np.where(keep, ade, np.inf).min(1).mean()),
            "minFDE": float(np.where(keep, fde, np.inf).min(1).mean())}


# Motion primitives (seed Table 2): bins of speed [m/s], acceleration [m/s^2] and heading change
# rate [rad/s] (the derivative of the heading, wrapped to (-pi, pi]; the official code divides the
# heading itself by dt).
PRIMITIVE_BINS = {"speed": np.arange(0.0, 4.01, 0.25), "acceleration": np.arange(-4.0, 4.01, 0.5),
                  "heading_rate": np.linspace(-np.pi, np.pi, 17)}


def motion_primitives(traj, fps):
    """traj (..., T, 2) -> speed (..., T-1), acceleration (..., T-2), heading rate (..., T-2)."""
    step = np.diff(traj, axis=-2)
    speed = np.linalg.norm(step, axis=-1) * fps
    head = np.arctan2(step[..., 1], step[..., 0])
    dhead = np.angle(np.exp(1j * np.diff(head, axis=-1)))
    return {"speed": speed, "acceleration": np.diff(speed, axis=-1) * fps, "heading_rate": dhead * fps}


def chi_square(a, b, bins):
    """Chi-square distance 0.5 sum (p - q)^2 / (p + q) of two histograms (values clipped into
    the outer bins), each normalised to sum 1."""
    p = np.histogram(np.clip(a, bins[0], bins[-1]), bins)[0].astype(float)
    q = np.histogram(np.clip(b, bins[0], bins[-1]), bins)[0].astype(float)
    p, q = p / max(p.sum(), 1), q / max(q.sum(), 1)
    m = (p + q) > 0
    return float(0.5 * ((p[m] - q[m]) ** 2 / (p[m] + q[m])).sum())


def locoval_filter(scores, lambda_):
    """Keep heads with score >= lambda_; where none passes, keep the best-scored head.
    scores (N, K) -> keep (N, K) bool, fallback (N,) bool (the sample used the fallback)."""
    keep = scores >= lambda_
    fallback = ~keep.any(1)
    keep[fallback, np.argmax(scores[fallback], 1)] = True
    return keep, fallback


def filter_report(pred, gt, scores, lambda_):
    """Metrics with the filter at lambda_, and of the rejected heads: a fallback head is kept, so it
    is neither counted nor summed among the rejected (the official code sums it without counting)."""
    keep, fallback = locoval_filter(scores, lambda_)
    ade, fde, _ = displacement(pred, gt)
    rejected = ~keep
    r = {"lambda": float(lambda_), **trajectory_metrics(pred, gt, keep),
         "rejected_heads": int(rejected.sum()), "rejected_share": float(rejected.mean()),
         "fallback_samples": int(fallback.sum())}
    r["rejected_ADE"] = float(ade[rejected].mean()) if rejected.any() else float("nan")
    r["rejected_FDE"] = float(fde[rejected].mean()) if rejected.any() else float("nan")
    return r


def binned_ade(scores, ade, edges=np.linspace(0, 1, 11)):
    """ADE of heads per plausibility bin, with counts (seed Figs. 13/14)."""
    k = np.clip(np.digitize(scores.ravel(), edges) - 1, 0, len(edges) - 2)
    a = ade.ravel()
    return [{"bin": f"{edges[b]:.1f}-{edges[b + 1]:.1f}", "count": int((k == b).sum()),
             "ADE": float(a[k == b].mean()) if (k == b).any() else float("nan")} for b in range(len(edges) - 1)]


@dataclasses.dataclass
class MetricsConfig:
    predictions: str = "out/predictions.npz"
    locoval: str = ""                          # LocoVal checkpoint ('' = no plausibility, no filter)
    lambdas: tuple = (0.75, 0.8, 0.85)         # lambda_ sweep of the LocoVal filter
    true_fps: float = 0.0                      # the recording's real frame rate when the file's
                                               # fps is nominal (ETH/UCY `eth`: 25 / 6; README)
    figures: str = ""                          # folder for the PNG figures ('' = none)
    figure_lambda: float = 0.8                 # the filter drawn in the figures
    samples: int = 6                           # samples drawn in <figures>/samples.png
    out: str = "out/metrics.json"
    seed: int = 0


def compute_metrics(cfg):
    data = check_predictions(read_npz(cfg.predictions), cfg.predictions)
    out, scores = prediction_metrics(data, cfg.locoval, cfg.lambdas, cfg.true_fps)
    if cfg.figures:
        prediction_figures(cfg, data, scores)
    return {"predictions": cfg.predictions, **out}


def prediction_metrics(data, locoval="", lambdas=(), true_fps=0.0):
    """(metrics, scores (N, K) or None) of a checked predictions dict; with a LocoVal checkpoint
    the metrics include the plausibility, ADE per score bin and the filter at each lambda_.
    Displacement metrics do not depend on time; motion primitives and the LocoVal do: with
    `true_fps` they use the real time axis (the `eth` scene: 12 rows are 2.88 s, not 4.8 s; the
    LocoVal continues paths shorter than its 4.8 s at their last velocity)."""
    pred, gt, obs = data["pred"].astype(np.float64), data["gt"].astype(np.float64), data["obs"]
    fps = true_fps or float(data["fps"])                       # the real time axis
    ade, _, err = displacement(pred, gt)
    out = {"samples": int(len(pred)), "heads": int(pred.shape[1]),
           **trajectory_metrics(pred, gt), "per_step_error": err.mean((0, 1)).tolist()}
    full_gt = np.concatenate([obs[:, -1:], gt], 1)
    full_pred = np.concatenate([np.repeat(obs[:, None, -1:], pred.shape[1], 1), pred], 2)
    prim_gt, prim_pred = motion_primitives(full_gt, fps), motion_primitives(full_pred, fps)
    out["chi_square"] = {k: chi_square(prim_gt[k], prim_pred[k], b) for k, b in PRIMITIVE_BINS.items()}
    out["mean_speed"] = {"pred": float(prim_pred["speed"].mean()), "gt": float(prim_gt["speed"].mean())}
    if locoval:
        from common.locoval import load_locoval, score_predictions
        t = lambda a: None if a is None else torch.as_tensor(a, dtype=torch.float32)
        with torch.no_grad():
            scores = score_predictions(load_locoval(locoval), t(obs), t(pred), fps, t(data.get("obs_pose"))).numpy()
        out["plausibility_mean"] = float(scores.mean())
        out["ade_by_plausibility"] = binned_ade(scores, ade)
        out["filter"] = [filter_report(pred, gt, scores, lam) for lam in lambdas]
        return out, scores
    return out, None


def prediction_figures(cfg, data, scores):
    """PNGs in cfg.figures: per-step error (seed Fig. 9); with a LocoVal also samples with every
    head coloured by plausibility, rejected heads dashed and the last observed skeleton (Figs. 10,
    11, 15, 16), ADE per score bin with counts (Figs. 13, 14) and ADE before / after the filter (Fig. 12)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from common.skeletons import SMPL24_PARENTS
    os.makedirs(cfg.figures, exist_ok=True)
    save = lambda fig, name: (fig.tight_layout(), fig.savefig(os.path.join(cfg.figures, name), dpi=110), plt.close(fig))
    pred, gt, obs = data["pred"].astype(np.float64), data["gt"].astype(np.float64), data["obs"]
    ade, _, err = displacement(pred, gt)
    fps = float(data["fps"])
    fig, ax = plt.subplots(figsize=(5, 3.2))
    steps = np.arange(1, err.shape[-1] + 1)
    ax.bar(steps / fps, err.mean((0, 1)), width=0.8 / fps, label="mean over heads")
    ax.bar(steps / fps, err.min(1).mean(0), width=0.4 / fps, label="best head")
    ax.set_xlabel("future time [s]"); ax.set_ylabel("displacement error [m]"); ax.legend(fontsize=8)
    ax.set_title(f"per-step error, {len(pred)} samples x {pred.shape[1]} heads", fontsize=9)
    save(fig, "per_step_error.png")
    if scores is None:
        return
    lam = cfg.figure_lambda
    keep, _ = locoval_filter(scores, lam)
    fig, ax = plt.subplots(figsize=(5, 3.2))
    bins = binned_ade(scores, ade)
    x = np.arange(len(bins))
    ax.bar(x, [b["ADE"] for b in bins])
    for i, b in enumerate(bins):
        ax.text(i, 0, str(b["count"]), ha="center", va="bottom", fontsize=7, color="w" if b["count"] else "k")
    ax.set_xticks(x, [b["bin"] for b in bins], rotation=45, fontsize=7)
    ax.set_xlabel("LocoVal score of the head"); ax.set_ylabel("ADE [m]"); ax.set_title("ADE per plausibility bin (counts in bars)", fontsize=9)
    save(fig, "ade_by_score.png")
    fig, ax = plt.subplots(figsize=(4.5, 3.4))
    kept_mean = (ade * keep).sum(1) / keep.sum(1)
    ax.boxplot([ade.mean(1), kept_mean], showfliers=False)
    ax.set_xticks([1, 2], ["all heads", f"filtered (lambda_ = {lam:g})"])
    ax.set_ylabel("ADE over heads per sample [m]"); ax.set_title("LocoVal filter", fontsize=9)
    save(fig, "ade_filter_box.png")
    rng = np.random.default_rng(cfg.seed)
    idx = rng.choice(len(pred), min(cfg.samples, len(pred)), replace=False)
    cols = 3
    rows = int(np.ceil(len(idx) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3.8 * rows), squeeze=False)
    cmap = plt.get_cmap("viridis")
    for ax, i in zip(axes.ravel(), idx):
        o = obs[i]
        ax.plot(*o.T, "o-", c="k", ms=3, label="observed")
        ax.plot(*np.r_[o[-1:], gt[i]].T, "o-", c="tab:red", ms=3, label="ground truth")
        for k in np.argsort(scores[i]):
            ax.plot(*np.r_[o[-1:], pred[i, k]].T, "-" if keep[i, k] else "--", c=cmap(scores[i, k]), lw=1)
        if "obs_pose" in data:                      # the last observed skeleton, side view (inset)
            j = data["obs_pose"][i, -1]
            fwd = o[-1] - o[-2]
            fwd = fwd / np.linalg.norm(fwd) if np.linalg.norm(fwd) > 1e-6 else np.array([1.0, 0.0])
            side = np.stack([j[:, :2] @ fwd, j[:, 2]], -1)
            inset = ax.inset_axes([0.0, 0.62, 0.22, 0.38])
            for c, par in enumerate(SMPL24_PARENTS):
                if par >= 0:
                    inset.plot(*np.stack([side[c], side[par]]).T, c="tab:gray", lw=1.2)
            inset.set_aspect("equal"); inset.set_xticks([]); inset.set_yticks([])
            inset.set_title("last pose", fontsize=6, pad=1)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"{data['ids'][i] if 'ids' in data else i}: best score {scores[i].max():.2f}", fontsize=8)
    for ax in axes.ravel()[len(idx):]:
        ax.axis("off")
    axes[0, 0].legend(fontsize=7, loc="lower right")
    fig.colorbar(plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, 1)), ax=axes.ravel().tolist(),
                 label=f"LocoVal score (dashed: rejected at lambda_ = {lam:g})", shrink=0.8)
    fig.savefig(os.path.join(cfg.figures, "samples.png"), dpi=110); plt.close(fig)


@dataclasses.dataclass
class TableConfig:
    metrics: tuple = ()                        # metrics JSON files (evaluate.py metrics), one per row
    names: tuple = ()                          # their row names (default: the file names)
    title: str = ""
    row_label: str = "scene"                   # the first column's name
    kind: str = "filter"                       # filter (per lambda_) | motion (speed, chi-square)
    mean: bool = True                          # add the mean over the files
    out: str = "out/table.md"
    seed: int = 0


FILTER_KEYS = ["ADE", "FDE", "minADE", "minFDE", "rejected_ADE", "rejected_FDE", "rejected_share"]


def table_rows(r, kind):
    """[(setting, values)] of one metrics file: per filter lambda_ (kind 'filter'), or one row of
    displacement, mean step speed, motion-primitive chi-square and plausibility (kind 'motion')."""
    if kind == "motion":
        return [("", [r[k] for k in FILTER_KEYS[:4]] + [r["mean_speed"]["pred"], r["mean_speed"]["gt"]]
                 + [r["chi_square"][k] for k in PRIMITIVE_BINS] + [r.get("plausibility_mean", np.nan)])]
    return [("no filter", [r[k] for k in FILTER_KEYS[:4]] + [np.nan] * 3)] + [
        (f"filter λ={fr['lambda']:g}", [fr[k] for k in FILTER_KEYS]) for fr in r.get("filter", [])]


def metrics_table(cfg):
    """Markdown of metrics files (evaluate.py metrics). kind 'filter': per name, ADE/FDE and
    minADE/minFDE, then per lambda_ of the filter the same with the filter and the rejected heads'
    ADE/FDE (seed Table 14 shape); kind 'motion': per name, displacement, mean step speed of the
    heads and the ground truth, chi-square of the motion primitives, mean LocoVal score. Files that
    share a name are seeds of one row: mean ± std over them; the `mean` row averages the names per
    seed first."""
    if not cfg.metrics:
        raise DataError("table: give --metrics [a.json, b.json, ...]")
    if cfg.kind not in ("filter", "motion"):
        raise DataError(f"table: unknown kind '{cfg.kind}' (filter, motion)")
    rows = []
    for path in cfg.metrics:
        if not os.path.isfile(path):
            raise DataError(f"{path}: metrics file not found")
        with open(path) as f:
            rows.append(json.load(f))
    names = list(cfg.names) or [os.path.basename(p).split(".")[0] for p in cfg.metrics]
    if len(names) != len(rows):
        raise DataError(f"table: {len(names)} names for {len(rows)} metrics files")
    groups = {}                                           # name -> [rows of each seed]
    for name, r in zip(names, rows):
        groups.setdefault(name, []).append(table_rows(r, cfg.kind))
    labels = [s for s, _ in next(iter(groups.values()))[0]]
    if any([s for s, _ in f] != labels for g in groups.values() for f in g):
        raise DataError("table: the metrics files were made with different filter lambdas")
    values = {n: np.array([[v for _, v in f] for f in g], float) for n, g in groups.items()}  # (S, rows, cols)
    seeds = {len(v) for v in values.values()}
    if cfg.mean and len(values) > 1 and len(seeds) == 1:
        values["mean"] = np.mean(list(values.values()), 0)   # per seed, the mean over names
    spread = max(len(v) for v in values.values()) > 1
    if cfg.kind == "motion":
        head = (f"| {cfg.row_label} | ADE | FDE | minADE | minFDE | head speed [m/s] | ground-truth speed [m/s] "
                "| χ² speed | χ² acceleration | χ² heading rate | mean LocoVal score |")
        percent = []
    else:
        head = (f"| {cfg.row_label} | setting | ADE | FDE | minADE | minFDE | rejected ADE | rejected FDE "
                "| rejected heads |")
        percent = [6]
    lines = ([cfg.title, ""] if cfg.title else []) + [head, "|" + " --- |" * head.count(" |")]

    def fmt(m, s, pct=False):
        if np.isnan(m):
            return "—"
        k, digits, unit = (100, 1, " %") if pct else (1, 3, "")
        return f"{k * m:.{digits}f}" + (f" ± {k * s:.{digits}f}" if spread else "") + unit
    with warnings.catch_warnings():                       # all-NaN columns (no rejected heads)
        warnings.simplefilter("ignore", RuntimeWarning)
        for name, v in values.items():
            m, s = np.nanmean(v, 0), np.nanstd(v, 0)      # (rows, cols)
            for i, setting in enumerate(labels):
                cells = [fmt(m[i, j], s[i, j], j in percent) for j in range(m.shape[1])]
                lines.append(f"| {name} | " + (f"{setting} | " if setting else "") + " | ".join(cells) + " |")
    if spread:
        lines += ["", f"Mean ± std over {'/'.join(str(n) for n in sorted(seeds))} seeds per row."]
    return "\n".join(lines) + "\n"


@dataclasses.dataclass
class HTPConfig:
    checkpoint: str = "out/htp.pt"
    data: str = ""                             # '' = the data the checkpoint was trained on
    split: str = "test"
    out: str = "out/predictions.npz"
    seed: int = 0


def htp_predictions(cfg):
    """A predictions file of a train_htp.py checkpoint on one split of its (or other) data."""
    from common.htp import load_htp, load_windows, predict
    model, ck = load_htp(cfg.checkpoint)
    c = ck["config"]
    w = load_windows(cfg.data or c["data"], cfg.split, c["obs_len"], c["pred_len"], c["fps"], c["format"])
    seen = slice(-c["obs_frames"], None)                       # what the predictor saw
    out = {"pred": predict(model, w, c["obs_frames"]), "gt": w["pred"], "obs": w["obs"][:, seen],
           "fps": np.float64(c["fps"]),
           "ids": np.array([f"{s}/{p}/{f}" for s, p, f in zip(w["scene"], w["person"], w["start_frame"])])}
    if "obs_pose" in w:
        out["obs_pose"] = w["obs_pose"][:, seen]
    return out


@dataclasses.dataclass
class ScoreConfig:
    checkpoint: str = "checkpoints/locoval_traj_vel.pt"
    cases: str = "out/cases.npz"
    out: str = "out/scores.npz"
    seed: int = 0


def score_cases(cfg):
    """plausibility (N,) of every case by the LocoVal; its variant says which inputs it needs."""
    from common.locoval import load_locoval
    model = load_locoval(cfg.checkpoint)
    cases = check_cases(read_npz(cfg.cases), cfg.cases)
    need = {"traj_vel": ["velocity"], "traj_vel_pose": ["velocity", "pose"]}.get(model.variant, [])
    missing = [k for k in need if k not in cases]
    if missing:
        raise DataError(f"{cfg.cases}: the '{model.variant}' LocoVal needs {missing}, which the case file lacks")
    t = lambda k: torch.as_tensor(cases[k], dtype=torch.float32) if k in cases else None
    with torch.no_grad():
        p = model(t("trajectory"), t("velocity") if need else None, t("pose") if "pose" in need else None)
    return {"plausibility": p.numpy()}


def summary(out):
    return {"cases": int(len(out["fell"])), "success_rate": float(out["success"].mean()),
            "no_fall_rate": float(1 - out["fell"].mean()), "mean_error_m": float(out["mean_error"].mean()),
            "mean_plausibility": float(out["plausibility"].mean())}


# ---------------------------------------------------------------- main
def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    subs = {"cases": CasesConfig, "locomotion": LocomotionConfig, "score": ScoreConfig,
            "metrics": MetricsConfig, "htp": HTPConfig, "table": TableConfig}
    if not argv or argv[0] not in subs:
        raise SystemExit(f"usage: python evaluate.py {{{','.join(subs)}}} [--key value ...]\n\n{__doc__}")
    sub, rest = argv[0], argv[1:]
    cfg = load_config(subs[sub], rest, f"evaluate.py {sub}", f"configs/evaluate_{sub}.yaml")
    seed_everything(cfg.seed)
    if sub == "cases":
        out = build_cases(cfg)
        atomic_save_npz(cfg.out, **out)
        save_config(cfg, cfg.out)
        t = out["trajectory"]
        speeds = np.array([mean_speed(x) for x in t])
        print(f"evaluate cases: {len(t)} cases ({cfg.source}) -> {cfg.out}; mean speed "
              f"{speeds.mean():.2f} m/s (5-95 %: {np.percentile(speeds, 5):.2f}-{np.percentile(speeds, 95):.2f})")
        return out
    if sub == "metrics":
        out = compute_metrics(cfg)
        atomic_write_text(cfg.out, json.dumps(out, indent=1))
        save_config(cfg, cfg.out)
        print(f"evaluate metrics: {out['samples']} samples x {out['heads']} heads: ADE {out['ADE']:.3f} "
              f"FDE {out['FDE']:.3f} minADE {out['minADE']:.3f} minFDE {out['minFDE']:.3f}")
        for r in out.get("filter", []):
            print(f"  LocoVal filter lambda {r['lambda']:.2f}: ADE {r['ADE']:.3f} FDE {r['FDE']:.3f} "
                  f"minADE {r['minADE']:.3f} minFDE {r['minFDE']:.3f}; rejected {r['rejected_heads']} heads "
                  f"(ADE {r['rejected_ADE']:.3f}, FDE {r['rejected_FDE']:.3f})")
        return out
    if sub == "table":
        out = metrics_table(cfg)
        atomic_write_text(cfg.out, out)
        save_config(cfg, cfg.out)
        print(out)
        return out
    if sub == "htp":
        out = htp_predictions(cfg)
        atomic_save_npz(cfg.out, **out)
        save_config(cfg, cfg.out)
        print(f"evaluate htp: {out['pred'].shape[0]} windows x {out['pred'].shape[1]} heads -> {cfg.out}")
        return out
    if sub == "score":
        out = score_cases(cfg)
        atomic_save_npz(cfg.out, **out)
        save_config(cfg, cfg.out)
        print(f"evaluate score: {len(out['plausibility'])} cases, mean plausibility "
              f"{out['plausibility'].mean():.3f} -> {cfg.out}")
        return out
    out = evaluate_locomotion(cfg)
    atomic_save_npz(cfg.out, **out)
    s = {"checkpoint": cfg.checkpoint, "case_file": cfg.cases, **summary(out)}
    atomic_write_text(cfg.out + ".summary.json", json.dumps(s, indent=1))
    save_config(cfg, cfg.out)
    if cfg.film >= 0:
        film(cfg, cfg.out + ".film.png")
    print(f"evaluate locomotion: {s['cases']} cases of {cfg.cases}: success {100 * s['success_rate']:.1f} %, "
          f"no fall {100 * s['no_fall_rate']:.1f} %, mean error {s['mean_error_m']:.2f} m, "
          f"mean plausibility {s['mean_plausibility']:.2f} -> {cfg.out}")
    return s


if __name__ == "__main__":
    try:
        main()
    except DataError as e:
        raise SystemExit(f"evaluate: error: {e}")
