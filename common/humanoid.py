"""The locomotion environment: the DeepMimic humanoid of pybullet_data following a root trajectory.

Used by train_locomotion.py (PPO), common/rollouts.py (rollouts of case files: evaluate.py
locomotion, train_locoval.py's labels). PyBullet DIRECT mode, flat ground, 240 Hz simulation, 30 Hz control,
stable PD (`STABLE_PD_CONTROL`) re-issued every substep, as the pretrained DeepMimic walk needs.

Frames: inside, the simulation is DeepMimic's (y up, humanoid loaded with globalScaling 0.25);
everything this module takes or returns is the project's world: z up, metres, (x, y) on the ground
(`yup_to_world`: (x, y, z) -> (x, -z, y)). A heading (yaw) is the angle of the body's forward axis
on the ground.

The observation and the reward are written as their equations in `observation` and `reward`
(section "the observation and the reward" below); the environment runs fast versions of them
(HumanoidEnv._observation_parts, HumanoidEnv._reward), tested equal (tests/test_stage1.py).
Observation = DeepMimic's 197 numbers (phase, root height, then for the 15 links position and
rotation (w x y z) relative to the root in the heading frame, then their linear and angular
velocities), exactly as the shipped policies were trained on, followed by the task: the target
root positions 0, 0.4, ..., 4.8 s ahead (13 points, PACER used 15 points 0.4 s apart) relative to
the root in the heading frame (26 numbers), optionally shown with an outer-loop lead (`lead` k:
every shown target is moved by k times the along-path part of (p(t) - root), p(t) the target now,
along the path's direction of motion now, so a humanoid that lags sees the path further ahead;
and `lead_cross` c: moved by c times the part across it, so one that drifts off sideways sees
the path further over; neither where the path moves slower than LEAD_MIN_SPEED; 0 is the path as
it is).
Phase clock: DeepMimic's phase (observation and style reference) runs at the walk clip's rate, so
the clip's cadence; with `phase_speed` e > 0 it runs faster where the path does,
    rate(t) = clip((v_path(t) / v_clip) ** e, 1, PHASE_RATE_MAX),
v_path the path's mean speed over the next PHASE_LOOKAHEAD s and v_clip the clip's root speed
(~0.98 m/s): a humanoid on a fast path is asked for quicker steps, as people take them, rather than
only for longer strides than the clip's; never slower than the clip's (the walk falls on a slowed
clock: docs/experiments.md H14; the committed slow skill walks on the clip's clock).
Reward (PACER's structure):
    r = w_traj * exp(-2 d^2) + w_style * exp(-2 sum_j w_j theta_j^2) - w_power * sum_j,axes |tau_j omega_j|
      [+ w_vel * exp(-2 |v_root - v_path|^2), optional, not PACER's: a speed signal that does not
       vanish when the humanoid lags a metre behind]
d = root-to-target distance on the ground (to the path itself, whatever the lead); theta_j = angle
between joint j's rotation and the style clip's at the current phase (DeepMimic's pose term); tau
from the PD law (stable PD reports no torques), clipped to the joint's force limit. Episodes end
when a body part other than the feet touches the ground (a fall) or, in training, when the root is
more than `max_dist` from the target.

The stand skill (`stand_radius` r > 0; evaluation only, nothing of it is learned): the walk cannot
hold still (stable PD is too soft against the ground: checkpoints/README.md, "Holding still"), so a
path whose mean distance from its start is at most r is handed to a fixed controller instead of
the policy: the humanoid starts standing (all joints at zero, h0's place, heading and root
velocity) and holds that pose with POSITION_CONTROL motors (constraints inside the contact solve,
so the ground's force is in them), its ankles pitched by a balance law on the whole body's centre
of mass c relative to the ankles, in the heading frame:
    pitch = STAND_KC * (c_fwd - STAND_COM_AHEAD) + STAND_DC * v_fwd     (v: c's velocity)
the policy's actions are ignored on such paths.
"""
import dataclasses
import math

import numpy as np

from common.kinematics import axis_rotation, yaw_of
from common.readers import deepmimic_smpl24, load_deepmimic_frames, shipped_motion
from common.skeletons import body_forward, heading_aligned
from common.trajectories import FPS, POINTS

# pybullet link indices of the humanoid loaded with URDF_MAINTAIN_LINK_ORDER (= DeepMimic's order)
PB_LINKS = ["root", "chest", "neck", "right_hip", "right_knee", "right_ankle", "right_shoulder",
            "right_elbow", "right_wrist", "left_hip", "left_knee", "left_ankle", "left_shoulder",
            "left_elbow", "left_wrist"]
# controlled joints in DeepMimic's motion / action order
JOINTS = ["chest", "neck", "right_hip", "right_knee", "right_ankle", "right_shoulder", "right_elbow",
          "left_hip", "left_knee", "left_ankle", "left_shoulder", "left_elbow"]
JOINT_IDS = [PB_LINKS.index(n) for n in JOINTS]
DOFS = [4, 4, 4, 1, 4, 4, 1, 4, 1, 4, 4, 1]
KP = [1000, 100, 500, 500, 400, 400, 300, 500, 500, 400, 400, 300]
KD = [100, 10, 50, 50, 40, 40, 30, 50, 50, 40, 40, 30]
MAX_FORCE = [200, 50, 200, 150, 90, 100, 60, 200, 150, 90, 100, 60]
STYLE_W = np.array([0.10416, 0.0625, 0.10416, 0.0625, 0.041666, 0.0625, 0.0416, 0.10416, 0.0625,
                    0.0416, 0.0625, 0.0416])        # DeepMimic's pose weights of these joints
