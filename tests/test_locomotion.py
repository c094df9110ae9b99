"""The humanoid environment, the shipped checkpoint reader, PPO and the locomotion evaluation."""
import csv
import dataclasses
import json
import math
import os

import numpy as np
import pytest
import torch

import evaluate
import train_locomotion
from common import cases, rollouts
from common.humanoid import (JOINT_IDS, START_PHASE, STATE_SIZE, TASK_SIZE, HumanoidEnv, InitialStates,
                             MotionLibrary, heading_yup, place, qmul, qrot, qyaw_yup, standing_path)
from common.io import DataError, atomic_save_npz
from common.policy import LocomotionPolicy, load_policy


@pytest.fixture(scope="module")
def lib():
    return MotionLibrary()


@pytest.fixture(scope="module")
def env(lib):
    e = HumanoidEnv(library=lib)
    yield e
    e.close()


@pytest.fixture(scope="module")
def pretrained():
    p = LocomotionPolicy()
    train_locomotion.warm_start(p, train_locomotion.pretrained_prefix(train_locomotion.Config()))
    return p.eval()


def test_quaternion_helpers_match_the_textbook_formulas():
    from common.humanoid import qlog, qmul, qyaw_yup
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(6, 4)), rng.normal(size=(6, 4))
    (ax, ay, az, aw), (bx, by, bz, bw) = a.T, b.T
    ref = np.stack([aw * bx + ax * bw + ay * bz - az * by, aw * by + ay * bw + az * bx - ax * bz,
                    aw * bz + az * bw + ax * by - ay * bx, aw * bw - ax * bx - ay * by - az * bz], -1)
    assert np.allclose(qmul(a, b), ref)
    assert np.allclose(qmul(a[0], b), qmul(np.repeat(a[:1], 6, 0), b))     # broadcasting
    axis = np.array([0.0, 0.6, 0.8])
    for angle in (0.3, 2.0, 3.0):                       # either sign of the quaternion: same rotation
        q = np.r_[axis * np.sin(angle / 2), np.cos(angle / 2)]
        assert np.allclose(qlog(q), axis * angle) and np.allclose(qlog(-q), axis * angle)
    assert np.allclose(qlog(np.array([0.0, 0.0, 0.0, 1.0])), 0.0)
    assert np.allclose(qyaw_yup(np.float64(0.5)), [0, np.sin(0.25), 0, np.cos(0.25)])


def test_checkpoint_reader_on_shipped_file():
    t = train_locomotion.read_tf_bundle(train_locomotion.pretrained_prefix(train_locomotion.Config()))
    assert t["agent/main/actor/0/dense/kernel"].shape == (197, 1024)
    assert t["agent/main/actor/dense/kernel"].shape == (512, 36)
    assert t["agent/resource/s_norm/mean"].shape == (197,)
    assert np.allclose(t["agent/resource/a_norm/std"][:2], [4.8, 1.0], atol=1e-3)
    with pytest.raises(DataError, match="not a readable TensorFlow checkpoint"):
        train_locomotion.read_tf_bundle("/nonexistent/policy.ckpt")


def test_warm_start_ignores_task_inputs_at_first(pretrained):
    obs = torch.randn(5, STATE_SIZE + TASK_SIZE)
    other = obs.clone(); other[:, STATE_SIZE:] = torch.randn(5, TASK_SIZE) * 10
    with torch.no_grad():
        assert torch.allclose(pretrained.mean_norm_action(obs), pretrained.mean_norm_action(other))


def test_clip_states_fit_the_shipped_normaliser(env, lib, pretrained):
    rng = np.random.default_rng(0)
    z = []
    for _ in range(40):
        st = place(lib.state("humanoid3d_walk.txt", rng.uniform(0, 1.2)), [0, 0], rng.uniform(-3, 3))
        env.reset(st, np.zeros((13, 2)))
        z.append(((torch.from_numpy(env.deepmimic_state()).float() - pretrained.s_mean) / pretrained.s_std).numpy())
    z = np.array(z)
    assert np.abs(z.mean(0)).mean() < 1.0 and z.std(0).mean() < 1.5      # measured: 0.36, 0.38


def test_observation_is_invariant_to_world_yaw_and_position(env, lib):
    base = lib.state("humanoid3d_walk.txt", 0.4)
    traj = np.cumsum(np.full((13, 2), [0.4, 0.1]), 0) - [0.4, 0.1]
    obs = []
    for yaw, xy in ((0.3, (0.0, 0.0)), (2.5, (5.0, -3.0))):
        c, s = np.cos(yaw - 0.3), np.sin(yaw - 0.3)
        tr = traj @ np.array([[c, s], [-s, c]]) + xy
        st = place(base, xy, yaw)
        obs.append(env.reset(st, tr))
    assert np.allclose(obs[0], obs[1], atol=1e-4)


