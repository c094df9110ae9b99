"""How well could any predictor do on the demo data, and does the LocoVal point there?

Reads   the windows (9 + 12 frames at 2.5 fps) of one split of a demo tracks/poses file
        (`out/demo_poses_filtered.npz` by default), the runs of a K = 1 `train_htp.py` sweep
        (`<sweep_dir>/table.json`) and one or more LocoVal checkpoints
Writes  a markdown table (`out`) and its numbers (`out`.json), with the config beside them

The demo is synthetic, so each person's latent state at the last observed frame is known:
position, heading, heading rate, speed and sitting stop (`make_demo_data.generate`). Its future
is drawn from the path model itself (`make_demo_data.sample_futures`, `samples` draws), and the
point that minimises the expected distance at each future step is their geometric median

    m_t = argmin_m  E || x_t - m ||        (Weiszfeld iterations)

so the ADE / FDE of m is a (Monte-Carlo) lower bound on the expected ADE / FDE of any predictor
that sees only the observed frames: given the latent state the future does not depend on them.
Each row is then scored by each LocoVal, and `LocoVal prefers the bound` is the share of windows
(with a last pose, for the pose variant) whose bound point it scores above the predictor's, and
`cos(its gradient, bound - row)` the mean cosine between the direction in which the score rises
(the way L_E moves a prediction) and the way to the bound's point: near 0 (or a share near 0.5)
the LocoVal says nothing about the gap between the two.

    python demo/bayes_bound.py --sweep-dir out/tables/demo_k1 --out results/demo_bound.md
"""
import dataclasses
import json
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_demo_data  # noqa: E402
from common.config import load_config, save_config  # noqa: E402
from common.htp import load_htp, load_windows, predict  # noqa: E402
from common.io import DataError, atomic_write_text  # noqa: E402
from common.locoval import load_locoval, score_predictions  # noqa: E402

KINDS = {"walker": "walkers", "sitter": "walkers with a sitting stop", "runner": "runners", "stander": "standers"}


@dataclasses.dataclass
class Config:
    data: str = "out/demo_poses_filtered.npz"
    split: str = "test"
    sweep_dir: str = "out/tables/demo_k1"     # a K = 1 train_htp.py --alphas sweep ("" = no predictors)
    locovals: tuple = ("checkpoints/locoval_traj_vel_pose.pt",)
    samples: int = 2000                       # futures drawn per window
    seed: int = 0
    out: str = "out/demo_bound.md"
    figure: str = "out/demo_bound.png"        # six windows drawn ("" = none)


def geometric_median(x, iters=100):
    """(S, T, 2) samples -> (T, 2): per step the point of least mean distance (Weiszfeld)."""
    m = x.mean(0)
    for _ in range(iters):
        d = np.linalg.norm(x - m, axis=-1).clip(1e-6)              # (S, T)
        m = (x / d[..., None]).sum(0) / (1 / d).sum(0)[:, None]
    return m


def bound_points(w, latents, cfg):
    """The bound's prediction (W, 12, 2) of every window, each window's person kind (W,) and 100 of
    its drawn futures (W, 100, 12, 2)."""
    rng = np.random.default_rng(cfg.seed)
    points, kinds, off, clouds = [], [], [], []
    for b in range(len(w["obs"])):
        latent = latents[int(w["person"][b])]
        frame = int(w["start_frame"][b]) + w["obs"].shape[1] - 1 - latent["start"]   # last observed
        off.append(np.linalg.norm(latent["path"][frame] - w["obs"][b, -1]))
        fut = make_demo_data.sample_futures(latent, frame, w["pred"].shape[1], cfg.samples, rng)
        points.append(geometric_median(fut))
        clouds.append(fut[:100])
        kinds.append("sitter" if latent["sit_at"] >= 0 else latent["kind"])
    if np.median(off) > 0.05:
        raise DataError(f"{cfg.data}: its windows do not lie on the paths of make_demo_data.py's default "
                        f"config (median {np.median(off):.2f} m off): not the demo data")
    return np.stack(points), np.array(kinds), np.stack(clouds)


