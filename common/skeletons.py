"""Joint layouts, the SMPL-24 target skeleton, and how every source layout maps onto it.

SMPL-24 here is the topology (joint order and parents) of SMPL; no SMPL model file is used. Its
rest pose (TEMPLATE) is an upright adult standing with arms down, facing +x, left = +y, z up, in
metres, pelvis at the origin. The fit in convert_poses.py scales the bones per person.

Each source layout maps SMPL joints to its own joints ("direct": the source has the joint) or to
the midpoint of two of its joints; every other SMPL joint is derived geometrically by DERIVE. Both
midpoints and derived joints are marked derived in the output.
"""
import numpy as np

from common.kinematics import axis_rotation, yaw_of

SMPL24 = ["pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2",
          "left_ankle", "right_ankle", "spine3", "left_foot", "right_foot", "neck", "left_collar",
          "right_collar", "head", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
          "left_wrist", "right_wrist", "left_hand", "right_hand"]
SMPL24_PARENTS = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21]
IDX = {n: i for i, n in enumerate(SMPL24)}
# Left/right pairs, as (left index, right index), grouped the way the swap fix checks them.
LR = {s: (IDX["left_" + s], IDX["right_" + s]) for s in
      ["hip", "knee", "ankle", "foot", "collar", "shoulder", "elbow", "wrist", "hand"]}

# Rest pose: absolute joint positions [m] (left side; the right side mirrors y).
_REST_LEFT = {
    "pelvis": (0.0, 0.0, 0.0), "spine1": (-0.01, 0.0, 0.11), "spine2": (-0.01, 0.0, 0.24),
    "spine3": (-0.01, 0.0, 0.30), "neck": (-0.01, 0.0, 0.50), "head": (0.02, 0.0, 0.60),
    "left_hip": (0.0, 0.085, -0.08), "left_knee": (0.0, 0.09, -0.48),
    "left_ankle": (-0.01, 0.09, -0.90), "left_foot": (0.11, 0.10, -0.95),
    "left_collar": (-0.01, 0.072, 0.48), "left_shoulder": (-0.01, 0.18, 0.45),
    "left_elbow": (-0.01, 0.20, 0.18), "left_wrist": (-0.01, 0.21, -0.07),
    "left_hand": (-0.01, 0.2132, -0.15),
}


def _template():
    rest = np.zeros((24, 3))
    for name, p in _REST_LEFT.items():
        rest[IDX[name]] = p
        if name.startswith("left_"):
            rest[IDX["right_" + name[5:]]] = (p[0], -p[1], p[2])
    offsets = rest - rest[[max(p, 0) for p in SMPL24_PARENTS]]
    offsets[0] = 0.0
    return rest, offsets


TEMPLATE_REST, TEMPLATE_OFFSETS = _template()   # (24, 3) each

# ---------------------------------------------------------------- source layouts
LAYOUTS = {
    "smpl24": SMPL24,
    # JTA (Fabbri et al. 2018), joint ids 0..21 of the annotation files.
    "jta22": ["head_top", "head_center", "neck", "right_clavicle", "right_shoulder", "right_elbow",
              "right_wrist", "left_clavicle", "left_shoulder", "left_elbow", "left_wrist",
              "spine0", "spine1", "spine2", "spine3", "spine4", "right_hip", "right_knee",
              "right_ankle", "left_hip", "left_knee", "left_ankle"],
    # Human3.6M 17-joint layout used by VideoPose3D and most 3D pose estimators.
    "h36m17": ["pelvis", "right_hip", "right_knee", "right_ankle", "left_hip", "left_knee",
               "left_ankle", "spine", "thorax", "nose", "head_top", "left_shoulder",
               "left_elbow", "left_wrist", "right_shoulder", "right_elbow", "right_wrist"],
    # CMU mocap skeleton of the BVH conversions (31 joints, End Sites excluded).
    "cmu31": ["Hips", "LHipJoint", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RHipJoint",
              "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase", "LowerBack", "Spine", "Spine1",
              "Neck", "Neck1", "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
              "LeftFingerBase", "LeftHandIndex1", "LThumb", "RightShoulder", "RightArm",
              "RightForeArm", "RightHand", "RightFingerBase", "RightHandIndex1", "RThumb"],
    # The pybullet DeepMimic humanoid: its 15 joints plus the head centre and the toes.
    "deepmimic": ["root", "chest", "neck", "right_hip", "right_knee", "right_ankle",
                  "right_shoulder", "right_elbow", "right_wrist", "left_hip", "left_knee",
                  "left_ankle", "left_shoulder", "left_elbow", "left_wrist", "head", "right_toe",
                  "left_toe"],
    # JRDB 3D keypoints of the Human Scene Transformer preprocessing: the 33 BlazePose landmarks.
    "blazepose33": ["nose", "left_eye_inner", "left_eye", "left_eye_outer", "right_eye_inner",
                    "right_eye", "right_eye_outer", "left_ear", "right_ear", "mouth_left",
                    "mouth_right", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
                    "left_wrist", "right_wrist", "left_pinky", "right_pinky", "left_index",
                    "right_index", "left_thumb", "right_thumb", "left_hip", "right_hip",
                    "left_knee", "right_knee", "left_ankle", "right_ankle", "left_heel",
                    "right_heel", "left_foot_index", "right_foot_index"],
}


