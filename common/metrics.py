"""Metrics of a predictions file (evaluate.py metrics, train_htp.py): ADE/FDE over heads,
minADE/minFDE, per-step error, chi-square of motion primitives, and with a LocoVal the
plausibility (of the heads and of the truth), how well it orders a sample's heads, ADE per score
bin and the LocoVal filter (the paper's rule, and optionally ours).

Predictions file (npz): pred (N, K, T, 2), gt (N, T, 2), obs (N, To, 2), optional obs_pose
(N, To, 24, 3), fps, optional ids (N,).
"""
import numpy as np
import torch

from common.io import DataError


def check_predictions(data, path):
    """A predictions file: pred (N, K, T, 2), gt (N, T, 2), obs (N, To, 2), optional obs_pose
    (N, To, 24, 3), fps, optional ids (N,)."""
    missing = [k for k in ("pred", "gt", "obs", "fps") if k not in data]
    if missing:
        raise DataError(f"{path}: missing key(s) {missing}; found {sorted(data)}")
    pred, obs = data["pred"], data["obs"]
    if pred.ndim != 4 or pred.shape[-1] != 2 or len(pred) == 0:
        raise DataError(f"{path}: 'pred' has shape {pred.shape}, expected (N, K, T, 2)")
    n, _, T, _ = pred.shape
    for k, shape in (("gt", (n, T, 2)), ("obs", (n, obs.shape[1] if obs.ndim == 3 else -1, 2))):
        if data[k].shape != shape:
            raise DataError(f"{path}: '{k}' has shape {data[k].shape}, expected {shape}")
    if obs.shape[1] < 2:
        raise DataError(f"{path}: 'obs' needs at least 2 observed frames, has {obs.shape[1]}")
    if "obs_pose" in data and data["obs_pose"].shape != (n, obs.shape[1], 24, 3):
        raise DataError(f"{path}: 'obs_pose' has shape {data['obs_pose'].shape}, expected {(n, obs.shape[1], 24, 3)}")
    for k in ("pred", "gt", "obs", "obs_pose"):
        if k in data and not np.isfinite(data[k]).all():
            raise DataError(f"{path}: '{k}' holds NaN or inf")
    return data


def displacement(pred, gt):
    """Per-head errors: ade (N, K), fde (N, K), and per-step error (N, K, T)."""
    err = np.linalg.norm(pred - gt[:, None], axis=-1)
    return err.mean(-1), err[..., -1], err


def trajectory_metrics(pred, gt, keep=None):
    """ADE/FDE averaged over (kept) heads, as the seed reports them, and minADE/minFDE over them.
    keep (N, K) bool: heads that count (default all)."""
    ade, fde, _ = displacement(pred, gt)
    keep = np.ones(ade.shape, bool) if keep is None else keep
    n = keep.sum(1)
    return {"ADE": float(((ade * keep).sum(1) / n).mean()), "FDE": float(((fde * keep).sum(1) / n).mean()),
            "minADE": float(np.where(keep, ade, np.inf).min(1).mean()),
            "minFDE": float(np.where(keep, fde, np.inf).min(1).mean())}


# Motion primitives (seed Table 2): bins of speed [m/s], acceleration [m/s^2] and heading change
# rate [rad/s] (the derivative of the heading, wrapped to (-pi, pi]; the official code divides the
# heading itself by dt). A step slower than HEADING_MIN_SPEED has no heading (a standing person's
# jitter would spike the heading rate), so a heading rate next to one is left out (NaN).
PRIMITIVE_BINS = {"speed": np.arange(0.0, 4.01, 0.25), "acceleration": np.arange(-4.0, 4.01, 0.5),
                  "heading_rate": np.linspace(-np.pi, np.pi, 17)}
HEADING_MIN_SPEED = 0.1     # m/s


def motion_primitives(traj, fps):
    """traj (..., T, 2) -> speed (..., T-1), acceleration (..., T-2), heading rate (..., T-2), the
    heading rate NaN where either of its two steps is slower than HEADING_MIN_SPEED."""
    step = np.diff(traj, axis=-2)
    speed = np.linalg.norm(step, axis=-1) * fps
    head = np.arctan2(step[..., 1], step[..., 0])
    dhead = np.angle(np.exp(1j * np.diff(head, axis=-1)))
    moving = speed >= HEADING_MIN_SPEED
    heading_rate = np.where(moving[..., 1:] & moving[..., :-1], dhead * fps, np.nan)
    return {"speed": speed, "acceleration": np.diff(speed, axis=-1) * fps, "heading_rate": heading_rate}