def test_observation_matches_its_definition(env, lib, pretrained):
    """The one-matrix-product observation against its definition, link by link with the quaternion
    helpers, while walking and past the path's end (targets hold its last point)."""
    traj = np.cumsum(np.full((13, 2), [0.35, -0.1]), 0) + [2.0, 1.0]
    obs = env.reset(place(lib.state("humanoid3d_walk.txt", 0.7), traj[0], -2.0), traj)
    for n in range(25):
        if n in (0, 24):
            if n == 24:
                env.n = 200                                   # 6.7 s: past the path's end (4.8 s)
                obs = env.observe()[0]
            pos, orn = env.root()
            h = heading_yup(orn)
            turn = qyaw_yup(-h)
            links = env.pb.getLinkStates(env.body, list(range(15)), computeLinkVelocity=1,
                                         physicsClientId=env.cid)
            rel = qrot(turn, np.array([l[0] for l in links]) - pos)
            q = qmul(np.broadcast_to(turn, (15, 4)), np.array([l[1] for l in links]))[:, [3, 0, 1, 2]]
            q *= np.where(q[:, :1] < 0, -1, 1)                # w >= 0
            vel = np.concatenate([qrot(turn, np.array([l[6] for l in links])),
                                  qrot(turn, np.array([l[7] for l in links]))], 1)
            c, s = np.cos(h), np.sin(h)
            targets = env.target(env.t + np.arange(13) * 0.4) - [pos[0], -pos[2]]
            expected = np.concatenate([[env.phase(), pos[1]], np.concatenate([rel, q], 1).ravel(),
                                       vel.ravel(), (targets @ np.array([[c, -s], [s, c]])).ravel()])
            assert np.allclose(obs, expected, atol=1e-5)
        with torch.no_grad():
            a = pretrained.act(torch.from_numpy(obs)[None], deterministic=True)[0][0]
        obs = env.step(a.numpy().astype(np.float64))[0]


def test_lead_moves_the_shown_path_along_it_but_not_the_measured_distance(env, lib):
    """With lead k the task shows every target moved by k times the along-path part of (target now -
    root), with lead_cross c also by c times the part across the path, and not at all on a standing
    path; the distance the reward and the evaluation use stays the one to the path itself."""
    state = place(lib.state("humanoid3d_walk.txt", 0.4), [0.0, 0.0], 0.7)
    for k, c in ((1.5, 0.0), (0.0, 0.8), (1.5, 0.8)):
        led = HumanoidEnv(library=lib, lead=k, lead_cross=c)
        moving = np.cumsum(np.full((13, 2), [0.3, 0.2]), 0) + [0.1, -0.5]    # starts 0.5 m off the root
        for traj in (moving, np.full((13, 2), [0.3, -0.4])):               # moving, standing 0.5 m off
            (obs, d), (obs_led, d_led) = [(e.reset(state, traj), e.observe()[1]) for e in (env, led)]
            task, task_led = obs[-26:].reshape(13, 2), obs_led[-26:].reshape(13, 2)
            u = task[1] - task[0]
            u = u / np.linalg.norm(u) if np.linalg.norm(u) > 0 else u       # along the path (heading frame)
            along = (task[0] @ u) * u
            cross = task[0] - along if np.linalg.norm(u) > 0 else 0.0
            assert d == pytest.approx(0.5, abs=0.02) and d_led == pytest.approx(d, abs=1e-6)
            assert np.allclose(task_led, task + k * along + c * cross, atol=1e-5)
            assert np.allclose(obs_led[:-26], obs[:-26])
        led.close()


def test_speed_set_phase_clock_follows_the_path_speed_within_its_bounds(env, lib, pretrained):
    """phase_speed 0 (and any exponent on a path at or below the clip's speed) advances the phase at
    the clip's rate; on a path at 1.6 x the clip's speed exponent 1 runs it 1.5 x (the cap) and
    exponent 0.5 sqrt(1.6) x."""
    from common.humanoid import PHASE_RATE_MAX
    state = place(lib.state("humanoid3d_walk.txt", 0.4), [0.0, 0.0], 0.7)
    clocked = {e: HumanoidEnv(library=lib, phase_speed=e) for e in (0.5, 1.0)}
    assert clocked[1.0].clip_speed == pytest.approx(0.98, abs=0.02)
    steps = 15
    for speed, rates in ((0.0, {0.5: 1.0, 1.0: 1.0}), (0.6, {0.5: 1.0, 1.0: 1.0}),
                         (1.6, {0.5: np.sqrt(1.6), 1.0: PHASE_RATE_MAX})):
        traj = np.outer(np.arange(13) / 2.5, [speed * env.clip_speed, 0.0])
        for e, rate in rates.items():
            for x in (env, clocked[e]):
                x.reset(state, traj)
                p0 = x.phase()
                for _ in range(steps):
                    with torch.no_grad():
                        a, _, _ = pretrained.act(torch.from_numpy(x.observe()[0])[None], deterministic=True)
                    x.step(a[0].numpy().astype(np.float64))
            advance = lambda x: (x.phase() - state.phase) % 1.0                   # noqa: E731
            assert advance(env) == pytest.approx(steps / 30 / env.cycle, rel=1e-6)
            assert advance(clocked[e]) == pytest.approx(rate * steps / 30 / env.cycle, rel=1e-3)
            assert p0 == pytest.approx(state.phase)
    for x in clocked.values():
        x.close()


def test_case_starts_without_a_pose_use_the_start_phase(lib):
    states = InitialStates(lib)
    traj = np.outer(np.arange(13) / 2.5, [1.0, 0.0])
    fixed = [rollouts.case_state(states, traj[None], None, None, 0, seed, START_PHASE).phase
             for seed in (0, 1)]
    assert fixed == [pytest.approx(START_PHASE)] * 2
    drawn = [rollouts.case_state(states, traj[None], None, None, 0, seed, None).phase for seed in (0, 0, 1)]
    assert drawn[0] == drawn[1] != drawn[2]                    # seeded by (seed, case)


def test_fall_detection(env, lib):
    st = place(lib.state("humanoid3d_walk.txt", 0.2), [0, 0], 0.0)
    env.reset(st, np.zeros((13, 2)))
    assert not env.fallen()
    lying = dataclasses.replace(st, base_pos=np.array([0.0, 0.12, 0.0]),
                                base_orn=np.array([0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)]))
    env.reset(lying, np.zeros((13, 2)))
    _, _, done, info = env.step(np.asarray(LocomotionPolicy().a_mean))
    assert info["fell"] and done


