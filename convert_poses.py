"""Stage A.1: convert 3D joints of any supported format to the SMPL-24 format.

Reads   any source of common/readers.py (JTA json, trajnet++/Social-Transmotion ndjson, BVH,
        DeepMimic clips, or a tracks .npz whose joint_format is jta22 / h36m17 / cmu31 /
        deepmimic / blazepose33 / smpl24).
Writes  <out>               poses .npz (schema POSES, README "File formats")
        <out>.report.json   fitting error per joint, swaps fixed
        <out>.config.yaml   the resolved config

Steps:
1. map the source joints onto SMPL-24 names (common/skeletons.py); joints the source lacks are
   NaN for now and marked derived;
2. left/right swap fix (seed A.1): frames where left and right joints are swapped are detected as
   an inconsistent left/right configuration between parent and child joints, and swapped back:
     a. limbs vs their parents: the left elbow/wrist/hand (knee/ankle/foot) must lie on the left
        of their right counterparts along the shoulder (hip) axis (summed, by a margin);
     b. upper vs lower body: the shoulder axis must not point against the hip axis;
     c. whole body: the facing direction (from the hip and shoulder axes) must agree with the
        walking direction, the feet, and the facing of neighbouring frames; the labelling with
        the lowest cost is found by dynamic programming over the sequence (2 states per frame);
   causal on val/test (CAUSAL_SPLITS), so that what a predictor observes never depends on what
   comes after it: frame t is decided as the train rule decides the last frame of the track cut
   at t (walking direction by the backward difference at t, the argmin of the forward cost at t,
   no backtracking), from frames <= t only; the train rule's no-cue majority vote needs the whole
   track, so a val/test track with no cue so far keeps its labels. Train keeps the whole-track
   rule (central differences, Viterbi backtracked over the whole track);
3. derive the missing joints geometrically (skeletons.derive_missing);
4. fit a skeleton with SMPL topology: rest offsets (bone lengths and directions), per-frame local
   joint rotations (6D parametrisation) and root position, by least squares (Adam, full batch)
        min  sum_rows c_i [sum_j w_j |FK(offsets_i, R_i, root_i)_j - target_ij|^2 + lambda_rot mean_{j>0} |R_ij - I|^2]
             + lambda_off mean_{persons, joints} |offsets - offsets_init|^2
   with w_j = 1 for joints the source has and `w_derived` for derived ones, in two stages:
     a. train rows, c_i = 1/N_train: offsets_i = the person's offsets, fitted jointly with all its
        train frames from offsets_init = template directions x the person's median bone lengths
        over its train rows (the whole-track rule); the train persons only, so that nothing of
        val/test (not even their number of rows or persons) reaches (a);
     b. val/test rows (CAUSAL_SPLITS), c_i = 1: the offsets of a row (person p, frame f) are fixed,
        not fitted: per bone, the direction of the mean over the train persons of their offsets
        fitted in (a) (the template directions when the file has no train rows, e.g. a zero-shot
        conversion of held-out data only) x the running median of the bone's length over p's
        val/test rows with frames <= f. With c_i = 1 a row's rotations and root, Adam's
        per-parameter steps included, follow from its own target and offsets only: a val/test
        frame's pose depends on the train data and on frames <= it only. The stored skeleton of
        such a person is that of its last val/test frame (the median over its val/test track).
The output pose is the fitted skeleton: pelvis-relative joints (world axes, z up), the pelvis
trajectory, and the local rotations (quaternions w x y z; rest pose = skeletons.TEMPLATE_REST).
"""
import dataclasses
import json

import numpy as np
import torch
from tqdm import tqdm

from common.config import load_config, save_config
from common.io import DataError, atomic_write_text, seed_everything
from common.kinematics import forward_kinematics, mat_to_quat
from common.readers import CAUSAL_SPLITS, SPLITS, read_source
from common.schema import save
from common.skeletons import (IDX, LR, SMPL24, SMPL24_PARENTS, TEMPLATE_OFFSETS, body_forward,
                              derive_missing, map_to_smpl)