def chi_square(a, b, bins):
    """Chi-square distance 0.5 sum (p - q)^2 / (p + q) of two histograms (values clipped into
    the outer bins, NaN left out), each normalised to sum 1."""
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    p = np.histogram(np.clip(a, bins[0], bins[-1]), bins)[0].astype(float)
    q = np.histogram(np.clip(b, bins[0], bins[-1]), bins)[0].astype(float)
    p, q = p / max(p.sum(), 1), q / max(q.sum(), 1)
    m = (p + q) > 0
    return float(0.5 * ((p[m] - q[m]) ** 2 / (p[m] + q[m])).sum())


# Filter rules. 'paper' (seed B.4): drop a head scoring below lambda_. 'median' (ours, not the
# paper's; issue 34): drop a head scoring below lambda_ times the median score of its sample's
# heads, i.e. clearly worse than the sample's typical head. The LocoVal scores whole samples low
# (fast walkers, stops, turns: every head, the true future too), where the paper's rule drops all
# heads and keeps one; ours only drops a sample's outliers, is unchanged by rescaling the scores,
# and a few heads in the LocoVal's blind spot cannot move a median. For lambda_ <= 1 it keeps
# every head the paper's rule keeps (median <= 1), its fallback head included.
FILTER_RULES = ("paper", "median")


def locoval_filter(scores, lambda_, rule="paper"):
    """Keep heads with score >= the rule's threshold; where none passes, keep the best-scored head.
        paper:  keep_k = s_k >= lambda_
        median: keep_k = s_k >= lambda_ * median_j s_j       (ours; j over the sample's K heads)
    scores (N, K) -> keep (N, K) bool, fallback (N,) bool (the sample used the fallback)."""
    if rule not in FILTER_RULES:
        raise ValueError(f"unknown filter rule '{rule}'; known: {FILTER_RULES}")
    threshold = lambda_ if rule == "paper" else lambda_ * np.median(scores, 1, keepdims=True)  # scalar or (N, 1)
    keep = scores >= threshold
    fallback = ~keep.any(1)
    keep[fallback, np.argmax(scores[fallback], 1)] = True
    return keep, fallback


def filter_report(pred, gt, scores, lambda_, rule="paper"):
    """Metrics with the filter (`rule`, FILTER_RULES) at lambda_, and of the rejected heads: a
    fallback head is kept, so it is neither counted nor summed among the rejected (the official
    code sums it without counting)."""
    keep, fallback = locoval_filter(scores, lambda_, rule)
    ade, fde, _ = displacement(pred, gt)
    rejected = ~keep
    r = {"lambda": float(lambda_), **trajectory_metrics(pred, gt, keep),
         "rejected_heads": int(rejected.sum()), "rejected_share": float(rejected.mean()),
         "fallback_samples": int(fallback.sum())}
    r["rejected_ADE"] = float(ade[rejected].mean()) if rejected.any() else float("nan")
    r["rejected_FDE"] = float(fde[rejected].mean()) if rejected.any() else float("nan")
    return r


def average_ranks(a):
    """Row-wise ranks 0 .. K-1 of a (N, K), ties given the mean of their places (as Spearman's rho needs)."""
    N, K = a.shape
    order = a.argsort(1, kind="stable")
    s = np.take_along_axis(a, order, 1)                                           # each row sorted
    group = np.cumsum(np.concatenate([np.ones((N, 1), bool), s[:, 1:] != s[:, :-1]], 1), 1) - 1
    flat = (np.arange(N)[:, None] * K + group).ravel()                            # (row, tie group)
    place = np.broadcast_to(np.arange(K, dtype=np.float64), (N, K)).ravel()
    mean = np.bincount(flat, place, N * K) / np.maximum(np.bincount(flat, minlength=N * K), 1)
    ranks = np.empty((N, K))
    np.put_along_axis(ranks, order, mean[flat].reshape(N, K), 1)
    return ranks