def test_velocity_reward_prefers_the_path_the_humanoid_moves_along(lib):
    from common.humanoid import RewardConfig
    env = HumanoidEnv(RewardConfig(w_traj=0.0, w_style=0.0, w_power=0.0, w_vel=1.0), library=lib)
    state = place(lib.state("humanoid3d_walk.txt", 0.3), [0, 0], 0.0, velocity=[1.0, 0.0])
    action = np.asarray(LocomotionPolicy().a_mean, float)
    rewards = []
    for direction in (1.0, -1.0):                     # along its velocity, then against it
        env.reset(state, np.outer(np.arange(13) / 2.5, [direction, 0.0]))
        rewards.append(env.step(action)[1])
    env.close()
    assert 0 < rewards[1] < rewards[0] <= 1


def test_stand_skill_holds_still_on_standing_paths_and_leaves_walks_alone(env, lib, pretrained):
    """With stand_radius r, a path whose mean distance from its start is <= r starts standing (all
    joints at zero) and is held up by the stand skill for 4.8 s near its start, whatever the actions;
    a moving path is the walk's as before, also right after a standing episode (no motor left on)."""
    assert standing_path(np.zeros((13, 2)), 0.4) and not standing_path(np.zeros((13, 2)), 0.0)
    moving = np.outer(np.arange(13) * 0.4, [1.0, 0.0])
    assert not standing_path(moving, 0.4)
    stand = HumanoidEnv(library=lib, stand_radius=0.4)
    walk_state = place(lib.state("humanoid3d_walk.txt", 0.5), [1.0, 2.0], 0.7, velocity=[0.1, 0.05])
    still = np.full((13, 2), [1.0, 2.0])
    rng = np.random.default_rng(0)
    for _ in range(2):
        stand.reset(walk_state, still)
        assert stand.standing
        joints = stand.pb.getJointStatesMultiDof(stand.body, JOINT_IDS, physicsClientId=stand.cid)
        assert all(np.allclose(j[0], [0, 0, 0, 1] if len(j[0]) == 4 else 0) for j in joints)
        assert heading_yup(stand.root()[1]) == pytest.approx(0.7, abs=1e-6)
        for _ in range(144):
            _, _, _, info = stand.step(rng.normal(size=36), training=False)     # actions are ignored
            assert not info["fell"]
        assert info["dist"] < 0.15
    # a walk after a standing episode equals the walk of an environment that never stood
    paths = []
    for e in (stand, env):
        obs = e.reset(walk_state, moving + [1.0, 2.0])
        assert not e.standing
        for _ in range(20):
            with torch.no_grad():
                a, _, _ = pretrained.act(torch.from_numpy(obs)[None], deterministic=True)
            obs, _, _, _ = e.step(a[0].numpy().astype(np.float64), training=False)
        paths.append(obs)
    stand.close()
    assert np.allclose(paths[0], paths[1], atol=1e-6)


def test_pretrained_walk_replays(env, lib, pretrained):
    rng = np.random.default_rng(3)
    up = 0
    for _ in range(4):
        yaw = rng.uniform(-3, 3)
        obs = env.reset(place(lib.state("humanoid3d_walk.txt", rng.uniform(0, 1.2)), [0, 0], yaw),
                        np.outer(np.arange(13) * 0.4, [np.cos(yaw), np.sin(yaw)]))
        for _ in range(60):
            with torch.no_grad():
                a, _, _ = pretrained.act(torch.from_numpy(obs)[None], deterministic=True)
            obs, _, _, info = env.step(a[0].numpy().astype(np.float64), training=False)
            if info["fell"]:
                break
        up += not info["fell"]
        assert np.linalg.norm(env.root_xy()) > 1.0 or info["fell"]      # it walked somewhere
    assert up >= 3


def test_rollouts_are_deterministic(env, lib, pretrained):
    paths = []
    for _ in range(2):
        obs = env.reset(place(lib.state("humanoid3d_walk.txt", 0.5), [0, 0], 1.0), np.zeros((13, 2)))
        gen = torch.Generator().manual_seed(7)
        for _ in range(20):
            with torch.no_grad():
                a, _, _ = pretrained.act(torch.from_numpy(obs)[None], generator=gen)
            obs, _, _, _ = env.step(a[0].numpy().astype(np.float64))
        paths.append(obs)
    assert np.array_equal(paths[0], paths[1])


def test_tiny_ppo_run_changes_parameters_and_resumes(tmp_path):
    out = str(tmp_path / "loco.pt")
    args = ["--out", out, "--workers", "1", "--steps-per-worker", "48", "--minibatch", "24",
            "--epochs", "1", "--critic-warmup", "0", "--actor-lr", "1e-3"]
    before = LocomotionPolicy()
    train_locomotion.warm_start(before, train_locomotion.pretrained_prefix(train_locomotion.Config()))
    train_locomotion.main(args + ["--iterations", "2"])
    p, ck = load_policy(out)
    assert ck["iteration"] == 2 and ck["samples"] == 96
    changed = [not torch.equal(a, b) for a, b in zip(before.actor.parameters(), p.actor.parameters())]
    assert any(changed)
    train_locomotion.main(args + ["--iterations", "3", "--resume", "true"])
    _, ck = load_policy(out)
    assert ck["iteration"] == 3
    assert len(open(out + ".csv").read().strip().splitlines()) == 1 + 3
    assert "actor_opt" not in torch.load(out, weights_only=False)          # slim; optimisers in .resume.pt


