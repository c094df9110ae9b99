"""The LocoVal filter's rules (common/metrics.py FILTER_RULES): the paper's (default, unchanged) and
ours ('median': drop a head scoring below lambda_ x its sample's median head score), on hand-built
scores and zero-shot on an external predictor's predictions file (noisy constant velocity), scored
by a hand-built LocoVal."""
import json

import numpy as np
import pytest
import torch

import evaluate
from common import metrics
from common.io import DataError, atomic_save_npz
from common.locoval import LocoVal
from common.trajectories import POINTS


# ---------------------------------------------------------------- hand-built scores
SCORES = np.array([[0.90, 0.20, 0.80, 0.85],       # typical: both keep 0, 2, 3
                   [0.32, 0.50, 0.45, 0.10],       # all low: paper falls back to head 1; median 0.385
                   [0.95, 0.97, 0.96, 0.99],       # all high: both keep all
                   [0.45, 0.10, 0.40, 0.425]])     # row 0 x 0.5: paper keeps one, median the same as row 0


def test_paper_rule_kept_sets_unchanged():
    keep, fallback = metrics.locoval_filter(SCORES, 0.8)         # the default rule is the paper's
    assert keep.tolist() == [[True, False, True, True], [False, True, False, False],
                             [True, True, True, True], [True, False, False, False]]
    assert fallback.tolist() == [False, True, False, True]
    assert np.array_equal(metrics.locoval_filter(SCORES, 0.8, "paper")[0], keep)


def test_median_rule_kept_sets():
    keep, fallback = metrics.locoval_filter(SCORES, 0.8, "median")
    # thresholds 0.8 x median: 0.66, 0.308, 0.772, 0.33
    assert keep.tolist() == [[True, False, True, True], [True, True, True, False],
                             [True, True, True, True], [True, False, True, True]]
    assert not fallback.any()                                    # the best head passes when lambda_ <= 1
    assert np.array_equal(keep[3], keep[0])                      # unchanged by rescaling the scores
    with pytest.raises(ValueError, match="unknown filter rule"):
        metrics.locoval_filter(SCORES, 0.8, "magic")


def test_median_rule_keeps_what_the_paper_keeps():
    """For lambda_ <= 1, every head the paper keeps (its fallback head included) is kept by ours."""
    rng = np.random.default_rng(0)
    s = rng.beta(rng.uniform(0.3, 5, (500, 1)), rng.uniform(0.3, 5, (500, 1)), (500, 20))
    for lam in (0.5, 0.75, 0.8, 0.85, 1.0):
        paper, _ = metrics.locoval_filter(s, lam)
        ours, fallback = metrics.locoval_filter(s, lam, "median")
        assert (ours | ~paper).all() and not fallback.any()
        assert ours[np.arange(len(s)), s.argmax(1)].all()


def test_median_rule_fallback_above_one():
    keep, fallback = metrics.locoval_filter(np.full((2, 3), 0.5), 1.2, "median")   # none passes
    assert fallback.all() and keep.sum(1).tolist() == [1, 1]


# ---------------------------------------------------------------- an external predictor, zero-shot
def hand_built_locoval(path, b=3.0, w=6.0):
    """A 'traj_vel' LocoVal checkpoint whose score is sigmoid(b - w sum |second differences|) of the
    canonical path [-0.4 v_root0, 0, tau_f[1], ..., tau_f[12]]: smooth paths at the observed
    velocity score high, jumps in speed or heading and jitter low. One hidden layer of 48 ReLUs
    (12 second differences x 2 axes x 2 signs: |a| = relu(a) + relu(-a))."""
    net = LocoVal("traj_vel", hidden=(48,))
    n_in = 2 * (POINTS - 1) + 2                                  # tau_f[1:] (24) + v_root0 (2)
    W = torch.zeros(48, n_in)
    p = lambda i, a: 2 * (i - 1) + a                             # feature of tau_f[i], axis a (i >= 1)
    for i in range(POINTS - 1):                                  # d2 at point i: p[i+1] - 2 p[i] + p[i-1]
        for a in range(2):
            row = torch.zeros(n_in)
            row[p(i + 1, a)] += 1
            if i >= 1:
                row[p(i, a)] -= 2
            if i >= 2:
                row[p(i - 1, a)] += 1
            if i == 0:
                row[2 * (POINTS - 1) + a] -= 0.4                 # p[-1] = -0.4 s x v_root0
            W[4 * i + 2 * a], W[4 * i + 2 * a + 1] = row, -row
    with torch.no_grad():
        net.net[0].weight.copy_(W); net.net[0].bias.zero_()
        net.net[2].weight.fill_(-w); net.net[2].bias.fill_(b)
    torch.save({"kind": "locoval", "variant": "traj_vel", "hidden": [48], "model": net.state_dict()}, path)
    return path


