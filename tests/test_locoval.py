"""The LocoVal: canonicalisation, frozen gradients, checkpoints, a tiny training run, scoring."""
import math

import numpy as np
import pytest
import torch

import evaluate
import train_locoval
from common import rollouts
from common.io import DataError, atomic_save_npz, read_npz
from common.locoval import VARIANTS, LocoVal, LocoValEnsemble, heading, inputs_from_predictions, load_locoval


def _inputs(n=6, seed=0):
    g = torch.Generator().manual_seed(seed)
    tau = torch.cumsum(torch.randn(n, 13, 2, generator=g) * 0.4, 1) + torch.randn(n, 1, 2, generator=g)
    v = torch.randn(n, 2, generator=g)
    j0 = torch.randn(n, 24, 3, generator=g) * 0.3
    return tau, v, j0


def _rotate(tau, v, j0, yaw, shift):
    c, s = np.cos(yaw), np.sin(yaw)
    R = torch.tensor([[c, -s], [s, c]], dtype=torch.float32)
    j = j0.clone(); j[..., :2] = j0[..., :2] @ R.T
    return tau @ R.T + torch.tensor(shift, dtype=torch.float32), v @ R.T, j


@pytest.mark.parametrize("variant", VARIANTS)
def test_score_invariant_to_world_rotation_and_translation(variant):
    torch.manual_seed(0)
    model = LocoVal(variant).eval()
    tau, v, j0 = _inputs()
    a = model(tau, v, j0)
    b = model(*_rotate(tau, v, j0, 2.1, (5.0, -3.0)))
    assert torch.allclose(a, b, atol=1e-5)


def test_heading_defined_for_a_standing_start():
    tau = torch.zeros(2, 13, 2)
    tau[1, 5:] = torch.tensor([0.0, 1.0])            # starts moving after 2 s, along +y
    h = heading(tau)
    assert torch.isfinite(h).all() and torch.allclose(h[1], torch.tensor([0.0, 1.0]))
    assert torch.allclose(h[0], torch.tensor([1.0, 0.0]))


def test_gradient_reaches_tau_f_not_the_frozen_network(tmp_path):
    path = tmp_path / "lv.pt"
    m = LocoVal("traj_vel")
    torch.save({"kind": "locoval", "variant": "traj_vel", "hidden": [256, 256], "model": m.state_dict()}, path)
    model = load_locoval(str(path), "traj_vel")
    before = [p.clone() for p in model.parameters()]
    tau, v, _ = _inputs()
    tau.requires_grad_(True)
    loss = ((model(tau, v) - 1) ** 2).mean()                       # the EmLoco loss
    loss.backward()
    assert tau.grad is not None and tau.grad.abs().sum() > 0
    assert all(p.grad is None and not p.requires_grad for p in model.parameters())
    opt = torch.optim.Adam([tau], lr=0.1); opt.step()
    assert all(torch.equal(a, b) for a, b in zip(before, model.parameters()))
    assert not model.training


def test_inputs_resample_and_continue_short_horizons():
    obs = torch.tensor([[[-1.0, 0.0], [0.0, 0.0]]])                     # (1, 2, 2) at 1 m/s (1 fps)
    # 4.8 s at 2.5 fps: used as it is
    pred = torch.cumsum(torch.full((1, 1, 12, 2), 0.4), 2)
    tau, v, j0 = inputs_from_predictions(obs, pred, 2.5)
    assert torch.allclose(tau[0, 0, 1:], pred[0, 0]) and j0 is None
    # 1 s at 30 fps (mocap): resampled at 0.4 s, then continued at the mean velocity of its last 0.4 s
    t = torch.arange(1, 31, dtype=torch.float32) / 30
    pred = torch.stack([t, t ** 2], -1)[None, None]                     # (1, 1, 30, 2)
    tau, v, _ = inputs_from_predictions(obs, pred, 30.0)
    assert tau.shape == (1, 1, 13, 2) and torch.allclose(v, torch.tensor([[[30.0, 0.0]]]))
    assert torch.allclose(tau[0, 0, 1], torch.tensor([0.4, 0.16]), atol=1e-5)      # inside the horizon
    v_end = torch.tensor([1.0 - 0.6, 1.0 - 0.6 ** 2]) / 0.4                         # (p(1) - p(0.6)) / 0.4
    assert torch.allclose(tau[0, 0, -1], pred[0, 0, -1] + v_end * (4.8 - 1.0), atol=1e-4)
    # 2.88 s at 4.17 fps (eth on its real time axis), between frames
    pred = torch.cumsum(torch.full((1, 1, 12, 2), 0.3), 2)
    tau, _, _ = inputs_from_predictions(obs, pred, 25 / 6)
    assert torch.allclose(tau[0, 0, -1], torch.full((2,), 0.3 * 4.8 * 25 / 6), atol=1e-4)