class _ScriptedEnv:
    """A stand-in for HumanoidEnv whose step k reports dist dists[k] and falls at step fall_at
    (0-based; None: never): the rollout record is what the test chose."""

    def __init__(self, dists, fall_at=None, roots=lambda k: np.zeros(2)):
        self.dists, self.fall_at, self.steps, self.reset_with = list(dists), fall_at, 0, None
        self.roots = roots                  # the root's ground position after k control steps

    def root_xy(self):
        return np.asarray(self.roots(self.steps), float)

    def reset(self, state, traj, fps):
        self.reset_with, self.steps = (state, traj, fps), 0
        return np.zeros(STATE_SIZE + TASK_SIZE, np.float32)

    def step(self, a, training=True):
        assert not training and a.dtype == np.float64 and a.shape == (36,)
        assert self.steps < len(self.dists), "stepped past the end of the rollout or after a fall"
        d, fell = self.dists[self.steps], self.steps == self.fall_at
        self.steps += 1
        return np.full(STATE_SIZE + TASK_SIZE, self.steps, np.float32), 0.0, fell, {"dist": d, "fell": fell}


class _FixedPolicy:
    def __init__(self):
        self.seen = []

    def act(self, obs, deterministic=False):
        assert deterministic and obs.shape == (1, STATE_SIZE + TASK_SIZE)
        self.seen.append(float(obs[0, 0]))
        return torch.zeros(1, 36), None, None


def _scripted(dists, fall_at=None):
    """(dists, fall_at) of a hand-built record: fall_at cuts dists after the falling step."""
    return _ScriptedEnv(dists if fall_at is None else dists[:fall_at + 1], fall_at)


def test_rollout_metrics_of_a_hand_built_record():
    """rollout's metrics against their definitions (common/rollouts.py), computed by hand: S = 4.8 s
    x 30 Hz = 144 steps; after a fall d = inf, so plausibility sums the steps up to the fall only."""
    S = 144
    assert round(rollouts.HORIZON * rollouts.CONTROL_HZ) == S
    traj, state = np.zeros((13, 2)), object()
    # no fall: 72 steps on the path, then 72 steps 1 m off it
    env, policy = _ScriptedEnv([0.0] * 72 + [1.0] * 72), _FixedPolicy()
    frames = []
    r = rollouts.rollout(env, policy, state, traj, record=lambda e, k: frames.append((e, k)))
    assert env.reset_with == (state, traj, 2.5) and env.steps == S
    assert policy.seen == list(range(S))                 # each action from the latest observation
    assert frames == [(env, k) for k in range(S)]
    assert r == {"fell": False, "time_to_fall": 4.8, "mean_error": 0.5, "final_error": 1.0,
                 "plausibility": pytest.approx((72 * 1.0 + 72 * np.exp(-2.0)) / 144),
                 "velocity_plausibility": pytest.approx((72 * 1.0 + 72 * np.exp(-2.0)) / 144)}   # root still on a still path
    assert r["plausibility"] == pytest.approx(0.5676676416)     # (1 + e^-2) / 2
    # a fall at step 35 (the 36th step) on the path: 36 of 144 terms are exp(0) = 1, the rest 0
    env = _scripted([0.0] * S, fall_at=35)
    r = rollouts.rollout(env, _FixedPolicy(), state, traj)
    assert env.steps == 36
    assert r == {"fell": True, "time_to_fall": pytest.approx(36 / 30), "mean_error": 0.0, "final_error": 0.0,
                 "plausibility": 0.25, "velocity_plausibility": pytest.approx(0.25 * 2 / 12)}   # 2 of 12 steps done
    # d_s = 0.01 s m, falling at step 59: the errors of the 60 steps up to the fall
    d = [0.01 * s for s in range(S)]
    env = _scripted(d, fall_at=59)
    r = rollouts.rollout(env, _FixedPolicy(), state, traj)
    total = 0.0
    for s in range(60):
        total += math.exp(-2 * (0.01 * s) ** 2)
    assert env.steps == 60
    assert r["fell"] and r["time_to_fall"] == pytest.approx(2.0)
    assert r["mean_error"] == pytest.approx(0.295) and r["final_error"] == pytest.approx(0.59)
    assert r["plausibility"] == pytest.approx(total / 144) and r["plausibility"] == pytest.approx(0.336802, abs=1e-6)
    assert r["velocity_plausibility"] == pytest.approx(r["plausibility"] * 4 / 12)   # 0.4 s steps done: 4


def test_velocity_plausibility_of_a_zigzag_walked_through_its_middle():
    """The humanoid walks the middle line (1 m/s along x) of a path that zig-zags +-0.3 m sideways
    every 0.4 s: it stays within 0.3 m of every target, but its velocity misses the path's by
    0.75 m/s on the first 0.4 s step and 1.5 m/s on the other eleven (e_j = lateral step * 2.5 Hz):
        velocity_plausibility = p * (exp(-0.75^2 / (2 0.5^2)) + 11 exp(-1.5^2 / (2 0.5^2))) / 12."""
    from common.trajectories import zigzag
    S, sigma = 144, rollouts.VELOCITY_SIGMA
    line = np.stack([0.4 * np.arange(13), np.zeros(13)], -1)          # (13, 2) 1 m/s along x
    traj = zigzag(line, np.array([0.0, 1.0]), 0.3)
    env = _ScriptedEnv([0.3] * S, roots=lambda k: np.array([k / 30, 0.0]))   # on the line, 1 m/s
    r = rollouts.rollout(env, _FixedPolicy(), object(), traj)
    p = math.exp(-2 * 0.3 ** 2)
    match = (math.exp(-0.75 ** 2 / (2 * sigma ** 2)) + 11 * math.exp(-1.5 ** 2 / (2 * sigma ** 2))) / 12
    assert r["plausibility"] == pytest.approx(p)
    assert r["velocity_plausibility"] == pytest.approx(p * match) and r["velocity_plausibility"] < 0.05 * p
    # the same root on the straight line itself: the velocity matches every step
    env = _ScriptedEnv([0.0] * S, roots=lambda k: np.array([k / 30, 0.0]))
    assert rollouts.rollout(env, _FixedPolicy(), object(), line)["velocity_plausibility"] == pytest.approx(1.0)