JITTERY, FAST = [16, 17], [18, 19]                               # the bad heads of the predictor


def noisy_cv_predictions(n=40, k=20, seed=0, tracker_noise=0.25):
    """An external predictor: K heads = constant-velocity extrapolation of the observed mean
    velocity, per-head noise on speed (10 %) and heading (0.1 rad), heads 16-17 jittery (0.2 m per
    point), 18-19 too fast (2.5x). Every other person carries tracker noise on the last observed
    frame (the LocoVal's v_root0 is then off, so it scores every head of theirs lower)."""
    rng = np.random.default_rng(seed)
    To, T, fps = 8, 12, 2.5
    speed = rng.uniform(0.6, 1.6, n); head0 = rng.uniform(-np.pi, np.pi, n)
    v = np.stack([np.cos(head0), np.sin(head0)], -1) * speed[:, None]          # (n, 2) [m/s]
    t_obs, t_fut = np.arange(-To + 1, 1) / fps, np.arange(1, T + 1) / fps
    obs = t_obs[None, :, None] * v[:, None]                                    # (n, To, 2), now at 0
    turn = rng.normal(0, 0.15, n)                                              # the truth curves a bit
    h = head0[:, None] + turn[:, None] * t_fut[None]
    gt = np.cumsum(np.stack([np.cos(h), np.sin(h)], -1) * speed[:, None, None] / fps, 1)   # (n, T, 2)
    noisy = np.arange(n) % 2 == 1
    obs[noisy, -1] += rng.normal(0, tracker_noise, (noisy.sum(), 2))          # tracker noise [m]
    v_hat = (obs[:, -2] - obs[:, 0]) / ((To - 2) / fps)                        # robust: skips the last frame
    s = rng.normal(1, 0.1, (n, k)); a = rng.normal(0, 0.1, (n, k))
    s[:, FAST] = 2.5
    c, si = np.cos(a), np.sin(a)
    vk = np.stack([c * v_hat[:, None, 0] - si * v_hat[:, None, 1], si * v_hat[:, None, 0] + c * v_hat[:, None, 1]], -1)
    vk = vk * s[..., None]                                                     # (n, k, 2)
    pred = obs[:, None, -1:] + t_fut[None, None, :, None] * vk[:, :, None]     # (n, k, T, 2)
    pred[:, JITTERY] += rng.normal(0, 0.2, (n, len(JITTERY), T, 2))
    return {"pred": pred, "gt": gt, "obs": obs, "fps": np.float64(fps), "ids": np.arange(n)}, noisy


@pytest.fixture
def external(tmp_path):
    data, noisy = noisy_cv_predictions()
    path = tmp_path / "noisy_cv.npz"
    atomic_save_npz(path, **data)
    metrics.check_predictions(np.load(path), path)               # the contract evaluate.py metrics reads
    return path, data, noisy, hand_built_locoval(tmp_path / "lv.pt")


def paper_reference(pred, gt, scores, lam):
    """The paper's rule written out again: drop heads scoring < lambda_, keep the best-scored head
    where none passes; ADE / minADE over kept heads."""
    ade = np.linalg.norm(pred - gt[:, None], axis=-1).mean(-1)
    keep = scores >= lam
    none = ~keep.any(1)
    keep[none, scores[none].argmax(1)] = True
    return keep, ((ade * keep).sum(1) / keep.sum(1)).mean(), np.where(keep, ade, np.inf).min(1).mean()


