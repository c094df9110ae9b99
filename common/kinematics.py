"""Rotations and forward kinematics shared by the readers, the demo generator and the SMPL-24 fit.

Quaternions are (w, x, y, z). Forward kinematics works on numpy arrays and torch tensors alike:
    G_j = G_parent(j) @ R_j,    p_j = p_parent(j) + G_parent(j) @ offset_j
so a joint's rotation moves its children, as in BVH, URDF and SMPL.
"""
import numpy as np

# Y-up (DeepMimic, BVH) to Z-up world: (x, y, z) -> (x, -z, y), a rotation of +90 deg about x.
Y_UP_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def quat_to_mat(q):
    """(..., 4) w x y z -> (..., 3, 3)."""
    q = np.asarray(q, dtype=np.float64)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def mat_to_quat(m):
    """(..., 3, 3) -> (..., 4) w x y z with w >= 0."""
    m = np.asarray(m, dtype=np.float64)
    t = np.stack([
        1 + m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2],
        1 + m[..., 0, 0] - m[..., 1, 1] - m[..., 2, 2],
        1 - m[..., 0, 0] + m[..., 1, 1] - m[..., 2, 2],
        1 - m[..., 0, 0] - m[..., 1, 1] + m[..., 2, 2],
    ], -1)
    k = np.argmax(t, axis=-1)
    cand = np.stack([
        np.stack([t[..., 0], m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]], -1),
        np.stack([m[..., 2, 1] - m[..., 1, 2], t[..., 1], m[..., 1, 0] + m[..., 0, 1], m[..., 0, 2] + m[..., 2, 0]], -1),
        np.stack([m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] + m[..., 0, 1], t[..., 2], m[..., 2, 1] + m[..., 1, 2]], -1),
        np.stack([m[..., 1, 0] - m[..., 0, 1], m[..., 0, 2] + m[..., 2, 0], m[..., 2, 1] + m[..., 1, 2], t[..., 3]], -1),
    ], -2)
    q = np.take_along_axis(cand, k[..., None, None], axis=-2)[..., 0, :]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return q * np.where(q[..., :1] < 0, -1.0, 1.0)


def axis_rotation(axis, angle):
    """Rotation matrices (..., 3, 3) of `angle` radians about coordinate axis 'x', 'y' or 'z'."""
    c, s = np.cos(angle), np.sin(angle)
    o, z = np.ones_like(angle), np.zeros_like(angle)
    rows = {"x": [[o, z, z], [z, c, -s], [z, s, c]],
            "y": [[c, z, s], [z, o, z], [-s, z, c]],
            "z": [[c, -s, z], [s, c, z], [z, z, o]]}[axis]
    return np.stack([np.stack(r, -1) for r in rows], -2)


def yaw_of(forward_xy):
    """Heading angle of a horizontal direction (..., 2)."""
    return np.arctan2(forward_xy[..., 1], forward_xy[..., 0])


def forward_kinematics(parents, offsets, local_rot, root_pos):
    """Joint positions (..., J, 3) and global rotations (..., J, 3, 3).

    parents: list of J parent indices (-1 for the root, parents before children);
    offsets (..., J, 3) rest offsets from the parent; local_rot (..., J, 3, 3); root_pos (..., 3).
    Works for numpy arrays and torch tensors.
    """
    xp = np if isinstance(local_rot, np.ndarray) else __import__("torch")
    glob, pos = [], []
    for j, p in enumerate(parents):
        if p < 0:
            glob.append(local_rot[..., j, :, :])
            pos.append(root_pos)
        else:
            glob.append(glob[p] @ local_rot[..., j, :, :])
            pos.append(pos[p] + (glob[p] @ offsets[..., j, :, None])[..., 0])
    return xp.stack(pos, -2), xp.stack(glob, -3)