def test_rollout_cases_success_rule_at_its_radius(monkeypatch):
    """success = not fell and mean_error <= SUCCESS_RADIUS (0.3 m): at the radius a case succeeds,
    1 um past it not; a fall fails a case whatever its error. The rollouts run in rollout_cases'
    forked workers on scripted environments (case i's path starts at x = i to say which)."""
    assert rollouts.SUCCESS_RADIUS == 0.3
    S = 144
    script = [([0.3] * S, None), ([0.3 + 1e-6] * S, None), ([0.3 - 1e-6] * S, None),
              ([0.1] * S, 10), ([0.0] * 72 + [1.0] * 72, None)]
    monkeypatch.setattr(rollouts, "load_policy", lambda checkpoint: None)
    monkeypatch.setattr(rollouts, "_init_worker", lambda checkpoint: rollouts._worker.update(states=None, skills=None))
    monkeypatch.setattr(rollouts, "case_state", lambda *a: None)
    monkeypatch.setattr(rollouts, "skill_for", lambda skills, traj: (_scripted(*script[int(traj[0, 0])]), _FixedPolicy()))
    traj = np.zeros((len(script), 13, 2))
    traj[:, :, 0] = np.arange(len(script))[:, None]
    out = rollouts.rollout_cases("scripted.pt", traj, workers=1)
    assert out["mean_error"][0] == rollouts.SUCCESS_RADIUS              # exactly at the radius
    assert out["mean_error"][1] > rollouts.SUCCESS_RADIUS > out["mean_error"][2]
    assert out["success"].tolist() == [True, False, True, False, False]
    assert out["fell"].tolist() == [False, False, False, True, False]
    assert out["time_to_fall"] == pytest.approx([4.8, 4.8, 4.8, 11 / 30, 4.8])
    assert out["mean_error"][3:] == pytest.approx([0.1, 0.5]) and out["final_error"] == pytest.approx([0.3, 0.300001, 0.299999, 0.1, 1.0])
    e = lambda d: math.exp(-2 * d * d)                                  # noqa: E731
    assert out["plausibility"] == pytest.approx([e(0.3), e(0.300001), e(0.299999), 11 * e(0.1) / 144, (1 + e(1.0)) / 2])
    assert rollouts.summary(out) == pytest.approx({"cases": 5, "success_rate": 0.4, "no_fall_rate": 0.8,
                                                   "mean_error_m": (0.3 + 0.300001 + 0.299999 + 0.1 + 0.5) / 5,
                                                   "mean_plausibility": out["plausibility"].mean(),
                                                   "mean_velocity_plausibility": out["velocity_plausibility"].mean()})


def test_evaluate_locomotion_contract(tmp_path):
    cases = tmp_path / "cases.npz"
    evaluate.main(["cases", "--n", "2", "--out", str(cases)])
    ck = tmp_path / "p.pt"
    p = LocomotionPolicy()
    train_locomotion.warm_start(p, train_locomotion.pretrained_prefix(train_locomotion.Config()))
    torch.save({"kind": "locomotion_policy", "policy": p.state_dict()}, ck)
    out = tmp_path / "eval.npz"
    evaluate.main(["locomotion", "--checkpoint", str(ck), "--cases", str(cases), "--out", str(out),
                   "--workers", "1", "--film", "0"])
    r = np.load(out)
    for k in ("fell", "time_to_fall", "mean_error", "final_error", "plausibility", "success"):
        assert r[k].shape == (2,)
    assert ((r["plausibility"] >= 0) & (r["plausibility"] <= 1)).all()
    # the rules between the metrics: success, time to fall (whole control steps), the terms counted
    assert np.array_equal(r["success"], ~r["fell"] & (r["mean_error"] <= rollouts.SUCCESS_RADIUS))
    assert np.allclose(r["time_to_fall"][~r["fell"]], 4.8) and (r["time_to_fall"][r["fell"]] < 4.8).all()
    steps = r["time_to_fall"] * 30
    assert np.allclose(steps, np.round(steps)) and (r["plausibility"] <= steps / 144 + 1e-12).all()
    s = json.load(open(str(out) + ".summary.json"))
    assert s["success_rate"] == pytest.approx(r["success"].mean())
    assert s["mean_plausibility"] == pytest.approx(r["plausibility"].mean())
    assert os.path.getsize(str(out) + ".film.png") > 10000


@pytest.mark.parametrize("case,msg", [("shape", "expected \\(N, 13, 2\\)"), ("nan", "NaN"),
                                      ("missing", "missing key 'trajectory'")])
def test_bad_case_files(tmp_path, case, msg):
    t = np.zeros((3, 13, 2))
    data = {"shape": {"trajectory": np.zeros((3, 12, 2))}, "nan": {"trajectory": t.copy()},
            "missing": {"velocity": np.zeros((3, 2))}}[case]
    if case == "nan":
        data["trajectory"][1, 4, 0] = np.nan
    f = tmp_path / "c.npz"
    atomic_save_npz(f, **data)
    with pytest.raises(DataError, match=msg):
        cases.check_cases(dict(np.load(f)), str(f))


def test_bad_checkpoint(tmp_path):
    bad = tmp_path / "x.pt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(DataError, match="not a readable checkpoint"):
        load_policy(str(bad))
    torch.save({"kind": "locoval"}, bad)
    with pytest.raises(DataError, match="not a locomotion policy"):
        load_policy(str(bad))


