"""Schemas of the array files that pass between stages (documented in README, "File formats").

A schema maps each key to (dtype kind, shape, required). Shapes use symbols that must agree
across keys of one file: N rows, J joints, P persons, W windows, To/Tp observed/predicted frames,
M neighbours. Kinds: 'f' float, 'i' integer, 'b' bool, 'U' string. Float arrays must be finite.
"""
import numpy as np

from common.io import DataError, atomic_save_npz, read_npz

# A tracks file: one row per (person, frame), sorted by person then frame.
TRACKS = {
    "person": ("i", ("N",), True),        # person id, unique within the file
    "frame": ("i", ("N",), True),         # frame index at `fps`
    "root": ("f", ("N", 2), True),        # ground-plane position x, y [m], z-up world
    "scene": ("U", ("N",), True),         # scene / sequence name
    "split": ("U", ("N",), True),         # train | val | test
    "fps": ("f", (), True),               # frames per second of `frame`
    "joint_format": ("U", (), True),      # 'none' or a layout of common/skeletons.py
    "joints": ("f", ("N", "J", 3), False),  # 3D joints [m], z-up world, in `joint_format` order
    "pose_valid": ("b", ("N",), False),   # False where the row has no usable pose
    "action": ("U", ("N",), False),       # action label per row, when the source has one
}

# A poses file (convert_poses.py output; filter_poses.py input and output): tracks + SMPL-24 fit.
POSES = {
    **{k: v for k, v in TRACKS.items() if k != "joints"},
    "pose": ("f", ("N", 24, 3), True),       # SMPL-24 joints relative to the pelvis [m], world axes
    "pelvis": ("f", ("N", 3), True),         # pelvis position [m], z-up world
    "rotations": ("f", ("N", 24, 4), True),  # local joint rotations, quaternions w x y z
    "skeleton_person": ("i", ("P",), True),  # person id of each fitted skeleton
    "skeleton_offsets": ("f", ("P", 24, 3), True),  # rest-pose offsets of each joint from its parent
        # [m]: fitted for train persons; for val/test persons fixed, their last val/test frame's
        # causal skeleton (convert_poses.py step 4)
    "derived": ("b", (24,), True),           # True where the source lacks the joint
    "fit_error": ("f", ("N", 24), True),     # |fit - source| per joint [m] (derived: vs derived target)
    "swap_fixed": ("b", ("N",), True),       # True where the left/right swap fix changed the frame
    "pose_valid": ("b", ("N",), True),
    "removed_rule": ("b", ("N",), False),         # set by filter_poses.py
    "removed_consistency": ("b", ("N",), False),
    "removed_action": ("b", ("N",), False),
}

# A windows file: training/evaluation windows of obs + pred frames at `fps`.
WINDOWS = {
    "obs": ("f", ("W", "To", 2), True),            # observed root positions [m]
    "pred": ("f", ("W", "Tp", 2), True),           # future root positions [m]
    "obs_pose": ("f", ("W", "To", 24, 3), False),  # observed SMPL-24 poses, pelvis-relative [m]
    "obs_pose_valid": ("b", ("W", "To"), False),
    "neighbours": ("f", ("W", "M", "To", 2), True),  # observed positions of up to M neighbours [m]
    "neighbours_valid": ("b", ("W", "M", "To"), True),
    "person": ("i", ("W",), True),
    "start_frame": ("i", ("W",), True),            # first observed frame, at the tracks' fps
    "scene": ("U", ("W",), True),
    "split": ("U", ("W",), True),
    "fps": ("f", (), True),
}

SCHEMAS = {"tracks": TRACKS, "poses": POSES, "windows": WINDOWS}


def check(data, schema, path):
    """Raise DataError unless `data` (dict of arrays) matches `schema`."""
    schema = SCHEMAS[schema] if isinstance(schema, str) else schema
    missing = [k for k, (_, _, req) in schema.items() if req and k not in data]
    if missing:
        raise DataError(f"{path}: missing key(s) {missing}; found {sorted(data)}")
    sizes = {}
    for key, (kind, shape, _) in schema.items():
        if key not in data:
            continue
        a = np.asarray(data[key])
        if a.dtype.kind != kind and not (kind == "f" and a.dtype.kind in "iu" and a.ndim == 0):
            raise DataError(f"{path}: '{key}' has dtype {a.dtype}, expected kind '{kind}'")
        if a.ndim != len(shape):
            raise DataError(f"{path}: '{key}' has shape {a.shape}, expected {len(shape)} dims {shape}")
        for dim, sym in zip(a.shape, shape):
            if isinstance(sym, int):
                if dim != sym:
                    raise DataError(f"{path}: '{key}' has shape {a.shape}, expected {shape}")
            elif sizes.setdefault(sym, dim) != dim:
                raise DataError(f"{path}: '{key}' has shape {a.shape}: size {dim} for {sym}, "
                                f"other keys have {sizes[sym]}")
        if kind == "f" and not np.all(np.isfinite(a)):
            bad = np.argwhere(~np.isfinite(a))[0]
            raise DataError(f"{path}: '{key}' holds NaN or inf (first at index {tuple(bad)})")
    if sizes.get("N", 1) == 0 or sizes.get("W", 1) == 0:
        raise DataError(f"{path}: file holds no rows")
    return data


def load(path, schema):
    """Read an npz and check it against a schema name ('tracks', 'poses', 'windows')."""
    return check(read_npz(path), schema, path)


def save(path, data, schema):
    """Check, then write atomically: a bad array never replaces a good file."""
    check(data, schema, path)
    atomic_save_npz(path, **data)
