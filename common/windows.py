"""Tracks (or poses) -> windows of obs + pred frames at a given fps (schema WINDOWS).

A window is one primary person seen for `obs_len` frames and predicted for `pred_len` frames, all
present at the target fps (9 + 12 at 2.5 fps for JTA/JRDB/demo, 8 + 12 for ETH/UCY). Neighbours
are chosen from observed frames only: people of the same scene present at the last observed
frame, nearest first there, with their positions in the observed frames. Nothing from a future
frame enters any input of a window except `pred`.
"""
from collections import defaultdict

import numpy as np

from common.io import DataError
from common.schema import check


def build_windows(tracks, obs_len, pred_len, fps, stride=1, max_neighbours=8, split=None,
                  path="<tracks>"):
    """tracks: a tracks or poses dict. stride: window start step, in target frames."""
    step_f = float(tracks["fps"]) / fps
    step = int(round(step_f))
    if step < 1 or abs(step_f - step) > 1e-3 * step_f:
        raise DataError(f"{path}: tracks at {float(tracks['fps']):g} fps cannot be sampled at "
                        f"{fps:g} fps (needs an integer frame step, got {step_f:.4f})")
    length = obs_len + pred_len
    rows = {}                                   # (person, frame) -> row
    at = defaultdict(list)                      # (scene, frame) -> rows present
    for i, (p, f, s) in enumerate(zip(tracks["person"], tracks["frame"], tracks["scene"])):
        rows[(p, f)] = i
        at[(s, f)].append(i)
    has_pose = "pose" in tracks
    out = defaultdict(list)
    for person in np.unique(tracks["person"]):
        idx = np.flatnonzero(tracks["person"] == person)
        if split is not None and tracks["split"][idx[0]] != split:
            continue
        frames = tracks["frame"][idx]
        for start in frames:
            if (start - frames[0]) % (step * stride):
                continue
            want = start + step * np.arange(length)
            r = [rows.get((person, f)) for f in want]
            if any(v is None for v in r):
                continue
            r = np.array(r)
            obs_rows = r[:obs_len]
            last = obs_rows[-1]
            others = [j for j in at[(tracks["scene"][last], want[obs_len - 1])]
                      if tracks["person"][j] != person]
            d = [np.linalg.norm(tracks["root"][j] - tracks["root"][last]) for j in others]
            chosen = [tracks["person"][others[k]] for k in np.argsort(d)[:max_neighbours]]
            nb = np.zeros((max_neighbours, obs_len, 2), np.float32)
            nb_valid = np.zeros((max_neighbours, obs_len), bool)
            for m, q in enumerate(chosen):
                for t, f in enumerate(want[:obs_len]):
                    j = rows.get((q, f))
                    if j is not None:
                        nb[m, t], nb_valid[m, t] = tracks["root"][j], True
            out["obs"].append(tracks["root"][obs_rows])
            out["pred"].append(tracks["root"][r[obs_len:]])
            out["neighbours"].append(nb)
            out["neighbours_valid"].append(nb_valid)
            out["person"].append(person)
            out["start_frame"].append(start)
            out["scene"].append(tracks["scene"][last])
            out["split"].append(tracks["split"][last])
            if has_pose:
                out["obs_pose"].append(tracks["pose"][obs_rows])
                out["obs_pose_valid"].append(tracks["pose_valid"][obs_rows])
    if not out:
        raise DataError(f"{path}: no person has {length} consecutive frames at {fps:g} fps"
                        + (f" in split '{split}'" if split else ""))
    w = {k: np.asarray(v) for k, v in out.items()}
    for k in ("obs", "pred", "neighbours", "obs_pose"):
        if k in w:
            w[k] = w[k].astype(np.float32)
    w["person"] = w["person"].astype(np.int64)
    w["start_frame"] = w["start_frame"].astype(np.int64)
    w["fps"] = np.float64(fps)
    return check(w, "windows", path)


def real_futures(paths, points=13, fps=2.5, split="train"):
    """Futures (K, points, 2) of every `split` window of one or several tracks/poses .npz files or
    ETH/UCY folders, each starting at the origin: real paths for training the humanoid and the LocoVal."""
    from common.readers import read_source
    out = []
    for path in [paths] if isinstance(paths, str) else paths:
        tracks = read_source(path, "auto", split)
        w = build_windows(tracks, 1, points - 1, fps, split=split, path=path)
        out.append(np.concatenate([w["obs"], w["pred"]], 1).astype(np.float64))
    futures = np.concatenate(out)
    return futures - futures[:, :1]
