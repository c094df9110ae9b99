"""Every metric of evaluate.py against hand-computed cases; the LocoVal filter's fallback and
counting; bad prediction files; the real-data rule of tests/conftest.py (fail under CI, skip elsewhere)."""
import json
import os

import numpy as np
import pytest
import torch

import evaluate
from common import metrics
from common.io import DataError, atomic_save_npz
from common.locoval import LocoVal


def _case():
    gt = np.array([[[1.0, 0.0], [2.0, 0.0]]])                     # (1, T=2, 2)
    pred = np.array([[[[1.0, 1.0], [2.0, 1.0]],                   # head 0: 1 m off everywhere
                      [[1.0, 0.0], [2.0, 3.0]]]])                 # head 1: exact, then 3 m off
    return pred, gt


def test_displacement_and_trajectory_metrics():
    pred, gt = _case()
    ade, fde, err = metrics.displacement(pred, gt)
    assert np.allclose(ade, [[1.0, 1.5]]) and np.allclose(fde, [[1.0, 3.0]])
    m = metrics.trajectory_metrics(pred, gt)
    assert m == pytest.approx({"ADE": 1.25, "FDE": 2.0, "minADE": 1.0, "minFDE": 1.0})
    m = metrics.trajectory_metrics(pred, gt, keep=np.array([[False, True]]))
    assert m == pytest.approx({"ADE": 1.5, "FDE": 3.0, "minADE": 1.5, "minFDE": 3.0})
    assert np.allclose(err.mean((0, 1)), [0.5, 2.0])               # per-step error


def test_motion_primitives():
    line = np.stack([np.arange(5) * 0.4, np.zeros(5)], -1)         # 1 m/s at 2.5 fps
    p = metrics.motion_primitives(line, 2.5)
    assert np.allclose(p["speed"], 1.0) and np.allclose(p["acceleration"], 0) and np.allclose(p["heading_rate"], 0)
    # heading 170 deg then -170 deg: a change of +20 deg, not -340 deg
    a, b = np.deg2rad(170), np.deg2rad(-170)
    turn = np.array([[0, 0], [np.cos(a), np.sin(a)], [np.cos(a) + np.cos(b), np.sin(a) + np.sin(b)]])
    assert np.allclose(metrics.motion_primitives(turn, 2.5)["heading_rate"], np.deg2rad(20) * 2.5)
    speedup = np.stack([np.array([0.0, 0.4, 1.2]), np.zeros(3)], -1)   # 1 then 2 m/s
    assert np.allclose(metrics.motion_primitives(speedup, 2.5)["acceleration"], 2.5)

    # a standing person's jitter (1 cm steps = 0.025 m/s) has no heading: no heading rate next to a still step
    rng = np.random.default_rng(0)
    jitter = np.cumsum(rng.normal(0, 0.01, (6, 2)), 0)
    walk_stop_walk = np.array([[0, 0], [0.4, 0], [0.8, 0], [0.81, 0], [0.81, 0.4], [0.81, 0.8]])
    assert np.isnan(metrics.motion_primitives(jitter, 2.5)["heading_rate"]).all()
    hr = metrics.motion_primitives(walk_stop_walk, 2.5)["heading_rate"]          # steps 1, 1, 0.025, 1, 1 m/s
    assert np.allclose(hr[[0, 3]], 0) and np.isnan(hr[[1, 2]]).all()
    # the chi-square leaves them out: a jittering stander's heading rates cannot spike it
    assert metrics.chi_square(np.r_[hr, np.nan], np.zeros(2), metrics.PRIMITIVE_BINS["heading_rate"]) == 0.0


def test_chi_square():
    bins = np.array([0.0, 1.0, 2.0])
    assert metrics.chi_square(np.array([0.5, 1.5]), np.array([1.5, 0.5]), bins) == 0.0
    assert metrics.chi_square(np.array([0.5]), np.array([1.5]), bins) == pytest.approx(1.0)
    # p = (0.5, 0.5), q = (1, 0): 0.5 * (0.25 / 1.5 + 0.25 / 0.5) = 1/3
    assert metrics.chi_square(np.array([0.5, 1.5]), np.array([0.5, 0.2]), bins) == pytest.approx(1 / 3)


def test_filter_fallback_and_counting():
    pred = np.zeros((2, 3, 2, 2)); gt = np.zeros((2, 2, 2))
    pred[:, 0] += 1.0; pred[:, 1] += 2.0; pred[:, 2] += 3.0        # head errors sqrt(2) * (1, 2, 3)
    scores = np.array([[0.9, 0.2, 0.8],                            # keeps heads 0 and 2
                       [0.1, 0.3, 0.2]])                           # none passes: fallback head 1
    keep, fallback = metrics.locoval_filter(scores, 0.75)
    assert keep.tolist() == [[True, False, True], [False, True, False]] and fallback.tolist() == [False, True]
    r = metrics.filter_report(pred, gt, scores, 0.75)
    s2 = np.sqrt(2)
    assert r["ADE"] == pytest.approx(((1 + 3) / 2 * s2 + 2 * s2) / 2)
    assert r["minADE"] == pytest.approx((1 * s2 + 2 * s2) / 2)
    assert r["rejected_heads"] == 3 and r["fallback_samples"] == 1  # the fallback is not rejected
    assert r["rejected_ADE"] == pytest.approx((2 + 1 + 3) * s2 / 3)