def test_episodes_from_real_paths(chdir_repo):
    cfg = train_locomotion.Config(real_paths="demo/demo_tracks.npz", p_real_paths=1.0)
    paths = train_locomotion.load_real_paths(cfg)
    assert paths.shape[1:] == (13, 2) and np.allclose(paths[:, 0], 0)
    from common.trajectories import GeneratorConfig
    rng = np.random.default_rng(0)
    states = InitialStates()
    state, traj = train_locomotion.new_episode(rng, states, cfg, GeneratorConfig(), paths)
    lengths = np.linalg.norm(np.diff(traj, axis=0), axis=-1)
    assert any(np.allclose(lengths, np.linalg.norm(np.diff(p, axis=0), axis=-1)) for p in paths)


def test_init_from_starts_from_a_checkpoint(tmp_path):
    src, dst = str(tmp_path / "a.pt"), str(tmp_path / "b.pt")
    base = ["--workers", "1", "--steps-per-worker", "32", "--minibatch", "32", "--epochs", "1"]
    train_locomotion.main(base + ["--out", src, "--iterations", "1", "--critic-warmup", "0", "--actor-lr", "1e-3"])
    train_locomotion.main(base + ["--out", dst, "--iterations", "1", "--init-from", src, "--critic-warmup", "5"])
    a, _ = load_policy(src)
    b, _ = load_policy(dst)
    assert all(torch.equal(x, y) for x, y in zip(a.actor.parameters(), b.actor.parameters()))
    assert torch.equal(a.task_in.weight, b.task_in.weight)


def test_fast_and_slow_skills_are_saved_and_take_their_paths(tmp_path, lib):
    """fast_from / slow_from save other checkpoints' policies and configs as the fast / slow skills;
    evaluate.py rolls a path out with the fast one when its mean speed reaches fast_speed, with the
    slow one when it is below slow_below, with the walk otherwise."""
    fast, slow, walk = str(tmp_path / "fast.pt"), str(tmp_path / "slow.pt"), str(tmp_path / "walk.pt")
    base = ["--workers", "1", "--steps-per-worker", "32", "--minibatch", "32", "--epochs", "1"]
    for out, seed, clock in ((fast, "0", "1.0"), (slow, "1", "0.5")):
        train_locomotion.main(base + ["--out", out, "--iterations", "1", "--critic-warmup", "0", "--actor-lr", "1e-3",
                                      "--seed", seed, "--phase-speed", clock])
    train_locomotion.main(base + ["--out", walk, "--iterations", "0", "--fast-from", fast, "--fast-speed", "1.3",
                                  "--slow-from", slow, "--slow-below", "0.5"])
    f, s = load_policy(fast)[0], load_policy(slow)[0]
    w, ck = load_policy(walk)
    skills = rollouts.skills(w, ck, InitialStates(lib))
    line = lambda v: np.outer(np.arange(13) / 2.5, [v, 0.0])         # noqa: E731
    for v, policy, clock in ((0.3, s, 0.5), (0.49, s, 0.5), (0.51, w, 0.0), (1.29, w, 0.0), (1.31, f, 1.0),
                             (3.0, f, 1.0)):
        env, p = rollouts.skill_for(skills, line(v))
        assert env.phase_speed == clock
        assert all(torch.equal(x, y) for x, y in zip(p.state_dict().values(), policy.state_dict().values()))
    for a, b in ((f, w), (s, w), (f, s)):
        assert not any(torch.equal(x, y) for x, y in zip(a.actor.parameters(), b.actor.parameters()))
    for _, _, env in skills:
        env.close()
    for skill in ("fast", "slow"):
        torch.save({**ck, skill: {"policy": {}, "config": {}}}, str(tmp_path / "bad.pt"))
        with pytest.raises(DataError, match=f"{skill} skill.*policy weights do not fit"):
            load_policy(str(tmp_path / "bad.pt"))


def test_slow_episodes_start_and_stay_slow():
    from common.trajectories import GeneratorConfig
    cfg = train_locomotion.Config(p_slow=1.0)
    rng = np.random.default_rng(0)
    states = InitialStates()
    for _ in range(5):
        state, traj = train_locomotion.new_episode(rng, states, cfg, GeneratorConfig())
        speeds = np.linalg.norm(np.diff(traj, axis=0), axis=-1) * 2.5
        assert speeds.max() <= train_locomotion.SLOW_SPEED + 1e-9
        assert np.hypot(state.base_vel[0], state.base_vel[2]) <= train_locomotion.SLOW_SPEED + 1e-9


def test_case_start_episodes_start_as_evaluate_starts_a_case():
    from common.humanoid import START_PHASE
    from common.trajectories import GeneratorConfig
    cfg = train_locomotion.Config(p_case_start=1.0)
    rng = np.random.default_rng(0)
    states = InitialStates()
    for _ in range(5):
        state, traj = train_locomotion.new_episode(rng, states, cfg, GeneratorConfig())
        expected = states.for_case(traj, (traj[1] - traj[0]) * 2.5, None, rng, phase=START_PHASE)
        assert state.phase == pytest.approx(START_PHASE)
        assert np.allclose(state.base_pos, expected.base_pos) and np.allclose(state.base_orn, expected.base_orn)
        assert np.allclose([state.base_vel[0], -state.base_vel[2]], (traj[1] - traj[0]) * 2.5)


def test_free_v0_episodes_start_at_a_speed_of_their_own_along_the_path():
    from common.trajectories import GeneratorConfig
    cfg = train_locomotion.Config(p_case_start=1.0, p_v0_free=1.0)
    rng = np.random.default_rng(0)
    states = InitialStates()
    gaps = []
    for _ in range(10):
        state, traj = train_locomotion.new_episode(rng, states, cfg, GeneratorConfig())
        v, first = np.array([state.base_vel[0], -state.base_vel[2]]), (traj[1] - traj[0]) * 2.5
        assert np.linalg.norm(v) <= train_locomotion.V0_FREE_MAX + 1e-9
        if min(np.linalg.norm(v), np.linalg.norm(first)) > 0.1:          # along the path's start
            assert v @ first / np.linalg.norm(v) / np.linalg.norm(first) > 0.9
        gaps.append(abs(np.linalg.norm(v) - np.linalg.norm(first)))
    assert max(gaps) > 0.3                                               # not the path's first step