@dataclasses.dataclass
class Config:
    input: str = "demo/demo_tracks.npz"   # source file (or folder for ETH/UCY)
    format: str = "auto"                  # see common.readers.read_source
    split: str = ""                       # split for sources that carry none ('' = from folder)
    scene_splits: tuple = ()              # "scene=split" items: those scenes' rows get that split
                                          # (e.g. held-out clips of a folder of BVH files)
    out: str = "out/demo_poses.npz"       # the converted poses .npz (schema POSES; + .report.json)
    swap_fix: bool = True                 # fix left/right swaps (steps 2a-2c)
    swap_margin: float = 0.1              # m: a limb is swapped when its children lie this far on
                                          # the wrong side, summed over the chain (step 2a)
    beta: float = 1.0                     # cost of a 180 deg facing flip between frames (step 2c)
    min_speed: float = 0.2                # m/s under which the walking direction is no cue
    fit_iters: int = 400                  # Adam iterations of the SMPL-24 skeleton fit (step 4)
    lr: float = 0.02                      # Adam learning rate of the fit
    w_derived: float = 0.05               # fit weight w_j of joints derived from others (1 for measured)
    lambda_rot: float = 1e-4              # fit penalty on joint rotations away from the rest pose
    lambda_off: float = 1e-2              # fit penalty on bone offsets away from their initial values [1/m^2]
    seed: int = 0                         # random seed


# ---------------------------------------------------------------- 2. left/right swap fix
def _swap(t, rows, pairs):
    for l, r in pairs:
        t[rows, l], t[rows, r] = t[rows, r].copy(), t[rows, l].copy()


def _lateral(t, pair):
    """Horizontal left-minus-right vector of a joint pair (N, 2), NaN -> 0."""
    return np.nan_to_num(t[:, pair[0], :2] - t[:, pair[1], :2])


def _unit(v):
    return v / (np.linalg.norm(v, axis=-1, keepdims=True) + 1e-9)


def label_facing(unary, agree, same, beta, last=None):
    """Step 2c on one track: states (T,), 1 = the frame's left/right labels are swapped.
    unary (T, 2) cost of state 0/1; agree (T,) cos of the facing change from the previous row;
    same (T,) the previous row is the previous frame.
    last None (train): the cheapest labelling of the whole track (Viterbi, backtracked; with no cue
      at all the majority is right).
    last (T, 2) (val/test, causal): each frame's unary as the last frame of the track cut there
      (backward velocity); the state of frame t is the argmin of the forward cost of the track cut
      at t, i.e. the last state of its cheapest labelling: frames <= t only."""
    T = len(unary)

    def step(cost, i, u):   # cost_i(s) = min_r [cost_{i-1}(r) + pair_i(r, s)] + u(s), and its argmin r
        if not same[i]:
            return cost.min() + u, np.full(2, cost.argmin())
        keep, flip = beta * (1 - agree[i]) / 2, beta * (1 + agree[i]) / 2   # pair: beta (1 -+ cos) / 2
        trans = cost[:, None] + np.array([[keep, flip], [flip, keep]])
        return trans.min(0) + u, trans.argmin(0)

    cost, back, state = unary[0].copy(), np.zeros((T, 2), int), np.zeros(T, int)
    if last is not None:
        state[0] = last[0].argmin()
    for i in range(1, T):
        if last is not None:
            state[i] = step(cost, i, last[i])[0].argmin()
        cost, back[i] = step(cost, i, unary[i])
    if last is not None:
        return state
    s = cost.argmin()
    for i in range(T - 1, -1, -1):
        state[i] = s
        s = back[i][s]
    if unary.sum() < 1e-6 and state.mean() > 0.5:   # no cue at all: majority is right
        state = 1 - state
    return state


