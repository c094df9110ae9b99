"""Evaluation, the command line over common/cases.py, common/rollouts.py and common/metrics.py.
Subcommands (each with its own Config; `python evaluate.py SUB --help`):

  cases       build a case file: 4.8 s futures from ETH/UCY (or any tracks) windows, or from the
              trajectory generator (speed / turn ranges, x `scale` for impossible paths)
  locomotion  roll the frozen humanoid policy out on every case of a case file
  score       score every case of a case file with a LocoVal checkpoint (train_locoval.py)
  table       markdown table of metrics JSON files (per scene + mean; with the filter per lambda_)
  htp         predictions file of a train_htp.py checkpoint on a split of its data
  metrics     ADE/FDE over heads, minADE/minFDE, per-step error, chi-square of motion
              primitives, and with a LocoVal (or, ours, the humanoid's measured plausibility of
              every head, `rollouts`): plausibility (of the heads and the truth), how well it
              orders a sample's heads (head_rank_correlation), ADE per score bin, the LocoVal filter
              (lambda_ sweep) of a predictions file: pred (N, K, T, 2), gt (N, T, 2),
              obs (N, To, 2), optional obs_pose (N, To, 24, 3), fps, optional ids (N,)

The case file and the rollout metrics are documented in common/cases.py and common/rollouts.py.
"""
import dataclasses
import json
import os
import sys
import warnings

import numpy as np
import torch

from common.cases import CasesConfig, build_cases, check_cases
from common.config import load_config, read_yaml, save_config
from common.humanoid import CONTROL_HZ, START_PHASE, InitialStates
from common.io import DataError, atomic_save_npz, atomic_write_text, read_npz, seed_everything
from common.locoval import labeller_mismatch
from common.metrics import (FILTER_RULES, PRIMITIVE_BINS, binned_ade, check_predictions, displacement,
                            locoval_filter, prediction_metrics)
from common.policy import load_policy
from common.rollouts import case_state, rollout, rollout_cases, skill_for, skills, summary
from common.trajectories import HORIZON, mean_speed


# ---------------------------------------------------------------- locomotion rollouts
@dataclasses.dataclass
class LocomotionConfig:
    checkpoint: str = "checkpoints/locomotion.pt"  # the humanoid (train_locomotion.py checkpoint)
    cases: str = "out/cases.npz"     # case file (evaluate.py cases)
    out: str = "out/locomotion_eval.npz"  # per-case metrics .npz (+ .summary.json)
    workers: int = 0                 # rollout processes (0 = one per core)
    film: int = 0                    # render this case to <out>.film.png (-1 = none)
    seed: int = 0                    # random seed
    start_phase: float = START_PHASE  # walk-clip phase [0, 1) of a pose-less case's h0 (null: random per case)


def evaluate_locomotion(cfg):
    """(the checked case file, the rollout metrics of its cases)."""
    cases = check_cases(read_npz(cfg.cases), cfg.cases)
    return cases, rollout_cases(cfg.checkpoint, cases["trajectory"], cases.get("velocity"), cases.get("pose"),
                                cfg.workers, cfg.seed, cfg.start_phase)