def _sym(pairs):
    """Expand {'X': src} with 'left_'/'right_' variants written once as 'side_'."""
    out = {}
    for smpl, src in pairs.items():
        if smpl.startswith("side_"):
            for side, s in (("left", "left"), ("right", "right")):
                fill = (lambda v: v.replace("side", s)) if isinstance(src, str) else None
                out[side + smpl[4:]] = fill(src) if fill else tuple(v.replace("side", s) for v in src)
        else:
            out[smpl] = src
    return out


# SMPL joint -> source joint name (direct) or (a, b) midpoint of two source joints.
TO_SMPL = {
    "smpl24": {n: n for n in SMPL24},
    "jta22": _sym({"pelvis": ("left_hip", "right_hip"), "neck": "neck", "head": "head_center",
                   "side_collar": "side_clavicle", "side_shoulder": "side_shoulder",
                   "side_elbow": "side_elbow", "side_wrist": "side_wrist", "side_hip": "side_hip",
                   "side_knee": "side_knee", "side_ankle": "side_ankle"}),
    "h36m17": _sym({"pelvis": "pelvis", "spine2": "spine", "neck": "thorax",
                    "head": ("nose", "head_top"), "side_shoulder": "side_shoulder",
                    "side_elbow": "side_elbow", "side_wrist": "side_wrist", "side_hip": "side_hip",
                    "side_knee": "side_knee", "side_ankle": "side_ankle"}),
    "cmu31": {"pelvis": "Hips", "spine1": "Spine", "spine3": "Spine1", "neck": "Neck1", "head": "Head",
              "left_hip": "LeftUpLeg", "left_knee": "LeftLeg", "left_ankle": "LeftFoot",
              "left_foot": "LeftToeBase", "right_hip": "RightUpLeg", "right_knee": "RightLeg",
              "right_ankle": "RightFoot", "right_foot": "RightToeBase",
              "left_shoulder": "LeftArm", "left_elbow": "LeftForeArm", "left_wrist": "LeftHand",
              "left_hand": "LeftHandIndex1", "right_shoulder": "RightArm",
              "right_elbow": "RightForeArm", "right_wrist": "RightHand",
              "right_hand": "RightHandIndex1"},
    "deepmimic": _sym({"pelvis": "root", "spine2": "chest", "neck": "neck", "head": "head",
                       "side_hip": "side_hip", "side_knee": "side_knee", "side_ankle": "side_ankle",
                       "side_foot": "side_toe", "side_shoulder": "side_shoulder",
                       "side_elbow": "side_elbow", "side_wrist": "side_wrist"}),
    "blazepose33": _sym({"pelvis": ("left_hip", "right_hip"),
                         "neck": ("left_shoulder", "right_shoulder"),
                         "head": ("left_ear", "right_ear"), "side_hip": "side_hip",
                         "side_knee": "side_knee", "side_ankle": "side_ankle",
                         "side_foot": "side_foot_index", "side_shoulder": "side_shoulder",
                         "side_elbow": "side_elbow", "side_wrist": "side_wrist",
                         "side_hand": ("side_index", "side_pinky")}),
}

SPINE_CHAIN = ["pelvis", "spine1", "spine2", "spine3", "neck"]


def body_facing(t):
    """Horizontal forward direction (..., 2), not normalised, of SMPL-24 joints (..., 24, 3) (numpy
    or torch), from the hip and shoulder axes: forward = left x up, with left = (left hip - right
    hip) + (left shoulder - right shoulder); in numpy, NaN joints count as zero."""
    left = (t[..., IDX["left_hip"], :2] - t[..., IDX["right_hip"], :2]
            + t[..., IDX["left_shoulder"], :2] - t[..., IDX["right_shoulder"], :2])
    if isinstance(t, np.ndarray):
        left = np.nan_to_num(left)
        return np.stack([left[..., 1], -left[..., 0]], -1)
    import torch                       # here, so that numpy-only stages do not load torch
    return torch.stack([left[..., 1], -left[..., 0]], -1)


def body_forward(t):
    """Horizontal unit forward direction (..., 2) of SMPL-24 joints (..., 24, 3) (body_facing)."""
    f = body_facing(t)
    return f / (np.linalg.norm(f, axis=-1, keepdims=True) + 1e-9)


