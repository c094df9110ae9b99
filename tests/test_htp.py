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
from common.htp import HTPModel, load_htp, load_windows, make_inputs, predict, validity_masks
from common.io import DataError, atomic_save_npz, atomic_torch_save
from common.locoval import LocoVal, score_predictions
from common import metrics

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


@pytest.fixture
def one_thread():
    """torch on one thread for the test (as the DDP ranks run: OMP_NUM_THREADS=1): these tiny models
    gain nothing from more, and lose seconds to a busy machine's other jobs."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


@pytest.mark.parametrize("heads", [1, 20])
def test_model_shapes(data, heads):
    w = load_windows(data, "train", 9, 12, 2.5)
    model = HTPModel(9, 12, heads=heads, d_model=16, layers=1, social_layers=1, attn_heads=2)
    inp = make_inputs(w, np.arange(5), 9)
    assert inp["obs"].shape == (5, 9, 2) and inp["pose"].shape == (5, 9, 24, 3)
    assert torch.allclose(inp["obs"][:, -1], torch.zeros(5, 2))          # origin: last observed
    assert model(inp).shape == (5, heads, 12, 2)


@pytest.mark.parametrize("layers", [1, 2, 3])
@pytest.mark.parametrize("mode", ["train", "eval"])
def test_first_token_equals_the_full_encoder(layers, mode):
    """The fast encoder (the last layer for the first token only; PyTorch's attention or ours written
    out) gives the plain encoder's first output, and the same gradients, to float rounding, with
    masked tokens in every sequence."""
    from common.htp import _encoder, first_token, first_token_plain
    torch.manual_seed(0)
    enc = getattr(_encoder(32, 4, layers, 0.0), mode)()
    x = torch.randn(40, 9, 32, requires_grad=True)
    mask = torch.rand(40, 9) < 0.3
    mask[:, 0] = False                                           # the first token is never masked
    outs, grads = [], []
    fast = [lambda e, x, m, w=w: first_token(e, x, m, written_out=w) for w in (False, True)]
    for f in (first_token_plain, *fast):
        y = f(enc, x, mask)                                      # (40, 32)
        outs.append(y.detach())
        grads.append(torch.autograd.grad((y * torch.linspace(-1, 1, 32)).sum(), [x, *enc.parameters()]))
    with torch.autocast("cpu", torch.bfloat16):                  # (train_htp.py --precision bf16)
        assert torch.equal(first_token(enc, x, mask), first_token(enc, x, mask, written_out=True))
    assert outs[0].shape == (40, 32)
    for out, grad in zip(outs[1:], grads[1:]):                   # PyTorch's attention, written out
        assert torch.allclose(outs[0], out, atol=1e-5)
        for a, b in zip(grads[0], grad):
            assert torch.allclose(a, b, atol=1e-5)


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
    loss, _ = train_htp.emloco_loss(locoval, inp, model(inp), 2.5)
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
    loss, _ = train_htp.emloco_loss(locoval, inp, pred, 2.5, min_speed=0.3)
    loss.backward()
    assert (pred.grad[:4] == 0).all() and pred.grad[4:].abs().sum() > 0
    # the moving samples' loss alone; 0 keeps every sample (the seed's loss)
    moving = {k: v[4:] for k, v in inp.items()}
    assert torch.allclose(loss, train_htp.emloco_loss(locoval, moving, pred[4:], 2.5, min_speed=0.3)[0])
    assert not torch.allclose(loss, train_htp.emloco_loss(locoval, inp, pred, 2.5)[0])


def test_emloco_loss_reports_the_share_of_saturated_scores(data, tmp_path):
    from common.locoval import load_locoval
    locoval = load_locoval(_locoval(str(tmp_path / "lv.pt")))
    w = load_windows(data, "train", 9, 12, 2.5)
    inp = make_inputs(w, np.arange(8), 9)
    pred = HTPModel(9, 12, heads=3, d_model=16, layers=1, social_layers=1, attn_heads=2)(inp).detach()
    loss, share = train_htp.emloco_loss(locoval, inp, pred, 2.5)
    s = score_predictions(locoval, inp["obs"], pred, 2.5, inp["pose"])              # (8, 3)
    posed = inp["pose_valid"][:, -1].bool()                   # the pose LocoVal scores samples with a last pose
    assert 0 < posed.sum() and loss == pytest.approx(float(((s[posed] - 1) ** 2).mean()))
    assert share == pytest.approx(float(((s[posed] < 0.01) | (s[posed] > 0.99)).float().mean()))
    locoval.net[-1].bias.data += 100.0                                              # every score -> 1
    assert train_htp.emloco_loss(locoval, inp, pred, 2.5)[1] == 1.0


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
    assert torch.equal(train_htp.emloco_loss(locoval, a, pa, 2.5)[0], train_htp.emloco_loss(locoval, b, pb, 2.5)[0])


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
    assert load_htp(str(part / "htp.pt"))[1]["epochs"] == 6
    # a finished run whose checkpoint is not its end (killed before the last save): written again
    ck3 = torch.load(part / "htp.pt", weights_only=False)
    torch.save({**ck3, "epochs": 3}, part / "htp.pt")
    train_htp.main(_args(part, data, epochs=6, alpha=0.5, locoval=lv, heads=2, lr=3e-3, resume="true"))
    assert load_htp(str(part / "htp.pt"))[1]["epochs"] == 6
    # resuming an EmLoco run against another LocoVal stops with a message (alpha = 0 trains without it)
    other = _locoval(str(tmp_path / "other.pt"), "traj_vel")
    with pytest.raises(DataError, match="trained against another LocoVal"):
        train_htp.main(_args(part, data, epochs=6, alpha=0.5, locoval=other, heads=2, resume="true"))
    # ... on another number of DDP ranks, or with another model: a message naming the file
    resume = torch.load(part / "htp.pt.resume.pt", weights_only=False)
    torch.save({**resume, "world": 2}, part / "htp.pt.resume.pt")
    with pytest.raises(DataError, match="htp.pt.resume.pt: trained on 2 DDP ranks, not 1"):
        train_htp.main(_args(part, data, epochs=7, alpha=0.5, locoval=lv, heads=2, resume="true"))
    torch.save(resume, part / "htp.pt.resume.pt")
    with pytest.raises(DataError, match="htp.pt.resume.pt: does not fit this run's model"):
        train_htp.main(_args(part, data, epochs=7, alpha=0.5, locoval=lv, heads=3, resume="true"))


def test_bf16_training_lowers_loss_repeats_and_keeps_fp32_weights(data, tmp_path, one_thread):
    """precision bf16 (configs/htp_eth_ucy_bf16.yaml): the forward pass in bfloat16 trains, is
    deterministic on a CPU, starts where fp32 starts, and saves fp32 weights."""
    runs = {}
    for name, precision in (("a", "bf16"), ("b", "bf16"), ("fp32", "fp32")):
        (tmp_path / name).mkdir()
        train_htp.main(_args(tmp_path / name, data, epochs=4, heads=2, lr=3e-3, precision=precision))
        runs[name] = list(csv.DictReader(open(tmp_path / name / "htp.pt.csv")))
    strip = lambda rs: [{k: v for k, v in r.items() if k != "seconds"} for r in rs]
    assert strip(runs["a"]) == strip(runs["b"])
    assert float(runs["a"][-1]["L_T"]) < float(runs["a"][0]["L_T"])
    assert abs(float(runs["a"][0]["L_T"]) / float(runs["fp32"][0]["L_T"]) - 1) < 0.05
    _, ck = load_htp(str(tmp_path / "a" / "htp.pt"))
    assert all(v.dtype == torch.float32 for v in ck["model"].values() if v.is_floating_point())
    with pytest.raises(DataError, match="precision 'fp16'"):
        train_htp.main(_args(tmp_path, data, precision="fp16"))


def test_early_stopping_with_patience_stops_and_stays_stopped(data, tmp_path, monkeypatch):
    """patience p: training stops p epochs after the best validation epoch, keeps that epoch's
    weights, and a resumed run stays stopped. The validation metric is scripted: best at epoch 2."""
    script = iter([0.5, 0.4, 0.45, 0.41, 0.43, 0.3, 0.2, 0.1])
    real = train_htp.split_metrics

    def scripted(model, w, cfg, locoval=None):
        out, pred, scores = real(model, w, cfg, locoval)
        return {**out, "ADE": next(script)}, pred, scores
    monkeypatch.setattr(train_htp, "split_metrics", scripted)
    train_htp.main(_args(tmp_path, data, epochs=8, patience=3))
    rows = list(csv.DictReader(open(tmp_path / "htp.pt.csv")))
    assert [r["val_ADE"] for r in rows] == ["0.5", "0.4", "0.45", "0.41", "0.43"]   # 3 epochs without gain
    ck = torch.load(tmp_path / "htp.pt", weights_only=False)
    assert ck["best_epoch"] == 2 and ck["best_val"] == 0.4 and ck["epochs"] == 5
    mtimes = [os.stat(tmp_path / f).st_mtime_ns for f in ("htp.pt", "htp.pt.config.yaml")]
    train_htp.main(_args(tmp_path, data, epochs=8, patience=3, resume="true"))     # a finished run: kept
    assert len(list(csv.DictReader(open(tmp_path / "htp.pt.csv")))) == 5
    assert [os.stat(tmp_path / f).st_mtime_ns for f in ("htp.pt", "htp.pt.config.yaml")] == mtimes


def _md_rows(text):
    """[cells] of every markdown table row of text but the rule rows, in order."""
    return [[c.strip() for c in line.strip().strip("|").split("|")]
            for line in text.splitlines() if line.startswith("|") and not line.startswith("| ---")]


def _mean_std(values):
    """The table's cell for one metric over seeds: mean ± population std (ddof 0) of the values
    that are not NaN, by hand; a dash when every value is NaN."""
    v = [x for x in values if x == x]
    if not v:
        return "—"
    mean = sum(v) / len(v)
    return f"{mean:.3f} ± {(sum((x - mean) ** 2 for x in v) / len(v)) ** 0.5:.3f}"


def test_alpha_sweep_writes_table(data, tmp_path, one_thread):
    """Every cell of table.md is the mean ± std over seeds of its alpha's runs in table.json, and
    those runs' numbers are their checkpoints' test metrics."""
    from common.locoval import load_locoval
    lv = _locoval(str(tmp_path / "lv.pt"))
    train_htp.main(_args(tmp_path, data, epochs=1, heads=2, locoval=lv, alphas="[0,1]", seeds="[0,1]", lr=3e-3,
                         sweep_dir=str(tmp_path / "sweep")))
    table = open(tmp_path / "sweep" / "table.md").read()
    assert "| 0 |" in table and "| 1 |" in table and "+ filter" in table
    assert len([f for f in os.listdir(tmp_path / "sweep") if f.endswith("_seed1.pt")]) == 2
    # each run records the validation metric its checkpoint was chosen on (to choose alpha on)
    runs = json.load(open(tmp_path / "sweep" / "table.json"))["runs"]
    assert "validation minADE" in table
    assert all(r["val"] == pytest.approx(float(torch.load(r["checkpoint"], weights_only=False)["best_val"])) for r in runs)
    assert sorted((r["alpha"], r["seed"]) for r in runs) == [(0.0, 0), (0.0, 1), (1.0, 0), (1.0, 1)]
    assert table.startswith(f"Test split of `{data}`, K = 2, obs 9 frames, 1 epochs, seeds [0, 1] "
                            "(mean ± std over seeds).")

    # the runs' numbers: each checkpoint's test-split metrics, recomputed by hand
    w = load_windows(data, "test", 9, 12, 2.5)
    locoval = load_locoval(lv)
    for r in runs:
        model, ck = load_htp(r["checkpoint"])
        assert (ck["config"]["alpha"], ck["config"]["seed"]) == (r["alpha"], r["seed"])
        pred = predict(model, w, 9)                                     # (W, 2, 12, 2)
        err = np.linalg.norm(pred - w["pred"][:, None], axis=-1)                  # (W, K, 12)
        ade, fde = err.mean(-1), err[..., -1]
        assert r["ADE"] == pytest.approx(ade.mean(), rel=1e-5) and r["FDE"] == pytest.approx(fde.mean(), rel=1e-5)
        assert r["minADE"] == pytest.approx(ade.min(1).mean(), rel=1e-5)
        assert r["minFDE"] == pytest.approx(fde.min(1).mean(), rel=1e-5)
        t = lambda a: torch.as_tensor(a, dtype=torch.float32)                    # noqa: E731
        with torch.no_grad():
            scores = score_predictions(locoval, t(w["obs"]), t(pred), 2.5, t(w["obs_pose"])).numpy()
        assert r["score"] == pytest.approx(scores.mean(), rel=1e-5)
        keep = scores >= 0.8
        keep[~keep.any(1), scores[~keep.any(1)].argmax(1)] = True                # fallback: the best head
        assert r["filter"]["rejected_share"] == pytest.approx((~keep).mean())
        assert r["filter"]["ADE"] == pytest.approx(((ade * keep).sum(1) / keep.sum(1)).mean(), rel=1e-5)

    # the table's cells: mean ± std over the seeds of each alpha, formatted
    lines = _md_rows(table)
    assert [c[0] for c in lines] == ["alpha", "0", "1", "alpha", "0 + filter", "1 + filter"]
    assert lines[0][1:] == ["ADE", "FDE", "minADE", "minFDE", "mean LocoVal score", "validation minADE"]
    assert lines[3][1:] == ["ADE", "FDE", "minADE", "minFDE", "rejected ADE", "rejected FDE", "rejected heads"]
    rows = {c[0]: c[1:] for c in lines}
    keys = ["ADE", "FDE", "minADE", "minFDE", "score"]
    fkeys = ["ADE", "FDE", "minADE", "minFDE", "rejected_ADE", "rejected_FDE"]
    for a in ("0", "1"):
        rs = [r for r in runs if r["alpha"] == float(a)]
        assert len(rs) == 2
        assert rows[a] == [_mean_std([r[k] for r in rs]) for k in keys] + [_mean_std([r["val"] for r in rs])]
        share = sum(r["filter"]["rejected_share"] for r in rs) / len(rs)
        assert rows[f"{a} + filter"] == [_mean_std([r["filter"][k] for r in rs]) for k in fkeys] + [f"{100 * share:.1f} %"]
    assert rows["0"] != rows["1"]                          # the rows tell the alphas apart


def test_bad_settings_stop_clearly(data, tmp_path):
    with pytest.raises(DataError, match="needs a LocoVal"):
        train_htp.main(_args(tmp_path, data, alpha=1.0))
    with pytest.raises(DataError, match="obs_frames"):
        train_htp.main(_args(tmp_path, data, obs_frames=1))
    with pytest.raises(DataError, match="epochs 0"):
        train_htp.main(_args(tmp_path, data, epochs=0))
    lv = _locoval(str(tmp_path / "lv.pt"))
    path = _tracks(str(tmp_path / "nopose.npz"))
    d = dict(np.load(path)); del d["pose"]; del d["pose_valid"]
    atomic_save_npz(path, **d)
    with pytest.raises(DataError, match="no poses"):
        train_htp.main(_args(tmp_path, path, locoval=lv))


@pytest.mark.skipif(not torch.cuda.is_available(), reason="no CUDA device: the GPU path is not checked here")
def test_cuda_run_trains_scores_and_matches_the_cpu_one(data, tmp_path):
    """A tiny EmLoco run on a GPU (inputs, masks, LocoVal scoring and validation on the device)."""
    lv = _locoval(str(tmp_path / "lv.pt"))
    runs = {}
    for device in ("cpu", "cuda"):
        (tmp_path / device).mkdir()
        train_htp.main(_args(tmp_path / device, data, alpha=0.5, locoval=lv, heads=2, device=device))
        runs[device] = list(csv.DictReader(open(tmp_path / device / "htp.pt.csv")))
    assert len(runs["cpu"]) == len(runs["cuda"])
    for a, b in zip(*runs.values()):
        for k in ("L_T", "L_E", "val_minADE", "val_score"):
            assert float(a[k]) == pytest.approx(float(b[k]), rel=1e-3, abs=1e-4), k


_RANK_DUMP = """import os, sys
sys.path.insert(0, {repo!r})
import torch
import train_htp
model = train_htp.main(sys.argv[1:])                  # what `python train_htp.py ...` runs
torch.save(model.state_dict(), os.environ["EMLOCO_DUMP"] + ".rank" + os.environ["RANK"] + ".pt")
"""


def test_ddp_two_ranks_gloo(data, tmp_path, one_thread):
    """Two gloo ranks end with the same weights, and with those of one process on the same data.

    train() splits each batch of 2B windows of one permutation between the ranks (rank r the
    positions r::2); every rank draws the rotations and masks of the whole batch from the same
    seeded generator and keeps its share, so the generators stay in step and the two ranks'
    step b is the single process's step b at batch 2B, epoch after epoch. With no dropout, no poses
    (their input layer then gets no gradient: find_unused_parameters) and an even number of windows
    (equal halves, the last step too), every loss term (L_T: mean over samples of min over heads;
    L_E of a traj_vel LocoVal: mean over samples and heads) is a mean over the batch, so DDP's
    average of the two ranks' gradients is the whole batch's gradient; gradient clipping and Adam
    then see the same gradient. Exact up to float rounding, except where the exact gradient is 0:
    the key part of each attention in_proj_bias (softmax ignores a shift common to every key), where
    Adam's m / sqrt(v) turns rounding noise into steps of up to lr: those are held to Adam's bound
    instead (with betas (0.9, 0.999) step t moves a weight at most 1, 1.0014, 1.0036, 1.0068 lr for
    t = 1..4, so two runs of 4 steps differ by at most 8.024 lr)."""
    lv = _locoval(str(tmp_path / "lv.pt"), "traj_vel")
    lr, batch, d_model = 1e-3, 16, 16
    n = len(load_windows(data, "train", 9, 12, 2.5)["obs"])
    steps = -(-(n // 2) // batch)
    assert n % 2 == 0 and steps == 2                          # 36 windows: steps of 16 + 2 per rank
    same = dict(epochs=2, heads=2, alpha=0.5, locoval=lv, lr=lr, use_pose="false")   # masks and rotation on
    wrapper = tmp_path / "rank.py"
    wrapper.write_text(_RANK_DUMP.format(repo=REPO))
    ddp = tmp_path / "ddp"
    ddp.mkdir()
    cmd = [sys.executable, "-m", "torch.distributed.run", "--nproc_per_node=2", "--master_port=29533",
           str(wrapper), *_args(ddp, data, batch=batch, **same)]
    r = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=240,
                       env={**os.environ, "OMP_NUM_THREADS": "1", "EMLOCO_DUMP": str(ddp / "htp.pt")})
    assert r.returncode == 0, r.stderr[-2000:]
    assert os.path.exists(ddp / "htp.pt")
    rank0, rank1 = (torch.load(ddp / f"htp.pt.rank{k}.pt") for k in (0, 1))
    saved = torch.load(ddp / "htp.pt", weights_only=False)
    # the ranks: bit for bit (same broadcast start, the same all-reduced gradients: a + b == b + a)
    assert rank0.keys() == rank1.keys() and all(torch.equal(rank0[k], rank1[k]) for k in rank0)
    assert all(torch.equal(saved["model"][k], rank0[k]) for k in rank0)       # rank 0 wrote them

    def single(folder, b):
        folder.mkdir()
        argv = _args(folder, data, batch=b, **same)
        cfg = train_htp.load_config(train_htp.Config, argv, None, os.path.join(REPO, "configs", "train_htp.yaml"))
        model = train_htp.train(cfg)[0]             # main() without the test-split pass
        return model.state_dict(), torch.load(folder / "htp.pt", weights_only=False)

    def gap(a, b):               # (largest difference off the key biases, largest on them)
        off, on = 0.0, 0.0
        for k in a:
            d = (a[k] - b[k]).abs()
            if k.endswith("in_proj_bias"):
                on = max(on, float(d[d_model:2 * d_model].max()))
                d = torch.cat([d[:d_model], d[2 * d_model:]])
            off = max(off, float(d.max()))
        return off, on

    whole, whole_ck = single(tmp_path / "one", 2 * batch)     # one process, the two halves together
    off, on = gap(whole, rank0)
    assert off <= 1e-5, off             # 1 % of one Adam step (lr)
    assert on <= 8.024 * lr, on
    assert whole_ck["best_val"] == pytest.approx(saved["best_val"], rel=1e-5)
    assert whole_ck["best_epoch"] == saved["best_epoch"] and saved["epochs"] == 2
    logged = [list(csv.DictReader(open(f / "htp.pt.csv"))) for f in (ddp, tmp_path / "one")]
    assert len(logged[0]) == len(logged[1]) == 2
    for a, b in zip(*logged):                   # the CSV logs every rank's losses, not rank 0's half
        for k in ("loss", "L_T", "L_E"):
            assert float(a[k]) == pytest.approx(float(b[k]), rel=1e-4), k
    # the tolerance tells the maths apart: one process at the rank's batch takes other steps
    other, _ = single(tmp_path / "half", batch)
    assert gap(other, rank0)[0] > 100 * 1e-5


def test_evaluate_htp_writes_a_checked_predictions_file(data, tmp_path):
    import evaluate  # the CLI
    from common.io import read_npz
    train_htp.main(_args(tmp_path, data, epochs=1, heads=3, obs_frames=2))
    out = str(tmp_path / "pred.npz")
    evaluate.main(["htp", "--checkpoint", str(tmp_path / "htp.pt"), "--out", out])
    p = metrics.check_predictions(read_npz(out), out)
    w = load_windows(data, "test", 9, 12, 2.5)
    assert p["pred"].shape == (len(w["obs"]), 3, 12, 2) and p["obs"].shape == (len(w["obs"]), 2, 2)
    assert np.allclose(p["obs"], w["obs"][:, -2:]) and p["obs_pose"].shape[1] == 2
    m = evaluate.main(["metrics", "--predictions", out, "--out", str(tmp_path / "m.json")])
    assert m["heads"] == 3
    sub = str(tmp_path / "sub.npz")                                   # a random subset of the windows
    evaluate.main(["htp", "--checkpoint", str(tmp_path / "htp.pt"), "--windows", "5", "--out", sub])
    s = metrics.check_predictions(read_npz(sub), sub)
    rows = np.flatnonzero(np.isin(p["ids"], s["ids"]))
    assert len(rows) == 5 and np.array_equal(p["ids"][rows], s["ids"]) and np.array_equal(p["gt"][rows], s["gt"])
    assert np.allclose(p["pred"][rows], s["pred"], atol=1e-5)
    with pytest.raises(DataError, match="not an HTP checkpoint"):
        evaluate.main(["htp", "--checkpoint", str(tmp_path / "htp.pt.resume.pt"), "--out", out])