def film(cfg, path, frames=6):
    """Render case `cfg.film` with PyBullet's TinyRenderer to a PNG filmstrip."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    policy, ck = load_policy(cfg.checkpoint)
    cases = check_cases(read_npz(cfg.cases), cfg.cases)
    i = cfg.film
    states = InitialStates()
    traj = cases["trajectory"]
    skill_list = skills(policy, ck, states)
    env, policy = skill_for(skill_list, traj[i])
    state = case_state(states, traj, cases.get("velocity"), cases.get("pose"), i, cfg.seed, cfg.start_phase)
    shots, path_xy = [], []
    at = set(np.linspace(0, round(HORIZON * CONTROL_HZ) - 1, frames).astype(int))

    def record(e, k):
        path_xy.append(e.root_xy())
        if k in at:
            pos, _ = e.root()
            view = e.pb.computeViewMatrixFromYawPitchRoll(pos, 3.0, 90, -15, 0, 1, physicsClientId=e.cid)
            proj = e.pb.computeProjectionMatrixFOV(50, 1.0, 0.1, 20, physicsClientId=e.cid)
            img = e.pb.getCameraImage(240, 240, view, proj, renderer=e.pb.ER_TINY_RENDERER,
                                      physicsClientId=e.cid)[2]
            shots.append((k, np.reshape(img, (240, 240, 4))[..., :3]))
    r = rollout(env, policy, state, traj[i], record)
    for _, _, e in skill_list:
        e.close()
    fig, axes = plt.subplots(1, len(shots) + 1, figsize=(2.6 * len(shots) + 4, 3.2),
                             gridspec_kw={"width_ratios": [1] * len(shots) + [1.6]})
    for ax, (k, img) in zip(axes, shots):
        ax.imshow(img); ax.set_title(f"t = {(k + 1) / CONTROL_HZ:.1f} s", fontsize=9); ax.axis("off")
    ax = axes[-1]
    ax.plot(*traj[i].T, "o-", c="tab:blue", ms=3, label="target")
    ax.plot(*np.array(path_xy).T, c="tab:red", label="humanoid root")
    ax.set_aspect("equal", adjustable="datalim"); ax.legend(fontsize=7, loc="best")
    ax.set_title("top view [m]", fontsize=9)
    fig.suptitle(f"case {i}: fell={r['fell']}, mean error {r['mean_error']:.2f} m, "
                 f"plausibility {r['plausibility']:.2f}", fontsize=10)
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=100); plt.close(fig); os.replace(tmp, path)


# ---------------------------------------------------------------- predictions and metrics
@dataclasses.dataclass
class MetricsConfig:
    predictions: str = "out/predictions.npz"   # predictions file (evaluate.py htp, or any predictor's)
    locoval: str = ""                          # LocoVal checkpoint ('' = no plausibility, no filter)
    humanoid: str = "checkpoints/locomotion.pt"  # the humanoid the scores stand for: a warning when
                                               # the LocoVal was labelled by another ('' = no check)
    lambdas: tuple = (0.75, 0.8, 0.85)         # lambda_ sweep of the LocoVal filter
    filter_rule: str = "paper"                 # paper (seed B.4: drop heads scoring < lambda_) | median
                                               # (ours, beside the paper's: drop heads scoring <
                                               # lambda_ x their sample's median head score)
    rollouts: str = ""                         # ours: the humanoid itself as the judge instead of a
                                               # LocoVal: an evaluate.py locomotion output of every
                                               # head in order (evaluate.py cases --source predictions
                                               # --n 0 of this file); what a LocoVal learns to predict
    rollout_label: str = "plausibility"        # the rollouts' measured score used: plausibility (the
                                               # seed's label) | velocity_plausibility (ours)
    true_fps: float = 0.0                      # the recording's real frame rate when the file's
                                               # fps is nominal (ETH/UCY `eth`: 25 / 6; README)
    figures: str = ""                          # folder for the PNG figures ('' = none)
    figure_lambda: float = 0.8                 # the filter drawn in the figures
    samples: int = 6                           # samples drawn in <figures>/samples.png
    out: str = "out/metrics.json"              # the metrics JSON written
    seed: int = 0                    # random seed


def compute_metrics(cfg):
    if cfg.filter_rule not in FILTER_RULES:
        raise DataError(f"metrics: unknown filter_rule '{cfg.filter_rule}' ({', '.join(FILTER_RULES)})")
    if cfg.locoval and cfg.humanoid and (warning := labeller_mismatch(cfg.locoval, cfg.humanoid)):
        print(f"evaluate metrics: {warning}", file=sys.stderr)
    data = check_predictions(read_npz(cfg.predictions), cfg.predictions)
    measured = measured_scores(cfg, data) if cfg.rollouts else None
    out, scores = prediction_metrics(data, cfg.locoval, cfg.lambdas, cfg.true_fps, cfg.filter_rule, measured)
    if cfg.figures:
        prediction_figures(cfg, data, scores)
    return {"predictions": cfg.predictions, **out}


def measured_scores(cfg, data):
    """(N, K) measured plausibility of every head, read from cfg.rollouts: an evaluate.py locomotion
    output whose case file (named in its .config.yaml) is this file's `cases --source predictions --n 0`."""
    if cfg.true_fps:
        raise DataError(f"metrics: {cfg.rollouts}: heads are rolled out at the predictions' fps, not true_fps "
                        f"{cfg.true_fps:g}")
    r = read_npz(cfg.rollouts)
    if cfg.rollout_label not in ("plausibility", "velocity_plausibility") or cfg.rollout_label not in r:
        raise DataError(f"{cfg.rollouts}: no rollout_label '{cfg.rollout_label}' (plausibility or velocity_plausibility "
                        f"of evaluate.py locomotion); found {sorted(r)}")
    cases_path = read_yaml(cfg.rollouts + ".config.yaml").get("cases") if os.path.exists(cfg.rollouts + ".config.yaml") else None
    if not cases_path or not os.path.exists(cases_path):
        raise DataError(f"{cfg.rollouts}: its .config.yaml names no case file that exists ({cases_path}): cannot tell "
                        f"which heads were rolled out")
    rolled = check_cases(read_npz(cases_path), cases_path)["trajectory"]
    heads = build_cases(CasesConfig(source="predictions", data=cfg.predictions, n=0))["trajectory"]   # what it should be
    N, K = data["pred"].shape[:2]
    s = r[cfg.rollout_label]
    if (s.shape != (N * K,) or rolled.shape != heads.shape or heads.shape[0] != N * K
            or not np.allclose(rolled, heads, atol=1e-5)):
        poses = (" (with poses, `cases` leaves out the heads of samples without a last pose: every sample needs one)"
                 if "obs_pose" in data else "")
        raise DataError(f"{cfg.rollouts}: its {len(s)} rollouts of {cases_path} are not the {N} x {K} heads of "
                        f"{cfg.predictions} in order (evaluate.py cases --source predictions --n 0 of it, then evaluate.py "
                        f"locomotion){poses}")
    return s.reshape(N, K).astype(np.float64)


