"""Make the embedded demo dataset: SYNTHETIC pedestrians built from the pybullet mocap clips.

Writes  <out_dir>/demo_tracks.npz    tracks (schema TRACKS), joint_format smpl24, 2.5 fps, world joints
        <out_dir>/demo_actions.csv   action label of every row: scene,person,frame,action
        <out_dir>/demo_planted.npz   where imperfections were planted: person, frame, swap, bad
        <out_dir>/demo_tracks.npz.config.yaml
(out/demo/ by default; the committed copies in demo/ are what it writes, byte for byte)

Nothing here is real data. Each person follows a smooth random path (walkers 0.8-1.6 m/s,
runners 2.5-3.5 m/s, standers with a slow sway) while a shipped DeepMimic clip (walk, walk
forward, turns, run) plays at the phase rate that matches their speed; the clip's joints are
mapped to SMPL-24 (skeletons.map_to_smpl + derive_missing), scaled per person (height 0.9-1.1 x)
and turned to face along the path. Then imperfections are planted at known rows:
  swap: a frame whose left/right labels are swapped: 'whole' body, 'legs' or 'arms'
  bad:  'jitter' (all joints noisy, a few far off), 'lying' (body tipped over on the ground,
        labelled walking like the frames around it), 'sitting' (a stop of 5-10 frames sitting
        on a bench, labelled sitting in the actions file)
Scenes 0-2 are the train split, 3 val, 4 test. `generate` also returns each person's latent state
and `sample_futures` draws its future from the path model: demo/bayes_bound.py uses them.

    python demo/make_demo_data.py --out-dir demo   # rewrites the committed files in demo/ (the same bytes)
"""
import dataclasses
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from common.config import load_config, save_config  # noqa: E402
from common.io import DataError, atomic_save_npz, atomic_write_text, seed_everything  # noqa: E402
from common.kinematics import axis_rotation, yaw_of  # noqa: E402
from common.readers import deepmimic_smpl24, load_deepmimic_frames, make_tracks, shipped_motion  # noqa: E402
from common.schema import save  # noqa: E402
from common.skeletons import IDX, LR  # noqa: E402


@dataclasses.dataclass
class Config:
    out_dir: str = "out/demo"        # folder written (demo/ holds the committed copies, the same bytes)
    seed: int = 0
    fps: float = 2.5
    scenes: int = 5
    people_per_scene: int = 12
    min_frames: int = 40
    max_frames: int = 70
    p_runner: float = 0.15
    p_stander: float = 0.15
    p_swap: float = 0.04          # per frame
    p_jitter: float = 0.03
    p_lying: float = 0.01
    p_sitter: float = 0.15        # per person: one sitting stop
    pose_noise: float = 0.01      # estimator noise on every joint [m]


WALK_CLIPS = ["humanoid3d_walk.txt", "walker/0walk_forward.txt", "walker/turn_left0.txt",
              "walker/turn_left1.txt", "walker/turn_right0.txt", "walker/turn_right1.txt"]
RUN_CLIPS = ["humanoid3d_run.txt"]


def clip_local_poses(name):
    """SMPL-24 joints of a clip relative to the pelvis ground point, facing +x: (T, 24, 3),
    the clip's speed [m/s] and cycle duration [s]."""
    frames = load_deepmimic_frames(shipped_motion(name))
    smpl = deepmimic_smpl24(frames)
    left = smpl[:, IDX["left_hip"]] - smpl[:, IDX["right_hip"]]
    yaw = yaw_of(np.stack([left[:, 1], -left[:, 0]], -1))
    local = smpl.copy()
    local[..., :2] -= smpl[:, :1, :2]
    local = np.einsum("tij,tkj->tki", axis_rotation("z", -yaw), local)
    duration = frames[:-1, 0].sum()
    speed = np.linalg.norm(frames[-1, [1, 3]] - frames[0, [1, 3]]) / duration
    return local[:-1], speed, duration          # the last frame repeats the first


def sitting_pose(stand):
    """A person sitting on a bench, from a standing pose (24, 3) facing +x."""
    p = stand.copy()
    p[:, 2] -= 0.45                                    # pelvis 45 cm lower
    for s in ("left", "right"):
        hip, knee, ankle, foot = (IDX[f"{s}_{n}"] for n in ("hip", "knee", "ankle", "foot"))
        p[knee] = p[hip] + [0.42, 0.0, 0.0]
        p[ankle] = p[knee] + [0.0, 0.0, -0.42]
        p[foot] = p[ankle] + [0.12, 0.0, -0.05]
    return p


SUB = 12                                         # the path is integrated at 30 Hz (12 steps a frame)