def test_head_rank_correlation_equals_a_spearman_loop():
    rng = np.random.default_rng(0)
    scores, ade = rng.random((50, 20)), rng.random((50, 20))
    ade[:10] = 1 - scores[:10]                                   # ten samples ordered exactly: rho 1
    scores[20:30, :5] = 1.0                                      # ties (saturated scores)
    scores[30] = 0.5                                             # one sample whose heads all score the same

    def ranks(v):                                                # plain: the mean place of each tie group
        r = np.empty(len(v))
        for x in np.unique(v):
            r[v == x] = np.mean(np.flatnonzero(np.sort(v) == x))
        return r

    plain = [np.corrcoef(ranks(s), ranks(-a))[0, 1] for k, (s, a) in enumerate(zip(scores, ade)) if k != 30]
    assert np.array_equal(metrics.average_ranks(scores[20:21]), ranks(scores[20])[None])
    assert metrics.head_rank_correlation(scores, ade) == pytest.approx(np.mean(plain), abs=1e-12)
    assert metrics.head_rank_correlation(scores[:10], ade[:10]) == pytest.approx(1.0)
    assert metrics.head_rank_correlation(scores[:10], -ade[:10]) == pytest.approx(-1.0)
    assert np.isnan(metrics.head_rank_correlation(scores[:, :1], ade[:, :1]))


def test_binned_ade_counts():
    b = metrics.binned_ade(np.array([[0.05, 0.95, 0.97]]), np.array([[1.0, 2.0, 4.0]]))
    assert b[0] == {"bin": "0.0-0.1", "count": 1, "ADE": 1.0}
    assert b[-1]["count"] == 2 and b[-1]["ADE"] == 3.0 and sum(x["count"] for x in b) == 3


def _predictions(n=4, k=3):
    rng = np.random.default_rng(0)
    obs = np.cumsum(np.full((n, 9, 2), 0.4), 1)
    gt = obs[:, -1:] + np.cumsum(np.full((n, 12, 2), 0.4), 1)
    pred = gt[:, None] + rng.normal(0, 0.3, (n, k, 12, 2))
    return {"pred": pred, "gt": gt, "obs": obs, "fps": np.float64(2.5), "ids": np.arange(n)}


def test_cases_from_predictions(tmp_path):
    d = _predictions(n=4, k=3)
    d["obs_pose"] = np.ones((4, 9, 24, 3)); d["obs_pose"][0] = 0          # sample 0: no last pose
    atomic_save_npz(tmp_path / "p.npz", **d)
    evaluate.main(["cases", "--source", "predictions", "--data", str(tmp_path / "p.npz"), "--n", "0",
                         "--out", str(tmp_path / "c.npz")])
    c = np.load(tmp_path / "c.npz")
    assert c["trajectory"].shape == (3 * 3, 13, 2) and c["pose"].shape == (9, 24, 3)   # heads of samples 1-3
    assert np.allclose(c["trajectory"][0, 0], d["obs"][1, -1]) and np.allclose(c["trajectory"][0, 1:], d["pred"][1, 0])
    assert np.allclose(c["velocity"], 1.0)                                 # 0.4 m per 0.4 s on each axis