def test_actor_learns_from_exploring_steps_only(tmp_path):
    """exp_rate: the share of control steps that explore; with none the actor has nothing to learn
    from (the critic still does), with some it moves."""
    base = ["--workers", "1", "--steps-per-worker", "48", "--minibatch", "48", "--epochs", "1",
            "--critic-warmup", "0", "--actor-lr", "1e-3", "--task-lr", "1e-3", "--iterations", "1"]
    before = LocomotionPolicy()
    train_locomotion.warm_start(before, train_locomotion.pretrained_prefix(train_locomotion.Config()))
    for rate, moves in (("0", False), ("0.5", True)):
        out = str(tmp_path / f"loco_{rate}.pt")
        train_locomotion.main(base + ["--out", out, "--exp-rate", rate])
        p, _ = load_policy(out)
        assert any(not torch.equal(a, b) for a, b in zip(before.actor.parameters(), p.actor.parameters())) == moves
        row = list(csv.DictReader(open(out + ".csv")))[-1]
        assert (int(row["actor_steps"]) > 0) == moves


def test_style_clip_is_saved_and_sets_the_rollouts_clock(tmp_path, lib):
    out = str(tmp_path / "run.pt")
    train_locomotion.main(["--out", out, "--workers", "1", "--steps-per-worker", "16", "--minibatch", "16",
                           "--iterations", "1", "--style-clip", "humanoid3d_run.txt"])
    _, ck = load_policy(out)
    env = rollouts.policy_env(ck, InitialStates(lib))
    assert env.cycle == pytest.approx(lib.duration("humanoid3d_run.txt"))
    env.close()
    with pytest.raises(DataError, match="unknown clip 'humanoid3d_sprint.txt'"):
        train_locomotion.main(["--out", str(tmp_path / "x.pt"), "--style-clip", "humanoid3d_sprint.txt"])


def test_ema_checkpoint_holds_the_average_and_resume_keeps_training_the_weights(tmp_path):
    """ema: <out> is the moving average of the weights (from the start's), <out>.resume.pt the
    trained weights, and a resumed run goes on averaging."""
    out = str(tmp_path / "loco.pt")
    args = ["--out", out, "--workers", "1", "--steps-per-worker", "48", "--minibatch", "24", "--epochs", "1",
            "--critic-warmup", "0", "--actor-lr", "1e-3", "--set", "ema=0.5"]
    start = LocomotionPolicy()
    train_locomotion.warm_start(start, train_locomotion.pretrained_prefix(train_locomotion.Config()))
    train_locomotion.main(args + ["--iterations", "1"])
    avg, trained = torch.load(out, weights_only=False)["policy"], torch.load(out + ".resume.pt", weights_only=False)
    w0, w1 = start.state_dict()["actor.4.weight"], trained["policy"]["actor.4.weight"]
    assert not torch.equal(w0, w1)
    assert torch.allclose(avg["actor.4.weight"], (w0 + w1) / 2)
    assert torch.equal(trained["ema"]["actor.4.weight"], avg["actor.4.weight"])
    train_locomotion.main(args + ["--iterations", "2", "--resume", "true"])
    avg2, trained2 = torch.load(out, weights_only=False)["policy"], torch.load(out + ".resume.pt", weights_only=False)
    assert torch.allclose(avg2["actor.4.weight"], (avg["actor.4.weight"] + trained2["policy"]["actor.4.weight"]) / 2)
    load_policy(out)                                     # evaluate.py loads the average


def test_ema_start_and_snapshots(tmp_path):
    """ema_start: <out> holds the raw weights until the average starts, then averages from there;
    snapshots keep <out> after the named iterations (the last one when the run is shorter)."""
    out = str(tmp_path / "loco.pt")
    args = ["--out", out, "--workers", "1", "--steps-per-worker", "32", "--minibatch", "32", "--epochs", "1",
            "--critic-warmup", "0", "--actor-lr", "1e-3", "--set", "ema=0.5", "--set", "ema_start=1",
            "--set", "snapshots=[1,5]", "--iterations", "2"]
    train_locomotion.main(args)
    it1 = torch.load(out[:-3] + "_it1.pt", weights_only=False)
    assert it1["iteration"] == 1
    w2 = torch.load(out + ".resume.pt", weights_only=False)["policy"]["actor.4.weight"]
    w1 = it1["policy"]["actor.4.weight"]                     # no average yet after iteration 1: the raw weights
    assert torch.allclose(torch.load(out, weights_only=False)["policy"]["actor.4.weight"], (w1 + w2) / 2)
    assert torch.equal(torch.load(out[:-3] + "_it5.pt", weights_only=False)["policy"]["actor.4.weight"],
                       torch.load(out, weights_only=False)["policy"]["actor.4.weight"])


def _tiny_recipe(tmp_path, phases):
    path = tmp_path / "recipe.yaml"
    path.write_text(json.dumps({"defaults": {"workers": 1, "steps_per_worker": 32, "minibatch": 32, "epochs": 1,
                                             "critic_warmup": 0, "iterations": 1}, "phases": phases}))
    return str(path)


