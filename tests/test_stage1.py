"""Stage 1 as written for reading against what runs: the plain observation and reward of
common/humanoid.py equal the environment's fast versions on random states; the TensorFlow-bundle
reader reads the shipped walk policy; the one MLP builder keeps the committed checkpoints' names."""
import os

import numpy as np
import pytest
import torch

import train_locomotion
from common.humanoid import (CENTRAL_DT, CENTRAL_STEPS, CONTROL_HZ, DOFS, REF_POINTS, HumanoidEnv, MotionLibrary,
                             RewardConfig, heading_yup, observation, pd_targets, place, qmul, reward)
from common.locoval import load_locoval
from common.policy import LocomotionPolicy, load_policy
from common.tf_bundle import read_tf_bundle

TRIALS = 200
WALK = "humanoid3d_walk.txt"          # the environments' style clip (HumanoidEnv's default)
CHECKPOINTS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "checkpoints")


@pytest.fixture(scope="module")
def lib():
    return MotionLibrary()


def unit_quaternions(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def random_joints(rng, ref, spread):
    """12 joint rotations (JOINTS order) off the reference ones by random rotations of about
    `spread` rad, the quaternions of either sign."""
    out = []
    for r, d in zip(ref, DOFS):
        if d == 4:
            v = rng.normal(size=3) * spread / 2                     # axis * angle
            angle = np.linalg.norm(v)
            q = qmul(r, np.r_[np.sin(angle / 2) * v / angle, np.cos(angle / 2)])
            out.append((q * rng.choice([-1, 1])).tolist())
        else:
            out.append([float(r[0] + rng.normal() * spread / 2)])
    return out


def random_path(rng):
    """(13, 2) world positions 0.4 s apart: a random walk from a random start, standing at times."""
    steps = rng.normal(size=(13, 2)) * rng.uniform(0, 0.8) * (rng.uniform(size=(13, 1)) > 0.2)
    return rng.uniform(-5, 5, size=2) + np.cumsum(steps, 0) - steps[0]


def reset_randomly(env, lib, rng):
    """A random clip state, heading and root velocity on a random path, at a random control step
    up to the last one the task reads the path at (env.n)."""
    state = place(lib.state(WALK, rng.uniform(0, 1.2)), rng.uniform(-5, 5, size=2), rng.uniform(-np.pi, np.pi),
                  velocity=rng.normal(size=2))
    env.reset(state, random_path(rng))
    env.n = int(rng.integers(0, len(env._step_targets) - 144))


def path_motion(env):
    """u of `observation`: the path's motion over the central difference, p(t + 0.1) - p(t - 0.1)."""
    t, half = env.t, CENTRAL_STEPS / CONTROL_HZ
    return env.target(t + half) - env.target(max(t - half, 0.0))


@pytest.mark.parametrize("lead,lead_cross", [(0.0, 0.0), (3.5, 1.0)])
def test_plain_observation_equals_the_fast_one_on_random_states(lib, lead, lead_cross):
    env = HumanoidEnv(library=lib, lead=lead, lead_cross=lead_cross)
    rng = np.random.default_rng(0)
    for _ in range(TRIALS):
        reset_randomly(env, lib, rng)
        root_pos, root_orn = rng.uniform([-5, 0.3, -5], [5, 1.2, 5]), unit_quaternions(rng, 1)[0]
        link_pos, link_orn = root_pos + rng.normal(size=(15, 3)) * 0.5, unit_quaternions(rng, 15)
        link_vel, link_ang_vel = rng.normal(size=(15, 3)), rng.normal(size=(15, 3)) * 5
        # getLinkStates' tuples: position, rotation, (4 unread), linear and angular velocity
        links = [(tuple(p), tuple(q), (), (), (), (), tuple(v), tuple(w))
                 for p, q, v, w in zip(*(x.tolist() for x in (link_pos, link_orn, link_vel, link_ang_vel)))]
        pos = tuple(root_pos.tolist())
        fast = np.concatenate(env._observation_parts(pos, heading_yup(root_orn), links), axis=None)
        targets = env.target(env.t + np.arange(13) * 0.4)
        plain = observation(env.phase(), root_pos, root_orn, link_pos, link_orn, link_vel, link_ang_vel,
                            targets, path_motion(env), lead, lead_cross)
        assert plain.shape == fast.shape == (223,)
        assert np.abs(plain - fast).max() < 1e-6
        d = np.linalg.norm(targets[0] - [root_pos[0], -root_pos[2]])            # the reward's d
        assert env._dist == pytest.approx(d, abs=1e-9)
        obs, dist = env.observe(pos, tuple(root_orn.tolist()), links)           # what the env returns
        assert np.array_equal(obs, fast.astype(np.float32)) and dist == env._dist
    env.close()


@pytest.mark.parametrize("cfg", [RewardConfig(), RewardConfig(w_vel=0.3), RewardConfig(0.2, 0.5, 1e-3, 0.6)])
def test_plain_reward_equals_the_fast_one_on_random_states(lib, cfg):
    env = HumanoidEnv(cfg, library=lib)
    rng = np.random.default_rng(1)
    for _ in range(TRIALS):
        reset_randomly(env, lib, rng)
        i = int(env.phase() * REF_POINTS) % REF_POINTS             # the reference at or before the phase
        ref = lib.state(WALK, env.cycle * i / REF_POINTS).joint_rot
        rot = random_joints(rng, ref, rng.uniform(0, 1.5))
        omega = [(rng.normal(size=3 if d == 4 else 1) * rng.uniform(0, 5)).tolist() for d in DOFS]
        # getJointStatesMultiDof's tuples: rotation, velocity, (2 unread)
        joints = [(tuple(q), tuple(w), (), ()) for q, w in zip(rot, omega)]
        # PD targets far off (torques at their limits) or near the joints (within them)
        far = pd_targets(np.asarray(LocomotionPolicy().a_mean) + rng.normal(size=36))
        targets, d = far if rng.uniform() < 0.5 else random_joints(rng, rot, 0.05), rng.uniform(0, 2)
        fast = env._reward(d, targets, joints)
        vx, _, vz = env.pb.getBaseVelocity(env.body, physicsClientId=env.cid)[0]
        plain = reward(cfg, d, rot, omega, targets, ref, np.array([vx, -vz]), path_motion(env) / CENTRAL_DT)
        assert plain == pytest.approx(fast, abs=1e-6)
    env.close()


def test_tf_bundle_reader_reads_the_shipped_walk_policy():
    t = read_tf_bundle(train_locomotion.pretrained_prefix(train_locomotion.Config()))
    assert t["agent/main/actor/0/dense/kernel"].shape == (197, 1024)
    assert t["agent/main/actor/1/dense/kernel"].shape == (1024, 512)
    assert t["agent/main/actor/dense/kernel"].shape == (512, 36)
    assert t["agent/resource/s_norm/mean"].shape == (197,)
    assert t["agent/main/actor/dense/bias"].dtype == np.float32


def test_one_mlp_builder_keeps_the_committed_checkpoints_loading():
    policy, ck = load_policy(os.path.join(CHECKPOINTS, "locomotion.pt"))
    assert [k for k in ck["policy"] if k.startswith("actor.")] == [
        f"actor.{i}.{p}" for i in (0, 2, 4) for p in ("weight", "bias")]
    assert torch.equal(policy.critic[4].bias, ck["policy"]["critic.4.bias"])
    assert [type(m).__name__ for m in LocomotionPolicy().critic] == ["Linear", "ReLU", "Linear", "ReLU", "Linear"]
    for name in ("locoval_traj.pt", "locoval_traj_vel.pt", "locoval_traj_vel_pose.pt"):
        load_locoval(os.path.join(CHECKPOINTS, name))