SPHERICAL = [k for k, d in enumerate(DOFS) if d == 4]
REVOLUTE = [k for k, d in enumerate(DOFS) if d == 1]
_COLS = np.cumsum([0] + DOFS[:-1]).tolist()             # first action column of each joint
# (joint, kp, kd, max force, style weight) per spherical / revolute joint, for the reward
_SPHERICAL_GAINS = [(k, KP[k], KD[k], MAX_FORCE[k], float(STYLE_W[k])) for k in SPHERICAL]
_REVOLUTE_GAINS = [(k, KP[k], KD[k], MAX_FORCE[k], float(STYLE_W[k])) for k in REVOLUTE]
_ALL_LINKS = list(range(15))
# The fast observation (`observation` as one matrix product, _observation_parts): rows (x y z | qx qy
# qz qw | v | omega) of the 15 links and (x 0 z | 0 ...) of the 13 targets, relative to the root in
# the simulation frame, times a (13, 15) block matrix of the heading h. Its first 13 columns turn a
# link's row into the heading frame: vectors by (rotation by -h about y)^T, the quaternion by
# qyaw(-h) * q written as (w, x, y, z); its last 2 turn a target into the heading frame on the
# world's axes (x, -z).
# _M_AT: the flattened positions of its entries that are not 0, in the order _observation_parts
# gives them: c, s, -s, c (vectors), ch, sh, sh, ch, -sh, ch, ch, -sh (quaternion), 1 (y up), and
# c, -s, -s, -c (targets)
_M_COLS = 15
_ROT = [(0, 0), (0, 2), (2, 0), (2, 2)]
_QUAT = [(0, 1), (0, 3), (1, 0), (1, 2), (2, 1), (2, 3), (3, 0), (3, 2)]
_M_AT = ([_M_COLS * i + j for i, j in _ROT] + [_M_COLS * (3 + i) + 3 + j for i, j in _QUAT]
         + [_M_COLS * (7 + i) + 7 + j for i, j in _ROT] + [_M_COLS * (10 + i) + 10 + j for i, j in _ROT]
         + [_M_COLS * k + k for k in (1, 8, 11)] + [13, 14, 2 * _M_COLS + 13, 2 * _M_COLS + 14])
# where _observation_parts writes its numbers into the product's operands, flattened one after the
# other: (28, 13) rows (15 links, all 13 numbers; 13 targets, x and z) then the (13, 15) matrix
_PRODUCT_AT = np.r_[0:15 * 13, [15 * 13 + 13 * i + j for i in range(13) for j in (0, 2)],
                    28 * 13 + np.array(_M_AT)]
# the observation's numbers in the product's (28, 15) flattened output: per link (position,
# rotation), per link (velocity, angular velocity), per target its 2 numbers
_OBS_AT = np.r_[[_M_COLS * i + j for i in range(15) for j in range(7)],
                [_M_COLS * i + j for i in range(15) for j in range(7, 13)],
                [_M_COLS * (15 + i) + j for i in range(13) for j in (13, 14)]]
FEET = {PB_LINKS.index("right_ankle"), PB_LINKS.index("left_ankle")}
# the stand skill: its pose (every joint at zero, as PD targets) and the ankles it pitches
REST_TARGETS = [[0.0, 0.0, 0.0, 1.0] if d == 4 else [0.0] for d in DOFS]
_ANKLE_LINKS = [PB_LINKS.index("right_ankle"), PB_LINKS.index("left_ankle")]
_ANKLE_JOINTS = [JOINTS.index("right_ankle"), JOINTS.index("left_ankle")]
SIM_HZ, CONTROL_HZ = 240, 30
SUBSTEPS = SIM_HZ // CONTROL_HZ
TASK_POINTS, TASK_DT = POINTS, 1.0 / FPS       # the case-file horizon: 13 points 0.4 s apart
STATE_SIZE, TASK_SIZE = 197, 2 * TASK_POINTS
_TASK_STEPS = np.arange(TASK_POINTS) * round(TASK_DT * CONTROL_HZ)   # 0, 12, ..., 144 control steps
# h0 of a case without a pose (common/rollouts.py): the walk clip at this phase of its cycle, the start
# the humanoid stayed up best from on validation paths (docs/experiments.md H3)
START_PHASE = 0.6875
LEAD_MIN_SPEED = 0.3      # m/s: no lead where the path moves slower (standing: no direction to lead along)
# the path's direction of motion (the lead's) and velocity (w_vel's) now: its central difference
# over 2 CENTRAL_STEPS control steps = CENTRAL_DT = 0.2 s
CENTRAL_STEPS = 3
CENTRAL_DT = 2 * CENTRAL_STEPS / CONTROL_HZ
LEAD_MIN_STEP = LEAD_MIN_SPEED * 2 * CENTRAL_STEPS / CONTROL_HZ     # m: the move over CENTRAL_DT at it
REF_POINTS = 240          # the style reference: the clip's joint rotations at this many phases of its cycle
PHASE_RATE_MAX = 1.5      # the speed-set phase clock's fastest rate (x the clip's)
PHASE_LOOKAHEAD = 0.5     # s: the path speed that sets it is its mean over this much ahead
# the stand skill's balance law (module docstring; measured on standing starts, checkpoints/README.md)
STAND_KC, STAND_DC = -5.0, -2.0   # rad per m of centre-of-mass offset, rad per m/s of its velocity
STAND_COM_AHEAD = 0.045           # m: the centre of mass held over mid-foot (soles span -0.04..0.13 m)
CLIPS = ["humanoid3d_walk.txt", "humanoid3d_run.txt", "walker/0walk_forward.txt",
         "walker/turn_left0.txt", "walker/turn_left1.txt", "walker/turn_right0.txt",
         "walker/turn_right1.txt"]


def yup_to_world(v):
    v = np.asarray(v, dtype=np.float64)
    return np.stack([v[..., 0], -v[..., 2], v[..., 1]], -1)


