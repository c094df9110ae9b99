"""Readers: every supported source -> one "tracks" dict (schema TRACKS in common/schema.py).

    ETH/UCY Social-GAN text      read_eth_ucy        frame ped_id x y, 2.5 fps, no joints
    trajnet++ / Social-Transmotion ndjson   read_ndjson   scene + track lines; 'jta' and 'jrdb'
                                                     variants carry 3D joints
    JTA json annotations         read_jta_json       rows [frame, person, joint, x2d, y2d, x3d, y3d,
                                                     z3d, occluded, self_occluded], camera frame
    BVH (CMU skeleton)           read_bvh            units detected (CMU units, inches, cm, m)
    DeepMimic motion clips       read_deepmimic_clip the clips shipped in pybullet_data
    Stanford Drone Dataset       read_sdd            annotations/<scene>/<videoN>/annotations.txt pixel
                                                     boxes x a per-video metres-per-pixel scale file
    tracks .npz                  common.schema.load

All outputs are z-up metres. `read_source` picks the reader from the file name.
"""
import json
import os
import re
import warnings
import zipfile
from collections import Counter

import numpy as np

from common.io import DataError, read_npz
from common.kinematics import Y_UP_TO_Z_UP, axis_rotation, forward_kinematics, quat_to_mat
from common.schema import check, load
from common.skeletons import (DEEPMIMIC_MOTION_DOFS, DEEPMIMIC_OFFSETS, DEEPMIMIC_PARENTS,
                              LAYOUTS)

SPLITS = ("train", "val", "test")
CAUSAL_SPLITS = ("val", "test")   # held-out splits: preprocessed causally, each frame from frames up to
                                  # it only (convert_poses.py swap fix, filter_poses.py consistency filter)


def make_tracks(person, frame, root, scene, split, fps, joint_format="none", joints=None,
                pose_valid=None, action=None, path="<tracks>"):
    """Assemble, sort by (person, frame) and check a tracks dict."""
    person, frame = np.asarray(person, np.int64), np.asarray(frame, np.int64)
    order = np.lexsort((frame, person))
    n = len(person)
    t = {"person": person[order], "frame": frame[order],
         "root": np.asarray(root, np.float32)[order],
         "scene": np.broadcast_to(np.asarray(scene, str), (n,))[order],
         "split": np.broadcast_to(np.asarray(split, str), (n,))[order],
         "fps": np.float64(fps), "joint_format": np.asarray(joint_format)}
    if joints is not None:
        t["joints"] = np.asarray(joints, np.float32)[order]
    if pose_valid is not None:
        t["pose_valid"] = np.asarray(pose_valid, bool)[order]
    if action is not None:
        t["action"] = np.asarray(action, str)[order]
    if len(np.unique(np.stack([t["person"], t["frame"]]), axis=1).T) != n:
        raise DataError(f"{path}: the same person appears twice in one frame")
    return check(t, "tracks", path)


def concat_tracks(parts, path="<tracks>"):
    """Join tracks dicts (same fps and joint format), renumbering persons to stay unique."""
    if not parts:
        raise DataError(f"{path}: no tracks to join")
    fps = {float(p["fps"]) for p in parts}
    fmt = {str(p["joint_format"]) for p in parts}
    if len(fps) > 1 or len(fmt) > 1:
        raise DataError(f"{path}: cannot join tracks with fps {fps} and joint formats {fmt}")
    out, offset = {}, 0
    for p in parts:
        ids = np.unique(p["person"], return_inverse=True)[1] + offset
        offset = ids.max() + 1
        for k, v in p.items():
            if k not in ("fps", "joint_format"):
                out.setdefault(k, []).append(ids if k == "person" else v)
    keys = set.intersection(*[set(p) for p in parts])
    return make_tracks(
        np.concatenate(out["person"]), np.concatenate(out["frame"]), np.concatenate(out["root"]),
        np.concatenate(out["scene"]), np.concatenate(out["split"]), fps.pop(), fmt.pop(),
        joints=np.concatenate(out["joints"]) if "joints" in keys else None,
        pose_valid=np.concatenate(out["pose_valid"]) if "pose_valid" in keys else None,
        action=np.concatenate(out["action"]) if "action" in keys else None, path=path)


def _frame_step(frames_by_person, path):
    diffs = Counter()
    for f in frames_by_person:
        d = np.diff(np.sort(f))
        diffs.update(d[d > 0].tolist())
    return diffs.most_common(1)[0][0] if diffs else 1


def _split_of(path, default):
    parent = os.path.basename(os.path.dirname(os.path.abspath(path)))
    return parent if parent in SPLITS else default