def figure(path, w, kinds, clouds, drawn, scores):
    """Six test windows (a stander, a runner, a sitter, three walkers): the observed path, drawn
    futures, the truth, the bound's point and the predictions of `drawn` {name: (W, 12, 2)}, with
    each one's LocoVal score in the legend."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    picks = []
    for k, at in (("stander", [0.5]), ("runner", [0.5]), ("sitter", [0.5]), ("walker", [0.2, 0.5, 0.8])):
        idx = np.flatnonzero(kinds == k)
        picks += [(k, idx[int(a * (len(idx) - 1))]) for a in at if len(idx)]
    fig, axes = plt.subplots(2, 3, figsize=(13, 8.5))
    colours = dict(zip(drawn, ["tab:green", "tab:blue", "tab:orange", "tab:red"]))
    for ax, (k, b) in zip(axes.flat, picks):
        start = w["obs"][b, -1:]
        for c in clouds[b]:
            ax.plot(*np.concatenate([start, c]).T, color="0.75", lw=0.5, alpha=0.4)
        ax.plot(*w["obs"][b].T, "k.-", lw=1.5, label="observed")
        for name, pred in drawn.items():
            ax.plot(*np.concatenate([start, pred[b]]).T, "o-", ms=2.5, lw=1.8, color=colours[name],
                    label=f"{name}: score {scores[name][b]:.2f}")
        ax.set_title(f"test window {b}: a {'walker with a sitting stop' if k == 'sitter' else k}", fontsize=10)
        ax.set_aspect("equal", "datalim"); ax.legend(fontsize=7, loc="best"); ax.grid(alpha=0.3)
    for ax in axes.flat[len(picks):]:
        ax.axis("off")
    fig.suptitle("Demo test windows: drawn futures (grey, from the latent state), the truth, the Bayes bound's point\n"
                 "(per-step geometric median) and one-head predictions, with their LocoVal scores; axes in metres", fontsize=11)
    fig.tight_layout()
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    fig.savefig(path + ".tmp.png", dpi=110)
    plt.close(fig)
    os.replace(path + ".tmp.png", path)


def row_metrics(pred, w, kinds, locovals):
    """ADE / FDE (overall and per kind) and mean step speed of predictions (W, 12, 2), and per
    LocoVal their scores (W,) and the scores' gradients d score / d pred (W, 12, 2)."""
    d = np.linalg.norm(pred - w["pred"], axis=-1)                   # (W, 12)
    steps = np.diff(np.concatenate([w["obs"][:, -1:], pred], 1), axis=1)
    out = {"ADE": d.mean(), "FDE": d[:, -1].mean(), "speed": np.linalg.norm(steps, axis=-1).mean() * float(w["fps"])}
    out.update({f"ADE {k}": d[kinds == k].mean() for k in KINDS})
    obs, pose = torch.as_tensor(w["obs"]), torch.as_tensor(w["obs_pose"]) if "obs_pose" in w else None
    scores = {}
    for name, lv in locovals.items():
        x = torch.as_tensor(pred, dtype=torch.float32).requires_grad_(True)
        s = score_predictions(lv, obs, x[:, None], float(w["fps"]), pose)[:, 0]    # (W,)
        scores[name] = (s.detach().numpy(), torch.autograd.grad(s.sum(), x)[0].numpy())
    return out, scores


def cosine(g, delta):
    """(W,) cosine of two (W, 12, 2) directions; NaN where delta is zero."""
    g, delta = g.reshape(len(g), -1), delta.reshape(len(delta), -1)
    n = np.linalg.norm(g, axis=1) * np.linalg.norm(delta, axis=1)
    return np.where(n > 1e-9, (g * delta).sum(1) / np.maximum(n, 1e-12), np.nan)


