"""The locomotion policy: DeepMimic's actor (197 -> 1024 -> 512 -> 36) with 26 task inputs added,
and a critic. Shared by train_locomotion.py (training) and evaluate.py (frozen rollouts).

    a = a_mean + a_std * (W3 relu(W2 relu(W1 norm(s) + W_task norm(task))) + eps),  eps ~ N(0, noise^2)

The state normaliser and the action normaliser are DeepMimic's (fixed); the task normaliser is a
running mean/std. With the warm start, W_task starts at zero, so the initial policy is the
pretrained walk whatever the task input; W_task (`task_in`) may learn faster than the rest.
"""
import math

import torch
from torch import nn

from common.humanoid import STATE_SIZE, TASK_SIZE
from common.io import DataError, load_torch
from common.nets import mlp

ACTION_SIZE = 36
LOG_SQRT_2PI = 0.5 * math.log(2 * math.pi)      # the Gaussian log-density's constant, per dimension


class RunningNorm(nn.Module):
    def __init__(self, size, clip=10.0):
        super().__init__()
        self.register_buffer("mean", torch.zeros(size))
        self.register_buffer("var", torch.ones(size))
        self.register_buffer("count", torch.tensor(1e-4))
        self.clip = clip

    @torch.no_grad()
    def update(self, x):
        n = x.shape[0]
        mean, var = x.mean(0), x.var(0, unbiased=False)
        tot = self.count + n
        delta = mean - self.mean
        self.var.copy_((self.var * self.count + var * n + delta ** 2 * self.count * n / tot) / tot)
        self.mean += delta * n / tot
        self.count.fill_(tot)

    def forward(self, x):
        return torch.clamp((x - self.mean) / torch.sqrt(self.var + 1e-8), -self.clip, self.clip)


class LocomotionPolicy(nn.Module):
    def __init__(self, hidden=(1024, 512), critic_hidden=(512, 256)):
        super().__init__()
        self.register_buffer("s_mean", torch.zeros(STATE_SIZE))
        self.register_buffer("s_std", torch.ones(STATE_SIZE))
        self.register_buffer("a_mean", torch.zeros(ACTION_SIZE))
        self.register_buffer("a_std", torch.ones(ACTION_SIZE))
        self.register_buffer("noise", torch.tensor(0.05))       # exploration std, normalised units
        self.task_norm = RunningNorm(TASK_SIZE)
        self.critic_norm = RunningNorm(STATE_SIZE + TASK_SIZE)
        # first layer split in two: DeepMimic's state weights and the new task weights, so that
        # the two can learn at different rates
        self.task_in = nn.Linear(TASK_SIZE, hidden[0], bias=False)
        self.actor = mlp([STATE_SIZE, *hidden, ACTION_SIZE])
        self.critic = mlp([STATE_SIZE + TASK_SIZE, *critic_hidden, 1])

    def mean_norm_action(self, obs):                # (B, 223) -> normalised action mean (B, 36)
        s = (obs[:, :STATE_SIZE] - self.s_mean) / self.s_std
        h = self.actor[1](self.actor[0](s) + self.task_in(self.task_norm(obs[:, STATE_SIZE:])))
        return self.actor[2:](h)

    def value(self, obs):                           # (B,)
        return self.critic(self.critic_norm(obs))[:, 0]

    def act(self, obs, deterministic=False, generator=None):
        """obs (B, 223) -> action (B, 36) in joint targets, normalised sample (B, 36), log-prob (B,)."""
        mu = self.mean_norm_action(obs)
        z = mu if deterministic else mu + self.noise * torch.randn(mu.shape, generator=generator)
        return z * self.a_std + self.a_mean, z, self.log_prob(mu, z)

    def log_prob(self, mu, z):
        """log N(z; mu, noise^2) summed over the action's dimensions:
        sum_i -(z_i - mu_i)^2 / (2 noise^2) - ln(noise) - 0.5 ln(2 pi)."""
        var = self.noise ** 2
        return (-0.5 * (z - mu) ** 2 / var - torch.log(self.noise) - LOG_SQRT_2PI).sum(-1)


def load_policy(path):
    """A frozen policy from a train_locomotion.py checkpoint, and the checkpoint (its 'fast' and
    'slow' skills, when it has them, are checked the same way)."""
    ck = load_torch(path)
    if not isinstance(ck, dict) or ck.get("kind") != "locomotion_policy":
        raise DataError(f"{path}: not a locomotion policy checkpoint (made by train_locomotion.py)")
    policy = frozen_policy(ck, path)
    for skill in ("fast", "slow"):
        if ck.get(skill) is not None:
            frozen_policy(ck[skill], f"{path} ({skill} skill)")
    return policy, ck


def frozen_policy(ck, name):
    """The LocomotionPolicy of a checkpoint dict (or its 'fast' / 'slow' skill), eval mode, no gradients."""
    policy = LocomotionPolicy()
    try:
        policy.load_state_dict(ck["policy"])
    except (RuntimeError, KeyError, TypeError) as e:
        raise DataError(f"{name}: policy weights do not fit ({e})") from None
    return policy.eval().requires_grad_(False)
