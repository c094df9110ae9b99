"""Case files: the paths a humanoid is asked to follow (evaluate.py cases / locomotion / score,
train_locoval.py).

Case file (npz): `trajectory` (N, 13, 2) future root positions at 2.5 fps over 4.8 s, point 0 =
the current position, metres, any world yaw; optional `velocity` (N, 2) root velocity at t = 0
[m/s]; optional `pose` (N, 24, 3) SMPL-24 joints relative to the pelvis, z up; optional `scene` (N,).
Built from the trajectory generator (speed / turn ranges, x `scale` for impossible paths), from
ETH/UCY or any tracks' windows (the 4.8 s future after each observed window; ETH/UCY by `role`:
whole recordings, RECORDING_ROLES), or from a predictor's heads (a predictions file,
common/metrics.py); `zigzag` adds sideways jitter no walker can follow.
"""
import dataclasses
import os

import numpy as np
import torch

from common.io import DataError, read_npz
from common.trajectories import FPS, POINTS, GeneratorConfig, generate, heading_change, mean_speed, sideways, zigzag

ETH_UCY_OBS = 8           # observed frames of an ETH/UCY window (the standard 8 + 12 protocol) ...
TRACKS_OBS = 9            # ... and of a tracks / poses file's window (the demo's 9 + 12)
FUTURE = POINTS - 1       # predicted frames: 12 at 2.5 fps = 4.8 s

# One role per ETH/UCY recording for the stages that learn from real paths (the humanoid, the
# LocoVal). In the Social-GAN layout each <recording>_train.txt / _val.txt is a portion of a
# recording that is another scene's test file, so a split-based "validation" would hold test
# futures; here a recording is read whole (its test file, or its _train and _val portions) and
# belongs to one role only. The HTP stage keeps the literature's leave-one-scene-out splits.
RECORDING_ROLES = {
    "train": ("crowds_zara03", "uni_examples"),
    "val": ("students003", "biwi_eth"),
    "test": ("biwi_hotel", "students001", "crowds_zara01", "crowds_zara02"),
}
# The real frame rate of a recording whose rows are not 0.4 s apart: biwi_eth's frame ids step by
# 10 where its annotation steps by 6 (../shared/data/README.md), so its rows are 0.24 s apart.
TRUE_FPS = {"biwi_eth": FPS * 10 / 6}


def recording_files(root, recording):
    """The Social-GAN files that together hold one whole recording under an ETH/UCY root: its test
    file <recording>.txt, else its <recording>_train.txt and _val.txt portions (each read once,
    though every leave-one-out folder repeats them)."""
    found = {}
    for d, _, files in sorted(os.walk(root)):
        for f in sorted(files):
            if f in (f"{recording}.txt", f"{recording}_train.txt", f"{recording}_val.txt"):
                found.setdefault(f, os.path.join(d, f))
    whole = found.get(f"{recording}.txt")
    parts = [found[f] for f in (f"{recording}_train.txt", f"{recording}_val.txt") if f in found]
    if whole is None and len(parts) < 2:
        raise DataError(f"{root}: recording '{recording}' not found (neither {recording}.txt nor both "
                        f"{recording}_train.txt and {recording}_val.txt)")
    return [whole] if whole else parts


def role_futures(root, role, obs_len=ETH_UCY_OBS):
    """Every 4.8 s future of the recordings with `role` (RECORDING_ROLES) after `obs_len` observed
    rows (a whole observed window, as the HTP windows), on each recording's real time axis:
    trajectory (N, 13, 2) at 2.5 fps (point 0 = the last observed position; linearly resampled
    when the rows are not 0.4 s apart), velocity (N, 2) [m/s] from the last two observed rows,
    scene (N,) the recording."""
    from common.readers import read_eth_ucy
    from common.windows import build_windows
    if role not in RECORDING_ROLES:
        raise DataError(f"unknown role '{role}' ({', '.join(RECORDING_ROLES)})")
    out = {k: [] for k in ("trajectory", "velocity", "scene")}
    for rec in RECORDING_ROLES[role]:
        fps = TRUE_FPS.get(rec, FPS)
        rows = int(round((POINTS - 1) / FPS * fps))                  # future rows in 4.8 s (eth: 20)
        for path in recording_files(root, rec):
            w = build_windows(read_eth_ucy(path, fps=fps), obs_len, rows, fps, path=path)
            full = np.concatenate([w["obs"][:, -1:], w["pred"]], 1).astype(np.float64)   # (N, rows + 1, 2)
            at = np.arange(POINTS) * fps / FPS                        # rows at 0, 0.4, ..., 4.8 s
            lo = np.minimum(np.floor(at).astype(int), rows - 1)
            a = (at - lo)[:, None]
            out["trajectory"].append(full[:, lo] * (1 - a) + full[:, lo + 1] * a)   # (N, 13, 2)
            out["velocity"].append((w["obs"][:, -1] - w["obs"][:, -2]).astype(np.float64) * fps)
            out["scene"].append(np.full(len(w["obs"]), rec))
    return {k: np.concatenate(v) for k, v in out.items()}