# ---------------------------------------------------------------- quaternions (x y z w, pybullet)
def _qmul_table():
    """(16, 4): the Hamilton product as one matrix product, ab = (a_i b_j)_{4i+j} @ table."""
    t = np.zeros((4, 4, 4))
    for i, j, k, sign in [(3, 3, 3, 1), (0, 0, 3, -1), (1, 1, 3, -1), (2, 2, 3, -1),
                          (3, 0, 0, 1), (0, 3, 0, 1), (1, 2, 0, 1), (2, 1, 0, -1),
                          (3, 1, 1, 1), (1, 3, 1, 1), (2, 0, 1, 1), (0, 2, 1, -1),
                          (3, 2, 2, 1), (2, 3, 2, 1), (0, 1, 2, 1), (1, 0, 2, -1)]:
        t[i, j, k] = sign
    return t.reshape(16, 4)


_QMUL = _qmul_table()


def qmul(a, b):
    """Hamilton product of quaternions (..., 4), as one matrix product."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape:
        a, b = np.broadcast_arrays(a, b)
    return (a[..., :, None] * b[..., None, :]).reshape(a.shape[:-1] + (16,)) @ _QMUL


def qconj(q):
    q = np.asarray(q, float)
    return np.concatenate([-q[..., :3], q[..., 3:]], -1)


def qrot(q, v):
    """Rotate vectors v (..., 3) by quaternions q (..., 4)."""
    qv = np.concatenate([np.asarray(v, float), np.zeros(np.shape(v)[:-1] + (1,))], -1)
    return qmul(qmul(q, qv), qconj(q))[..., :3]


def qlog(q):
    """Axis * angle (..., 3) of quaternions, the short way round."""
    q = np.asarray(q, float)
    v, w = q[..., :3], q[..., 3:]
    s = np.sqrt((v * v).sum(-1, keepdims=True))
    # angle / sin(angle / 2) of the rotation, signed so that the angle is at most pi
    return v * np.copysign(2 * np.arctan2(s, np.abs(w)) / np.maximum(s, 1e-12), w)


def qyaw_yup(angle):
    """Rotation about the y (up) axis of the simulation."""
    angle = np.asarray(angle, float)
    q = np.zeros(angle.shape + (4,))
    q[..., 1], q[..., 3] = np.sin(angle / 2), np.cos(angle / 2)
    return q


def heading_yup(orn):
    """DeepMimic's heading of a root rotation: angle of its x axis about y (= world yaw)."""
    x, y, z, w = orn
    return math.atan2(-2 * (x * z - w * y), 1 - 2 * (y * y + z * z))


# ---------------------------------------------------------------- the observation and the reward
# Both as their equations, for reading. The environment runs fast versions of the same numbers
# (HumanoidEnv._observation_parts: one matrix product laid out by index tables; HumanoidEnv._reward:
# plain floats), tested equal to these to 1e-6 on random states (tests/test_stage1.py).
@dataclasses.dataclass
class RewardConfig:
    w_traj: float = 0.6
    w_style: float = 0.4
    w_power: float = 2e-4
    w_vel: float = 0.0             # optional (not PACER's): + w_vel exp(-2 |v_root - v_path|^2)
    max_dist: float = 2.0          # training: terminate when the root is this far from the target


def _stack(per_joint, joints):
    """The entries `joints` of a per-joint list (JOINTS order) as one array."""
    return np.array([per_joint[k] for k in joints], float)


def observation(phase, root_pos, root_orn, link_pos, link_orn, link_vel, link_ang_vel, targets, u,
                lead=0.0, lead_cross=0.0):
    """The observation (223,) = DeepMimic's state (197,) + the task (26,), everything in the heading
    frame: the simulation frame (y up) turned by -h about y, h = heading_yup(root_orn).

    phase                   the phase clock now, in [0, 1)
    root_pos, root_orn      the root's position (3,) and rotation (4,) x y z w (simulation frame)
    link_pos, link_orn      (15, 3), (15, 4): the links' (PB_LINKS order) positions and rotations
    link_vel, link_ang_vel  (15, 3), (15, 3): their linear and angular velocities
    targets                 (13, 2): the path p (world ground positions) at t, t + 0.4, ..., t + 4.8 s,
                            its last point past its end
    u                       (2,): the path's motion now, p(t + 0.1 s) - p(max(t - 0.1 s, 0))

        state = [phase, y_root,                                  (root height)
                 per link: qyaw(-h) (x_l - x_root),  qyaw(-h) q_l  (as w x y z, w >= 0),
                 per link: qyaw(-h) v_l,             qyaw(-h) omega_l]
        task_k = R(-h) (p_k + l - p_root)                        (k = 0..12, R: the 2-d rotation)
        l = lead e_u + lead_cross (e - e_u),   e = p_0 - p_root,   e_u = (e . u / |u|^2) u
    the outer-loop lead l shows a humanoid that lags (e along u) or drifts (e across u) the path
    further on; it is 0 where the path moves slower than LEAD_MIN_SPEED (|u| <= LEAD_MIN_STEP)."""
    h = heading_yup(root_orn)
    turn = np.broadcast_to(qyaw_yup(np.float64(-h)), (len(link_pos), 4))      # (15, 4)
    pos = qrot(turn, np.asarray(link_pos) - root_pos)                          # (15, 3)
    rot = qmul(turn, link_orn)[:, [3, 0, 1, 2]]                                # (15, 4) w x y z
    rot = np.where(rot[:, :1] < 0, -rot, rot)                                  # w >= 0
    vel = np.concatenate([qrot(turn, link_vel), qrot(turn, link_ang_vel)], 1)  # (15, 6)
    root_xy = yup_to_world(root_pos)[:2]
    e, u = targets[0] - root_xy, np.asarray(u, float)
    l = np.zeros(2)
    if np.linalg.norm(u) > LEAD_MIN_STEP:
        e_u = (e @ u / (u @ u)) * u
        l = lead * e_u + lead_cross * (e - e_u)
    c, s = math.cos(h), math.sin(h)
    task = (targets + l - root_xy) @ np.array([[c, -s], [s, c]])                # (13, 2): R(-h) each row
    return np.concatenate([[phase, root_pos[1]], np.concatenate([pos, rot], 1).ravel(), vel.ravel(),
                           task.ravel()])