# ---------------------------------------------------------------- ETH / UCY
def read_eth_ucy(path, split="train", fps=2.5):
    """A Social-GAN text file, or a folder of them (searched recursively; a file's split is its
    folder's name when that is train/val/test). Frame ids are divided by their step (10)."""
    files = [path] if os.path.isfile(path) else sorted(
        os.path.join(d, f) for d, _, fs in os.walk(path) for f in fs if f.endswith(".txt"))
    if not os.path.exists(path):
        raise DataError(f"{path}: file or folder not found")
    if not files:
        raise DataError(f"{path}: no .txt files found")
    parts = []
    for fpath in files:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")          # an empty file is reported below
                rows = np.loadtxt(fpath, ndmin=2)
        except ValueError as e:
            raise DataError(f"{fpath}: not a 'frame ped_id x y' table ({e})") from None
        if rows.size == 0:
            raise DataError(f"{fpath}: empty file")
        if rows.shape[1] != 4:
            raise DataError(f"{fpath}: expected 4 columns 'frame ped_id x y', found {rows.shape[1]}")
        if not np.isfinite(rows).all():
            raise DataError(f"{fpath}: NaN or inf values")
        frame, ped = rows[:, 0].astype(np.int64), rows[:, 1].astype(np.int64)
        step = _frame_step([frame[ped == p] for p in np.unique(ped)], fpath)
        scene = os.path.splitext(os.path.basename(fpath))[0]
        parts.append(make_tracks(ped, frame // step, rows[:, 2:4], scene,
                                 _split_of(fpath, split), fps, path=fpath))
    return concat_tracks(parts, path)


# ---------------------------------------------------------------- camera -> ground frame
ANKLE_HEIGHT = 0.08  # height of the ankle joint above the floor [m]


def camera_to_ground(joints, ankle_idx, head_idx):
    """Camera-frame joints (N, J, 3) -> z-up ground frame: z along the normal of the plane fitted
    to the stance ankles (the lower ankle of each pose; two passes), pointing to the heads; x the
    camera's viewing direction on that plane; origin under the camera; ankles at ANKLE_HEIGHT."""
    def plane(points):
        centre = points.mean(0)
        normal = np.linalg.svd(points - centre)[2][-1]
        if np.mean((joints[:, head_idx] - joints[:, ankle_idx[0]]) @ normal) < 0:
            normal = -normal
        return centre, normal

    centre, normal = plane(joints[:, ankle_idx].reshape(-1, 3))
    ankles = joints[:, ankle_idx]                                    # (N, 2, 3)
    lower = np.argmin((ankles - centre) @ normal, axis=1)
    centre, normal = plane(ankles[np.arange(len(ankles)), lower])
    x = np.array([0.0, 0.0, 1.0]) - normal[2] * normal
    x /= np.linalg.norm(x)
    rot = np.stack([x, np.cross(normal, x), normal])       # rows: world axes in camera coords
    origin = (centre @ normal) * normal                     # the camera projected on the plane
    out = (joints - origin) @ rot.T
    out[..., 2] += ANKLE_HEIGHT
    return out


# ---------------------------------------------------------------- JTA json
def read_jta_json(path, split=None, fps=30.0):
    """JTA annotation file: a JSON list of [frame, person, joint, x2d, y2d, x3d, y3d, z3d, occ,
    self_occ] rows, 3D in the camera frame (x right, y down, z forward, metres)."""
    try:
        with open(path) as f:
            rows = np.asarray(json.load(f), dtype=np.float64)
    except FileNotFoundError:
        raise DataError(f"{path}: file not found") from None
    except (ValueError, TypeError) as e:
        raise DataError(f"{path}: not a JTA annotation JSON list of rows ({e})") from None
    if rows.ndim != 2 or rows.shape[1] != 10 or len(rows) == 0:
        raise DataError(f"{path}: expected rows of 10 numbers [frame, person, joint, x2d, y2d, "
                        f"x3d, y3d, z3d, occluded, self_occluded], got shape {rows.shape}")
    if not np.isfinite(rows).all():
        raise DataError(f"{path}: NaN or inf values")
    keys = rows[:, :2].astype(np.int64)
    uniq, inv = np.unique(keys, axis=0, return_inverse=True)
    joints = np.full((len(uniq), 22, 3), np.nan)
    joints[inv.ravel(), rows[:, 2].astype(int)] = rows[:, 5:8]
    complete = ~np.isnan(joints).any((1, 2))
    if not complete.any():
        raise DataError(f"{path}: no frame has all 22 joints")
    uniq, joints = uniq[complete], joints[complete]
    names = LAYOUTS["jta22"]
    world = camera_to_ground(joints, [names.index("left_ankle"), names.index("right_ankle")],
                             names.index("head_top"))
    root = 0.5 * (world[:, names.index("left_hip"), :2] + world[:, names.index("right_hip"), :2])
    scene = os.path.splitext(os.path.basename(path))[0]
    return make_tracks(uniq[:, 1], uniq[:, 0], root, scene, split or _split_of(path, "train"),
                       fps, "jta22", world, path=path)