def fix_swaps(t, person, frame, root, fps, direct, beta, min_speed, margin, causal=False):
    """Swap back left/right-swapped joints of SMPL targets t (N, 24, 3), in place.
    Rows are sorted by (person, frame). causal (val/test): each frame decided as the train rule
    decides the last frame of its track cut there (label_facing). Returns swapped (N,) bool."""
    n = len(t)
    before = t.copy()
    # a. limbs vs their parents
    for parent, children in (("shoulder", ("elbow", "wrist", "hand")), ("hip", ("knee", "ankle", "foot"))):
        axis = _unit(_lateral(t, LR[parent]))
        score = sum((_lateral(t, LR[c]) * axis).sum(-1) for c in children)
        _swap(t, score < -margin, [LR[c] for c in children])
    # b. upper body vs lower body: the shoulder and hip axes more than 120 deg apart
    upper = [LR[s] for s in ("collar", "shoulder", "elbow", "wrist", "hand")]
    bad = (_unit(_lateral(t, LR["shoulder"])) * _unit(_lateral(t, LR["hip"]))).sum(-1) < -0.5
    _swap(t, bad, upper)
    # c. whole body: facing vs walking direction, feet and neighbouring frames
    facing = body_forward(t)
    same = np.r_[False, (person[1:] == person[:-1]) & (np.diff(frame) == 1)]
    dt = 1.0 / fps
    vel = np.zeros((2, n, 2))   # v_i = (root_hi - root_lo) / ((hi - lo) dt): [central, backward]
    for i in range(n):
        lo = i - 1 if same[i] else i
        for k, hi in enumerate((i + 1 if i + 1 < n and same[i + 1] else i, i)):
            if hi > lo:
                vel[k, i] = (root[hi] - root[lo]) / ((hi - lo) * dt)
    speed = np.linalg.norm(vel, axis=-1)
    w_walk = np.clip((speed - min_speed) / 0.3, 0.0, 1.0)
    cue = w_walk * (facing * _unit(vel)).sum(-1)                                # (2, N)
    if direct[LR["foot"][0]]:
        feet = _lateral(t, (LR["foot"][0], LR["ankle"][0])) + _lateral(t, (LR["foot"][1], LR["ankle"][1]))
        cue = cue + (facing * _unit(feet)).sum(-1)
    unary = np.stack([(np.abs(cue) - cue) / 2, (np.abs(cue) + cue) / 2], -1)   # (2, N, 2) cost of state 0/1
    agree = np.r_[0.0, (facing[1:] * facing[:-1]).sum(-1)]
    state = np.zeros(n, int)
    starts = np.flatnonzero(~np.r_[False, person[1:] == person[:-1]])
    for a, b in zip(starts, np.r_[starts[1:], n]):
        last = unary[1, a:b] if causal else None
        state[a:b] = label_facing(unary[0, a:b], agree[a:b], same[a:b], beta, last)
    _swap(t, state == 1, list(LR.values()))
    return ~np.all(np.isclose(np.nan_to_num(t), np.nan_to_num(before)), axis=(1, 2))


# ---------------------------------------------------------------- 4. skeleton fit
def rot6d_to_mat(x):
    a1, a2 = x[..., :3], x[..., 3:]
    b1 = torch.nn.functional.normalize(a1, dim=-1)
    b2 = torch.nn.functional.normalize(a2 - (b1 * a2).sum(-1, keepdim=True) * b1, dim=-1)
    return torch.stack([b1, b2, torch.cross(b1, b2, dim=-1)], -1)


def _adam_fit(target, weights, c, off0, person_index, fit_offsets, cfg):
    """Adam (full batch) of per-row local rotations and root positions, and if fit_offsets of the
    offsets off (K, 24, 3) from off0, to targets (n, 24, 3); row i uses off[person_index[i]]; c, one
    weight of every row:
        min  c sum_i [sum_j w_j |FK(off_i, R_i, root_i)_j - target_ij|^2 + lambda_rot mean_j |R_ij - I|^2]
             + lambda_off mean_k |off_k - off0_k|^2   (if fit_offsets)
    Rotations start at the rest pose turned to the hips' yaw. Returns joints (n, 24, 3), local
    rotations (n, 24, 3, 3), off (K, 24, 3)."""
    y = torch.as_tensor(target, dtype=torch.float64)
    w = torch.as_tensor(weights, dtype=torch.float64)
    pi = torch.as_tensor(person_index)
    off0 = torch.as_tensor(off0, dtype=torch.float64)
    left = target[:, IDX["left_hip"]] - target[:, IDX["right_hip"]]
    yaw = np.arctan2(-left[:, 0], left[:, 1])
    r6 = torch.zeros(len(y), 24, 6, dtype=torch.float64)
    r6[..., 0], r6[..., 4] = 1.0, 1.0
    r6[:, 0, 0], r6[:, 0, 1] = torch.as_tensor(np.cos(yaw)), torch.as_tensor(np.sin(yaw))
    r6[:, 0, 3], r6[:, 0, 4] = torch.as_tensor(-np.sin(yaw)), torch.as_tensor(np.cos(yaw))
    r6.requires_grad_(True)
    root = y[:, 0].clone().requires_grad_(True)
    off = off0.clone().requires_grad_(fit_offsets)
    eye = torch.eye(3, dtype=torch.float64)
    opt = torch.optim.Adam([r6, root] + ([off] if fit_offsets else []), lr=cfg.lr)

    def fk():
        rot = rot6d_to_mat(r6)
        return forward_kinematics(SMPL24_PARENTS, off[pi], rot, root)[0], rot

    for _ in tqdm(range(cfg.fit_iters), desc="fit SMPL-24", leave=False):
        joints, rot = fk()
        row = ((((joints - y) ** 2).sum(-1) * w).sum(-1)
               + cfg.lambda_rot * ((rot[:, 1:] - eye) ** 2).sum((-1, -2)).mean(-1))   # (n,)
        loss = c * row.sum()
        if fit_offsets:
            loss = loss + cfg.lambda_off * ((off - off0) ** 2).sum(-1).mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
    with torch.no_grad():
        joints, rot = fk()
    return joints.numpy(), rot.numpy(), off.detach().numpy()