def step_path(pos, yaw, yaw_rate, v, stander, noise, dt):
    """One 30 Hz step of the path model, for one person or arrays of samples (pos (..., 2)): the
    heading rate is an Ornstein-Uhlenbeck process (decay 0.5 /s, 0.6 rad/s per sqrt(s) of unit
    `noise`; damped for standers), the speed v is the person's own (0 while sitting)."""
    yaw_rate = yaw_rate + (-0.5 * yaw_rate * dt + 0.6 * np.sqrt(dt) * noise)
    if stander:
        yaw_rate = yaw_rate * 0.9
    yaw = yaw + yaw_rate * dt
    return pos + v * dt * np.stack([np.cos(yaw), np.sin(yaw)], -1), yaw, yaw_rate


def sitting_at(latent, frame):
    """Whether a person is in its sitting stop (walkers only; sit_at -1: none) at a frame."""
    return 0 <= latent["sit_at"] <= frame < latent["sit_at"] + latent["sit_len"]


def make_person(rng, cfg, clips, n_frames):
    """Path (T, 2), yaw (T,), local poses (T, 24, 3), action labels and the latent state of one
    person (kind, speed, sitting stop, heading rate (T,) at every frame)."""
    kind = rng.choice(["walker", "runner", "stander"],
                      p=[1 - cfg.p_runner - cfg.p_stander, cfg.p_runner, cfg.p_stander])
    name = rng.choice(RUN_CLIPS if kind == "runner" else WALK_CLIPS)
    poses, clip_speed, cycle = clips[name]
    speed = {"walker": rng.uniform(0.8, 1.6), "runner": rng.uniform(2.5, 3.5), "stander": 0.0}[kind]
    dt = 1.0 / (cfg.fps * SUB)
    yaw = rng.uniform(-np.pi, np.pi)
    pos = rng.uniform(-8, 8, size=2)
    yaw_rate, phase = 0.0, rng.uniform()
    stand = poses.mean(0)                        # cycle average: a neutral standing pose
    sit_at = rng.integers(5, n_frames - 15) if (kind == "walker" and rng.uniform() < cfg.p_sitter) else -1
    latent = {"kind": kind, "speed": speed, "sit_at": sit_at, "sit_len": rng.integers(5, 11)}
    path, yaws, rates, local, actions = [], [], [], [], []
    for k in range(n_frames * SUB):
        frame = k // SUB
        sitting = sitting_at(latent, frame)
        v = 0.0 if sitting else speed
        pos, yaw, yaw_rate = step_path(pos, yaw, yaw_rate, v, kind == "stander", rng.normal(), dt)
        phase = (phase + v / clip_speed * dt / cycle) % 1.0
        if k % SUB == 0:
            if sitting:
                pose = sitting_pose(stand)
            elif kind == "stander":
                pose = stand + rng.normal(0, 0.005, size=3)
            else:
                pose = poses[int(phase * len(poses)) % len(poses)]
            path.append(pos.copy()); yaws.append(yaw); rates.append(yaw_rate); local.append(pose)
            actions.append("sitting" if sitting else {"walker": "walking", "runner": "running",
                                                      "stander": "standing"}[kind])
    latent["yaw_rate"] = np.array(rates)
    return np.array(path), np.array(yaws), np.array(local), actions, latent