# ---------------------------------------------------------------- trajnet++ ndjson
def read_ndjson(path, variant="trajnet", split=None):
    """trajnet++ ndjson: {"scene": {...,"fps"}} and {"track": {"f","p","x","y",...}} lines.
    variant 'jta' (Social-Transmotion): 3D joints in x0..x21, y0..y21, z0..z21 (camera frame);
    variant 'jrdb': 'keypoints', 33 x [x, y, z] BlazePose landmarks, z-up, or null."""
    if variant not in ("trajnet", "jta", "jrdb"):
        raise DataError(f"{path}: unknown ndjson variant '{variant}' (trajnet, jta, jrdb)")
    if not os.path.isfile(path):
        raise DataError(f"{path}: file not found")
    rows, joints, valid, fps = [], [], [], None
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                item = json.loads(line)
            except json.JSONDecodeError as e:
                raise DataError(f"{path}:{n}: not JSON ({e})") from None
            if "scene" in item:
                fps = item["scene"].get("fps", fps)
                continue
            tr = item.get("track")
            if tr is None:
                raise DataError(f"{path}:{n}: line is neither a scene nor a track")
            try:
                rows.append((tr["f"], tr["p"], tr["x"], tr["y"]))
                if variant == "jta":
                    joints.append([[tr[f"{a}{j}"] for a in "xyz"] for j in range(22)])
                elif variant == "jrdb":
                    kp = tr.get("keypoints")
                    valid.append(kp is not None)
                    joints.append(kp if kp is not None else np.zeros((33, 3)))
            except KeyError as e:
                raise DataError(f"{path}:{n}: track line lacks field {e}") from None
    if not rows:
        raise DataError(f"{path}: no track lines")
    rows = np.asarray(rows, np.float64)
    if not np.isfinite(rows).all():
        raise DataError(f"{path}: NaN or inf values in track positions")
    frame, ped = rows[:, 0].astype(np.int64), rows[:, 1].astype(np.int64)
    step = _frame_step([frame[ped == p] for p in np.unique(ped)], path)
    scene = os.path.splitext(os.path.basename(path))[0]
    kw = {}
    if variant != "trajnet":
        j = np.asarray(joints, np.float64)
        expect = 22 if variant == "jta" else 33
        if j.shape[1:] != (expect, 3):
            raise DataError(f"{path}: {variant} joints must be {expect} x 3, got {j.shape[1:]}")
        if variant == "jta":
            names = LAYOUTS["jta22"]
            j = camera_to_ground(j, [names.index("left_ankle"), names.index("right_ankle")],
                                 names.index("head_top"))
            kw = {"joint_format": "jta22", "joints": j}
        else:
            kw = {"joint_format": "blazepose33", "joints": j, "pose_valid": np.asarray(valid)}
    return make_tracks(ped, frame // step, rows[:, 2:4], scene, split or _split_of(path, "train"),
                       fps or 2.5, path=path, **kw)


# ---------------------------------------------------------------- BVH
BVH_SCALES = {"m": 1.0, "cm": 0.01, "inch": 0.0254, "cmu": 0.0254 / 0.45}


def _parse_bvh(path):
    with open(path) as f:
        text = f.read()
    if "MOTION" not in text or "HIERARCHY" not in text:
        raise DataError(f"{path}: not a BVH file (no HIERARCHY / MOTION section)")
    head, motion = text.split("MOTION", 1)
    names, parents, offsets, channels, stack, last = [], [], [], [], [], None
    tokens = re.findall(r"[^\s]+", head)
    i = 0
    while i < len(tokens):
        tok = tokens[i]
        if tok in ("ROOT", "JOINT"):
            names.append(tokens[i + 1]); parents.append(stack[-1] if stack else -1)
            last = len(names) - 1; i += 2
        elif tok == "End":
            last = None; i += 2
        elif tok == "{":
            stack.append(last); i += 1
        elif tok == "}":
            stack.pop(); i += 1
        elif tok == "OFFSET":
            if last is not None:
                offsets.append([float(v) for v in tokens[i + 1:i + 4]])
            i += 4
        elif tok == "CHANNELS":
            k = int(tokens[i + 1])
            channels.append(tokens[i + 2:i + 2 + k]); i += 2 + k
        else:
            i += 1
    lines = motion.strip().splitlines()
    n_frames = int(lines[0].split(":")[1])
    frame_time = float(lines[1].split(":")[1])
    data = np.array([[float(v) for v in l.split()] for l in lines[2:2 + n_frames]])
    return names, parents, np.array(offsets), channels, data, frame_time