def _direction(v):   # unit vectors, 0 for 0
    return v / (np.linalg.norm(v, axis=-1, keepdims=True) + 1e-12)


def fit_skeleton(target, person_index, n_persons, held_out, frame, weights, cfg):
    """Step 4 (module docstring: a. train rows fitted, b. val/test rows posed causally on fixed
    offsets). target (N, 24, 3) complete SMPL-24 targets; person_index (N,) in [0, P); held_out (N,)
    bool, the val/test rows; frame (N,) their frames.
    Returns joints (N, 24, 3), local rotations (N, 24, 3, 3), offsets (P, 24, 3): a person's fitted
    offsets, or for a person with val/test rows those of its last val/test frame (also when it has
    train rows: those were posed with its fitted offsets)."""
    n = len(target)
    parents = [max(p, 0) for p in SMPL24_PARENTS]
    bone = np.linalg.norm(target - target[:, parents], axis=-1)   # (N, 24), 0 for the root
    tdir = _direction(TEMPLATE_OFFSETS)
    joints, rot = np.zeros((n, 24, 3)), np.zeros((n, 24, 3, 3))
    offsets = np.zeros((n_persons, 24, 3))
    # 1. train: offsets_init = template directions x each train person's median train bone lengths
    train = np.flatnonzero(~held_out)
    trained, t_index = np.unique(person_index[train], return_inverse=True)   # train persons, (N_train,)
    if len(train):
        length = np.stack([np.median(bone[train[t_index == k]], 0) for k in range(len(trained))])   # (P_train, 24)
        joints[train], rot[train], offsets[trained] = _adam_fit(
            target[train], weights, 1.0 / len(train), tdir[None] * length[:, :, None],
            t_index, True, cfg)
    # 2. val/test: fixed offsets, directions from the train persons, running-median lengths
    held = np.flatnonzero(held_out)
    if not len(held):
        return joints, rot, offsets
    direction = _direction(offsets[trained].mean(0)) if len(trained) else tdir   # (24, 3)
    running = np.zeros((n, 24))   # (N, 24) each val/test row's running-median bone lengths
    for k in np.unique(person_index[held]):
        r = held[person_index[held] == k]
        r = r[np.argsort(frame[r], kind="stable")]                      # frame order
        upto = np.searchsorted(frame[r], frame[r], side="right")        # rows with frame <= f
        running[r] = [np.median(bone[r[:m]], 0) for m in upto]
        offsets[k] = direction * running[r[-1], :, None]                # its last val/test frame
    joints[held], rot[held], _ = _adam_fit(
        target[held], weights, 1.0, direction[None] * running[held, :, None],
        np.arange(len(held)), False, cfg)
    return joints, rot, offsets