def check_cases(data, path):
    """The case file `data` read from `path`, checked (keys, shapes, finite); else a DataError."""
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
    source: str = "generator"        # where the paths come from: generator | eth_ucy | tracks | predictions
    data: str = ""                   # eth_ucy root folder, a tracks/poses .npz, or a predictions .npz
    role: str = ""                   # eth_ucy: the recordings of a role (train | val | test: RECORDING_ROLES,
                                     # whole recordings, eth on its real time axis); '' = scenes + split
    scenes: tuple = ("hotel", "univ", "zara1", "zara2")  # eth_ucy without role: leave-one-out folders read
    split: str = "test"              # eth_ucy without role / tracks: the split whose windows become cases
    max_per_scene: int = 500         # random subset of each scene's windows (0 = all)
    n: int = 200                     # generator cases; predictions: random heads (0 = all)
    speed_min: float = 0.3           # generator: slowest accepted mean speed [m/s] ...
    speed_max: float = 2.0           # ... and fastest [m/s]
    max_turn_deg: float = 90.0       # generator: accepted heading change over 4.8 s
    scale: float = 1.0               # multiply every displacement (4 = four times faster)
    zigzag: float = 0.0              # then offset alternate points (0.4 s apart) sideways by +- this [m]:
                                     # jitter no walker can follow (0 = none)
    out: str = "out/cases.npz"       # the case file written
    seed: int = 0                    # random seed (generated paths, subsets)


def build_cases(cfg):
    """The arrays of a case file (trajectory, velocity, optional pose and scene) from cfg.source."""
    if cfg.role and cfg.source != "eth_ucy":
        raise DataError(f"role '{cfg.role}' is for --source eth_ucy, not '{cfg.source}'")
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
    elif cfg.source == "eth_ucy" and cfg.role:
        f = role_futures(cfg.data, cfg.role)
        keep = []                                                   # a random subset of each recording's
        for rec in RECORDING_ROLES[cfg.role]:
            idx = np.flatnonzero(f["scene"] == rec)
            if cfg.max_per_scene and len(idx) > cfg.max_per_scene:
                idx = np.sort(rng.choice(idx, cfg.max_per_scene, replace=False))
            keep.append(idx)
        out = {k: f[k][np.concatenate(keep)] for k in ("trajectory", "velocity", "scene")}
    elif cfg.source in ("eth_ucy", "tracks"):
        from common.readers import read_eth_ucy, read_source
        from common.windows import build_windows
        parts = []
        if cfg.source == "eth_ucy":
            seen = set()     # train / val folders of the leave-one-out splits repeat the other scenes' files
            for scene in cfg.scenes:
                folder = os.path.join(cfg.data, scene, cfg.split)
                w = build_windows(read_eth_ucy(folder, cfg.split), ETH_UCY_OBS, FUTURE, FPS, path=folder)
                keep = np.flatnonzero(~np.isin(w["scene"], list(seen)))
                seen.update(np.unique(w["scene"]).tolist())
                if cfg.max_per_scene and len(keep) > cfg.max_per_scene:
                    keep = np.sort(rng.choice(keep, cfg.max_per_scene, replace=False))
                parts.append({k: w[k][keep] for k in ("obs", "pred", "scene")})
        else:
            w = build_windows(read_source(cfg.data), TRACKS_OBS, FUTURE, FPS, split=cfg.split, path=cfg.data)
            parts.append({k: w[k] for k in ("obs", "pred", "scene", "obs_pose", "obs_pose_valid") if k in w})
        cat = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
        traj = np.concatenate([cat["obs"][:, -1:], cat["pred"]], 1).astype(np.float64)
        out = {"trajectory": traj, "velocity": (cat["obs"][:, -1] - cat["obs"][:, -2]) * FPS,
               "scene": cat["scene"]}
        if "obs_pose" in cat and cat["obs_pose_valid"][:, -1].all():
            out["pose"] = cat["obs_pose"][:, -1]
    elif cfg.source == "predictions":        # a predictor's heads as cases (hard negatives, train_locoval)
        from common.locoval import inputs_from_predictions
        from common.metrics import check_predictions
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
    if cfg.zigzag:
        out["trajectory"] = zigzag(out["trajectory"], sideways(out["trajectory"]), cfg.zigzag)
    return check_cases(out, cfg.out)