def reward(cfg, d, rot, omega, targets, ref, v_root=None, v_path=None):
    """PACER's reward of one control step, and the power in it: (r, power).

        r = w_traj exp(-2 d^2) + w_style r_style - w_power power
            [+ w_vel exp(-2 |v_root - v_path|^2)]
        r_style = exp(-2 sum_j w_j theta_j^2)                (DeepMimic's pose reward)
        theta_j = |log(q_j^-1 q*_j)|    (spherical joint: the angle between the two rotations),
                  a_j - a*_j            (revolute joint)
        power = sum_j sum_axes |tau_j omega_j|              (per axis, then summed)
        tau_j = clip(kp_j log(q_j^-1 qT_j) - kd_j omega_j, -f_j, f_j)
                (revolute: clip(kp_j (aT_j - a_j) - kd_j omega_j, -f_j, f_j))

    d        the root's distance to the target now on the ground [m] (to the path itself, whatever
             the lead)
    rot      12 joint rotations (JOINTS order): unit quaternions q_j (4,) x y z w or angles a_j (1,)
    omega    their angular velocities (3,) / (1,) in the joint frames
    targets  this step's PD targets qT_j / aT_j, in the same forms
    ref      the style clip's joint rotations q*_j / a*_j at the current phase (the env samples them
             at REF_POINTS phases of the cycle and takes the one at or before the phase)
    v_root, v_path (2,) the root's and the path's ground velocities (w_vel only; the path's: its
             motion u / CENTRAL_DT, see `observation`)
    w_j: STYLE_W, kp, kd, f: KP, KD, MAX_FORCE. tau is the PD law's torque (stable PD reports none)."""
    sph, rev = SPHERICAL, REVOLUTE
    q, q_ref, q_tgt, w_q = (_stack(x, sph) for x in (rot, ref, targets, omega))      # (8, 4) x 3, (8, 3)
    a, a_ref, a_tgt, w_a = (_stack(x, rev)[:, 0] for x in (rot, ref, targets, omega))  # (4,) each
    kp, kd, f, w = (np.array(x, float) for x in (KP, KD, MAX_FORCE, STYLE_W))           # (12,) each
    theta_q = np.linalg.norm(qlog(qmul(qconj(q), q_ref)), axis=-1)                   # (8,)
    theta_a = a - a_ref                                                              # (4,)
    r_style = math.exp(-2 * ((w[sph] * theta_q ** 2).sum() + (w[rev] * theta_a ** 2).sum()))
    tau_q = np.clip(kp[sph, None] * qlog(qmul(qconj(q), q_tgt)) - kd[sph, None] * w_q,
                    -f[sph, None], f[sph, None])                                     # (8, 3)
    tau_a = np.clip(kp[rev] * (a_tgt - a) - kd[rev] * w_a, -f[rev], f[rev])          # (4,)
    power = np.abs(tau_q * w_q).sum() + np.abs(tau_a * w_a).sum()
    r = cfg.w_traj * math.exp(-2 * d ** 2) + cfg.w_style * r_style - cfg.w_power * power
    if cfg.w_vel:
        r += cfg.w_vel * math.exp(-2 * np.sum((np.asarray(v_root) - v_path) ** 2))
    return r, power


# ---------------------------------------------------------------- initial states from mocap
@dataclasses.dataclass
class State:
    """A full humanoid state in the simulation frame (y up)."""
    base_pos: np.ndarray          # (3,)
    base_orn: np.ndarray          # (4,) x y z w
    base_vel: np.ndarray          # (3,)
    base_ang_vel: np.ndarray      # (3,)
    joint_rot: list               # 12 x ((4,) quaternion or (1,) angle), JOINTS order
    joint_vel: list               # 12 x ((3,) or (1,)) in the joint frames
    phase: float = 0.0


class MotionLibrary:
    """The shipped mocap clips, as states of the humanoid at any time of any clip."""

    def __init__(self, clips=CLIPS):
        self.clips = {name: load_deepmimic_frames(shipped_motion(name)) for name in clips}

    def duration(self, name):
        return float(self.clips[name][:-1, 0].sum())

    @staticmethod
    def _split(frame):
        """A 44-number motion frame -> base pos, base orn (xyzw), 12 joint rotations."""
        pos, orn = frame[1:4], np.r_[frame[5:8], frame[4]]
        rots, col = [], 8
        for d in DOFS:
            v = frame[col:col + d]
            rots.append(np.r_[v[1:], v[0]] if d == 4 else v.copy())
            col += d
        return pos, orn, rots

    def state(self, name, t):
        """State at time t (s) of a clip, looping; velocities by finite differences."""
        frames = self.clips[name]
        dt = frames[0, 0]
        n = len(frames) - 1
        cycle = n * dt
        tt = t % cycle
        i = min(int(tt / dt), n - 1)
        a = (tt - i * dt) / dt
        p0, o0, r0 = self._split(frames[i])
        p1, o1, r1 = self._split(frames[i + 1])
        o1 = o1 if np.dot(o0, o1) >= 0 else -o1
        orn = o0 + a * (o1 - o0)
        rots, vels = [], []
        for q0, q1, d in zip(r0, r1, DOFS):
            if d == 4:
                q1 = q1 if np.dot(q0, q1) >= 0 else -q1
                q = q0 + a * (q1 - q0)
                rots.append(q / np.linalg.norm(q))
                vels.append(qlog(qmul(qconj(q0), q1)) / dt)
            else:
                rots.append(q0 + a * (q1 - q0))
                vels.append((q1 - q0) / dt)
        cycles = math.floor(t / cycle)
        base = p0 + a * (p1 - p0) + cycles * (frames[-1, 1:4] - frames[0, 1:4])
        return State(base, orn / np.linalg.norm(orn), (p1 - p0) / dt,
                     qlog(qmul(o1, qconj(o0))) / dt, rots, vels, phase=tt / cycle)