def head_rank_correlation(scores, ade):
    """How well the scores order each sample's heads, which is what the filter relies on: the mean
    over samples of Spearman's rho between s_k and -ADE_k over the K heads (1: the more plausible,
    the closer; 0: no relation; samples whose heads all score the same left out; NaN for K < 2).
    scores, ade (N, K) -> float."""
    if scores.shape[1] < 2:
        return float("nan")
    a, b = average_ranks(scores), average_ranks(-ade)
    a, b = a - a.mean(1, keepdims=True), b - b.mean(1, keepdims=True)
    norm = np.sqrt((a * a).sum(1) * (b * b).sum(1))
    ok = norm > 0
    return float(((a * b).sum(1)[ok] / norm[ok]).mean()) if ok.any() else float("nan")


SCORE_BINS = np.linspace(0, 1, 11)     # ten plausibility bins of width 0.1


def score_bin(scores, edges=SCORE_BINS):
    """The bin index (0 .. len(edges) - 2) of each score; 1.0 falls in the last bin."""
    return np.clip(np.digitize(scores, edges) - 1, 0, len(edges) - 2)


def binned_ade(scores, ade, edges=SCORE_BINS):
    """ADE of heads per plausibility bin, with counts (seed Figs. 13/14)."""
    k = score_bin(scores.ravel(), edges)
    a = ade.ravel()
    return [{"bin": f"{edges[b]:.1f}-{edges[b + 1]:.1f}", "count": int((k == b).sum()),
             "ADE": float(a[k == b].mean()) if (k == b).any() else float("nan")} for b in range(len(edges) - 1)]


def prediction_metrics(data, locoval="", lambdas=(), true_fps=0.0, filter_rule="paper", measured=None):
    """(metrics, scores (N, K) or None) of a checked predictions dict; with a LocoVal checkpoint
    the metrics include the plausibility, ADE per score bin and the paper's filter at each lambda_
    (`filter`), and with filter_rule another rule (FILTER_RULES) beside it (`filter_<rule>`);
    `measured` (N, K), the humanoid's measured plausibility of every head (evaluate.py metrics
    --rollouts), is the judge instead of a LocoVal's scores.
    Displacement metrics do not depend on time; motion primitives and the LocoVal do: with
    `true_fps` they use the real time axis (the `eth` scene: 12 rows are 2.88 s, not 4.8 s; the
    LocoVal continues paths shorter than its 4.8 s at their last velocity)."""
    pred, gt, obs = data["pred"].astype(np.float64), data["gt"].astype(np.float64), data["obs"]
    fps = true_fps or float(data["fps"])                       # the real time axis
    ade, _, err = displacement(pred, gt)
    out = {"samples": int(len(pred)), "heads": int(pred.shape[1]),
           **trajectory_metrics(pred, gt), "per_step_error": err.mean((0, 1)).tolist()}
    full_gt = np.concatenate([obs[:, -1:], gt], 1)
    full_pred = np.concatenate([np.repeat(obs[:, None, -1:], pred.shape[1], 1), pred], 2)
    prim_gt, prim_pred = motion_primitives(full_gt, fps), motion_primitives(full_pred, fps)
    out["chi_square"] = {k: chi_square(prim_gt[k], prim_pred[k], b) for k, b in PRIMITIVE_BINS.items()}
    out["mean_speed"] = {"pred": float(prim_pred["speed"].mean()), "gt": float(prim_gt["speed"].mean())}
    if not locoval and measured is None:
        return out, None
    if locoval and measured is not None:
        raise DataError("metrics: give one judge, a LocoVal (--locoval) or rollouts (--rollouts), not both")
    scores = measured
    if locoval:
        from common.locoval import load_locoval, score_predictions
        t = lambda a: None if a is None else torch.as_tensor(a, dtype=torch.float32)
        lv, o, pose = load_locoval(locoval), t(obs), t(data.get("obs_pose"))
        with torch.no_grad():
            scores = score_predictions(lv, o, t(pred), fps, pose).numpy()
            truth = score_predictions(lv, o, t(gt[:, None]), fps, pose).numpy()
        out["plausibility_truth"] = float(truth.mean())               # the ground-truth futures', as a head's
    out["plausibility_mean"] = float(scores.mean())
    out["head_rank_correlation"] = head_rank_correlation(scores, ade)
    out["ade_by_plausibility"] = binned_ade(scores, ade)
    out["filter"] = [filter_report(pred, gt, scores, lam) for lam in lambdas]
    if filter_rule != "paper":                                        # ours, reported beside the paper's
        out[f"filter_{filter_rule}"] = [filter_report(pred, gt, scores, lam, filter_rule) for lam in lambdas]
    return out, scores