def main(argv=None):
    cfg = load_config(Config, argv, "Bayes lower bound of the demo's K = 1 error, and the LocoVal's view of it")
    w = load_windows(cfg.data, cfg.split, 9, 12, 2.5)
    _, latents = make_demo_data.generate(make_demo_data.Config())
    if int(w["person"].max()) >= len(latents):
        raise DataError(f"{cfg.data}: person {int(w['person'].max())} is not in the demo data")
    locovals = {p: load_locoval(p) for p in cfg.locovals}
    keep = w["obs_pose_valid"][:, -1] if "obs_pose" in w else np.ones(len(w["obs"]), bool)   # scored windows
    if "obs_pose" not in w and any(lv.variant == "traj_vel_pose" for lv in locovals.values()):
        raise DataError(f"{cfg.data}: no poses, so the pose LocoVal cannot score it (use locoval_traj_vel.pt)")
    bound, kinds, clouds = bound_points(w, latents, cfg)
    vel = w["obs"][:, -1] - w["obs"][:, -2]
    rows = {"ground truth": [w["pred"]], "Bayes bound (latent state known)": [bound],
            "constant velocity": [w["obs"][:, -1:] + vel[:, None] * np.arange(1, 13)[:, None]]}
    seeds = {}                                  # the seed of each alpha row's first predictor
    if cfg.sweep_dir:
        table_json = os.path.join(cfg.sweep_dir, "table.json")
        try:
            with open(table_json) as f:
                runs = json.load(f)["runs"]
        except (OSError, ValueError, KeyError) as e:
            raise DataError(f"{table_json}: not a train_htp.py sweep table ({e})") from None
        for r in runs:
            model = load_htp(r["checkpoint"])[0]
            if model.heads != 1:
                raise DataError(f"{r['checkpoint']}: {model.heads} heads; the bound is of one prediction (K = 1)")
            name = f"alpha = {r['alpha']:g}"
            rows.setdefault(name, []).append(predict(model, w, model.obs_frames)[:, 0])
            seeds.setdefault(name, r["seed"])
    measured = {name: [row_metrics(p, w, kinds, locovals) for p in preds] for name, preds in rows.items()}
    bound_scores = measured["Bayes bound (latent state known)"][0][1]
    truth_scores = measured["ground truth"][0][1]
    results = {}
    for name, preds in rows.items():
        per = []
        for p, (m, s) in zip(preds, measured[name]):
            for lv in locovals:
                score, grad = s[lv]
                m[f"score {lv}"] = score[keep].mean()
                m[f"prefers bound {lv}"] = (bound_scores[lv][0] > score)[keep].mean()
                m[f"prefers truth {lv}"] = (truth_scores[lv][0] > score)[keep].mean()
                reference = name in ("ground truth", "Bayes bound (latent state known)")
                m[f"towards bound {lv}"] = np.nan if reference else np.nanmean(cosine(grad, bound - p)[keep])
            per.append(m)
        results[name] = {k: [float(m[k]) for m in per] for k in per[0]}
    ms = lambda v: "—" if np.isnan(v).all() else f"{np.mean(v):.3f}" + (f" ± {np.std(v):.3f}" if len(v) > 1 else "")
    cols = ["ADE", "FDE"] + [f"ADE {k}" for k in KINDS] + ["speed"] + [
        f"{c} {lv}" for lv in locovals for c in ("score", "prefers bound", "prefers truth", "towards bound")]
    head = (["ADE", "FDE"] + [f"ADE {v} ({(kinds == k).sum()})" for k, v in KINDS.items()] + ["mean speed [m/s]"]
            + [f"{c} ({lv})" for lv in locovals for c in ("mean LocoVal score", "LocoVal prefers the bound", "LocoVal prefers the truth",
                                             "cos(its gradient, bound - row)")])
    lines = [f"{cfg.split.capitalize()} windows of `{cfg.data}` ({len(kinds)}; K = 1, 9 + 12 frames), Bayes bound from "
             f"{cfg.samples} futures per window; predictors from `{cfg.sweep_dir}` (mean ± std over seeds); LocoVal columns over "
             f"the {int(keep.sum())} windows with a last pose.", "",
             "| predictor | " + " | ".join(head) + " |", "|" + " --- |" * (len(head) + 1)]
    for name, r in results.items():
        lines.append(f"| {name} | " + " | ".join(ms(r[c]) for c in cols) + " |")
    table = "\n".join(lines) + "\n"
    atomic_write_text(cfg.out, table)
    atomic_write_text(cfg.out + ".json", json.dumps(results, indent=1))
    save_config(cfg, cfg.out)
    if cfg.figure:
        alphas = list(seeds)
        names = ["ground truth", "Bayes bound (latent state known)"] + ([alphas[0], alphas[-1]] if alphas else [])
        label = lambda n: n + (f" (seed {seeds[n]})" if n in seeds else "")
        figure(cfg.figure, w, kinds, clouds, {label(n): rows[n][0] for n in names},
               {label(n): measured[n][0][1][cfg.locovals[0]][0] for n in names})
    print(table)
    return results


if __name__ == "__main__":
    try:
        main()
    except DataError as e:
        raise SystemExit(f"bayes_bound: error: {e}")