def place(state, xy, yaw, velocity=None):
    """Move a state to ground position xy (world), turn it to heading yaw; optionally replace its
    horizontal root velocity by `velocity` (world, (2,))."""
    turn = qyaw_yup(np.float64(yaw - heading_yup(state.base_orn)))
    vel = qrot(turn, state.base_vel)
    if velocity is not None:
        vel = np.array([velocity[0], vel[1], -velocity[1]])
    return dataclasses.replace(
        state, base_pos=np.array([xy[0], state.base_pos[1], -xy[1]]),
        base_orn=qmul(turn, state.base_orn), base_vel=vel, base_ang_vel=qrot(turn, state.base_ang_vel))


class InitialStates:
    """Mocap frames of the shipped clips, as humanoid states and as heading-aligned SMPL-24 poses."""

    def __init__(self, library=None):
        self.lib = library or MotionLibrary()
        self.keys, poses, vels = [], [], []
        for name, frames in self.lib.clips.items():
            smpl = deepmimic_smpl24(frames[:-1])
            poses.append(heading_aligned(smpl - smpl[:, :1]))
            yaw = yaw_of(body_forward(smpl))
            v = yup_to_world((frames[1:, 1:4] - frames[:-1, 1:4]) / frames[0, 0])[:, :2]
            vels.append(np.einsum("nij,nj->ni", axis_rotation("z", -yaw)[:, :2, :2], v))
            self.keys += [(name, k * frames[0, 0]) for k in range(len(frames) - 1)]
        self.poses = np.concatenate(poses)                              # (F, 24, 3) facing +x
        self.velocities = np.concatenate(vels)                          # (F, 2) in that frame

    def for_case(self, traj, velocity, pose, rng, clip="humanoid3d_walk.txt", phase=None):
        """h0 for a case: the clip frame nearest to `pose`, else `clip` at `phase` of its cycle
        (None: a random phase from rng), at traj[0], facing along `velocity` (else along the path),
        root velocity := `velocity` (else the path's first step)."""
        if pose is not None:
            d = np.linalg.norm(self.poses - heading_aligned(pose[None])[0], axis=-1).mean(-1)
            name, t = self.keys[int(np.argmin(d))]
        else:
            cycle = self.lib.duration(clip)
            name, t = clip, rng.uniform(0, cycle) if phase is None else phase * cycle
        step = traj[1] - traj[0]
        v = np.asarray(velocity, float) if velocity is not None else step * FPS
        direction = v if np.linalg.norm(v) > 0.1 else step
        yaw = float(np.arctan2(direction[1], direction[0])) if np.linalg.norm(direction) > 1e-3 else 0.0
        return place(self.lib.state(name, t), traj[0], yaw, velocity=v)


# ---------------------------------------------------------------- actions
def pd_targets(action):
    """DeepMimic's action (36,) -> PD targets for setJointMotorControlMultiDofArray, a list per
    joint: a quaternion (x y z w) per spherical joint from its (angle, axis), an angle per revolute
    one. Plain floats: for 12 joints this is twice as fast as numpy."""
    a = np.asarray(action, float).tolist()
    targets = []
    for col, dof in zip(_COLS, DOFS):
        if dof == 1:
            targets.append([a[col]])
            continue
        angle, x, y, z = a[col:col + 4]
        n = math.sqrt(x * x + y * y + z * z)
        if n < 1e-9:                                   # no axis: about x
            x, y, z, n = 1.0, 0.0, 0.0, 1.0
        s = math.sin(angle / 2) / n
        targets.append([x * s, y * s, z * s, math.cos(angle / 2)])
    return targets


# ---------------------------------------------------------------- the environment
def standing_path(traj, radius):
    """Whether a path (T, 2) is one for the stand skill: its mean distance from its start <= radius."""
    traj = np.asarray(traj, float)
    return radius > 0 and float(np.linalg.norm(traj - traj[0], axis=-1).mean()) <= radius