def test_loading_checks_variant_and_kind(tmp_path):
    path = tmp_path / "lv.pt"
    torch.save({"kind": "locoval", "variant": "traj", "hidden": [256, 256], "model": LocoVal("traj").state_dict()}, path)
    with pytest.raises(DataError, match="is the 'traj' variant, 'traj_vel_pose' was asked for"):
        load_locoval(str(path), "traj_vel_pose")
    torch.save({"kind": "locomotion_policy"}, path)
    with pytest.raises(DataError, match="not a LocoVal checkpoint"):
        load_locoval(str(path))
    torch.save({"kind": "locoval", "variant": "traj", "hidden": [256, 256], "members": []}, path)
    with pytest.raises(DataError, match="without members"):
        load_locoval(str(path))
    torch.save({"kind": "locoval", "variant": "traj", "hidden": [256, 256], "members": [{"mean": 1}]}, path)
    with pytest.raises(DataError, match="weights do not fit"):
        load_locoval(str(path))
    with pytest.raises(ValueError, match="needs v_root0"):
        LocoVal("traj_vel")(torch.zeros(1, 13, 2))


def test_metrics_hand_cases():
    assert train_locoval.roc_auc(np.array([0.9, 0.8, 0.3, 0.2]), np.array([1, 1, 0, 0], bool)) == 1.0
    assert train_locoval.roc_auc(np.array([0.5, 0.5]), np.array([1, 0], bool)) == 0.5
    assert train_locoval.roc_auc(np.array([0.1, 0.9, 0.5, 0.3]), np.array([1, 0, 1, 0], bool)) == 0.25
    assert train_locoval.spearman(np.arange(6), np.arange(6) ** 3) == pytest.approx(1.0)
    edits = train_locoval.impossible_edits(np.cumsum(np.ones((3, 13, 2)) * 0.5, 1), np.random.default_rng(0))
    assert set(edits) == {*train_locoval.IMPOSSIBLE, "zigzag_0.3m", "x2_speed"} and edits["teleport"].shape == (3, 13, 2)


def test_a_cache_of_fewer_pairs_keeps_its_labels_and_one_of_more_serves_its_first(tmp_path, chdir_repo, monkeypatch):
    """n_pairs / n_test raised, nothing else: the cached pairs are the first of the new draw, their
    labels are kept, only the new pairs are rolled out, and the cache equals one labelled afresh.
    Lowered again: the first pairs of the bigger cache are read, equal to the small labelling, and the file is kept;
    per split (fewer training, more held-out pairs). Other pair settings: a DataError, the cache untouched."""
    import dataclasses
    import train_locomotion
    from common.policy import LocomotionPolicy
    policy = tmp_path / "p.pt"
    p = LocomotionPolicy()
    train_locomotion.warm_start(p, train_locomotion.pretrained_prefix(train_locomotion.Config()))
    torch.save({"kind": "locomotion_policy", "policy": p.state_dict(), "iteration": 0}, policy)
    cfg = train_locoval.Config(policy=str(policy), cache=str(tmp_path / "small.npz"), n_pairs=6, n_test=3, workers=1,
                               real_paths=("demo/demo_tracks.npz",))
    small = train_locoval.build_cache(cfg)
    fresh = train_locoval.build_cache(dataclasses.replace(cfg, cache=str(tmp_path / "fresh.npz"), n_pairs=10))
    rolled, rollout_cases = [], train_locoval.rollout_cases
    monkeypatch.setattr(train_locoval, "rollout_cases", lambda *a, **k: rolled.append(len(a[1])) or rollout_cases(*a, **k))
    grown = train_locoval.build_cache(dataclasses.replace(cfg, n_pairs=10))
    assert rolled == [4, 4]                                          # 4 new training pairs, from j0 and pose-less
    assert set(grown) == set(fresh) and str(grown["sampling"]) == str(fresh["sampling"])
    for k, v in fresh.items():
        if k.startswith("train_") and k[6:] not in train_locoval.INPUTS:
            assert np.array_equal(grown[k][:6], small[k]) and np.allclose(grown[k], v, atol=1e-4), k
        elif k not in ("policy", "sampling"):
            assert np.array_equal(grown[k], v), k
    assert train_locoval.build_cache(dataclasses.replace(cfg, n_pairs=10))["train_traj"].shape == (10, 13, 2)
    assert rolled == [4, 4]                                          # now reused whole
    first = train_locoval.build_cache(dataclasses.replace(cfg, cache=str(tmp_path / "fresh.npz")))   # 6 of its 10
    assert rolled == [4, 4] and set(first) == set(small)             # no rollout
    for k, v in small.items():
        assert (np.allclose(first[k], v, atol=1e-4) if k[6:] not in train_locoval.INPUTS and k.startswith("train_")
                else np.array_equal(first[k], v)), k
    assert len(read_npz(tmp_path / "fresh.npz")["train_traj"]) == 10   # the bigger cache is kept
    mixed = train_locoval.build_cache(dataclasses.replace(cfg, cache=str(tmp_path / "fresh.npz"), n_test=5))
    assert rolled == [4, 4, 2, 2]                                    # per split: only the 2 new held-out pairs
    assert len(mixed["train_traj"]) == 6 and len(mixed["test_traj"]) == 5 and len(mixed["test_success"]) == 5
    kept = read_npz(tmp_path / "fresh.npz")
    assert len(kept["train_traj"]) == 10 and len(kept["test_nopose_success"]) == 5   # each split's longer draw kept
    with pytest.raises(DataError, match="other settings"):          # another draw is not written over the cache
        train_locoval.build_cache(dataclasses.replace(cfg, cache=str(tmp_path / "fresh.npz"), p_real=0.9))
    assert len(read_npz(tmp_path / "fresh.npz")["train_traj"]) == 10
    bad = dict(small); bad["train_traj"] = bad["train_traj"] + 1.0   # pairs that are not the draw's first
    atomic_save_npz(tmp_path / "small.npz", **bad)
    with pytest.raises(DataError, match="not the first of this draw"):
        train_locoval.build_cache(dataclasses.replace(cfg, n_pairs=10))


