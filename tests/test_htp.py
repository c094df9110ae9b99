"""The HTP network and train_htp.py: shapes, masking levels, the frozen LocoVal in the EmLoco loss,
momentary observation, a tiny training run, resume, the alpha sweep and the DDP path (gloo)."""
import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest
import torch

import train_htp
from common.htp import HTPModel, load_htp, load_windows, make_inputs, validity_masks
from common.io import DataError, atomic_save_npz, atomic_torch_save
from common.locoval import LocoVal

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _tracks(path, people=8, frames=26, seed=0):
    """People walking smooth curves at 0.6-1.8 m/s, 2.5 fps, with SMPL-24-shaped poses; people
    0-5 train, 6 val, 7 test (each split its own scene)."""
    rng = np.random.default_rng(seed)
    rows = {k: [] for k in ("person", "frame", "root", "scene", "split", "pose", "pose_valid")}
    for p in range(people):
        split = "train" if p < people - 2 else ("val" if p == people - 2 else "test")
        speed, yaw0, turn = rng.uniform(0.6, 1.8), rng.uniform(-np.pi, np.pi), rng.uniform(-0.2, 0.2)
        yaw = yaw0 + turn * np.arange(frames)
        xy = np.cumsum(speed * 0.4 * np.stack([np.cos(yaw), np.sin(yaw)], -1), 0) + rng.normal(0, 2, 2)
        for f in range(frames):
            rows["person"].append(p); rows["frame"].append(f); rows["root"].append(xy[f])
            rows["scene"].append(f"scene{split}"); rows["split"].append(split)
            rows["pose"].append(rng.normal(0, 0.3, (24, 3))); rows["pose_valid"].append(f % 7 != 3)
    arrays = {k: np.array(v) for k, v in rows.items()}
    arrays["pose"] = arrays["pose"].astype(np.float32)
    atomic_save_npz(path, fps=np.float64(2.5), joint_format=np.asarray("none"), **arrays)
    return path


def _locoval(path, variant="traj_vel_pose"):
    torch.manual_seed(0)
    model = LocoVal(variant, (16,))
    atomic_torch_save({"kind": "locoval", "variant": variant, "hidden": [16], "model": model.state_dict(),
                       "policy": "test", "config": {}, "metrics": {}}, path)
    return path


def _args(tmp_path, data, **kw):
    base = {"data": data, "epochs": 2, "batch": 16, "d_model": 16, "layers": 1, "social_layers": 1,
            "attn_heads": 2, "out": str(tmp_path / "htp.pt")}
    base.update(kw)
    return [f"--{k.replace('_', '-')}={v}" for k, v in base.items()]


@pytest.fixture
def data(tmp_path):
    return _tracks(str(tmp_path / "tracks.npz"))


@pytest.mark.parametrize("heads", [1, 20])
def test_model_shapes(data, heads):
    w = load_windows(data, "train", 9, 12, 2.5)
    model = HTPModel(9, 12, heads=heads, d_model=16, layers=1, social_layers=1, attn_heads=2)
    inp = make_inputs(w, np.arange(5), 9)
    assert inp["obs"].shape == (5, 9, 2) and inp["pose"].shape == (5, 9, 24, 3)
    assert torch.allclose(inp["obs"][:, -1], torch.zeros(5, 2))          # origin: last observed
    assert model(inp).shape == (5, heads, 12, 2)


@pytest.mark.parametrize("level", ["p_modality", "p_keypoint", "p_frame", "p_location"])
def test_each_masking_level_masks(data, level):
    w = load_windows(data, "train", 9, 12, 2.5)
    inp = make_inputs(w, np.arange(8), 9)
    inp["pose_valid"][:] = True
    inp["nb_valid"][:] = True
    cfg = train_htp.Config(p_modality=0, p_keypoint=0, p_frame=0, p_location=0)
    none = train_htp.training_masks(inp, cfg, torch.Generator().manual_seed(0))
    assert not any(m.any() for m in none.values())
    cfg = train_htp.Config(**{**{k: 0.0 for k in ("p_modality", "p_keypoint", "p_frame", "p_location")}, level: 1.0})
    m = train_htp.training_masks(inp, cfg, torch.Generator().manual_seed(0))
    if level in ("p_modality", "p_keypoint"):        # every joint of every frame; nothing else
        assert m["pose"].all() and not m["traj"].any() and not m["nb"].any()
    if level == "p_frame":                           # every frame but the current one, all tokens
        assert m["traj"][:, :-1].all() and m["pose"][:, :-1].all() and m["nb"][:, :, :-1].all()
        assert not m["traj"][:, -1].any() and not m["pose"][:, -1].any()
    if level == "p_location":                        # positions only, never the pose
        assert m["traj"][:, :-1].all() and m["nb"].all() and not m["pose"].any()
    model = HTPModel(9, 12, d_model=16, layers=1, social_layers=1, attn_heads=2).eval()
    assert not torch.allclose(model(inp, m), model(inp, none))          # the model sees the masks