def read_bvh(path, split=None, units="auto", skip_first=True):
    """BVH of the CMU skeleton -> tracks (joint format 'cmu31'). Units: 'auto' picks the scale
    (m, cm, inch, CMU units = inch / 0.45) that gives a rest leg length nearest 0.85 m.
    skip_first drops frame 0, the T-pose the MotionBuilder-friendly conversion adds."""
    if not os.path.isfile(path):
        raise DataError(f"{path}: file not found")
    try:
        names, parents, offsets, channels, data, frame_time = _parse_bvh(path)
    except (ValueError, IndexError) as e:
        raise DataError(f"{path}: malformed BVH ({e})") from None
    if set(names) != set(LAYOUTS["cmu31"]):
        raise DataError(f"{path}: unknown joint format: BVH joints {names} are not the CMU skeleton")
    width = sum(len(c) for c in channels)
    if data.ndim != 2 or data.shape[1] != width or len(data) == 0:
        raise DataError(f"{path}: motion rows have {data.shape[1:]} values, expected {width}")
    if not np.isfinite(data).all():
        raise DataError(f"{path}: NaN or inf in motion data")
    if skip_first:
        data = data[1:]
    leg = sum(np.linalg.norm(offsets[names.index(n)]) for n in ("LeftLeg", "LeftFoot"))
    if units == "auto":
        units = min(BVH_SCALES, key=lambda u: abs(np.log(leg * BVH_SCALES[u] / 0.85)))
    scale = BVH_SCALES[units]
    T, J = len(data), len(names)
    local = np.tile(np.eye(3), (T, J, 1, 1))
    root_pos = np.zeros((T, 3))
    col = 0
    for j, chans in enumerate(channels):
        for c in chans:
            v = data[:, col]; col += 1
            if c.endswith("position"):
                root_pos[:, "XYZ".index(c[0])] = v
            else:
                local[:, j] = local[:, j] @ axis_rotation(c[0].lower(), np.deg2rad(v))
    pos, _ = forward_kinematics(parents, np.broadcast_to(offsets, (T, J, 3)), local, root_pos)
    world = scale * pos @ Y_UP_TO_Z_UP.T
    order = [names.index(n) for n in LAYOUTS["cmu31"]]
    world = world[:, order]
    scene = os.path.splitext(os.path.basename(path))[0]
    return make_tracks(np.zeros(T), np.arange(T), world[:, 0, :2], scene,
                       split or _split_of(path, "train"), 1.0 / frame_time, "cmu31", world,
                       path=path)


def read_bvh_folder(path, split=None):
    """Every .bvh clip of a folder (sorted by name), one person and one scene (the file name) each."""
    files = sorted(f for f in os.listdir(path) if f.lower().endswith(".bvh"))
    if not files:
        raise DataError(f"{path}: no .bvh files in this folder")
    return concat_tracks([read_bvh(os.path.join(path, f), split) for f in files], path)


# ---------------------------------------------------------------- AMASS
AMASS_BODY_JOINTS = 22               # SMPL / SMPL-H / SMPL-X: the first 22 rotations are the body's


def axis_angle_to_mat(r):
    """(..., 3) axis-angle -> (..., 3, 3)."""
    angle = np.linalg.norm(r, axis=-1, keepdims=True)
    axis = r / np.maximum(angle, 1e-12)
    return quat_to_mat(np.concatenate([np.cos(angle / 2), axis * np.sin(angle / 2)], -1))