def test_tiny_training_run_caches_and_scores(tmp_path, chdir_repo):
    import train_locomotion
    from common.policy import LocomotionPolicy
    policy = tmp_path / "p.pt"
    p = LocomotionPolicy()
    train_locomotion.warm_start(p, train_locomotion.pretrained_prefix(train_locomotion.Config()))
    torch.save({"kind": "locomotion_policy", "policy": p.state_dict(), "iteration": 0}, policy)
    args = ["--policy", str(policy), "--cache", str(tmp_path / "pairs.npz"), "--out-dir", str(tmp_path),
            "--n-pairs", "24", "--n-test", "8", "--epochs", "2", "--workers", "1",
            "--real-paths", "demo/demo_tracks.npz"]
    report = train_locoval.main(args)
    assert set(report["variants"]) == set(VARIANTS)
    cache = dict(np.load(tmp_path / "pairs.npz"))
    assert "sha256" in str(cache["policy"]) and cache["train_traj"].shape == (24, 13, 2)
    assert ((cache["train_plausibility"] >= 0) & (cache["train_plausibility"] <= 1)).all()
    # the variants without j0 learn the rollouts from evaluate.py's pose-less start
    free = rollouts.rollout_cases(str(policy), cache["test_traj"], cache["test_vel"], None, 1)
    assert np.array_equal(cache["test_nopose_plausibility"], free["plausibility"])
    assert not np.array_equal(cache["test_nopose_plausibility"], cache["test_plausibility"])
    model = load_locoval(str(tmp_path / "locoval_traj.pt"), "traj")
    p = model(torch.as_tensor(cache["test_traj"], dtype=torch.float32)).numpy()
    assert report["variants"]["traj"]["test_mae"] == pytest.approx(np.abs(p - free["plausibility"]).mean(), abs=1e-6)
    assert np.array_equal(cache["test_nopose_velocity_plausibility"], free["velocity_plausibility"])
    # a cache without every label (an older version) is relabelled, to the same labels
    atomic_save_npz(tmp_path / "pairs.npz", **{k: v for k, v in cache.items() if "velocity_plausibility" not in k})
    train_locoval.main(args + ["--variants", "[traj]"])
    relabelled = np.load(tmp_path / "pairs.npz")
    assert set(relabelled.files) == set(cache) and all(np.array_equal(relabelled[k], v) for k, v in cache.items())
    mtime = (tmp_path / "pairs.npz").stat().st_mtime
    train_locoval.main(args)                                        # reuses the labels
    assert (tmp_path / "pairs.npz").stat().st_mtime == mtime
    train_locoval.main(args + ["--label", "velocity_plausibility", "--variants", "[traj_vel]"])   # ours, same cache
    assert (tmp_path / "pairs.npz").stat().st_mtime == mtime
    moved = tmp_path / "moved" / "p.pt"                             # the same weights elsewhere
    moved.parent.mkdir()
    moved.write_bytes(policy.read_bytes())
    train_locoval.main(args + ["--policy", str(moved), "--variants", "[traj]"])
    assert (tmp_path / "pairs.npz").stat().st_mtime == mtime
    # hard cases: labelled by rollouts (cached beside the pairs) and added to the training pairs
    hard = tmp_path / "hard.npz"
    atomic_save_npz(hard, trajectory=cache["test_traj"][:6], velocity=cache["test_vel"][:6],
                    pose=cache["test_pose"][:6])
    report = train_locoval.main(args + ["--hard-cases", f"[{hard}]", "--variants", "[traj]"])
    assert report["pairs"] == 24 + 6 and len(list(tmp_path.glob("pairs_hard_*.npz"))) == 1
    assert (tmp_path / "pairs.npz").stat().st_mtime == mtime                # base labels reused
    # an ensemble: one checkpoint, members of different seeds, scored by their mean
    ens = tmp_path / "ens"
    report = train_locoval.main(args + ["--ensemble", "2", "--variants", "[traj_vel]", "--out-dir", str(ens)])
    model = load_locoval(str(ens / "locoval_traj_vel.pt"), "traj_vel")
    assert isinstance(model, LocoValEnsemble) and len(model.members) == 2
    a, b = (m.net[0].weight for m in model.members)
    assert not torch.equal(a, b)
    tau, v = torch.as_tensor(cache["test_traj"], dtype=torch.float32), torch.as_tensor(cache["test_vel"], dtype=torch.float32)
    assert torch.allclose(model(tau, v), (model.members[0](tau, v) + model.members[1](tau, v)) / 2)
    assert not any(p.requires_grad for p in model.parameters())
    cases = tmp_path / "cases.npz"
    atomic_save_npz(cases, trajectory=cache["test_traj"], velocity=cache["test_vel"])
    out = evaluate.main(["score", "--checkpoint", str(tmp_path / "locoval_traj_vel.pt"),
                         "--cases", str(cases), "--out", str(tmp_path / "s.npz")])
    assert out["plausibility"].shape == (8,)
    single = load_locoval(str(tmp_path / "locoval_traj_vel.pt"), "traj_vel")     # the same network, called directly
    assert np.allclose(out["plausibility"], single(tau, v).numpy(), rtol=0, atol=1e-6)
    assert np.array_equal(np.load(tmp_path / "s.npz")["plausibility"], out["plausibility"])
    with pytest.raises(DataError, match="needs \\['velocity', 'pose'\\]"):
        atomic_save_npz(cases, trajectory=cache["test_traj"])
        evaluate.main(["score", "--checkpoint", str(tmp_path / "locoval_traj_vel_pose.pt"),
                       "--cases", str(cases), "--out", str(tmp_path / "s.npz")])