def map_to_smpl(joints, joint_format):
    """Source joints (..., J, 3) -> SMPL-24 targets (..., 24, 3) with NaN where the source lacks
    the joint, and `direct` (24,) bool: True where the SMPL joint is a source joint itself."""
    if joint_format not in TO_SMPL:
        raise ValueError(f"unknown joint format '{joint_format}'; known: {sorted(TO_SMPL)}")
    names = {n: i for i, n in enumerate(LAYOUTS[joint_format])}
    out = np.full(joints.shape[:-2] + (24, 3), np.nan)
    direct = np.zeros(24, bool)
    for smpl, src in TO_SMPL[joint_format].items():
        if isinstance(src, str):
            out[..., IDX[smpl], :] = joints[..., names[src], :]
            direct[IDX[smpl]] = True
        else:
            out[..., IDX[smpl], :] = 0.5 * (joints[..., names[src[0]], :] + joints[..., names[src[1]], :])
    return out, direct


def heading_aligned(pose):
    """Rotate each pelvis-relative pose (N, 24, 3) about z so that it faces +x."""
    rot = axis_rotation("z", -yaw_of(body_forward(pose)))        # (N, 3, 3)
    return np.einsum("nij,nkj->nki", rot, pose)


def derive_missing(t):
    """Fill the NaN joints of SMPL-24 targets t (..., 24, 3) geometrically, in place; returns t.

    pelvis = mid-hips; neck = mid-shoulders; spine joints interpolated along the spine chain by the
    template's proportions; collars 40 % of the way neck -> shoulder; head 10 cm above the neck;
    hands 8 cm beyond the wrist along the forearm; feet 12 cm ahead of and 5 cm below the ankle
    along the body's forward direction (from the hip and shoulder axes).
    """
    def fill(name, value):
        i = IDX[name]
        miss = np.isnan(t[..., i, :]).any(-1, keepdims=True)
        t[..., i, :] = np.where(miss, value, t[..., i, :])

    mid = lambda a, b: 0.5 * (t[..., IDX[a], :] + t[..., IDX[b], :])
    fill("pelvis", mid("left_hip", "right_hip"))
    fill("neck", mid("left_shoulder", "right_shoulder"))
    height = TEMPLATE_REST[[IDX[n] for n in SPINE_CHAIN], 2]
    for k in range(1, 4):
        lo = max(i for i in range(k) if not np.isnan(t[..., IDX[SPINE_CHAIN[i]], :]).all())
        hi = min(i for i in range(k + 1, 5) if not np.isnan(t[..., IDX[SPINE_CHAIN[i]], :]).all())
        w = (height[k] - height[lo]) / (height[hi] - height[lo])
        a, b = t[..., IDX[SPINE_CHAIN[lo]], :], t[..., IDX[SPINE_CHAIN[hi]], :]
        fill(SPINE_CHAIN[k], a + w * (b - a))
    fill("head", t[..., IDX["neck"], :] + np.array([0.0, 0.0, 0.10]))
    f2 = body_forward(t)
    forward = np.concatenate([f2, np.zeros(f2.shape[:-1] + (1,))], -1)
    for s in ("left", "right"):
        sh, el, wr = (t[..., IDX[f"{s}_{n}"], :] for n in ("shoulder", "elbow", "wrist"))
        fill(f"{s}_collar", t[..., IDX["neck"], :] + 0.4 * (sh - t[..., IDX["neck"], :]))
        arm = wr - el
        fill(f"{s}_hand", wr + 0.08 * arm / (np.linalg.norm(arm, axis=-1, keepdims=True) + 1e-9))
        fill(f"{s}_foot", t[..., IDX[f"{s}_ankle"], :] + 0.12 * forward - np.array([0, 0, 0.05]))
    return t


# ---------------------------------------------------------------- the DeepMimic humanoid
# Joint origins of pybullet_data/humanoid/humanoid.urdf (y up, x forward, z right) times the
# globalScaling 0.25 DeepMimic loads it with, in the order of LAYOUTS["deepmimic"]; the last three
# are points on the head sphere centre and under the toes of the foot boxes.
DEEPMIMIC_PARENTS = [-1, 0, 1, 0, 3, 4, 1, 6, 7, 0, 9, 10, 1, 12, 13, 2, 5, 11]
DEEPMIMIC_OFFSETS = 0.25 * np.array([
    [0, 0, 0], [0, 0.944604, 0], [0, 0.895576, 0],
    [0, 0, 0.339548], [0, -1.686184, 0], [0, -1.639480, 0],
    [-0.0962, 0.974, 0.73244], [0, -1.099152, 0], [0, -1.035788, 0],
    [0, 0, -0.339548], [0, -1.686184, 0], [0, -1.639480, 0],
    [-0.0962, 0.974, -0.73244], [0, -1.099152, 0], [0, -1.035788, 0],
    [0, 0.7, 0], [0.44, -0.18, 0], [0.44, -0.18, 0]])
# Order of the joints in a DeepMimic motion frame after [duration, root xyz, root quat]:
# (layout index, 4 = quaternion w x y z | 1 = revolute angle about z).
DEEPMIMIC_MOTION_DOFS = [(1, 4), (2, 4), (3, 4), (4, 1), (5, 4), (6, 4), (7, 1),
                         (9, 4), (10, 1), (11, 4), (12, 4), (13, 1)]