def read_amass(path, split=None):
    """An AMASS .npz (`poses` (T, 3 x joints) axis-angle in SMPL joint order, `trans` (T, 3),
    `mocap_framerate`), or a folder of them (one person and scene per file) -> tracks of SMPL-24
    joints. No SMPL model file: the joints are the forward kinematics of the 22 body rotations on the
    project's SMPL-topology template skeleton (common/skeletons.py; the hands follow the wrists), so
    bone lengths are the template's, not the subject's (`betas` are not used); the root is `trans`.
    AMASS is z-up, as the project's world."""
    from common.skeletons import SMPL24_PARENTS, TEMPLATE_OFFSETS
    if os.path.isdir(path):
        files = sorted(f for f in os.listdir(path) if f.lower().endswith(".npz"))
        if not files:
            raise DataError(f"{path}: no .npz files in this folder")
        return concat_tracks([read_amass(os.path.join(path, f), split) for f in files], path)
    d = read_npz(path)
    fps_key = next((k for k in ("mocap_framerate", "mocap_frame_rate") if k in d), None)
    missing = [k for k in ("poses", "trans") if k not in d] + ([] if fps_key else ["mocap_framerate"])
    if missing:
        raise DataError(f"{path}: not an AMASS file, missing {missing}; found {sorted(d)}")
    poses, trans = d["poses"].astype(np.float64), d["trans"].astype(np.float64)
    T = len(poses)
    if poses.ndim != 2 or poses.shape[1] < 3 * AMASS_BODY_JOINTS or poses.shape[1] % 3 or trans.shape != (T, 3) or T == 0:
        raise DataError(f"{path}: 'poses' {poses.shape} / 'trans' {trans.shape}: expected (T, 3 x J >= 66) and (T, 3)")
    if not (np.isfinite(poses).all() and np.isfinite(trans).all()):
        raise DataError(f"{path}: NaN or inf in 'poses' or 'trans'")
    rot = np.tile(np.eye(3), (T, 24, 1, 1))
    rot[:, :AMASS_BODY_JOINTS] = axis_angle_to_mat(poses[:, :3 * AMASS_BODY_JOINTS].reshape(T, AMASS_BODY_JOINTS, 3))
    native = TEMPLATE_OFFSETS[:, [1, 2, 0]]          # SMPL's rest frame: x left, y up, z forward
    joints, _ = forward_kinematics(SMPL24_PARENTS, np.broadcast_to(native, (T, 24, 3)), rot, trans)
    scene = os.path.splitext(os.path.basename(path))[0]
    return make_tracks(np.zeros(T), np.arange(T), joints[:, 0, :2], scene, split or _split_of(path, "train"),
                       float(d[fps_key]), "smpl24", joints, path=path)


def is_amass(path):
    """An .npz file, or a folder of them, whose (first) file has AMASS's `poses` and `trans`."""
    if os.path.isdir(path):
        files = sorted(f for f in os.listdir(path) if f.lower().endswith(".npz"))
        return bool(files) and is_amass(os.path.join(path, files[0]))
    try:
        with np.load(path, allow_pickle=False) as z:            # the keys only, no array read
            return {"poses", "trans"} <= set(z.files)
    except (OSError, ValueError, EOFError, zipfile.BadZipFile):
        return False


# ---------------------------------------------------------------- DeepMimic clips
def deepmimic_fk(frames):
    """DeepMimic motion frames (T, 44) -> joint positions (T, 18, 3) of LAYOUTS['deepmimic'],
    z-up metres, and the y-up local rotations (T, 18, 3, 3) of the humanoid's joints."""
    frames = np.asarray(frames, np.float64)
    T = len(frames)
    local = np.tile(np.eye(3), (T, 18, 1, 1))
    local[:, 0] = quat_to_mat(frames[:, 4:8])
    col = 8
    for j, dof in DEEPMIMIC_MOTION_DOFS:
        if dof == 4:
            local[:, j] = quat_to_mat(frames[:, col:col + 4])
        else:
            local[:, j] = axis_rotation("z", frames[:, col])
        col += dof
    pos, _ = forward_kinematics(DEEPMIMIC_PARENTS, np.broadcast_to(DEEPMIMIC_OFFSETS, (T, 18, 3)),
                                local, frames[:, 1:4])
    return pos @ Y_UP_TO_Z_UP.T, local


def deepmimic_smpl24(frames):
    """DeepMimic motion frames (T, 44) -> SMPL-24 world joints (T, 24, 3), z-up."""
    from common.skeletons import derive_missing, map_to_smpl
    world, _ = deepmimic_fk(frames)
    return derive_missing(map_to_smpl(world, "deepmimic")[0])


def shipped_motion(name):
    """Path of a mocap clip shipped in pybullet_data/data/motions (e.g. 'humanoid3d_walk.txt')."""
    import pybullet_data
    return os.path.join(pybullet_data.getDataPath(), "data", "motions", name)


def load_deepmimic_frames(path):
    try:
        with open(path) as f:
            frames = np.asarray(json.load(f)["Frames"], np.float64)
    except FileNotFoundError:
        raise DataError(f"{path}: file not found") from None
    except (ValueError, KeyError, TypeError) as e:
        raise DataError(f"{path}: not a DeepMimic motion clip ({e})") from None
    if frames.ndim != 2 or frames.shape[1] != 44 or len(frames) < 2:
        raise DataError(f"{path}: DeepMimic frames must be rows of 44 numbers, got {frames.shape}")
    if not np.isfinite(frames).all():
        raise DataError(f"{path}: NaN or inf in motion frames")
    return frames


