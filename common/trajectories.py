"""A PACER-like generator of future root trajectories, used to train and test the humanoid and
the LocoVal.

A trajectory is (13, 2) ground positions at 2.5 fps over 4.8 s, point 0 = the start. It is
integrated at 10 Hz: the speed moves towards a target speed (redrawn every 1-2 s, uniform in
[speed_min, speed_max], standing still with probability p_stop) with acceleration at most
`max_accel`; the heading rate follows a smooth random process bounded by `max_turn_rate`, and with
probability p_sharp the path makes one sharp turn of 60-150 deg within 1 s.
"""
import dataclasses

import numpy as np

FPS, POINTS = 2.5, 13            # 0.4 s apart, 4.8 s
HORIZON = (POINTS - 1) / FPS     # 4.8 s


@dataclasses.dataclass
class GeneratorConfig:
    speed_min: float = 0.0
    speed_max: float = 3.0
    p_stop: float = 0.1
    max_accel: float = 1.5          # m/s^2
    max_turn_rate: float = 1.0      # rad/s of the smooth turns
    turn_noise: float = 1.0         # rad/s^1.5 of the heading-rate process
    p_sharp: float = 0.15


def generate(rng, cfg, v0=None, heading0=None, points=POINTS, fps=FPS):
    """One trajectory (points, 2) from the origin. v0: initial speed (default: a target speed);
    heading0: initial heading (default: uniform)."""
    dt = 0.1
    steps = int(round((points - 1) / fps / dt))
    def draw_speed():
        return 0.0 if rng.uniform() < cfg.p_stop else rng.uniform(cfg.speed_min, cfg.speed_max)
    target = draw_speed()
    v = target if v0 is None else float(v0)
    yaw = rng.uniform(-np.pi, np.pi) if heading0 is None else float(heading0)
    rate = 0.0
    sharp_at = rng.integers(0, steps) if rng.uniform() < cfg.p_sharp else -1
    sharp = rng.choice([-1, 1]) * np.deg2rad(rng.uniform(60, 150))
    next_change = rng.uniform(1, 2)
    pos = np.zeros(2)
    out = [pos.copy()]
    for k in range(steps):
        t = k * dt
        if t >= next_change:
            target, next_change = draw_speed(), t + rng.uniform(1, 2)
        v += np.clip(target - v, -cfg.max_accel * dt, cfg.max_accel * dt)
        rate = np.clip(rate + cfg.turn_noise * np.sqrt(dt) * rng.normal() - 0.5 * rate * dt,
                       -cfg.max_turn_rate, cfg.max_turn_rate)
        yaw += rate * dt
        if sharp_at >= 0 and sharp_at <= k < sharp_at + 10:
            yaw += sharp / 10
        pos = pos + v * dt * np.array([np.cos(yaw), np.sin(yaw)])
        if (k + 1) % int(round(1 / (fps * dt))) == 0:
            out.append(pos.copy())
    return np.array(out)


def rotate(xy, c, s):
    """Rotate ground vectors xy (..., 2) (numpy or torch) by the angle of cosine c and sine s
    (scalars or arrays broadcast against xy[..., 0]):  x' = c x - s y,  y' = s x + c y."""
    x, y = xy[..., 0], xy[..., 1]
    if isinstance(xy, np.ndarray):
        return np.stack([c * x - s * y, s * x + c * y], -1)
    import torch                       # here, so that numpy-only stages do not load torch
    return torch.stack([c * x - s * y, s * x + c * y], -1)


def rotate_xy(xy, yaw):
    """rotate(xy, cos yaw, sin yaw) of a numpy array as one matrix product (equal to 1e-12; the
    generated training paths are made with this form)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return xy @ np.array([[c, s], [-s, c]])


def heading_change(traj):
    """Absolute change of the path direction between its first and last 0.8 s [rad]; 0 for
    paths that barely move."""
    a, b = traj[2] - traj[0], traj[-1] - traj[-3]
    if np.linalg.norm(a) < 0.05 or np.linalg.norm(b) < 0.05:
        return 0.0
    return float(abs(np.angle(np.exp(1j * (np.arctan2(b[1], b[0]) - np.arctan2(a[1], a[0]))))))


def mean_speed(traj, fps=FPS):
    return float(np.linalg.norm(np.diff(traj, axis=0), axis=-1).sum() / ((len(traj) - 1) / fps))


ZIGZAG = np.where(np.arange(POINTS) % 2, 1.0, -1.0) * (np.arange(POINTS) > 0)   # 0, +1, -1, +1, ...


def sideways(traj):
    """Unit vector (..., 2) across paths (..., 13, 2): the overall displacement turned by +90 deg;
    (0, 1) for a path that moves under 0.1 m."""
    d = traj[..., -1, :] - traj[..., 0, :]
    n = np.linalg.norm(d, axis=-1, keepdims=True)
    return np.where(n > 0.1, np.stack([-d[..., 1], d[..., 0]], -1) / np.maximum(n, 1e-9), np.array([0.0, 1.0]))


def zigzag(traj, side, amplitude=1.0):
    """traj (..., 13, 2) offset sideways by +-amplitude [m] at alternate points (0.4 s apart), along
    the unit vector side (..., 2): no walker can follow it."""
    return traj + amplitude * ZIGZAG[:, None] * side[..., None, :]
