"""Small files in the published formats of sources we cannot download here (JTA, JRDB, H36M),
made from the shipped walk clip so the true joints are known."""
import json

import numpy as np

from common.kinematics import axis_rotation
from common.skeletons import IDX, LAYOUTS


def smpl_to(fmt, s):
    """SMPL-24 joints (..., 24, 3) -> joints of a source layout (synthetic, for fixtures)."""
    g = lambda n: s[..., IDX[n], :]
    up = np.array([0.0, 0.0, 1.0])
    if fmt == "jta22":
        spine = {f"spine{k}": g("neck") + (k + 1) / 6 * (g("pelvis") - g("neck")) for k in range(5)}
        src = {"head_top": g("head") + 0.12 * up, "head_center": g("head"), "neck": g("neck"),
               "right_clavicle": g("right_collar"), "left_clavicle": g("left_collar"), **spine}
    elif fmt == "h36m17":
        src = {"pelvis": g("pelvis"), "spine": g("spine2"), "thorax": g("neck"),
               "nose": g("head") - 0.06 * up, "head_top": g("head") + 0.06 * up}
    else:
        raise ValueError(fmt)
    out = []
    for name in LAYOUTS[fmt]:
        out.append(src[name] if name in src else g(name))
    return np.stack(out, -2)


CAM_HEIGHT, CAM_PITCH = 6.0, np.deg2rad(35)


def world_to_camera(p):
    """z-up world (x forward) -> a camera 6 m up, pitched 35 deg down: x right, y down, z forward."""
    q = p - np.array([0.0, 0.0, CAM_HEIGHT])
    q = q @ axis_rotation("y", -CAM_PITCH).T        # look down
    return np.stack([-q[..., 1], -q[..., 2], q[..., 0]], -1)


def two_walkers(walk):
    """Two people (T, 24, 3) each, 6 and 9 m in front of the camera."""
    a = walk + np.array([6.0, -1.0, 0.0])
    b = walk + np.array([9.0, 1.5, 0.0])
    return a, b


def write_jta_json(path, people):
    rows = []
    for pid, seq in enumerate(people):
        cam = world_to_camera(smpl_to("jta22", seq))
        for f, joints in enumerate(cam):
            for j, (x, y, z) in enumerate(joints):
                rows.append([f + 1, pid, j, 100.0, 200.0, x, y, z, 0, 0])
    with open(path, "w") as fh:
        json.dump(rows, fh)


def write_ndjson(path, people, variant):
    lines = [json.dumps({"scene": {"id": 0, "p": 0, "s": 0, "e": 12 * (len(people[0]) - 1), "fps": 2.5}})]
    for pid, seq in enumerate(people):
        for f, s in enumerate(seq):
            tr = {"f": 12 * f, "p": pid, "x": float(s[0, 0]), "y": float(s[0, 1])}
            if variant == "jta":
                cam = world_to_camera(smpl_to("jta22", s))
                for j, (x, y, z) in enumerate(cam):
                    tr[f"x{j}"], tr[f"y{j}"], tr[f"z{j}"] = float(x), float(y), float(z)
            if variant == "jrdb":
                kp = np.zeros((33, 3))
                for i, name in enumerate(LAYOUTS["blazepose33"]):
                    base = {"left_ear": "head", "right_ear": "head", "nose": "head",
                            "left_heel": "left_ankle", "right_heel": "right_ankle",
                            "left_foot_index": "left_foot", "right_foot_index": "right_foot"}.get(name)
                    if name in IDX:
                        kp[i] = s[IDX[name]]
                    elif base:
                        kp[i] = s[IDX[base]]
                    else:   # eyes, mouth, fingers: near head / wrists
                        kp[i] = s[IDX["head"]] if ("eye" in name or "mouth" in name) else s[IDX[name.split("_")[0] + "_wrist"]]
                tr["keypoints"] = None if f == 1 else kp.tolist()
            lines.append(json.dumps({"track": tr}))
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