def read_deepmimic_clip(path, split=None):
    frames = load_deepmimic_frames(path)
    world, _ = deepmimic_fk(frames)
    scene = os.path.splitext(os.path.basename(path))[0]
    return make_tracks(np.zeros(len(frames)), np.arange(len(frames)), world[:, 0, :2], scene,
                       split or "train", 1.0 / frames[0, 0], "deepmimic", world, path=path)


# ---------------------------------------------------------------- Stanford Drone Dataset
SDD_FPS = 30.0
SDD_COLUMNS = 'track_id xmin ymin xmax ymax frame lost occluded generated "label"'
SDD_SCALE_FILES = ("estimated_scales.yaml", "estimated_scales.yml", "estimated_scales.json",
                   "scales.yaml", "scales.yml", "scales.json", "scales.txt")


def _sdd_yaml(path, kind):
    """The content of a YAML / JSON `kind` ('scale' or 'split') file."""
    import yaml
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except FileNotFoundError:
        raise DataError(f"{path}: {kind} file not found") from None
    except yaml.YAMLError as e:
        raise DataError(f"{path}: not a YAML / JSON {kind} file ({e})") from None


def read_sdd_scales(path):
    """A metres-per-pixel scale file -> {(scene, video): scale}. YAML or JSON: scene -> video ->
    scale, the scale a number or a mapping with a 'scale' key (as OpenTraj's estimated_scales.yaml:
    `bookstore: {video0: {scale: 0.0385, certainty: 1.0}}`); .txt: 'scene video scale' lines,
    '#' comments. `path` may also be such a mapping already (errors then name '<scales>')."""
    if isinstance(path, dict):
        data, path = path, "<scales>"
    elif str(path).lower().endswith(".txt"):
        data = {}
        try:
            with open(path) as f:
                for n, line in enumerate(f, 1):
                    parts = line.split("#", 1)[0].split()
                    if not parts:
                        continue
                    if len(parts) != 3:
                        raise DataError(f"{path}:{n}: expected 'scene video scale', found {len(parts)} fields")
                    data.setdefault(parts[0], {})[parts[1]] = parts[2]
        except FileNotFoundError:
            raise DataError(f"{path}: scale file not found") from None
    else:
        data = _sdd_yaml(path, "scale")
    if not data:
        raise DataError(f"{path}: empty scale file")
    if not isinstance(data, dict) or not all(isinstance(v, dict) for v in data.values()):
        raise DataError(f"{path}: expected a mapping scene -> video -> scale (metres per pixel)")
    out = {}
    for scene, videos in data.items():
        for video, v in videos.items():
            value = v.get("scale") if isinstance(v, dict) else v
            try:
                scale = float(value)
            except (TypeError, ValueError):
                scale = float("nan")
            if isinstance(value, bool) or not (np.isfinite(scale) and scale > 0):
                raise DataError(f"{path}: scale of {scene}/{video} is {value!r}: expected a positive "
                                f"number of metres per pixel")
            out[(str(scene), str(video))] = scale
    return out


def _sdd_parse(path):
    """Line by line: (numbers (R, 9), labels (R,), line numbers (R,)); errors name the line."""
    nums, labels, lines = [], [], []
    try:
        with open(path) as f:
            for n, line in enumerate(f, 1):
                parts = line.split(None, 9)
                if not parts:
                    continue
                if len(parts) != 10:
                    raise DataError(f"{path}:{n}: expected 10 columns {SDD_COLUMNS}, found {len(parts)}")
                nums.append(parts[:9])
                labels.append(parts[9].strip().strip('"'))
                lines.append(n)
    except UnicodeDecodeError as e:
        raise DataError(f"{path}: not a text file ({e})") from None
    if not nums:
        raise DataError(f"{path}: empty file")
    for n, row in zip(lines, nums):
        try:
            [float(v) for v in row]
        except ValueError as e:
            raise DataError(f"{path}:{n}: not a number ({e}); expected {SDD_COLUMNS}") from None
    return np.array(nums, dtype=np.float64), np.asarray(labels, str), np.asarray(lines)


