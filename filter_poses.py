"""Stage A.3: filter implausible SMPL-24 poses before they teach the humanoid or the LocoVal.

Reads   a poses .npz (convert_poses.py output, schema POSES); optionally an action-label file.
Writes  <out>               the same poses file with removed_rule / removed_consistency /
                            removed_action flags and pose_valid cleared where a filter removed
                            the pose (the trajectory rows stay: only the pose is dropped)
        <out>.report.json   % of poses removed per split and per filter
        <figure>            PCA of kept vs removed poses per split (seed Fig. 8)
        <out>.config.yaml

Filters (seed A.3), each switchable, applied per split to rows whose pose is valid:
  rule         head above both knees and the pelvis; pelvis above both ankles and below both
               shoulders; "above" means by at least `rule_margin` metres (0 = plain comparison)
  consistency  per person sequence, each pose aligned to its own heading: the L2 distance of
               each joint from its centred moving average (window `window` frames), z-scored per
               joint over the sequence; remove the pose where at least `min_joints` joints have a
               z-score above `z_threshold` (min_joints = 1 is the literal per-joint rule; 3 keeps
               the normal swing of arms and legs at 2.5 fps from removing clean poses).
               Causal on val/test (CAUSAL_SPLITS), so that an observed frame's pose_valid never
               depends on later frames: the trailing moving average (the `window` frames ending
               at t) and the z-score against the frames seen so far, t included,
                   z_t = (d_t - mean(d_0..d_t)) / std(d_0..d_t);
               a sequence's first 2 frames are kept (as sequences under 3 frames are on train),
               and with n frames seen z <= sqrt(n - 1), so z_threshold 2 keeps the first 5.
               Train keeps the centred window and the whole-sequence z-score.
  action       remove poses whose action label is not locomotion (`locomotion_actions`); labels
               from `actions` (CSV with header scene,person,frame,action, an empty frame meaning
               the whole track; or a JSON list of such objects) or the file's own `action` column
"""
import csv
import dataclasses
import json
import os

import numpy as np

from common.config import load_config, save_config
from common.io import DataError, atomic_write_text, seed_everything
from common.readers import CAUSAL_SPLITS
from common.schema import load, save
from common.skeletons import IDX, heading_aligned

FILTERS = ("rule", "consistency", "action")


@dataclasses.dataclass
class Config:
    input: str = "out/demo_poses.npz"         # poses .npz to filter (convert_poses.py output)
    out: str = "out/demo_poses_filtered.npz"  # the filtered poses .npz (+ .report.json, .config.yaml)
    figure: str = "out/demo_filter_pca.png"   # '' = no figure
    filters: tuple = FILTERS                  # the filters to apply: rule, consistency, action
    actions: str = "demo/demo_actions.csv"    # '' = use the file's own action column, if any
    locomotion_actions: tuple = ("walking", "standing", "running", "jogging")  # action labels kept
    rule_margin: float = 0.1                  # m: "above" in the rule filter means by at least this
    window: int = 5                           # frames of the consistency filter's centred moving average
    z_threshold: float = 2.0                  # a joint is inconsistent above this z-score
    min_joints: int = 3                       # a pose is removed when this many joints are inconsistent
    seed: int = 0                             # random seed (the PCA figure's subsample)


def rule_filter(pose, m):
    """pose (N, 24, 3) pelvis-relative -> removed (N,) bool."""
    z = pose[..., 2]
    head, pelvis = z[:, IDX["head"]], z[:, IDX["pelvis"]]
    ok = ((head > z[:, IDX["left_knee"]] + m) & (head > z[:, IDX["right_knee"]] + m)
          & (head > pelvis + m)
          & (pelvis > z[:, IDX["left_ankle"]] + m) & (pelvis > z[:, IDX["right_ankle"]] + m)
          & (pelvis < z[:, IDX["left_shoulder"]] - m) & (pelvis < z[:, IDX["right_shoulder"]] - m))
    return ~ok


def consistency_filter(pose, person, frame, window, z_threshold, min_joints, causal=False):
    """Rows of one split, sorted by (person, frame) -> removed (N,) bool.
    causal (val/test): trailing window and the z-score against the frames seen so far."""
    aligned = heading_aligned(pose)
    removed = np.zeros(len(pose), bool)
    half = window // 2
    for p in np.unique(person):
        idx = np.flatnonzero(person == p)
        if len(idx) < 3 and not causal:
            continue
        f, a = frame[idx], aligned[idx]
        dist = np.empty((len(idx), 24))                  # (T, 24) distance from moving average
        for k in range(len(idx)):                        # same sequence; trailing or centred window
            near = (f <= f[k]) & (f > f[k] - window) if causal else np.abs(f - f[k]) <= half
            dist[k] = np.linalg.norm(a[k] - a[near].mean(0), axis=-1)
        if causal:   # z-score of each joint against the frames seen so far; first 2 frames kept
            z = np.zeros_like(dist)
            for k in range(2, len(idx)):
                seen = dist[:k + 1]
                z[k] = (dist[k] - seen.mean(0)) / (seen.std(0) + 1e-9)
        else:        # z-score of each joint over the sequence
            z = (dist - dist.mean(0)) / (dist.std(0) + 1e-9)
        removed[idx] = (z > z_threshold).sum(1) >= min_joints
    return removed