# ---------------------------------------------------------------- main
def convert(cfg):
    tracks = read_source(cfg.input, cfg.format, cfg.split or None)
    for item in cfg.scene_splits:
        scene, _, split = str(item).partition("=")
        rows = tracks["scene"] == scene
        if split not in SPLITS or not rows.any():
            raise DataError(f"{cfg.input}: scene_splits item '{item}' is not 'scene=split' (split one of {SPLITS}) "
                            f"of a scene in the source (scenes: {sorted(set(tracks['scene'].tolist()))})")
        tracks["split"] = np.where(rows, split, tracks["split"])
    fmt = str(tracks["joint_format"])
    if "joints" not in tracks or fmt == "none":
        raise DataError(f"{cfg.input}: the source has no 3D joints to convert")
    try:
        target, direct = map_to_smpl(tracks["joints"].astype(np.float64), fmt)
    except ValueError as e:
        raise DataError(f"{cfg.input}: {e}") from None
    n = len(target)
    valid = tracks.get("pose_valid", np.ones(n, bool))
    if not valid.any():
        raise DataError(f"{cfg.input}: no row has a valid pose")
    swapped = np.zeros(n, bool)
    held_out = np.isin(tracks["split"], CAUSAL_SPLITS)
    if cfg.swap_fix:
        for causal in (False, True):   # train: whole track; val/test: frames up to each frame
            rows = np.flatnonzero(valid & (held_out == causal))
            if not len(rows):
                continue
            sub = target[rows]
            swapped[rows] = fix_swaps(sub, tracks["person"][rows], tracks["frame"][rows],
                                      tracks["root"][rows].astype(np.float64), float(tracks["fps"]),
                                      direct, cfg.beta, cfg.min_speed, cfg.swap_margin, causal)
            target[rows] = sub
    target = derive_missing(target)

    rows = np.flatnonzero(valid)
    persons, person_index = np.unique(tracks["person"][rows], return_inverse=True)
    weights = np.where(direct, 1.0, cfg.w_derived)
    joints, rot, offsets = fit_skeleton(target[rows], person_index, len(persons), held_out[rows],
                                         tracks["frame"][rows], weights, cfg)

    pose = np.zeros((n, 24, 3)); pelvis = np.zeros((n, 3)); quat = np.tile([1.0, 0, 0, 0], (n, 24, 1))
    err = np.zeros((n, 24))
    pelvis[rows] = joints[:, 0]
    pose[rows] = joints - joints[:, :1]
    quat[rows] = mat_to_quat(rot)
    err[rows] = np.linalg.norm(joints - target[rows], axis=-1)
    out = {k: v for k, v in tracks.items() if k not in ("joints", "joint_format", "pose_valid")}
    out.update({"joint_format": np.asarray("smpl24"), "pose": pose.astype(np.float32),
                "pelvis": pelvis.astype(np.float32), "rotations": quat.astype(np.float32),
                "skeleton_person": persons.astype(np.int64),
                "skeleton_offsets": offsets.astype(np.float32), "derived": ~direct,
                "fit_error": err.astype(np.float32), "swap_fixed": swapped, "pose_valid": valid})
    e = err[rows]
    report = {
        "input": cfg.input, "source_format": fmt, "rows": int(n), "persons": int(len(persons)),
        "swaps_fixed": int(swapped.sum()),
        "fit_error_mean_m": {"source_joints": float(e[:, direct].mean()),
                             "derived_joints": float(e[:, ~direct].mean()) if (~direct).any() else None},
        "fit_error_per_joint_m": {name: {"mean": float(e[:, j].mean()), "max": float(e[:, j].max()),
                                         "derived": bool(not direct[j])}
                                  for j, name in enumerate(SMPL24)},
    }
    return out, report


def main(argv=None):
    cfg = load_config(Config, argv, __doc__.splitlines()[0], "configs/convert_poses.yaml")
    seed_everything(cfg.seed)
    out, report = convert(cfg)
    save(cfg.out, out, "poses")
    atomic_write_text(cfg.out + ".report.json", json.dumps(report, indent=1))
    save_config(cfg, cfg.out)
    print(f"convert_poses: {report['rows']} poses of {report['persons']} persons "
          f"({report['source_format']} -> smpl24) -> {cfg.out}")
    print(f"  left/right swaps fixed: {report['swaps_fixed']} frames")
    fe = report["fit_error_mean_m"]
    print(f"  fit error, mean over source joints: {100 * fe['source_joints']:.2f} cm"
          + (f"; derived joints: {100 * fe['derived_joints']:.2f} cm" if fe["derived_joints"] is not None else ""))
    return report


if __name__ == "__main__":
    try:
        main()
    except DataError as e:
        raise SystemExit(f"convert_poses: error: {e}")