def test_metrics_command_with_a_locoval(tmp_path):
    path = tmp_path / "p.npz"
    atomic_save_npz(path, **_predictions())
    lv = tmp_path / "lv.pt"
    torch.save({"kind": "locoval", "variant": "traj_vel", "hidden": [256, 256], "model": LocoVal("traj_vel").state_dict()}, lv)
    out = evaluate.main(["metrics", "--predictions", str(path), "--locoval", str(lv), "--out", str(tmp_path / "m.json")])
    assert set(out["chi_square"]) == {"speed", "acceleration", "heading_rate"}
    assert len(out["filter"]) == 3 and len(out["per_step_error"]) == 12
    assert json.load(open(tmp_path / "m.json"))["ADE"] == pytest.approx(out["ADE"])
    # figures, and the real time axis of a file whose fps is nominal (the eth quirk)
    out2 = evaluate.main(["metrics", "--predictions", str(path), "--locoval", str(lv), "--true-fps", "4.0",
                          "--figures", str(tmp_path / "fig"), "--out", str(tmp_path / "m2.json")])
    assert out2["ADE"] == out["ADE"] and out2["plausibility_mean"] != out["plausibility_mean"]
    assert sorted(os.listdir(tmp_path / "fig")) == ["ade_by_score.png", "ade_filter_box.png",
                                                     "per_step_error.png", "samples.png"]
    # the table of several metrics files: a row per setting, and the mean
    table = evaluate.main(["table", "--metrics", f"[{tmp_path / 'm.json'}, {tmp_path / 'm2.json'}]",
                           "--names", "[a, b]", "--out", str(tmp_path / "t.md")])
    rows = [r for r in table.splitlines() if r.startswith("| ")][2:]           # after header, rule
    assert len(rows) == 3 * 4 and rows[-4].startswith("| mean | no filter |")
    assert f"{out['ADE']:.3f}" in rows[0]
    # files sharing a name are seeds of one row: mean ± std over them
    table = evaluate.main(["table", "--metrics", f"[{tmp_path / 'm.json'}, {tmp_path / 'm2.json'}]",
                           "--names", "[a, a]", "--out", str(tmp_path / "t2.md")])
    rows = [r for r in table.splitlines() if r.startswith("| ")][2:]
    assert len(rows) == 4 and rows[0].startswith("| a | no filter |")
    assert f"{out['ADE']:.3f} ± 0.000" in rows[0]                  # same ADE, different filter
    assert "Mean ± std over 2 seeds" in table
    # the motion kind: one row per name with speeds, chi-square and the score
    table = evaluate.main(["table", "--metrics", f"[{tmp_path / 'm.json'}, {tmp_path / 'm2.json'}]",
                           "--names", "[a, b]", "--kind", "motion", "--out", str(tmp_path / "t3.md")])
    rows = [r for r in table.splitlines() if r.startswith("| ")]
    assert len(rows) == 2 + 3 and rows[0].count(" |") == 11 and rows[2].count(" |") == 11
    assert f"{out['mean_speed']['pred']:.3f}" in rows[2] and f"{out['chi_square']['speed']:.3f}" in rows[2]
    # names 'scene: predictor': one mean row per predictor, averaged over the scenes
    table = evaluate.main(["table", "--metrics", f"[{tmp_path / 'm.json'}, {tmp_path / 'm2.json'}, {tmp_path / 'm.json'}]",
                           "--names", "['s1: p', 's2: p', 's1: q']", "--kind", "motion", "--out", str(tmp_path / "t4.md")])
    rows = [r for r in table.splitlines() if r.startswith("| ")][2:]
    assert [r.split(" | ")[0] for r in rows] == ["| s1: p", "| s2: p", "| s1: q", "| mean: p"]
    mean_score = (out["plausibility_mean"] + out2["plausibility_mean"]) / 2
    assert rows[-1].endswith(f"| {mean_score:.3f} |")


@pytest.mark.parametrize("case,msg", [("missing", "missing key"), ("shape", "expected \\(N, K, T, 2\\)"),
                                      ("nan", "NaN"), ("gt", "'gt' has shape")])
def test_bad_predictions(tmp_path, case, msg):
    d = _predictions()
    if case == "missing":
        del d["gt"]
    if case == "shape":
        d["pred"] = d["pred"][:, 0]
    if case == "nan":
        d["pred"][0, 0, 3, 1] = np.nan
    if case == "gt":
        d["gt"] = d["gt"][:, :5]
    path = tmp_path / "p.npz"
    atomic_save_npz(path, **d)
    with pytest.raises(DataError, match=msg) as e:
        evaluate.main(["metrics", "--predictions", str(path), "--out", str(tmp_path / "m.json")])
    assert "p.npz" in str(e.value)


@pytest.mark.parametrize("ci", ["true", "TRUE", "1", None, "false", ""])
def test_missing_real_data_fails_under_ci_and_skips_elsewhere(tmp_path, monkeypatch, ci):
    """tests/conftest.py shared(): a missing ../shared/data path fails the test under CI=true, and
    skips it with its message elsewhere; a present path is returned either way."""
    import conftest
    monkeypatch.setattr(conftest, "SHARED", str(tmp_path))
    if ci is None:
        monkeypatch.delenv("CI", raising=False)
    else:
        monkeypatch.setenv("CI", ci)
    missing = os.path.join(str(tmp_path), "eth_ucy", "zara1")
    if ci in ("true", "TRUE", "1"):
        with pytest.raises(pytest.fail.Exception, match="real data not found at .*zara1.*CI=true") as e:
            conftest.shared("eth_ucy", "zara1")
        assert missing in str(e.value)
    else:
        with pytest.raises(pytest.skip.Exception, match="real data not found at .*zara1.*skipped") as e:
            conftest.shared("eth_ucy", "zara1")
        assert missing in str(e.value)
    (tmp_path / "eth_ucy" / "zara1").mkdir(parents=True)
    assert conftest.shared("eth_ucy", "zara1") == missing