def _sdd_rows(path):
    """One annotations.txt -> (numbers (R, 9) float64, labels (R,) str). A fast numpy read, and
    the line-by-line one (_sdd_parse) when that fails or a row is bad, to name the line."""
    lines = None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")          # an empty file is reported below
            # two numeric reads of the file are 3x faster than one read as text converted after
            rows = np.loadtxt(path, usecols=range(9), dtype=np.float64, ndmin=2, comments=None,
                              quotechar='"')
            labels = np.loadtxt(path, usecols=9, dtype=str, ndmin=1, comments=None, quotechar='"')
        if len(rows) != len(labels):
            raise ValueError("row count")
    except (ValueError, UnicodeDecodeError):
        rows, labels, lines = _sdd_parse(path)
    if rows.size == 0:
        raise DataError(f"{path}: empty file")
    ints = rows[:, [0, 5, 6, 7, 8]]
    for bad, problem in ((~np.isfinite(rows).all(1), "NaN or inf values"),
                         ((ints != np.round(ints)).any(1) | ~np.isin(rows[:, 6:9], (0, 1)).all(1),
                          f"track_id and frame must be integers, lost, occluded and generated 0 or 1 "
                          f"({SDD_COLUMNS})")):
        if bad.any():
            lines = _sdd_parse(path)[2] if lines is None else lines
            raise DataError(f"{path}:{lines[bad][0]}: {problem}")
    return rows, labels


def _sdd_splits(splits):
    """{name: split} from a mapping '<scene>_<video>' (or '<scene>') -> split, or split -> [names],
    or a YAML / JSON file of either."""
    src = "<splits>"
    if not isinstance(splits, dict):
        src = str(splits)
        splits = _sdd_yaml(src, "split")
    if not isinstance(splits, dict):
        raise DataError(f"{src}: expected a mapping '<scene>_<video>' -> split, or split -> [names]")
    if splits and all(k in SPLITS and isinstance(v, (list, tuple)) for k, v in splits.items()):
        splits = {str(name): k for k, names in splits.items() for name in names}
    bad = {k: v for k, v in splits.items() if v not in SPLITS}
    if bad:
        raise DataError(f"{src}: splits must be one of {SPLITS}; got {bad}")
    return {str(k): v for k, v in splits.items()}


def _sdd_files(path):
    if os.path.isfile(path):
        return [path]
    return sorted(os.path.join(d, f) for d, _, fs in os.walk(path) for f in fs if f == "annotations.txt")


def _sdd_find_scales(ann_path):
    """The first SDD_SCALE_FILES file in the video, scene, annotations or dataset-root folder."""
    folder = os.path.dirname(os.path.abspath(ann_path))
    for _ in range(4):
        for name in SDD_SCALE_FILES:
            if os.path.isfile(os.path.join(folder, name)):
                return os.path.join(folder, name)
        folder = os.path.dirname(folder)
    return None


def is_sdd(path):
    """An annotations.txt, or a folder with one at SDD depths (video, scene, root, root/annotations)."""
    if os.path.isfile(path):
        return os.path.basename(path) == "annotations.txt"
    import glob
    return any(glob.glob(os.path.join(glob.escape(path), *(["*"] * k), "annotations.txt"))
               for k in range(3)) or bool(
        glob.glob(os.path.join(glob.escape(path), "annotations", "*", "*", "annotations.txt")))