def test_recipe_chains_phases_skips_finished_ones_and_restarts_what_follows_a_change(tmp_path):
    recipe = _tiny_recipe(tmp_path, [
        {"name": "walk", "iterations": 2, "snapshots": [1]},
        {"name": "fast", "init_from": "@walk_it1", "seed": 1},
        {"name": "both", "init_from": "@walk", "fast_from": "@fast", "iterations": 0}])
    out_dir = str(tmp_path / "h")
    run = lambda *extra: train_locomotion.main(["--recipe", recipe, "--out-dir", out_dir, *extra])  # noqa: E731
    rows = run("--recipe-max-iterations", "1")
    assert [(r["phase"], r["iterations"]) for r in rows] == [("walk", 1), ("fast", 1), ("both", 0)]
    _, both = load_policy(os.path.join(out_dir, "both.pt"))
    assert both["fast"]["source"] == os.path.join(out_dir, "fast.pt")
    assert both["config"]["init_from"] == os.path.join(out_dir, "walk.pt")
    stamp = {f: os.path.getmtime(os.path.join(out_dir, f)) for f in ("walk.pt", "fast.pt", "both.pt")}
    run("--recipe-max-iterations", "1")                                 # finished: nothing trains
    assert stamp == {f: os.path.getmtime(os.path.join(out_dir, f)) for f in stamp}
    rows = run()                                                        # the whole recipe: walk resumes to 2
    assert [(r["phase"], r["iterations"]) for r in rows] == [("walk", 2), ("fast", 1), ("both", 0)]
    assert len(open(os.path.join(out_dir, "walk.pt.csv")).read().strip().splitlines()) == 1 + 2
    assert os.path.getmtime(os.path.join(out_dir, "fast.pt")) == stamp["fast.pt"]    # its input walk_it1 is unchanged
    assert os.path.getmtime(os.path.join(out_dir, "both.pt")) > stamp["both.pt"]      # walk.pt changed: made again
    assert open(os.path.join(out_dir, "recipe.csv")).readline().strip() == "phase,iterations,samples,wall_s,out"
    with pytest.raises(DataError, match="other settings than phase 'walk'"):
        train_locomotion.main(["--recipe", _tiny_recipe(tmp_path, [{"name": "walk", "iterations": 2, "seed": 5}]),
                               "--out-dir", out_dir])
    with pytest.raises(DataError, match="walk.pt.resume.pt: 2 iterations, more than the 1 of phase .walk."):
        train_locomotion.main(["--recipe", _tiny_recipe(tmp_path, [{"name": "walk", "iterations": 1, "snapshots": [1]}]),
                               "--out-dir", out_dir])                  # fewer than on disk: never the longer one


@pytest.mark.parametrize("phases, msg", [
    ([{"name": "a", "lr": 1}], "phase 1 \\(a\\).*unknown: \\['lr'\\]"),
    ([{"name": "a", "out": "x.pt"}], "not \\[.recipe.*unknown: \\[.out.\\]"),
    ([{"iterations": 1}], "phase 1 \\(no name\\)"),
    ([{"name": "a"}, {"name": "a"}], "phase 2 \\(a\\): needs a .name. not used by an earlier phase"),
    ([{"name": "a", "init_from": "@b"}, {"name": "b"}], "init_from @b is not an earlier phase"),
    ([{"name": "a", "snapshots": [3]}], "snapshots \\[3\\] must lie in 1..1"),
    ([{"name": "a", "actor_lr": "fast"}], "phase 1 \\(a\\): config key actor_lr: expected a number"),
])
def test_bad_recipes(tmp_path, phases, msg):
    with pytest.raises(DataError, match=msg):
        train_locomotion.main(["--recipe", _tiny_recipe(tmp_path, phases), "--out-dir", str(tmp_path / "h")])


def test_shipped_recipe_runs_cut_to_one_iteration_per_phase(tmp_path, chdir_repo):
    """configs/locomotion_recipe.yaml end to end, every phase cut to 1 iteration: the humanoid it
    writes routes paths to its fast and slow skills as the recipe says."""
    from conftest import shared
    shared("eth_ucy")
    out_dir = str(tmp_path / "humanoid")
    rows = train_locomotion.main(["--recipe", "configs/locomotion_recipe.yaml", "--out-dir", out_dir,
                                  "--recipe-max-iterations", "1"])
    assert [r["phase"] for r in rows] == ["walk", "fast", "slow", "locomotion"]
    _, ck = load_policy(os.path.join(out_dir, "locomotion.pt"))
    assert ck["fast"]["config"]["phase_speed"] == 1.0 and ck["config"]["fast_speed"] == 0.7
    assert ck["slow"]["config"]["speed_max"] == 0.7 and ck["config"]["stand_radius"] == 0.4
    for r in rows[:3]:
        assert r["iterations"] == 1 and os.path.exists(os.path.join(out_dir, r["phase"] + ".pt.csv"))


def test_long_recipe_records_the_lineage_of_the_committed_humanoid(chdir_repo):
    """configs/locomotion_recipe_phase26.yaml parses (keys, '@' references) and ends as the committed
    file was assembled: the phase-11 walk, 26 K's fast skill from 0.7 m/s, phase 21's slow skill below."""
    phases = dict(train_locomotion.recipe_phases(train_locomotion.Config(
        recipe="configs/locomotion_recipe_phase26.yaml", out_dir="out/p26")))
    final, committed = phases["locomotion"], load_policy(os.path.join("checkpoints", "locomotion.pt"))[1]
    assert final.init_from == phases["phase11"].out and final.fast_from == phases["phase26k"].out
    assert final.slow_from == phases["phase21"].out
    for key in ("fast_speed", "slow_below", "stand_radius", "lead", "lead_cross"):
        assert getattr(final, key) == committed["config"][key]
    for name, skill in (("phase26k", "fast"), ("phase21", "slow")):
        assert phases[name].iterations == committed[skill]["iteration"]
        for key in ("exp_rate", "max_dist", "speed_min", "speed_max", "actor_lr", "p_v0_free", "phase_speed", "ema"):
            if key in committed[skill]["config"]:
                assert getattr(phases[name], key) == committed[skill]["config"][key], (name, key)