def prediction_figures(cfg, data, scores):
    """PNGs in cfg.figures: per-step error (seed Fig. 9); with a LocoVal also samples with every
    head coloured by plausibility, rejected heads dashed and the last observed skeleton (Figs. 10,
    11, 15, 16), ADE per score bin with counts (Figs. 13, 14) and ADE before / after the filter (Fig. 12)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from common.skeletons import SMPL24_PARENTS
    os.makedirs(cfg.figures, exist_ok=True)
    save = lambda fig, name: (fig.tight_layout(), fig.savefig(os.path.join(cfg.figures, name), dpi=110), plt.close(fig))
    pred, gt, obs = data["pred"].astype(np.float64), data["gt"].astype(np.float64), data["obs"]
    ade, _, err = displacement(pred, gt)
    fps = float(data["fps"])
    fig, ax = plt.subplots(figsize=(5, 3.2))
    steps = np.arange(1, err.shape[-1] + 1)
    ax.bar(steps / fps, err.mean((0, 1)), width=0.8 / fps, label="mean over heads")
    ax.bar(steps / fps, err.min(1).mean(0), width=0.4 / fps, label="best head")
    ax.set_xlabel("future time [s]"); ax.set_ylabel("displacement error [m]"); ax.legend(fontsize=8)
    ax.set_title(f"per-step error, {len(pred)} samples x {pred.shape[1]} heads", fontsize=9)
    save(fig, "per_step_error.png")
    if scores is None:
        return
    lam = cfg.figure_lambda
    keep, _ = locoval_filter(scores, lam)
    fig, ax = plt.subplots(figsize=(5, 3.2))
    bins = binned_ade(scores, ade)
    x = np.arange(len(bins))
    ax.bar(x, [b["ADE"] for b in bins])
    for i, b in enumerate(bins):
        ax.text(i, 0, str(b["count"]), ha="center", va="bottom", fontsize=7, color="w" if b["count"] else "k")
    ax.set_xticks(x, [b["bin"] for b in bins], rotation=45, fontsize=7)
    ax.set_xlabel("LocoVal score of the head"); ax.set_ylabel("ADE [m]"); ax.set_title("ADE per plausibility bin (counts in bars)", fontsize=9)
    save(fig, "ade_by_score.png")
    fig, ax = plt.subplots(figsize=(4.5, 3.4))
    kept_mean = (ade * keep).sum(1) / keep.sum(1)
    ax.boxplot([ade.mean(1), kept_mean], showfliers=False)
    ax.set_xticks([1, 2], ["all heads", f"filtered (lambda_ = {lam:g})"])
    ax.set_ylabel("ADE over heads per sample [m]"); ax.set_title("LocoVal filter", fontsize=9)
    save(fig, "ade_filter_box.png")
    rng = np.random.default_rng(cfg.seed)
    idx = rng.choice(len(pred), min(cfg.samples, len(pred)), replace=False)
    cols = 3
    rows = int(np.ceil(len(idx) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3.8 * rows), squeeze=False)
    cmap = plt.get_cmap("viridis")
    for ax, i in zip(axes.ravel(), idx):
        o = obs[i]
        ax.plot(*o.T, "o-", c="k", ms=3, label="observed")
        ax.plot(*np.r_[o[-1:], gt[i]].T, "o-", c="tab:red", ms=3, label="ground truth")
        for k in np.argsort(scores[i]):
            ax.plot(*np.r_[o[-1:], pred[i, k]].T, "-" if keep[i, k] else "--", c=cmap(scores[i, k]), lw=1)
        if "obs_pose" in data:                      # the last observed skeleton, side view (inset)
            j = data["obs_pose"][i, -1]
            fwd = o[-1] - o[-2]
            fwd = fwd / np.linalg.norm(fwd) if np.linalg.norm(fwd) > 1e-6 else np.array([1.0, 0.0])
            side = np.stack([j[:, :2] @ fwd, j[:, 2]], -1)
            inset = ax.inset_axes([0.0, 0.62, 0.22, 0.38])
            for c, par in enumerate(SMPL24_PARENTS):
                if par >= 0:
                    inset.plot(*np.stack([side[c], side[par]]).T, c="tab:gray", lw=1.2)
            inset.set_aspect("equal"); inset.set_xticks([]); inset.set_yticks([])
            inset.set_title("last pose", fontsize=6, pad=1)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"{data['ids'][i] if 'ids' in data else i}: best score {scores[i].max():.2f}", fontsize=8)
    for ax in axes.ravel()[len(idx):]:
        ax.axis("off")
    axes[0, 0].legend(fontsize=7, loc="lower right")
    fig.colorbar(plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, 1)), ax=axes.ravel().tolist(),
                 label=f"LocoVal score (dashed: rejected at lambda_ = {lam:g})", shrink=0.8)
    fig.savefig(os.path.join(cfg.figures, "samples.png"), dpi=110); plt.close(fig)


@dataclasses.dataclass
class TableConfig:
    metrics: tuple = ()                        # metrics JSON files (evaluate.py metrics, or locomotion's
                                               # .summary.json), one per row
    names: tuple = ()                          # their row names (default: the file names)
    title: str = ""                            # line above the table ('' = none)
    row_label: str = "scene"                   # the first column's name
    kind: str = "filter"                       # filter (per lambda_) | motion (speed, chi-square) | locomotion
    mean: bool = True                          # add the mean over the files
    out: str = "out/table.md"                  # the markdown table written
    seed: int = 0                              # random seed


FILTER_KEYS = ["ADE", "FDE", "minADE", "minFDE", "rejected_ADE", "rejected_FDE", "rejected_share"]
LOCOMOTION_KEYS = ["success_rate", "no_fall_rate", "mean_error_m", "mean_plausibility", "cases"]


def table_rows(r, kind):
    """[(setting, values)] of one metrics file: per filter lambda_ (kind 'filter'), or one row of
    displacement, mean step speed, motion-primitive chi-square and plausibility (kind 'motion'), or
    one row of a locomotion summary (kind 'locomotion')."""
    if kind == "locomotion":
        return [("", [r[k] for k in LOCOMOTION_KEYS])]
    if kind == "motion":
        return [("", [r[k] for k in FILTER_KEYS[:4]] + [r["mean_speed"]["pred"], r["mean_speed"]["gt"]]
                 + [r["chi_square"][k] for k in PRIMITIVE_BINS] + [r.get("plausibility_mean", np.nan)])]
    return [("no filter", [r[k] for k in FILTER_KEYS[:4]] + [np.nan] * 3)] + [
        (f"filter λ={fr['lambda']:g}", [fr[k] for k in FILTER_KEYS]) for fr in r.get("filter", [])] + [
        (f"{rule} filter (ours) λ={fr['lambda']:g}", [fr[k] for k in FILTER_KEYS])   # beside the paper's
        for rule in FILTER_RULES[1:] for fr in r.get(f"filter_{rule}", [])]


def metrics_table(cfg):
    """Markdown of metrics files (evaluate.py metrics). kind 'filter': per name, ADE/FDE and
    minADE/minFDE, then per lambda_ of the filter the same with the filter and the rejected heads'
    ADE/FDE (seed Table 14 shape), then the same for our rule where the files hold it (metrics
    --filter-rule median); kind 'motion': per name, displacement, mean step speed of the
    heads and the ground truth, chi-square of the motion primitives, mean LocoVal score; kind
    'locomotion': per name, success, no fall, mean error and plausibility of rollouts. Files that
    share a name are seeds of one row: mean ± std over them; the `mean` row averages the names per
    seed first (names 'scene: predictor' give one `mean: predictor` row per predictor)."""
    if not cfg.metrics:
        raise DataError("table: give --metrics [a.json, b.json, ...]")
    if cfg.kind not in ("filter", "motion", "locomotion"):
        raise DataError(f"table: unknown kind '{cfg.kind}' (filter, motion, locomotion)")
    rows = []
    for path in cfg.metrics:
        if not os.path.isfile(path):
            raise DataError(f"{path}: metrics file not found")
        with open(path) as f:
            rows.append(json.load(f))
    names = list(cfg.names) or [os.path.basename(p).split(".")[0] for p in cfg.metrics]
    if len(names) != len(rows):
        raise DataError(f"table: {len(names)} names for {len(rows)} metrics files")
    groups, parts = {}, set()                             # name -> [rows of each seed]; per-recording names
    for name, r in zip(names, rows):
        groups.setdefault(name, []).append(table_rows(r, cfg.kind))
        for scene, sub in (r.get("per_scene", {}).items() if cfg.kind == "locomotion" else ()):
            groups.setdefault(f"{name}: {scene}", []).append(table_rows(sub, cfg.kind))   # per recording
            parts.add(f"{name}: {scene}")
    labels = [s for s, _ in next(iter(groups.values()))[0]]
    if any([s for s, _ in f] != labels for g in groups.values() for f in g):
        raise DataError("table: the metrics files were made with different filter lambdas or rules")
    values = {n: np.array([[v for _, v in f] for f in g], float) for n, g in groups.items()}  # (S, rows, cols)
    seeds = {len(v) for v in values.values()}
    if cfg.mean and len(seeds) == 1:                      # per seed, the mean over names; names
        by = {}                                           # 'scene: predictor' average per predictor
        for n, v in values.items():
            if n not in parts:
                by.setdefault(n.split(": ", 1)[1] if ": " in n else "", []).append(v)
        for predictor, vs in by.items():
            if len(vs) > 1:
                values["mean" + (f": {predictor}" if predictor else "")] = np.mean(vs, 0)
    spread = max(len(v) for v in values.values()) > 1
    integer = []
    if cfg.kind == "locomotion":
        head = f"| {cfg.row_label} | success | no fall | mean error [m] | plausibility | cases |"
        percent, integer = [0, 1], [4]
    elif cfg.kind == "motion":
        head = (f"| {cfg.row_label} | ADE | FDE | minADE | minFDE | head speed [m/s] | ground-truth speed [m/s] "
                "| χ² speed | χ² acceleration | χ² heading rate | mean LocoVal score |")
        percent = []
    else:
        head = (f"| {cfg.row_label} | setting | ADE | FDE | minADE | minFDE | rejected ADE | rejected FDE "
                "| rejected heads |")
        percent = [6]
    lines = ([cfg.title, ""] if cfg.title else []) + [head, "|" + " --- |" * head.count(" |")]

    def fmt(m, s, pct=False, whole=False):
        if np.isnan(m):
            return "—"
        k, digits, unit = (100, 1, " %") if pct else (1, 0 if whole else 3, "")
        return f"{k * m:.{digits}f}" + (f" ± {k * s:.{digits}f}" if spread else "") + unit
    with warnings.catch_warnings():                       # all-NaN columns (no rejected heads)
        warnings.simplefilter("ignore", RuntimeWarning)
        for name, v in values.items():
            m, s = np.nanmean(v, 0), np.nanstd(v, 0)      # (rows, cols)
            for i, setting in enumerate(labels):
                cells = [fmt(m[i, j], s[i, j], j in percent, j in integer) for j in range(m.shape[1])]
                lines.append(f"| {name} | " + (f"{setting} | " if setting else "") + " | ".join(cells) + " |")
    if spread:
        lines += ["", f"Mean ± std over {'/'.join(str(n) for n in sorted(seeds))} seeds per row."]
    return "\n".join(lines) + "\n"


@dataclasses.dataclass
class HTPConfig:
    checkpoint: str = "out/htp.pt"             # train_htp.py checkpoint
    data: str = ""                             # '' = the data the checkpoint was trained on
    split: str = "test"                        # the split predicted (train | val | test)
    windows: int = 0                           # a random subset of this many of the split's windows (0 = all)
    out: str = "out/predictions.npz"           # the predictions file written
    seed: int = 0                    # random seed (the subset)


def htp_predictions(cfg):
    """A predictions file of a train_htp.py checkpoint on one split of its (or other) data."""
    from common.htp import load_htp, load_windows, predict
    model, ck = load_htp(cfg.checkpoint)
    c = ck["config"]
    w = load_windows(cfg.data or c["data"], cfg.split, c["obs_len"], c["pred_len"], c["fps"], c["format"])
    if 0 < cfg.windows < len(w["obs"]):
        keep = np.sort(np.random.default_rng(cfg.seed).choice(len(w["obs"]), cfg.windows, replace=False))
        w = {k: v[keep] if np.ndim(v) else v for k, v in w.items()}
    seen = slice(-c["obs_frames"], None)                       # what the predictor saw
    out = {"pred": predict(model, w, c["obs_frames"]), "gt": w["pred"], "obs": w["obs"][:, seen],
           "fps": np.float64(c["fps"]),
           "ids": np.array([f"{s}/{p}/{f}" for s, p, f in zip(w["scene"], w["person"], w["start_frame"])])}
    if "obs_pose" in w:
        out["obs_pose"] = w["obs_pose"][:, seen]
    return out


@dataclasses.dataclass
class ScoreConfig:
    checkpoint: str = "checkpoints/locoval_traj_vel.pt"  # LocoVal checkpoint (train_locoval.py)
    humanoid: str = "checkpoints/locomotion.pt"  # the humanoid the scores stand for: a warning when
                                     # the LocoVal was labelled by another ('' = no check)
    cases: str = "out/cases.npz"     # case file (evaluate.py cases)
    out: str = "out/scores.npz"      # plausibility (N,) of each case
    seed: int = 0                    # random seed


def score_cases(cfg):
    """plausibility (N,) of every case by the LocoVal; its variant says which inputs it needs."""
    from common.locoval import load_locoval
    model = load_locoval(cfg.checkpoint)
    if cfg.humanoid and (warning := labeller_mismatch(cfg.checkpoint, cfg.humanoid)):
        print(f"evaluate score: {warning}", file=sys.stderr)
    cases = check_cases(read_npz(cfg.cases), cfg.cases)
    need = {"traj_vel": ["velocity"], "traj_vel_pose": ["velocity", "pose"]}.get(model.variant, [])
    missing = [k for k in need if k not in cases]
    if missing:
        raise DataError(f"{cfg.cases}: the '{model.variant}' LocoVal needs {missing}, which the case file lacks")
    t = lambda k: torch.as_tensor(cases[k], dtype=torch.float32) if k in cases else None
    with torch.no_grad():
        p = model(t("trajectory"), t("velocity") if need else None, t("pose") if "pose" in need else None)
    return {"plausibility": p.numpy()}


# ---------------------------------------------------------------- main
def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    subs = {"cases": CasesConfig, "locomotion": LocomotionConfig, "score": ScoreConfig,
            "metrics": MetricsConfig, "htp": HTPConfig, "table": TableConfig}
    usage = f"usage: python evaluate.py {{{','.join(subs)}}} [--key value ...]"
    if argv[:1] in (["-h"], ["--help"]):
        print(f"{usage}\n\n{__doc__}")
        raise SystemExit(0)
    if not argv:
        raise SystemExit(f"{usage}\nevaluate: error: give a subcommand (--help lists them)")
    if argv[0] not in subs:
        raise SystemExit(f"{usage}\nevaluate: error: unknown subcommand '{argv[0]}'")
    sub, rest = argv[0], argv[1:]
    lines = __doc__.splitlines()                       # the subcommand's lines of the docstring above
    at = next(i for i, line in enumerate(lines) if line.split()[:1] == [sub])
    what = lines[at].split(None, 1)[1]
    for line in lines[at + 1:]:
        if not line.startswith(" " * 14):
            break
        what += " " + line.strip()
    cfg = load_config(subs[sub], rest, f"evaluate.py {sub}: {what}", f"configs/evaluate_{sub}.yaml")
    seed_everything(cfg.seed)
    if sub == "cases":
        out = build_cases(cfg)
        atomic_save_npz(cfg.out, **out)
        save_config(cfg, cfg.out)
        t = out["trajectory"]
        speeds = np.array([mean_speed(x) for x in t])
        print(f"evaluate cases: {len(t)} cases ({cfg.source}) -> {cfg.out}; mean speed "
              f"{speeds.mean():.2f} m/s (5-95 %: {np.percentile(speeds, 5):.2f}-{np.percentile(speeds, 95):.2f})")
        return out
    if sub == "metrics":
        out = compute_metrics(cfg)
        atomic_write_text(cfg.out, json.dumps(out, indent=1))
        save_config(cfg, cfg.out)
        print(f"evaluate metrics: {out['samples']} samples x {out['heads']} heads: ADE {out['ADE']:.3f} "
              f"FDE {out['FDE']:.3f} minADE {out['minADE']:.3f} minFDE {out['minFDE']:.3f}")
        for rule in FILTER_RULES:
            for r in out.get("filter" if rule == "paper" else f"filter_{rule}", []):
                print(f"  LocoVal filter{'' if rule == 'paper' else f' ({rule}, ours)'} lambda {r['lambda']:.2f}: "
                      f"ADE {r['ADE']:.3f} FDE {r['FDE']:.3f} minADE {r['minADE']:.3f} minFDE {r['minFDE']:.3f}; "
                      f"rejected {r['rejected_heads']} heads (ADE {r['rejected_ADE']:.3f}, FDE {r['rejected_FDE']:.3f})")
        return out
    if sub == "table":
        out = metrics_table(cfg)
        atomic_write_text(cfg.out, out)
        save_config(cfg, cfg.out)
        print(out)
        return out
    if sub == "htp":
        out = htp_predictions(cfg)
        atomic_save_npz(cfg.out, **out)
        save_config(cfg, cfg.out)
        print(f"evaluate htp: {out['pred'].shape[0]} windows x {out['pred'].shape[1]} heads -> {cfg.out}")
        return out
    if sub == "score":
        out = score_cases(cfg)
        atomic_save_npz(cfg.out, **out)
        save_config(cfg, cfg.out)
        print(f"evaluate score: {len(out['plausibility'])} cases, mean plausibility "
              f"{out['plausibility'].mean():.3f} -> {cfg.out}")
        return out
    cases, out = evaluate_locomotion(cfg)
    atomic_save_npz(cfg.out, **out)
    s = {"checkpoint": cfg.checkpoint, "case_file": cfg.cases, **summary(out)}
    scene = cases.get("scene")
    if scene is not None:                                  # real futures: per recording too
        s["per_scene"] = {str(n): summary({k: v[scene == n] for k, v in out.items()}) for n in np.unique(scene)}
    atomic_write_text(cfg.out + ".summary.json", json.dumps(s, indent=1))
    save_config(cfg, cfg.out)
    if cfg.film >= 0:
        film(cfg, cfg.out + ".film.png")
    print(f"evaluate locomotion: {s['cases']} cases of {cfg.cases}: success {100 * s['success_rate']:.1f} %, "
          f"no fall {100 * s['no_fall_rate']:.1f} %, mean error {s['mean_error_m']:.2f} m, "
          f"mean plausibility {s['mean_plausibility']:.2f} -> {cfg.out}")
    return s


if __name__ == "__main__":
    try:
        main()
    except DataError as e:
        raise SystemExit(f"evaluate: error: {e}")