def sample_futures(latent, frame, steps, n, rng, fps=2.5):
    """n draws (n, steps, 2) of a person's path at the `steps` frames after `frame` (an index into
    its own frames) from the path model, given its latent state there (a latent of `generate`)."""
    dt = 1.0 / (fps * SUB)
    pos = np.repeat(latent["path"][frame][None], n, 0)                 # (n, 2)
    yaw, yaw_rate = np.full(n, latent["yaw"][frame]), np.full(n, latent["yaw_rate"][frame])
    out = []
    for k in range(frame * SUB + 1, (frame + steps) * SUB + 1):        # frame f is drawn after step f * SUB
        v = 0.0 if sitting_at(latent, k // SUB) else latent["speed"]
        pos, yaw, yaw_rate = step_path(pos, yaw, yaw_rate, v, latent["kind"] == "stander", rng.normal(size=n), dt)
        if k % SUB == 0:
            out.append(pos)
    return np.stack(out, 1)


def plant(rng, cfg, local, actions):
    """Choose rows for swaps and bad poses (disjoint) and modify the local poses in place."""
    n = len(local)
    swap = np.full(n, "", dtype="<U5")
    bad = np.full(n, "", dtype="<U7")
    bad[np.array(actions) == "sitting"] = "sitting"
    free = lambda: np.flatnonzero((swap == "") & (bad == ""))
    for label, p in (("jitter", cfg.p_jitter), ("lying", cfg.p_lying)):
        rows = free()
        for i in rows[rng.uniform(size=len(rows)) < p]:
            bad[i] = label
            if label == "jitter":
                local[i] += rng.normal(0, 0.08, size=local[i].shape)
                far = rng.choice(24, size=4, replace=False)
                local[i, far] += rng.normal(0, 1, size=(4, 3)) * rng.uniform(0.25, 0.5) / np.sqrt(3)
            else:
                pitch = rng.choice([-1, 1]) * rng.uniform(np.deg2rad(75), np.deg2rad(105))
                local[i] = local[i] @ axis_rotation("y", pitch).T
                local[i, :, 2] += 0.15 - local[i, 0, 2]
    rows = free()
    groups = {"whole": list(LR), "legs": ["knee", "ankle", "foot"], "arms": ["elbow", "wrist", "hand"]}
    for i in rows[rng.uniform(size=len(rows)) < cfg.p_swap]:
        swap[i] = rng.choice(list(groups))
        for g in groups[swap[i]]:
            l, r = LR[g]
            local[i, [l, r]] = local[i, [r, l]]
    return swap, bad


def generate(cfg):
    """Columns of every row (person, frame, root, scene, split, joints, action, swap, bad) and the
    latent state of every person (make_person's, with `start`, its first frame)."""
    seed_everything(cfg.seed)
    rng = np.random.default_rng(cfg.seed)
    clips = {name: clip_local_poses(name) for name in WALK_CLIPS + RUN_CLIPS}
    splits = ["train"] * max(cfg.scenes - 2, 1) + ["val", "test"]
    cols = {k: [] for k in ("person", "frame", "root", "scene", "split", "joints", "action",
                            "swap", "bad")}
    latents = []
    pid = 0
    for s in range(cfg.scenes):
        for _ in range(cfg.people_per_scene):
            n = int(rng.integers(cfg.min_frames, cfg.max_frames + 1))
            start = int(rng.integers(0, 30))
            path, yaw, local, actions, latent = make_person(rng, cfg, clips, n)
            latents.append({**latent, "start": start, "path": path, "yaw": yaw})
            local = local * rng.uniform(0.9, 1.1) + rng.normal(0, cfg.pose_noise, size=local.shape)
            swap, bad = plant(rng, cfg, local, actions)
            world = np.einsum("tij,tkj->tki", axis_rotation("z", yaw), local)
            world[..., :2] += path[:, None]
            cols["person"].append(np.full(n, pid)); cols["frame"].append(start + np.arange(n))
            cols["root"].append(world[:, 0, :2]); cols["joints"].append(world)
            cols["scene"].append(np.full(n, f"demo_scene{s}")); cols["split"].append(np.full(n, splits[s]))
            cols["action"].append(np.array(actions)); cols["swap"].append(swap); cols["bad"].append(bad)
            pid += 1
    return {k: np.concatenate(v) for k, v in cols.items()}, latents


def main(argv=None):
    cfg = load_config(Config, argv, "make the synthetic demo dataset")
    c, latents = generate(cfg)
    tracks_path = os.path.join(cfg.out_dir, "demo_tracks.npz")
    tracks = make_tracks(c["person"], c["frame"], c["root"], c["scene"], c["split"], cfg.fps,
                         "smpl24", c["joints"], path=tracks_path)
    save(tracks_path, tracks, "tracks")
    order = np.lexsort((c["frame"], c["person"]))
    atomic_save_npz(os.path.join(cfg.out_dir, "demo_planted.npz"), person=c["person"][order],
                    frame=c["frame"][order], swap=c["swap"][order], bad=c["bad"][order])
    lines = ["scene,person,frame,action"] + [
        f"{s},{p},{f},{a}" for s, p, f, a in zip(c["scene"][order], c["person"][order],
                                                 c["frame"][order], c["action"][order])]
    atomic_write_text(os.path.join(cfg.out_dir, "demo_actions.csv"), "\n".join(lines) + "\n")
    save_config(cfg, tracks_path)
    print(f"demo data: {len(latents)} people, {len(order)} rows in {cfg.scenes} scenes -> {tracks_path}; "
          f"planted {np.count_nonzero(c['swap'])} swaps, "
          + ", ".join(f"{np.count_nonzero(c['bad'] == b)} {b}" for b in ("jitter", "lying", "sitting")))


if __name__ == "__main__":
    try:
        main()
    except DataError as e:
        raise SystemExit(f"make_demo_data: error: {e}")