def test_validity_masks_follow_absent_poses(data):
    w = load_windows(data, "train", 9, 12, 2.5)
    inp = make_inputs(w, np.arange(len(w["obs"])), 9)
    m = validity_masks(inp)
    assert torch.equal(m["pose"][..., 0], ~inp["pose_valid"]) and (~inp["pose_valid"]).any()
    assert (inp["pose"][~inp["pose_valid"]] == 0).all()


def test_emloco_gradient_reaches_predictor_not_locoval(data, tmp_path):
    from common.locoval import load_locoval
    locoval = load_locoval(_locoval(str(tmp_path / "lv.pt")))
    before = {k: v.clone() for k, v in locoval.state_dict().items()}
    w = load_windows(data, "train", 9, 12, 2.5)
    inp = make_inputs(w, np.arange(8), 9)
    model = HTPModel(9, 12, heads=3, d_model=16, layers=1, social_layers=1, attn_heads=2)
    opt = torch.optim.Adam(model.parameters(), lr=1e-2)
    loss = train_htp.emloco_loss(locoval, inp, model(inp), 2.5)
    loss.backward()
    assert all(p.grad is None and not p.requires_grad for p in locoval.parameters())
    assert model.head[-1].weight.grad.abs().sum() > 0
    opt.step()
    assert all(torch.equal(before[k], v) for k, v in locoval.state_dict().items())
    assert not locoval.training


def test_emloco_min_speed_leaves_slow_samples_out(data, tmp_path):
    from common.locoval import load_locoval
    locoval = load_locoval(_locoval(str(tmp_path / "lv.pt")))
    w = load_windows(data, "train", 9, 12, 2.5)
    inp = make_inputs(w, np.arange(8), 9)
    inp["obs"] = inp["obs"].clone()
    inp["obs"][:4, -2] = inp["obs"][:4, -1]                  # samples 0-3 observed standing: v_root0 = 0
    model = HTPModel(9, 12, heads=3, d_model=16, layers=1, social_layers=1, attn_heads=2)
    pred = model(inp).detach().requires_grad_(True)
    loss = train_htp.emloco_loss(locoval, inp, pred, 2.5, min_speed=0.3)
    loss.backward()
    assert (pred.grad[:4] == 0).all() and pred.grad[4:].abs().sum() > 0
    # the moving samples' loss alone; 0 keeps every sample (the seed's loss)
    moving = {k: v[4:] for k, v in inp.items()}
    assert torch.allclose(loss, train_htp.emloco_loss(locoval, moving, pred[4:], 2.5, min_speed=0.3))
    assert not torch.allclose(loss, train_htp.emloco_loss(locoval, inp, pred, 2.5))


def test_train_people_keeps_whole_people_the_same_for_every_seed(data):
    w = load_windows(data, "train", 9, 12, 2.5)                    # people 0-5
    kept = train_htp.keep_people(w, 2, 0, data)
    people = np.unique(kept["person"])
    assert len(people) == 2 and (kept["person"][:, None] == people).any(1).all()
    assert len(kept["obs"]) == np.isin(w["person"], people).sum()  # every window of the kept people
    assert all(len(v) == len(kept["obs"]) for v in kept.values() if np.ndim(v))
    assert (np.unique(train_htp.keep_people(w, 2, 0, data)["person"]) == people).all()
    draws = {tuple(np.unique(train_htp.keep_people(w, 2, s, data)["person"])) for s in range(5)}
    assert len(draws) > 1                                          # the draw seed picks other people
    with pytest.raises(DataError, match="train_people 7, but its train split has 6 people"):
        train_htp.keep_people(w, 7, 0, data)


def test_momentary_observation_uses_no_unseen_frame(data, tmp_path):
    from common.locoval import load_locoval
    locoval = load_locoval(_locoval(str(tmp_path / "lv.pt")))
    w = load_windows(data, "train", 9, 12, 2.5)
    edited = dict(w)
    for k in ("obs", "obs_pose", "neighbours"):
        edited[k] = w[k].copy()
    edited["obs"][:, :-2] += 5.0                                        # frames it must not see
    edited["obs_pose"][:, :-2] *= -3.0
    edited["neighbours"][:, :, :-2] += 7.0
    model = HTPModel(2, 12, heads=2, d_model=16, layers=1, social_layers=1, attn_heads=2).eval()
    idx = np.arange(8)
    a, b = make_inputs(w, idx, 2), make_inputs(edited, idx, 2)
    assert all(torch.equal(a[k], b[k]) for k in a)
    pa, pb = model(a), model(b)
    assert torch.equal(pa, pb)
    assert torch.equal(train_htp.emloco_loss(locoval, a, pa, 2.5), train_htp.emloco_loss(locoval, b, pb, 2.5))