def test_default_metrics_output_is_the_papers(external, tmp_path):
    path, data, _, lv = external
    out = evaluate.main(["metrics", "--predictions", str(path), "--locoval", str(lv), "--out", str(tmp_path / "m.json")])
    assert set(out) == {"predictions", "samples", "heads", "ADE", "FDE", "minADE", "minFDE", "per_step_error",
                        "chi_square", "mean_speed", "plausibility_mean", "plausibility_truth", "head_rank_correlation",
                        "ade_by_plausibility", "filter"}
    assert [set(r) for r in out["filter"]] == [{"lambda", "ADE", "FDE", "minADE", "minFDE", "rejected_heads",
                                                "rejected_share", "fallback_samples", "rejected_ADE", "rejected_FDE"}] * 3
    _, scores = metrics.prediction_metrics(data, str(lv), ())
    truth = metrics.prediction_metrics({**data, "pred": data["gt"][:, None]}, str(lv), ())[0]   # the truth as a head
    assert truth["plausibility_truth"] == pytest.approx(truth["plausibility_mean"])
    for r, lam in zip(out["filter"], (0.75, 0.8, 0.85)):
        keep, ade, min_ade = paper_reference(data["pred"], data["gt"], scores, lam)
        assert r["lambda"] == lam and r["ADE"] == pytest.approx(ade) and r["minADE"] == pytest.approx(min_ade)
        assert r["rejected_heads"] == (~keep).sum()
    explicit = evaluate.main(["metrics", "--predictions", str(path), "--locoval", str(lv), "--filter-rule", "paper",
                              "--out", str(tmp_path / "m2.json")])
    assert json.dumps(explicit["filter"]) == json.dumps(out["filter"]) and set(explicit) == set(out)
    table = evaluate.main(["table", "--metrics", f"[{tmp_path / 'm.json'}]", "--out", str(tmp_path / "t.md")])
    assert "ours" not in table and len([r for r in table.splitlines() if r.startswith("| ")]) == 2 + 4
    with pytest.raises(DataError, match="unknown filter_rule"):
        evaluate.main(["metrics", "--predictions", str(path), "--locoval", str(lv), "--filter-rule", "magic",
                       "--out", str(tmp_path / "m3.json")])


def test_median_rule_on_an_external_predictor(external, tmp_path):
    path, data, noisy, lv = external
    out = evaluate.main(["metrics", "--predictions", str(path), "--locoval", str(lv), "--filter-rule", "median",
                         "--lambdas", "[0.8]", "--out", str(tmp_path / "m.json")])
    paper, ours = out["filter"][0], out["filter_median"][0]
    default = evaluate.main(["metrics", "--predictions", str(path), "--locoval", str(lv), "--lambdas", "[0.8]",
                             "--out", str(tmp_path / "d.json")])
    assert json.dumps(default["filter"]) == json.dumps(out["filter"])        # the paper's, beside ours
    _, scores = metrics.prediction_metrics(data, str(lv), ())
    keep_p, fb_p = metrics.locoval_filter(scores, 0.8)
    keep_o, fb_o = metrics.locoval_filter(scores, 0.8, "median")
    assert (keep_o | ~keep_p).all() and not fb_o.any()                       # ours keeps what the paper keeps
    bad = JITTERY + FAST
    assert not keep_o[~noisy][:, bad].any() and keep_o[:, bad].mean() < 0.1  # the bad heads go
    assert keep_o[:, :16].mean() > 0.95                                      # the noisy-CV heads stay
    assert fb_p[noisy].mean() >= 0.4 and not fb_p[~noisy].any()              # the paper's collapse: tracker noise
    assert ours["minADE"] < paper["minADE"] and ours["minADE"] <= 1.1 * out["minADE"]
    assert ours["ADE"] < 0.8 * out["ADE"]                                    # mean ADE over kept heads falls
    assert ours["fallback_samples"] == 0 and ours["rejected_heads"] == (~keep_o).sum()
    table = evaluate.main(["table", "--metrics", f"[{tmp_path / 'm.json'}]", "--out", str(tmp_path / "t.md")])
    rows = [r for r in table.splitlines() if r.startswith("| ")][2:]
    assert [r.split(" | ")[1] for r in rows] == ["no filter", "filter λ=0.8", "median filter (ours) λ=0.8"]