def read_sdd(path, scales=None, split="train", splits=None, fps=2.5, labels=("Pedestrian",)):
    """Stanford Drone Dataset (Robicquet et al., ECCV 2016): `annotations/<scene>/<videoN>/annotations.txt`
    files, one row per box `track_id xmin ymin xmax ymax frame lost occluded generated "label"`, in
    pixels at 30 fps. `path`: one annotations.txt, or any folder above them (searched recursively).

    Rows with lost = 1 (outside the view) are dropped; only `labels` are kept (default pedestrians;
    None keeps every class: Biker, Skater, Cart, Car, Bus). root = box centre (pixels) x the video's
    metres-per-pixel scale, axes as the image's (x right, y down: a mirror of a z-up frame, as the
    SDD benchmarks use it). `scales`: a scale file (read_sdd_scales) or mapping; default the first
    of SDD_SCALE_FILES found in the video folder or up to three folders above it. `fps`: keep every
    (30 / fps)-th frame of the video (frame % step == 0, so people share frames), frame = frame //
    step; None keeps 30 fps. Scene '<scene>_<videoN>'; split from `splits` (read by _sdd_splits;
    '<scene>_<videoN>' before '<scene>'), else `split`. Person ids: the track ids, unique per video,
    renumbered to stay unique across videos."""
    if not os.path.exists(path):
        raise DataError(f"{path}: file or folder not found")
    files = _sdd_files(path)
    if not files:
        raise DataError(f"{path}: no annotations.txt files found (SDD layout "
                        f"annotations/<scene>/<videoN>/annotations.txt)")
    step = 1
    if fps is not None:
        ratio = SDD_FPS / fps if fps > 0 else 0.0
        if ratio < 1 or abs(ratio - round(ratio)) > 1e-6:
            raise DataError(f"{path}: fps {fps} is not 30 fps divided by a whole number (30, 15, 10, ..., 2.5)")
        step = int(round(ratio))
    split_of = _sdd_splits(splits) if splits is not None else {}
    if split not in SPLITS:
        raise DataError(f"{path}: split '{split}' is not one of {SPLITS}")
    keep = None if labels is None else {str(l).lower() for l in
                                        ([labels] if isinstance(labels, str) else labels)}
    scale_cache, parts = {}, []
    for fpath in files:
        video = os.path.basename(os.path.dirname(os.path.abspath(fpath)))
        scene = os.path.basename(os.path.dirname(os.path.dirname(os.path.abspath(fpath))))
        src = scales if scales is not None else _sdd_find_scales(fpath)
        if src is None:
            raise DataError(f"{fpath}: no scale file ({' / '.join(SDD_SCALE_FILES[:1])} ...) in its "
                            f"folder or the three above it; pass scales=")
        key = id(src) if isinstance(src, dict) else os.path.abspath(src)
        if key not in scale_cache:
            scale_cache[key] = (read_sdd_scales(src), "<scales>" if isinstance(src, dict) else src)
        table, src_name = scale_cache[key]
        if (scene, video) not in table:
            known = sorted({s for s, _ in table})
            raise DataError(f"{src_name}: no scale for scene '{scene}' video '{video}' (needed by "
                            f"{fpath}); scenes in the file: {known}")
        rows, row_labels = _sdd_rows(fpath)
        ok = rows[:, 6] == 0
        if keep is not None:
            ok &= np.isin(np.char.lower(row_labels.astype(str)), sorted(keep))
        ok &= rows[:, 5] % step == 0
        rows = rows[ok]
        name = f"{scene}_{video}"
        if len(rows) == 0:
            warnings.warn(f"{fpath}: no rows in view with labels {labels} at {SDD_FPS / step:g} fps; skipped")
            continue
        centre = 0.5 * (rows[:, 1:3] + rows[:, 3:5]) * table[(scene, video)]
        parts.append(make_tracks(rows[:, 0], rows[:, 5].astype(np.int64) // step, centre, name,
                                 split_of.get(name, split_of.get(scene, split)), SDD_FPS / step,
                                 path=fpath))
    if not parts:
        where = files[0] if len(files) == 1 else path
        raise DataError(f"{where}: no rows in view with labels {labels} in {len(files)} annotations file(s)")
    return concat_tracks(parts, path)


# ---------------------------------------------------------------- dispatch
def read_source(path, fmt="auto", split=None):
    """Read any supported source into tracks. fmt: auto | tracks | eth_ucy | trajnet | jta_ndjson
    | jrdb_ndjson | jta_json | bvh | amass | deepmimic | sdd."""
    if not os.path.exists(path):
        raise DataError(f"{path}: file or folder not found")
    if fmt == "auto":
        ext = os.path.splitext(path)[1].lower()
        fmt = {".npz": "tracks", ".bvh": "bvh", ".json": "jta_json", ".ndjson": "trajnet"}.get(ext)
        if (fmt == "tracks" or os.path.isdir(path)) and is_amass(path):
            fmt = "amass"
        if fmt is None and os.path.isdir(path) and any(f.lower().endswith(".bvh") for f in os.listdir(path)):
            fmt = "bvh"
        if fmt is None and (os.path.isdir(path) or ext == ".txt") and is_sdd(path):
            fmt = "sdd"
        if fmt is None and (os.path.isdir(path) or ext == ".txt"):
            with open(path if os.path.isfile(path) else os.devnull) as f:
                fmt = "deepmimic" if f.read(64).lstrip().startswith("{") else "eth_ucy"
        if fmt is None:
            raise DataError(f"{path}: unknown input format (extension '{ext}'); set --format")
    readers = {
        "tracks": lambda: load(path, "tracks"),
        "eth_ucy": lambda: read_eth_ucy(path, split or "train"),
        "trajnet": lambda: read_ndjson(path, "trajnet", split),
        "jta_ndjson": lambda: read_ndjson(path, "jta", split),
        "jrdb_ndjson": lambda: read_ndjson(path, "jrdb", split),
        "jta_json": lambda: read_jta_json(path, split),
        "bvh": lambda: read_bvh_folder(path, split) if os.path.isdir(path) else read_bvh(path, split),
        "amass": lambda: read_amass(path, split),
        "deepmimic": lambda: read_deepmimic_clip(path, split),
        "sdd": lambda: read_sdd(path, split=split or "train"),
    }
    if fmt not in readers:
        raise DataError(f"{path}: unknown input format '{fmt}'; known: {sorted(readers)}")
    return readers[fmt]()