def _save_locoval(path, model, hidden):
    torch.save({"kind": "locoval", "variant": model.variant, "hidden": list(hidden), "model": model.state_dict()}, path)
    return str(path)


def _score(tmp_path, checkpoint, **cases):
    atomic_save_npz(tmp_path / "cases.npz", **cases)
    out = evaluate.main(["score", "--checkpoint", checkpoint, "--cases", str(tmp_path / "cases.npz"),
                         "--out", str(tmp_path / "s.npz")])
    assert np.array_equal(np.load(tmp_path / "s.npz")["plausibility"], out["plausibility"])
    return out["plausibility"]


def test_score_of_a_hand_built_locoval_is_the_hand_computed_number(tmp_path):
    """evaluate.py score with a linear LocoVal (no hidden layer) whose logit is
    (x_12 - 0.8) / 2 + 0.5 v_x - 1, x_12 the last waypoint's forward displacement and v_x the forward
    root velocity, both in the humanoid's start frame (heading: v_root0 when faster than 0.1 m/s,
    else the path's first step over 5 cm, else +x)."""
    model = LocoVal("traj_vel", ())
    assert len(model.net) == 1 and model.net[0].weight.shape == (1, 26)
    with torch.no_grad():
        model.net[0].weight.zero_()
        model.net[0].weight[0, 22] = 1.0                     # features 0..23: tau_f[1:] - tau_f[0], x y
        model.net[0].weight[0, 24] = 0.5                     # features 24, 25: v_root0
        model.net[0].bias.fill_(-1.0)
        model.mean[22], model.std[22] = 0.8, 2.0
    checkpoint = _save_locoval(tmp_path / "lv.pt", model, ())
    t = np.arange(13)[:, None] * 0.4                         # s
    traj = np.stack([[3.0, -1.0] + t * [1.0, 0.0],           # 1 m/s along +x            logit 1.5
                     t * [0.0, 1.0],                          # 1 m/s along +y (turned)   logit 1.5
                     t * [0.5, 0.0],                          # 0.5 m/s along +x          logit 0.05
                     np.full((13, 2), 2.0),                   # standing: heading +x      logit -1.4
                     t * [1.0, 0.0]])                         # +x, but v_root0 along +y: logit -0.9
    vel = np.array([[1.0, 0.0], [0.0, 1.0], [0.5, 0.0], [0.0, 0.0], [0.0, 1.0]])
    sigmoid = lambda z: 1 / (1 + math.exp(-z))                # noqa: E731
    expected = [sigmoid((4.8 - 0.8) / 2 + 0.5 - 1), sigmoid((4.8 - 0.8) / 2 + 0.5 - 1),
                sigmoid((2.4 - 0.8) / 2 + 0.25 - 1), sigmoid((0 - 0.8) / 2 + 0 - 1),
                sigmoid((0 - 0.8) / 2 + 0.5 - 1)]              # case 4: path turned to -y, v to +x
    assert expected[0] == pytest.approx(0.8175744762) and expected[3] == pytest.approx(0.1978161114)
    assert _score(tmp_path, checkpoint, trajectory=traj, velocity=vel) == pytest.approx(expected, abs=1e-6)


