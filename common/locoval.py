"""The LocoVal function: plausibility in [0, 1] of following tau_f from (j0, v_root0).

Shared by train_locoval.py (training), train_htp.py (EmLoco loss), common/metrics.py (the filter's scores) and evaluate.py score.

    score = sigmoid(MLP(norm([canon(tau_f)[1:], canon(v_root0), canon(j0)])))

Canonicalisation (seed A.2): translate everything so the humanoid starts at the origin
(tau_f[0]), rotate by the yaw that turns the humanoid's heading to +x, which keeps the angles
between tau_f, j0 and v_root0. The heading is defined whatever the first waypoint does: the body's
facing (hip and shoulder axes) when j0 is given, else the direction of v_root0 when it moves
(> 0.1 m/s), else the direction from tau_f[0] to the first waypoint more than 5 cm away, else +x.
The official code divides by the first step, which is zero for a standing start.

Variants: 'traj' (tau_f only), 'traj_vel' (+ v_root0; for data without poses, e.g. ETH/UCY),
'traj_vel_pose' (+ j0, SMPL-24 pelvis-relative joints). An ensemble (`LocoValEnsemble`, several
networks of one variant) scores the mean of its members.
"""
import math
import os

import torch
from torch import nn

from common.io import DataError, file_digest, load_torch
from common.nets import mlp
from common.skeletons import body_facing
from common.trajectories import HORIZON, POINTS, rotate

VARIANTS = ("traj", "traj_vel", "traj_vel_pose")


def heading(tau_f, v_root0=None, j0=None):
    """(B, 2) unit heading of the humanoid at the current step."""
    dirs = torch.zeros_like(tau_f[:, 0])
    dirs[:, 0] = 1.0
    disp = tau_f[:, 1:] - tau_f[:, :1]                               # (B, 12, 2)
    far = disp.norm(dim=-1) > 0.05
    first = torch.argmax(far.to(torch.int64), dim=1)
    cand = disp[torch.arange(len(disp), device=disp.device), first]
    dirs = torch.where(far.any(1, keepdim=True), cand, dirs)
    if v_root0 is not None:
        dirs = torch.where(v_root0.norm(dim=-1, keepdim=True) > 0.1, v_root0, dirs)
    if j0 is not None:
        facing = body_facing(j0)                                      # (B, 2), not normalised
        dirs = torch.where(facing.norm(dim=-1, keepdim=True) > 1e-3, facing, dirs)
    return dirs / dirs.norm(dim=-1, keepdim=True).clamp_min(1e-9)


def canonicalise(tau_f, v_root0=None, j0=None):
    """-> features (B, F) without normalisation: tau_f[1:] (24), v_root0 (2), j0 (72) in the
    humanoid's start frame (whichever are given)."""
    h = heading(tau_f, v_root0, j0)
    c, s = h[:, 0:1], h[:, 1:2]

    def rot(xy):                                                      # (B, ..., 2) by -yaw
        shape = (-1,) + (1,) * (xy.dim() - 2)
        return rotate(xy, c.reshape(shape), -s.reshape(shape))

    parts = [rot(tau_f[:, 1:] - tau_f[:, :1]).flatten(1)]
    if v_root0 is not None:
        parts.append(rot(v_root0))
    if j0 is not None:
        parts.append(torch.cat([rot(j0[..., :2]), j0[..., 2:]], -1).flatten(1))
    return torch.cat(parts, -1)


def observed_velocity(obs, fps):
    """v_root0 (B, 2) [m/s] from the last two observed positions of obs (B, To, 2)."""
    return (obs[:, -1] - obs[:, -2]) * fps


def inputs_from_predictions(obs, pred, fps, obs_pose=None):
    """LocoVal inputs for predicted futures, from observed frames only.

    obs (B, To, 2), pred (B, K, T, 2) at `fps`, obs_pose (B, To, 24, 3) or None ->
    tau_f (B, K, 13, 2): the last observed position, then the prediction at 0.4, ..., 4.8 s
    (linearly resampled when fps != 2.5; a horizon under 4.8 s is continued at its mean velocity
    over its last 0.4 s, e.g. 1 s mocap futures or the `eth` scene on its real time axis; one
    frame's step at 30 fps would let a predictor steer the whole continuation with its last
    point), v_root0 (B, K, 2)
    from the last two observed positions, j0 (B, K, 24, 3) the last observed pose. New tensors:
    v_root0 and j0 are read-only expanded views: nothing shared is edited in place (the official
    code corrupts the pose across heads so)."""
    B, K, T, _ = pred.shape
    start = obs[:, -1]                                               # (B, 2)
    full = torch.cat([start[:, None, None].expand(B, K, 1, 2), pred], 2)   # (B, K, T + 1, 2)
    extra = max(0, math.ceil(HORIZON * fps - T - 1e-6))
    if extra:              # continued at the mean velocity of its last 0.4 s (one LocoVal step)
        back = min(0.4 * fps, T)                                     # frames
        lo = int(math.floor(T - back)); a = (T - back) - lo
        earlier = full[:, :, lo] * (1 - a) + full[:, :, min(lo + 1, T)] * a
        step = ((full[:, :, -1] - earlier) / back)[:, :, None]        # per frame (B, K, 1, 2)
        full = torch.cat([full, full[:, :, -1:] + step * torch.arange(1, extra + 1, dtype=pred.dtype, device=pred.device)[:, None]], 2)
    if abs(fps - 2.5) > 1e-9 or full.shape[2] != POINTS:
        pos = torch.arange(1, POINTS, dtype=pred.dtype, device=pred.device) * 0.4 * fps   # indices in `full`
        lo = pos.floor().long().clamp(max=full.shape[2] - 2)
        a = (pos - lo)[:, None]
        full = torch.cat([full[:, :, :1], full[:, :, lo] * (1 - a) + full[:, :, lo + 1] * a], 2)
    v = observed_velocity(obs, fps)[:, None].expand(B, K, 2)
    j0 = None if obs_pose is None else obs_pose[:, -1][:, None].expand(B, K, 24, 3)
    return full, v, j0