class HumanoidEnv:
    def __init__(self, reward=None, style_clip="humanoid3d_walk.txt", library=None, lead=0.0,
                 lead_cross=0.0, stand_radius=0.0, phase_speed=0.0):
        import pybullet as pb
        import pybullet_data
        self.pb = pb
        self.reward_cfg = reward or RewardConfig()
        self.lead, self.lead_cross = float(lead), float(lead_cross)
        self.stand_radius = float(stand_radius)
        self.phase_speed = float(phase_speed)
        self.cid = pb.connect(pb.DIRECT)
        kw = {"physicsClientId": self.cid}
        pb.setAdditionalSearchPath(pybullet_data.getDataPath(), **kw)
        z2y = pb.getQuaternionFromEuler([-math.pi / 2, 0, 0])
        self.plane = pb.loadURDF("plane_implicit.urdf", [0, 0, 0], z2y, useMaximalCoordinates=True, **kw)
        pb.setGravity(0, -9.8, 0, **kw)
        pb.setPhysicsEngineParameter(numSolverIterations=10, numSubSteps=1, **kw)
        pb.setTimeStep(1.0 / SIM_HZ, **kw)
        pb.changeDynamics(self.plane, -1, lateralFriction=0.9, **kw)
        flags = (pb.URDF_MAINTAIN_LINK_ORDER + pb.URDF_USE_SELF_COLLISION
                 + pb.URDF_USE_SELF_COLLISION_EXCLUDE_ALL_PARENTS)
        self.body = pb.loadURDF("humanoid/humanoid.urdf", [0, 0.9, 0], globalScaling=0.25,
                                flags=flags, **kw)
        pb.changeDynamics(self.body, -1, lateralFriction=0.9, linearDamping=0, angularDamping=0, **kw)
        for j in range(pb.getNumJoints(self.body, **kw)):
            pb.changeDynamics(self.body, j, lateralFriction=0.9, **kw)
        self.forces = [[f] * 3 if d == 4 else [f] for f, d in zip(MAX_FORCE, DOFS)]
        self.zero_vel = [[0.0] * 3 if d == 4 else [0.0] for d in DOFS]
        self._motors_off()
        self.library = library or MotionLibrary([style_clip])
        self.cycle = self.library.duration(style_clip)
        start, end = self.library.state(style_clip, 0.0), self.library.state(style_clip, self.cycle * 0.999)
        self.clip_speed = float(np.hypot(*(end.base_pos - start.base_pos)[[0, 2]]) / (self.cycle * 0.999))
        # style reference: the clip's joint rotations at REF_POINTS phases of its cycle (style_reference)
        ref = [self.library.state(style_clip, self.cycle * k / REF_POINTS) for k in range(REF_POINTS)]
        self.ref_quat = np.array([[r.joint_rot[k] for k in SPHERICAL] for r in ref]).tolist()    # (240, 8, 4)
        self.ref_angle = np.array([[r.joint_rot[k][0] for k in REVOLUTE] for r in ref]).tolist()  # (240, 4)
        self.trajectory = None
        self._product = np.zeros(28 * 13 + 13 * _M_COLS)        # _observation_parts' operands
        # the stand skill: each link's share of the mass (base first) and the standing state (all
        # joints at zero, the lowest point of the body on the ground)
        masses = np.array([pb.getDynamicsInfo(self.body, l, **kw)[0] for l in range(-1, 15)])
        self._mass_share = masses / masses.sum()
        pb.resetJointStatesMultiDof(self.body, JOINT_IDS, REST_TARGETS, self.zero_vel, **kw)
        high = 2.0
        pb.resetBasePositionAndOrientation(self.body, [0, high, 0], [0, 0, 0, 1], **kw)
        low = min(pb.getAABB(self.body, l, **kw)[0][1] for l in range(-1, 15))
        self.stand_state = State(np.array([0.0, high - low + 1e-3, 0.0]), np.array([0.0, 0.0, 0.0, 1.0]),
                                 np.zeros(3), np.zeros(3), [np.array(r) for r in REST_TARGETS],
                                 [np.zeros(len(v)) for v in self.zero_vel])
        self.standing = False

    def close(self):
        self.pb.disconnect(self.cid)

    def _motors_off(self):
        """No default motors (and none left by the stand skill): only the PD targets move the joints."""
        pb, kw = self.pb, {"physicsClientId": self.cid}
        for j in JOINT_IDS:
            pb.setJointMotorControl2(self.body, j, pb.POSITION_CONTROL, targetPosition=0,
                                     positionGain=0, targetVelocity=0, force=0, **kw)
            pb.setJointMotorControlMultiDof(self.body, j, pb.POSITION_CONTROL,
                                            targetPosition=[0, 0, 0, 1], targetVelocity=[0, 0, 0],
                                            positionGain=0, velocityGain=1, force=[0, 0, 0], **kw)

    # ------------------------------------------------------------ reset / state
    def reset(self, state, trajectory, fps=FPS):
        """Start from `state` and follow `trajectory` (T, 2) world positions at `fps`, point 0 =
        now (a path for the stand skill: start standing at the state's place, heading and root
        velocity). Returns the observation."""
        pb, kw = self.pb, {"physicsClientId": self.cid}
        was_standing, self.standing = self.standing, standing_path(trajectory, self.stand_radius)
        if was_standing:
            self._motors_off()
        if self.standing:
            v = yup_to_world(state.base_vel)
            state = place(self.stand_state, yup_to_world(state.base_pos)[:2], heading_yup(state.base_orn),
                          velocity=v[:2])
        pb.resetBasePositionAndOrientation(self.body, state.base_pos, state.base_orn, **kw)
        pb.resetBaseVelocity(self.body, state.base_vel, state.base_ang_vel, **kw)
        pb.resetJointStatesMultiDof(self.body, JOINT_IDS, [list(r) for r in state.joint_rot],
                                    [list(v) for v in state.joint_vel], **kw)
        self.trajectory = np.asarray(trajectory, float)
        self._times = np.arange(len(self.trajectory)) / fps
        # the targets at every control step until the last task point is past the path's end
        # (later ones hold the end): _observation_parts reads them instead of interpolating each step
        steps = int(self._times[-1] * CONTROL_HZ) + _TASK_STEPS[-1] + 2
        self._step_targets = self.target(np.arange(steps) / CONTROL_HZ)         # (steps, 2)
        self._step_targets_xz = [(x, -y) for x, y in self._step_targets.tolist()]  # simulation frame
        self.n = 0                                  # control steps since the reset
        # the phase at every control step (module docstring: phase clock)
        rate = np.ones(steps)
        if self.phase_speed:
            ahead = round(PHASE_LOOKAHEAD * CONTROL_HZ)
            later = self._step_targets[np.minimum(np.arange(steps) + ahead, steps - 1)]
            v_path = np.linalg.norm(later - self._step_targets, axis=1) / PHASE_LOOKAHEAD     # (steps,)
            rate = np.clip((v_path / self.clip_speed) ** self.phase_speed, 1.0, PHASE_RATE_MAX)
        clip_time = np.concatenate(([0.0], np.cumsum(rate))) / CONTROL_HZ        # (steps + 1,) s of the clip
        self._phases = (state.phase + clip_time / self.cycle) % 1.0
        return self.observe()[0]

    def root(self):
        pos, orn = self.pb.getBasePositionAndOrientation(self.body, physicsClientId=self.cid)
        return np.array(pos), np.array(orn)

    def root_xy(self):
        pos, _ = self.root()
        return np.array([pos[0], -pos[2]])

    def target(self, t):
        """Target ground position(s) at time(s) t [s], holding the last point after the end."""
        t = np.asarray(t, float)
        out = np.empty(t.shape + (2,))
        out[..., 0] = np.interp(t, self._times, self.trajectory[:, 0])
        out[..., 1] = np.interp(t, self._times, self.trajectory[:, 1])
        return out

    @property
    def t(self):
        """Time since the reset [s]."""
        return self.n / CONTROL_HZ

    def phase(self):
        return float(self._phases[min(self.n, len(self._phases) - 1)])

    def _observation_parts(self, pos, h, links):
        """The fast `observation` (tested equal): (phase, root height) and, in the heading frame, per
        link position relative to the root and rotation (w x y z) (15 x 7), per link linear and
        angular velocity (15 x 6), the targets 0, 0.4, ..., 4.8 s ahead relative to the root (13 x
        2), flattened in this order (221,). One matrix product (see _M_AT) and few numpy calls: each
        costs ~4-15 us right after the simulation steps (cold caches), and this is the step's hot
        path."""
        c, s = math.cos(h), math.sin(h)
        ch, sh = math.cos(h / 2), math.sin(h / 2)
        px, py, pz = pos
        values = []
        for l in links:
            (x, y, z), q = l[0], l[1]
            if sh * q[1] + ch * q[3] < 0:                 # w = sh qy + ch qw >= 0 in the heading frame
                q = (-q[0], -q[1], -q[2], -q[3])
            values += (x - px, y - py, z - pz) + q + l[6] + l[7]
        # the targets (x, z): past the path's end every target is its last point, so start no later
        # than the last slice
        n = min(self.n, len(self._step_targets_xz) - _TASK_STEPS[-1] - 1)
        ahead = self._step_targets_xz[n:n + _TASK_STEPS[-1] + 1:_TASK_STEPS[1]]
        ex, ez = ahead[0][0] - px, ahead[0][1] - pz              # root to the target now
        self._dist = math.hypot(ex, ez)
        lx = lz = 0.0
        if self.lead or self.lead_cross:
            # the lead: along the path's direction of motion now u (its central difference), where it moves
            (ax, az), (bx, bz) = (self._step_targets_xz[max(n - CENTRAL_STEPS, 0)],
                                  self._step_targets_xz[n + CENTRAL_STEPS])
            ux, uz = bx - ax, bz - az
            norm2 = ux * ux + uz * uz
            if norm2 > LEAD_MIN_STEP ** 2:
                along = (ex * ux + ez * uz) / norm2
                lag = self.lead * along
                lx, lz = lag * ux, lag * uz
                # the cross lead: the part of (p(t) - root) across u, times lead_cross
                lx += self.lead_cross * (ex - along * ux)
                lz += self.lead_cross * (ez - along * uz)
        for x, z in ahead:
            values += (x - px + lx, z - pz + lz)
        values += (c, s, -s, c, ch, sh, sh, ch, -sh, ch, ch, -sh, c, s, -s, c, c, s, -s, c, 1.0, 1.0, 1.0,
                   c, -s, -s, -c)
        self._product[_PRODUCT_AT] = values     # rows and matrix in one write, their zeros stay
        out = np.dot(self._product[:28 * 13].reshape(28, 13), self._product[28 * 13:].reshape(13, _M_COLS))
        return (self.phase(), py), out.take(_OBS_AT)

    def _links(self):
        return self.pb.getLinkStates(self.body, _ALL_LINKS, computeLinkVelocity=1,
                                     computeForwardKinematics=1, physicsClientId=self.cid)

    def deepmimic_state(self):
        """DeepMimic's 197-number state of the simulated humanoid: phase, root height, then per link
        position relative to the root and rotation (w x y z) in the heading frame, then per link
        linear and angular velocity in the heading frame."""
        pos, orn = self.pb.getBasePositionAndOrientation(self.body, physicsClientId=self.cid)
        parts = self._observation_parts(pos, heading_yup(orn), self._links())
        return np.concatenate(parts, axis=None)[:STATE_SIZE]

    def observe(self, pos=None, orn=None, links=None):
        """The observation (223,) float32 = DeepMimic's state + the task (26,), and the root's
        distance to the target now [m]. Reads the simulation unless given its root and links."""
        if pos is None:
            pos, orn = self.pb.getBasePositionAndOrientation(self.body, physicsClientId=self.cid)
            links = self._links()
        head, rest = self._observation_parts(pos, heading_yup(orn), links)
        return np.concatenate((head, rest), dtype=np.float32), self._dist

    # ------------------------------------------------------------ step
    def fallen(self, contacts=None):
        """Whether a body part other than the feet touches the ground (given or read contacts)."""
        if contacts is None:
            contacts = self.pb.getContactPoints(self.body, self.plane, physicsClientId=self.cid)
        return any(p[3] not in FEET for p in contacts)

    def step(self, action, training=True):
        """action (36,): DeepMimic's PD targets (axis-angle as angle + axis per spherical joint,
        an angle per revolute one). Returns obs, reward, done, info. training=False (evaluation
        rollouts): no termination by distance and no reward (NaN)."""
        pb, kw = self.pb, {"physicsClientId": self.cid}
        if self.standing:
            targets = self._stand()
        else:
            targets = pd_targets(action)
            for _ in range(SUBSTEPS):
                pb.setJointMotorControlMultiDofArray(self.body, JOINT_IDS, pb.STABLE_PD_CONTROL,
                                                     targetPositions=targets, targetVelocities=self.zero_vel,
                                                     forces=self.forces, positionGains=KP,
                                                     velocityGains=KD, **kw)
                pb.stepSimulation(**kw)
        self.n += 1
        # all reads of the simulation first, then the arithmetic on them: ~5 us faster per step than
        # interleaved (each part finds its code in the caches)
        pos, orn = pb.getBasePositionAndOrientation(self.body, **kw)
        links = self._links()
        contacts = pb.getContactPoints(self.body, self.plane, **kw)
        joints = pb.getJointStatesMultiDof(self.body, JOINT_IDS, **kw) if training else None
        obs, d = self.observe(pos, orn, links)
        fell = self.fallen(contacts)
        r, power = self._reward(d, targets, joints) if training else (math.nan, math.nan)
        done = fell or (training and d > self.reward_cfg.max_dist)
        return obs, r, done, {"dist": d, "fell": fell, "power": power}

    def _stand(self):
        """One control step of the stand skill (module docstring); returns the last PD targets."""
        pb, kw = self.pb, {"physicsClientId": self.cid}
        w = self._mass_share
        targets = list(REST_TARGETS)
        for _ in range(SUBSTEPS):
            pos, orn = pb.getBasePositionAndOrientation(self.body, **kw)
            vel, _ = pb.getBaseVelocity(self.body, **kw)
            links = pb.getLinkStates(self.body, _ALL_LINKS, computeLinkVelocity=1,
                                     computeForwardKinematics=1, **kw)
            com = w[0] * np.array(pos) + w[1:] @ np.array([l[0] for l in links])          # (3,)
            com_vel = w[0] * np.array(vel) + w[1:] @ np.array([l[6] for l in links])
            ankle = np.mean([links[k][4] for k in _ANKLE_LINKS], axis=0)   # between the ankle joints
            h = heading_yup(orn)
            forward = np.array([math.cos(h), 0.0, -math.sin(h)])                       # simulation frame
            pitch = STAND_KC * ((com - ankle) @ forward - STAND_COM_AHEAD) + STAND_DC * (com_vel @ forward)
            q = [0.0, 0.0, math.sin(pitch / 2), math.cos(pitch / 2)]                    # about the ankles' z
            for j in _ANKLE_JOINTS:
                targets[j] = q
            pb.setJointMotorControlMultiDofArray(self.body, JOINT_IDS, pb.POSITION_CONTROL,
                                                 targetPositions=targets, targetVelocities=self.zero_vel,
                                                 forces=self.forces, positionGains=[1.0] * len(JOINT_IDS),
                                                 velocityGains=[1.0] * len(JOINT_IDS), **kw)
            pb.stepSimulation(**kw)
        return targets

    def _reward(self, d, targets, states):
        """The fast `reward` (tested equal): (r, power) of d = distance to the target, targets = this
        step's PD targets, states = the joint states (getJointStatesMultiDof of JOINT_IDS), the
        style reference at the phase now. Plain floats over the 12 joints: three times as fast as
        numpy on arrays this small (the step's hot path)."""
        cfg = self.reward_cfg
        i = int(self.phase() * REF_POINTS) % REF_POINTS
        ref_quat, ref_angle = self.ref_quat[i], self.ref_angle[i]
        err = power = 0.0
        for (k, kp, kd, limit, weight), (rx, ry, rz, rw) in zip(_SPHERICAL_GAINS, ref_quat):
            (x, y, z, w), (wx, wy, wz), _, _ = states[k]
            dot = min(abs(x * rx + y * ry + z * rz + w * rw), 1.0)     # angle of q^-1 r = 2 acos |q . r|
            angle = 2 * math.acos(dot)
            err += weight * (angle * angle)
            tx, ty, tz, tw = targets[k]
            ex, ey, ez = w * tx - x * tw - y * tz + z * ty, w * ty - y * tw - z * tx + x * tz, \
                w * tz - z * tw - x * ty + y * tx                      # q^-1 t = (e, ew)
            ew = w * tw + x * tx + y * ty + z * tz
            sin = math.sqrt(ex * ex + ey * ey + ez * ez)
            # PD torque on the axis * angle of q^-1 t, the short way round
            f = math.copysign(2 * math.atan2(sin, abs(ew)) / (sin if sin > 1e-12 else 1e-12), ew)
            ux, uy, uz = kp * ex * f - kd * wx, kp * ey * f - kd * wy, kp * ez * f - kd * wz
            # |clip(torque, -limit, limit) . omega| per axis
            power += abs((limit if ux > limit else -limit if ux < -limit else ux) * wx)
            power += abs((limit if uy > limit else -limit if uy < -limit else uy) * wy)
            power += abs((limit if uz > limit else -limit if uz < -limit else uz) * wz)
        for (k, kp, kd, limit, weight), ref in zip(_REVOLUTE_GAINS, ref_angle):
            (a,), (om,), _, _ = states[k]
            err += weight * ((a - ref) * (a - ref))
            u = kp * (targets[k][0] - a) - kd * om
            power += abs((limit if u > limit else -limit if u < -limit else u) * om)
        r = cfg.w_traj * math.exp(-2 * d * d) + cfg.w_style * math.exp(-2 * err) - cfg.w_power * power
        if cfg.w_vel:
            # the path's velocity now (its central difference) vs the root's
            last = len(self._step_targets) - 1
            (ax, ay), (bx, by) = (self._step_targets[max(self.n - CENTRAL_STEPS, 0)],
                                  self._step_targets[min(self.n + CENTRAL_STEPS, last)])
            vx, _, vz = self.pb.getBaseVelocity(self.body, physicsClientId=self.cid)[0]
            path_vx, path_vy = (bx - ax) / CENTRAL_DT, (by - ay) / CENTRAL_DT
            r += cfg.w_vel * math.exp(-2 * ((vx - path_vx) ** 2 + (-vz - path_vy) ** 2))
        return r, power