@pytest.mark.parametrize("variant", VARIANTS)
def test_score_is_the_locoval_called_on_the_case(tmp_path, variant):
    """evaluate.py score of each case equals sigmoid(net((features - mean) / std)) by hand, on the
    inputs its variant takes (a pose-less variant ignores the file's pose, traj its velocity)."""
    torch.manual_seed(0)
    model = LocoVal(variant, (8,))
    with torch.no_grad():                                    # a normaliser that is not the identity
        model.mean.uniform_(-0.5, 0.5)
        model.std.uniform_(0.5, 2.0)
    checkpoint = _save_locoval(tmp_path / "lv.pt", model, (8,))
    tau, v, j0 = _inputs(7, seed=3)
    got = _score(tmp_path, checkpoint, trajectory=tau.double().numpy(), velocity=v.numpy(), pose=j0.numpy())
    from common.locoval import canonicalise
    feats = canonicalise(tau, None if variant == "traj" else v, j0 if variant == "traj_vel_pose" else None)
    with torch.no_grad():
        by_hand = torch.sigmoid(model.net((feats - model.mean) / model.std)[:, 0]).numpy()
        direct = load_locoval(checkpoint, variant)(tau, v, j0).numpy()
    assert got.shape == (7,) and np.allclose(got, by_hand, rtol=0, atol=1e-6)
    assert np.allclose(got, direct, rtol=0, atol=1e-6)
    assert got.std() > 1e-3                                  # the cases score differently


def test_jagged_paths_keep_the_start_and_are_rougher():
    rng = np.random.default_rng(0)
    t = np.linspace(0, 4.8, 13)
    tr = np.stack([1.2 * t, 0 * t], -1)
    for _ in range(12):
        j = train_locoval.jagged(tr, rng)
        assert j.shape == (13, 2) and np.allclose(j[0], tr[0])
        steps = np.linalg.norm(np.diff(j, axis=0), axis=-1)
        assert steps.mean() > np.linalg.norm(np.diff(tr, axis=0), axis=-1).mean() + 0.05


def test_labeller_mismatch_warns_for_another_humanoid(tmp_path):
    """A LocoVal records the sha256 of the humanoid that labelled it; scoring it beside another
    humanoid gives a warning naming both, beside its own none."""
    from common.io import atomic_torch_save, file_digest
    from common.locoval import labeller_mismatch
    own, other = tmp_path / "own.pt", tmp_path / "other.pt"
    own.write_bytes(b"one humanoid"); other.write_bytes(b"another humanoid")
    lv = tmp_path / "lv.pt"
    atomic_torch_save({"kind": "locoval", "policy": f"own.pt sha256:{file_digest(own)} iteration 3"}, lv)
    assert labeller_mismatch(lv, own) == ""
    warning = labeller_mismatch(lv, other)
    assert warning.startswith("warning:") and file_digest(own) in warning and file_digest(other) in warning