def score_predictions(locoval, obs, pred, fps, obs_pose=None):
    """Plausibility (B, K) of predicted futures pred (B, K, T, 2) after obs (B, To, 2) [+ obs_pose
    (B, To, 24, 3)], differentiable in pred; the LocoVal's variant picks the inputs it uses."""
    B, K = pred.shape[:2]
    tau, v, j0 = inputs_from_predictions(obs, pred, fps, obs_pose if locoval.variant == "traj_vel_pose" else None)
    if locoval.variant == "traj_vel_pose" and j0 is None:
        raise ValueError("the 'traj_vel_pose' LocoVal needs the observed poses")
    s = locoval(tau.reshape(B * K, POINTS, 2), v.reshape(B * K, 2) if locoval.variant != "traj" else None,
                None if j0 is None else j0.reshape(B * K, 24, 3))
    return s.reshape(B, K)


class LocoVal(nn.Module):
    def __init__(self, variant, hidden=(256, 256)):
        super().__init__()
        if variant not in VARIANTS:
            raise ValueError(f"unknown LocoVal variant '{variant}'; known: {VARIANTS}")
        self.variant = variant
        size = 24 + 2 * (variant != "traj") + 72 * (variant == "traj_vel_pose")
        self.register_buffer("mean", torch.zeros(size))
        self.register_buffer("std", torch.ones(size))
        self.net = mlp([size, *hidden, 1])

    def features(self, tau_f, v_root0=None, j0=None):
        need_v, need_j = self.variant != "traj", self.variant == "traj_vel_pose"
        if need_v and v_root0 is None:
            raise ValueError(f"the '{self.variant}' LocoVal needs v_root0")
        if need_j and j0 is None:
            raise ValueError(f"the '{self.variant}' LocoVal needs j0")
        return canonicalise(tau_f, v_root0 if need_v else None, j0 if need_j else None)

    def logits(self, tau_f, v_root0=None, j0=None):
        x = (self.features(tau_f, v_root0, j0) - self.mean) / self.std
        return self.net(x)[:, 0]

    def score(self, tau_f, v_root0=None, j0=None):
        """Differentiable plausibility (B,) in [0, 1] of torch tensors tau_f (B, 13, 2), v_root0
        (B, 2), j0 (B, 24, 3); with a frozen model, gradients reach the inputs only."""
        return torch.sigmoid(self.logits(tau_f, v_root0, j0))

    forward = score


class LocoValEnsemble(nn.Module):
    """Several LocoVals of one variant (trained with different seeds); the score is their mean.
    An EmLoco predictor drives its heads into whatever blind spot the network it is trained
    against has; the members' blind spots differ, so their mean is much harder to exploit."""

    def __init__(self, members):
        super().__init__()
        self.members = nn.ModuleList(members)
        self.variant = members[0].variant

    def score(self, tau_f, v_root0=None, j0=None):
        return torch.stack([m.score(tau_f, v_root0, j0) for m in self.members]).mean(0)

    forward = score


def labeller_mismatch(locoval_path, humanoid_path):
    """'' when the LocoVal checkpoint was labelled by rollouts of the humanoid checkpoint
    humanoid_path (the sha256 that train_locoval.py records as its `policy`), else a warning line:
    its scores then describe another humanoid than the one evaluated beside it."""
    recorded = str(load_torch(locoval_path).get("policy", ""))
    if not os.path.isfile(humanoid_path):
        return f"warning: {humanoid_path} not found: cannot check which humanoid labelled {locoval_path}"
    digest = file_digest(humanoid_path)
    if recorded.partition(" sha256:")[2].split()[:1] == [digest]:
        return ""
    return (f"warning: {locoval_path} was labelled by {recorded or 'an unrecorded humanoid'}, not by "
            f"{humanoid_path} (sha256:{digest}): its scores describe another humanoid")


def load_locoval(path, variant=None):
    """A frozen LocoVal (eval mode, no gradients into its weights) from train_locoval.py: one
    network (`model`: its weights) or an ensemble (`members`: a list of them)."""
    ck = load_torch(path)
    if not isinstance(ck, dict) or ck.get("kind") != "locoval":
        raise DataError(f"{path}: not a LocoVal checkpoint (made by train_locoval.py)")
    if variant is not None and ck["variant"] != variant:
        raise DataError(f"{path}: this LocoVal is the '{ck['variant']}' variant, "
                        f"'{variant}' was asked for")
    states = ck["members"] if "members" in ck else [ck.get("model")]
    if not states:
        raise DataError(f"{path}: an ensemble LocoVal without members")
    nets = [LocoVal(ck["variant"], tuple(ck["hidden"])) for _ in states]
    try:
        for net, state in zip(nets, states):
            net.load_state_dict(state)
    except (RuntimeError, KeyError, TypeError, AttributeError) as e:
        raise DataError(f"{path}: LocoVal weights do not fit ({e})") from None
    model = nets[0] if "members" not in ck else LocoValEnsemble(nets)
    return model.eval().requires_grad_(False)