def test_the_humanoids_measured_plausibility_as_the_judge(external, tmp_path):
    """evaluate.py metrics --rollouts: every head's measured plausibility (an evaluate.py locomotion
    output of `cases --source predictions --n 0`, one rollout per head, sample-major) judges the
    heads instead of a LocoVal: each score lands on its own head, the same filter and ordering
    metrics follow from it, and rollouts of other heads are refused."""
    path, data, _, lv = external
    N, K = data["pred"].shape[:2]
    cases = tmp_path / "cases.npz"
    evaluate.main(["cases", "--source", "predictions", "--data", str(path), "--n", "0", "--out", str(cases)])
    traj = np.load(cases)["trajectory"]                                        # (N K, 13, 2)
    roll = tmp_path / "rollouts.npz"

    def fake_rollouts(score_of_path):         # stands in for evaluate.py locomotion (the humanoid is slow)
        p = np.array([score_of_path(t) for t in traj])
        atomic_save_npz(roll, plausibility=p, velocity_plausibility=p / 2, fell=np.zeros(len(p), bool))
        (tmp_path / "rollouts.npz.config.yaml").write_text(f"cases: {cases}\nout: {roll}\n")
    # a score that is a function of the path: 1 / (1 + distance of the last point from the start)
    fake_rollouts(lambda t: 1 / (1 + np.linalg.norm(t[-1] - t[0])))
    expected = 1 / (1 + np.linalg.norm(data["pred"][:, :, -1] - data["obs"][:, None, -1], axis=-1))   # (N, K)
    argv = ["metrics", "--predictions", str(path), "--rollouts", str(roll), "--filter-rule", "median", "--lambdas", "[0.8]"]
    cfg = evaluate.MetricsConfig(predictions=str(path), rollouts=str(roll))
    scores = evaluate.measured_scores(cfg, metrics.check_predictions(np.load(path), path))
    assert np.allclose(scores, expected, atol=1e-6)                           # (the cases are float32 paths)
    out = evaluate.main(argv + ["--out", str(tmp_path / "m.json")])
    ade = metrics.displacement(data["pred"], data["gt"])[0]
    assert out["plausibility_mean"] == pytest.approx(scores.mean()) and "plausibility_truth" not in out
    assert out["head_rank_correlation"] == pytest.approx(metrics.head_rank_correlation(scores, ade))
    for key, rule in (("filter", "paper"), ("filter_median", "median")):
        ref = metrics.filter_report(data["pred"], data["gt"], scores, 0.8, rule)
        assert out[key][0].keys() == ref.keys() and all(out[key][0][k] == pytest.approx(v, nan_ok=True) for k, v in ref.items())
    ours = evaluate.main(argv + ["--rollout-label", "velocity_plausibility", "--out", str(tmp_path / "v.json")])
    assert ours["plausibility_mean"] == pytest.approx(expected.mean() / 2)
    with pytest.raises(DataError, match="one judge"):
        evaluate.main(argv + ["--locoval", str(lv), "--out", str(tmp_path / "x.json")])
    with pytest.raises(DataError, match="no rollout_label 'success'"):
        evaluate.main(argv + ["--rollout-label", "success", "--out", str(tmp_path / "x.json")])
    with pytest.raises(DataError, match="true_fps"):
        evaluate.main(argv + ["--true-fps", "4.1666667", "--out", str(tmp_path / "x.json")])
    other = {**data, "pred": data["pred"][:, ::-1].copy()}                   # the same count, other heads
    atomic_save_npz(tmp_path / "other.npz", **other)
    with pytest.raises(DataError, match=f"are not the {N} x {K} heads of"):
        evaluate.main(["metrics", "--predictions", str(tmp_path / "other.npz"), "--rollouts", str(roll),
                       "--out", str(tmp_path / "x.json")])
    (tmp_path / "rollouts.npz.config.yaml").unlink()
    with pytest.raises(DataError, match="names no case file"):
        evaluate.main(argv + ["--out", str(tmp_path / "x.json")])
    assert not (tmp_path / "x.json").exists()