def test_tiny_run_lowers_loss_and_resumes(data, tmp_path):
    lv = _locoval(str(tmp_path / "lv.pt"))
    args = _args(tmp_path, data, epochs=6, alpha=0.5, locoval=lv, heads=2, lr=3e-3)
    train_htp.main(args)
    rows = list(csv.DictReader(open(tmp_path / "htp.pt.csv")))
    assert len(rows) == 6 and float(rows[-1]["L_T"]) < float(rows[0]["L_T"])
    model, ck = load_htp(str(tmp_path / "htp.pt"))
    assert ck["config"]["heads"] == 2
    # stop after 3 epochs, resume to 6: the same rows as the straight run (CPU, same seed)
    part = tmp_path / "part"
    part.mkdir()
    train_htp.main(_args(part, data, epochs=3, alpha=0.5, locoval=lv, heads=2, lr=3e-3))
    train_htp.main(_args(part, data, epochs=6, alpha=0.5, locoval=lv, heads=2, lr=3e-3, resume="true"))
    resumed = list(csv.DictReader(open(part / "htp.pt.csv")))
    strip = lambda rs: [{k: v for k, v in r.items() if k != "seconds"} for r in rs]
    assert strip(resumed) == strip(rows)
    # resuming an EmLoco run against another LocoVal stops with a message (alpha = 0 never reads it)
    other = _locoval(str(tmp_path / "other.pt"), "traj_vel")
    with pytest.raises(DataError, match="trained against another LocoVal"):
        train_htp.main(_args(part, data, epochs=6, alpha=0.5, locoval=other, heads=2, resume="true"))


def test_alpha_sweep_writes_table(data, tmp_path):
    lv = _locoval(str(tmp_path / "lv.pt"))
    train_htp.main(_args(tmp_path, data, epochs=1, heads=2, locoval=lv, alphas="[0,1]", seeds="[0,1]",
                         sweep_dir=str(tmp_path / "sweep")))
    table = open(tmp_path / "sweep" / "table.md").read()
    assert "| 0 |" in table and "| 1 |" in table and "+ filter" in table
    assert len([f for f in os.listdir(tmp_path / "sweep") if f.endswith("_seed1.pt")]) == 2
    # each run records the validation metric its checkpoint was chosen on (to choose alpha on)
    runs = json.load(open(tmp_path / "sweep" / "table.json"))["runs"]
    assert "validation minADE" in table
    assert all(r["val"] == pytest.approx(float(torch.load(r["checkpoint"], weights_only=False)["best_val"])) for r in runs)


def test_bad_settings_stop_clearly(data, tmp_path):
    with pytest.raises(DataError, match="needs a LocoVal"):
        train_htp.main(_args(tmp_path, data, alpha=1.0))
    with pytest.raises(DataError, match="obs_frames"):
        train_htp.main(_args(tmp_path, data, obs_frames=1))
    lv = _locoval(str(tmp_path / "lv.pt"))
    path = _tracks(str(tmp_path / "nopose.npz"))
    d = dict(np.load(path)); del d["pose"]; del d["pose_valid"]
    atomic_save_npz(path, **d)
    with pytest.raises(DataError, match="no poses"):
        train_htp.main(_args(tmp_path, path, locoval=lv))


def test_ddp_two_ranks_gloo(data, tmp_path):
    cmd = [sys.executable, "-m", "torch.distributed.run", "--nproc_per_node=2", "--master_port=29533",
           os.path.join(REPO, "train_htp.py"), *_args(tmp_path, data, epochs=1)]
    r = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=240,
                       env={**os.environ, "OMP_NUM_THREADS": "1"})
    assert r.returncode == 0, r.stderr[-2000:]
    assert os.path.exists(tmp_path / "htp.pt")


def test_evaluate_htp_writes_a_checked_predictions_file(data, tmp_path):
    import evaluate
    from common.io import read_npz
    train_htp.main(_args(tmp_path, data, epochs=1, heads=3, obs_frames=2))
    out = str(tmp_path / "pred.npz")
    evaluate.main(["htp", "--checkpoint", str(tmp_path / "htp.pt"), "--out", out])
    p = evaluate.check_predictions(read_npz(out), out)
    w = load_windows(data, "test", 9, 12, 2.5)
    assert p["pred"].shape == (len(w["obs"]), 3, 12, 2) and p["obs"].shape == (len(w["obs"]), 2, 2)
    assert np.allclose(p["obs"], w["obs"][:, -2:]) and p["obs_pose"].shape[1] == 2
    m = evaluate.main(["metrics", "--predictions", out, "--out", str(tmp_path / "m.json")])
    assert m["heads"] == 3
    with pytest.raises(DataError, match="not an HTP checkpoint"):
        evaluate.main(["htp", "--checkpoint", str(tmp_path / "htp.pt.resume.pt"), "--out", out])