def read_actions(path):
    """Action labels -> {(scene, person, frame or None): action}."""
    if not os.path.isfile(path):
        raise DataError(f"{path}: action label file not found")
    try:
        if path.endswith(".json"):
            with open(path) as f:
                items = json.load(f)
        else:
            with open(path, newline="") as f:
                items = list(csv.DictReader(f))
        labels = {}
        for it in items:
            frame = it.get("frame")
            frame = None if frame in (None, "") else int(frame)
            labels[(str(it["scene"]), int(it["person"]), frame)] = str(it["action"])
    except (KeyError, ValueError, TypeError, json.JSONDecodeError) as e:
        raise DataError(f"{path}: expected columns scene, person, frame, action ({e})") from None
    if not labels:
        raise DataError(f"{path}: no action labels")
    return labels


def action_filter(data, labels, locomotion):
    removed = np.zeros(len(data["person"]), bool)
    for i, (s, p, f) in enumerate(zip(data["scene"], data["person"], data["frame"])):
        a = labels.get((str(s), int(p), int(f)), labels.get((str(s), int(p), None)))
        removed[i] = a is not None and a not in locomotion
    return removed


def pca_figure(data, removed, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    splits = [s for s in ("train", "val", "test") if (data["split"] == s).any()]
    fig, axes = plt.subplots(1, len(splits), figsize=(5 * len(splits), 4.5), squeeze=False)
    x = heading_aligned(data["pose"]).reshape(len(data["pose"]), -1)
    gone = np.zeros(len(x), bool)
    for r in removed.values():
        gone |= r
    kept = data["pose_valid_in"] & ~gone
    mean = x[kept].mean(0)                   # PCA basis of the kept poses; removed ones projected
    basis = np.linalg.svd(x[kept] - mean, full_matrices=False)[2][:2]
    y = (x - mean) @ basis.T
    style = {"consistency": ("tab:orange", 10), "action": ("tab:blue", 10), "rule": ("tab:red", 16)}
    for ax, split in zip(axes[0], splits):
        m = data["split"] == split
        ax.scatter(*y[m & kept].T, s=4, c="0.6", label=f"kept ({(m & kept).sum()})")
        for name in [n for n in style if n in removed]:          # rule drawn last, on top
            sel = m & removed[name]
            ax.scatter(*y[sel].T, s=style[name][1], c=style[name][0],
                       label=f"removed: {name} ({sel.sum()})")
        ax.set_title(f"{split}: PCA of heading-aligned poses")
        ax.set_xlabel("PC 1"); ax.set_ylabel("PC 2")
        ax.legend(fontsize=8, markerscale=2)
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


def main(argv=None):
    cfg = load_config(Config, argv, __doc__.splitlines()[0], "configs/filter_poses.yaml")
    seed_everything(cfg.seed)
    unknown = set(cfg.filters) - set(FILTERS)
    if unknown:
        raise DataError(f"unknown filter(s) {sorted(unknown)}; known: {list(FILTERS)}")
    data = load(cfg.input, "poses")
    valid = data["pose_valid"].copy()
    splits = [s for s in ("train", "val", "test") if (data["split"] == s).any()]
    for s in np.unique(data["split"]):
        if s not in splits:
            raise DataError(f"{cfg.input}: unknown split '{s}' (train, val, test)")
        if not (valid & (data["split"] == s)).any():
            raise DataError(f"{cfg.input}: split '{s}' has no valid pose to filter")

    removed = {}
    if "rule" in cfg.filters:
        removed["rule"] = rule_filter(data["pose"], cfg.rule_margin) & valid
    if "consistency" in cfg.filters:
        r = np.zeros(len(valid), bool)
        for s in splits:     # per split, per person sequence; val/test causal
            rows = np.flatnonzero(valid & (data["split"] == s))
            r[rows] = consistency_filter(data["pose"][rows], data["person"][rows],
                                         data["frame"][rows], cfg.window, cfg.z_threshold,
                                         cfg.min_joints, causal=s in CAUSAL_SPLITS)
        removed["consistency"] = r
    if "action" in cfg.filters:
        if cfg.actions:
            labels = read_actions(cfg.actions)
        elif "action" in data:
            labels = {(str(s), int(p), int(f)): str(a) for s, p, f, a in
                      zip(data["scene"], data["person"], data["frame"], data["action"])}
        else:
            labels = None
            print("filter_poses: no action labels given and none in the file: action filter skipped")
        if labels is not None:
            removed["action"] = action_filter(data, labels, set(cfg.locomotion_actions)) & valid

    out = dict(data)
    gone = np.zeros(len(valid), bool)
    for name, r in removed.items():
        out[f"removed_{name}"] = r
        gone |= r
    out["pose_valid"] = valid & ~gone
    report = {"input": cfg.input, "filters": list(removed), "per_split": {}}
    for s in splits:
        m = valid & (data["split"] == s)
        n = int(m.sum())
        report["per_split"][s] = {"poses": n,
                                  **{f"removed_{k}_pct": 100.0 * (r & m).sum() / n for k, r in removed.items()},
                                  "removed_total_pct": 100.0 * (gone & m).sum() / n}
    save(cfg.out, out, "poses")
    atomic_write_text(cfg.out + ".report.json", json.dumps(report, indent=1))
    save_config(cfg, cfg.out)
    if cfg.figure:
        pca_figure({**data, "pose_valid_in": valid}, removed, cfg.figure)
    print(f"filter_poses: {cfg.input} -> {cfg.out}" + (f", figure {cfg.figure}" if cfg.figure else ""))
    print(f"  {'split':6s} {'poses':>6s} " + " ".join(f"{k:>12s}" for k in removed) + f" {'total':>8s}")
    for s, r in report["per_split"].items():
        print(f"  {s:6s} {r['poses']:6d} " + " ".join(f"{r[f'removed_{k}_pct']:11.1f}%" for k in removed)
              + f" {r['removed_total_pct']:7.1f}%")
    return report


if __name__ == "__main__":
    try:
        main()
    except DataError as e:
        raise SystemExit(f"filter_poses: error: {e}")
