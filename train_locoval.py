"""Stage 1b (seed A.2): learn the LocoVal function from rollouts of the frozen humanoid.

Reads   the locomotion policy (checkpoints/locomotion.pt); optionally real train-split paths
        (`real_paths`: tracks/poses .npz or an ETH/UCY folder) and converted poses (`poses`).
Writes  <cache>                 labelled pairs (tau_f, v_root0, j0, source, and per start the
                                plausibility, fell, mean_error...), recording the policy
                                checkpoint that labelled them
        <out_dir>/locoval_<variant>.pt   one checkpoint per variant (best validation loss)
        <out_dir>/locoval_<variant>.pt.csv  per-epoch log;  <out_dir>/locoval_report.json
        <out_dir>/locoval_calibration.png, locoval_speed_turn.png

Pairs (h0, tau_f): j0 is a frame of any shipped clip (walk, run, turns; all phases) or a converted
dataset pose, turned to a random heading; v_root0 is the clip's root velocity scaled by 0.5-1.5,
or a random velocity (0-3 m/s, within 45 deg of the facing); tau_f is generated (common/
trajectories.py) either from v_root0 (speed and direction) or with no alignment to it at all (as
the seed), or is a real train-split future. Test-split paths are never used. Each pair is labelled
by rollouts of the frozen policy (evaluate.py locomotion): the measured plausibility
    p = (1/S) sum_s exp(-2 d_s^2), d_s := inf after a fall,
twice: started from j0 (the labels of the pose variant) and from the start common/rollouts.py gives a
case without a pose, the walk clip at its start phase with v_root0 (`nopose_` labels, those of
the variants that do not see j0: they predict what `evaluate.py locomotion` measures on data
without poses).
The LocoVal (common/locoval.py) is trained on canonicalised inputs with the binary cross-entropy
to the soft label p, AdamW lr 1e-3 with cosine annealing (seed A.2); a validation split is drawn
within each source and the best epoch is kept. `ensemble: N` trains N networks per variant
(seeds seed ... seed + N - 1) into one checkpoint that scores their mean (common/locoval.py).
"""
import dataclasses
import hashlib
import json
import os

import numpy as np
import torch
from tqdm import tqdm

from common.cases import RECORDING_ROLES, CasesConfig, build_cases, check_cases, role_futures
from common.config import load_config, save_config
from common.humanoid import InitialStates
from common.io import DataError, atomic_save_npz, atomic_torch_save, atomic_write_text, file_digest, read_npz, seed_everything
from common.locoval import VARIANTS, LocoVal, LocoValEnsemble
from common.metrics import SCORE_BINS, score_bin
from common.policy import load_policy
from common.rollouts import rollout_cases
from common.schema import load
from common.kinematics import axis_rotation
from common.skeletons import heading_aligned
from common.trajectories import FPS, POINTS, GeneratorConfig, generate, rotate_xy, sideways, zigzag
from common.windows import real_futures


@dataclasses.dataclass
class Config:
    policy: str = "checkpoints/locomotion.pt"  # the humanoid whose rollouts label the pairs
    cache: str = "out/locoval_pairs.npz"  # labelled pairs, reused while policy and settings match (up to n_pairs / n_test; more: only the new ones labelled)
    out_dir: str = "out/locoval"     # folder of locoval_<variant>.pt, the report and figures
    variants: tuple = VARIANTS       # inputs: traj (tau_f), traj_vel (+ v_root0), traj_vel_pose (+ j0)
    label: str = "plausibility"      # the measured score learned: plausibility (the seed's) |
                                     # velocity_plausibility (ours: x the velocity match; common/rollouts.py)
    n_pairs: int = 12000             # labelled pairs for training + validation
    n_test: int = 2000               # held-out pairs (other seed), never trained on
    p_real: float = 0.3              # share of tau_f from real_paths (when given)
    p_unaligned: float = 0.5         # share of generated tau_f with no alignment to v_root0
    p_jagged: float = 0.0            # share of tau_f made jagged (zigzag / jitter / x2-4 speed):
                                     # hard negatives an EmLoco-trained predictor would otherwise exploit
    p_dataset_pose: float = 0.5      # share of j0 from `poses` (when given)
    real_paths: tuple = ()           # tracks/poses .npz files or ETH/UCY folders/files (train split)
    eth_ucy_train: bool = False      # also the futures of the ETH/UCY training recordings, whole
                                     # (common/cases.py RECORDING_ROLES['train']), read from eth_ucy
    hard_cases: tuple = ()           # case files (e.g. an EmLoco predictor's train-split heads,
                                     # `evaluate.py cases --source predictions`): labelled by
                                     # rollouts too (cached per file) and added to the training
                                     # pairs (source 'hard')
    poses: str = ""                  # converted poses .npz: j0 also from its train-split poses
    workers: int = 0                 # rollout processes (0 = one per core)
    hidden: tuple = (256, 256)       # MLP hidden layer sizes
    ensemble: int = 1                # networks per variant (seeds seed, seed + 1, ...), scored by
                                     # their mean: harder for an EmLoco predictor to exploit
    lr: float = 1e-3                 # AdamW learning rate (the seed's)
    weight_decay: float = 1e-4       # AdamW weight decay
    epochs: int = 150                # passes over the training pairs
    batch: int = 256                 # pairs per step
    val_fraction: float = 0.1        # share of the n_pairs kept for validation (best epoch)
    eth_ucy: str = ""                # ETH/UCY root: score real futures vs impossible edits (report)
    eth_role: str = "val"            # ... of the recordings with this role (RECORDING_ROLES): val
                                     # while choosing, test once for the final report
    seed: int = 0                    # random seed (pairs, rollouts, initialisation)


# ---------------------------------------------------------------- pairs
def sample_pairs(n, rng, cfg, states, real=None, poses=None):
    """n unlabelled pairs: tau_f (n, 13, 2), v_root0 (n, 2), j0 (n, 24, 3), source (n,)."""
    gen = GeneratorConfig()
    out = {k: [] for k in ("traj", "vel", "pose", "source")}
    for _ in range(n):
        if poses is not None and rng.uniform() < cfg.p_dataset_pose:
            j, clip_v = poses[rng.integers(len(poses))], None        # facing +x
        else:
            k = rng.integers(len(states.keys))
            j, clip_v = states.poses[k], states.velocities[k]
        if clip_v is not None and rng.uniform() < 0.5:
            v = clip_v * rng.uniform(0.5, 1.5)
        else:
            a = rng.uniform(-np.pi / 4, np.pi / 4)
            v = rng.uniform(0, 3) * np.array([np.cos(a), np.sin(a)])
        if real is not None and rng.uniform() < cfg.p_real:
            tr, src = rotate_xy(real[rng.integers(len(real))], rng.uniform(-np.pi, np.pi)), "real"
        elif rng.uniform() < cfg.p_unaligned:
            tr, src = generate(rng, gen), "generator_unaligned"
        else:
            tr, src = generate(rng, gen, v0=np.linalg.norm(v), heading0=np.arctan2(v[1], v[0])), "generator"
        if rng.uniform() < cfg.p_jagged:
            tr, src = jagged(tr, rng), "jagged"
        yaw = rng.uniform(-np.pi, np.pi)                            # the whole pair to a random heading
        out["traj"].append(rotate_xy(tr, yaw))
        out["vel"].append(rotate_xy(v, yaw))
        out["pose"].append(j @ axis_rotation("z", yaw).T)
        out["source"].append(src)
    return (np.array(out["traj"]), np.array(out["vel"]), np.array(out["pose"], np.float32),
            np.array(out["source"]))


def jagged(tr, rng):
    """A path (13, 2) made jagged one of three ways (labelled by rollouts like any other pair):
    alternating sideways offsets of 0.3-2 m, per-point jitter of 0.2-1 m, or 2-4 times its speed."""
    kind = rng.integers(3)
    if kind == 0:
        return zigzag(tr, sideways(tr), rng.uniform(0.3, 2.0))
    if kind == 1:
        return tr + np.r_[np.zeros((1, 2)), rng.normal(0, rng.uniform(0.2, 1.0), (POINTS - 1, 2))]
    return tr[:1] + rng.uniform(2, 4) * (tr - tr[:1])


def policy_id(path):
    """'<path> sha256:<digest> iteration <i>' of a policy file, the path relative to the project
    (the working folder) when it lies inside it: no machine's absolute path in a checkpoint."""
    _, ck = load_policy(path)
    rel = os.path.relpath(path)
    return f"{path if rel.startswith('..') else rel} sha256:{file_digest(path)} iteration {ck.get('iteration')}"


def same_policy(a, b):
    """Two policy ids name the same weights: the same sha256 and iteration (the path may differ,
    e.g. another checkout or a renamed file)."""
    weights = lambda pid: str(pid).partition(" sha256:")[2]
    return weights(a) != "" and weights(a) == weights(b)


def label_prefix(variant):
    """The labels a variant learns: the rollouts from j0 for the pose variant, else the rollouts
    from the pose-less start (the variant cannot see j0)."""
    return "" if variant == "traj_vel_pose" else "nopose_"


def rollout_labels(cfg, traj, vel, pose, seed):
    """Both label sets of pairs: rollouts started from j0 and (keys prefixed `nopose_`) from the
    pose-less start."""
    labels = rollout_cases(cfg.policy, traj, vel, pose, cfg.workers, seed)
    free = rollout_cases(cfg.policy, traj, vel, None, cfg.workers, seed)
    return {**labels, **{f"nopose_{k}": v for k, v in free.items()}}


def splits(cfg):
    """(name, pairs, seed) of the training and held-out pairs: the seed samples and labels them."""
    return (("train", cfg.n_pairs, cfg.seed), ("test", cfg.n_test, cfg.seed + 1_000_000))


LABELS = ("plausibility", "velocity_plausibility")   # the measured scores a LocoVal can learn
SAMPLING = ("n_pairs", "n_test", "p_real", "p_unaligned", "p_jagged", "p_dataset_pose", "real_paths",
            "eth_ucy_train", "poses", "seed")     # the settings the pairs are drawn with (cache check; the
                                                  # files are named, not hashed: a remade file is not seen)


INPUTS = ("traj", "vel", "pose", "source")        # a split's pair arrays in the cache; the rest are its labels


def build_cache(cfg):
    """Sample and label the training and held-out pairs, or reuse the cache if the same policy
    labelled it from pairs drawn with the same settings but their numbers. Pairs are drawn one
    after another, so a cache's pairs are the first of a longer draw: per split, a cache of more
    pairs is read up to n (the file kept whole), one of fewer keeps its labels and only the rest are
    rolled out. A cache of other settings or another policy is not overwritten: a DataError."""
    pid = policy_id(cfg.policy)
    settings = lambda **kw: json.dumps({k: kw.get(k, getattr(cfg, k)) for k in SAMPLING + ("eth_ucy",) * cfg.eth_ucy_train},
                                       sort_keys=True)
    old = read_npz(cfg.cache) if os.path.exists(cfg.cache) else {}
    n_old = {name: len(old.get(f"{name}_traj", ())) for name, _, _ in splits(cfg)}   # pairs labelled in the cache
    if old and not (same_policy(old.get("policy"), pid)
                    and str(old.get("sampling")) == settings(n_pairs=n_old["train"], n_test=n_old["test"])):
        raise DataError(f"{cfg.cache}: pairs labelled by {old.get('policy')} with other settings than these "
                        f"({pid}); name another --cache, or delete it to relabel")
    if old and not all(f"{s}_{p}{k}" in old for s in n_old for p in ("", "nopose_") for k in LABELS):
        print(f"train_locoval: {cfg.cache} lacks labels of this version: relabelling its pairs")
        old, n_old = {}, dict.fromkeys(n_old, 0)
    grow = any(n_old[name] < n for name, n, _ in splits(cfg))      # some pairs to draw and roll out
    real = poses = states = None
    if grow:
        states = InitialStates()
        real = [real_futures(cfg.real_paths, POINTS)] if cfg.real_paths else []
        if cfg.eth_ucy_train:
            t = role_futures(cfg.eth_ucy, "train")["trajectory"]         # (N, 13, 2)
            real.append(t - t[:, :1])
        real = np.concatenate(real) if real else None
        if cfg.poses:
            d = load(cfg.poses, "poses")
            keep = d["pose_valid"] & (d["split"] == "train")
            poses = heading_aligned(d["pose"][keep].astype(np.float64))
    kept, data = {}, {"policy": np.asarray(old.get("policy", pid)), "sampling": np.asarray(settings())}
    for name, n, seed in splits(cfg):
        m = n_old[name]
        split = {k: v for k, v in old.items() if k.startswith(f"{name}_")}
        if m >= n:
            print(f"train_locoval: {name}: the first {n} of the {m} labelled pairs of {cfg.cache} ({pid})")
        else:
            traj, vel, pose, source = sample_pairs(n, np.random.default_rng(seed), cfg, states, real, poses)
            if m and not all(np.array_equal(old[f"{name}_{k}"], v[:m]) for k, v in
                             zip(INPUTS, (traj, vel, pose, source))):
                raise DataError(f"{cfg.cache}: its {name} pairs are not the first of this draw (were the files "
                                f"of real_paths or poses remade?): delete it to relabel")
            print(f"train_locoval: {name}: {m} of {n} pairs labelled in {cfg.cache}, rolling out the rest ({pid})")
            new = rollout_labels(cfg, traj[m:], vel[m:], pose[m:], seed)   # a label depends on its pair only
            split = {f"{name}_traj": traj, f"{name}_vel": vel, f"{name}_pose": pose, f"{name}_source": source,
                     **{f"{name}_{k}": np.concatenate([split[f"{name}_{k}"], v]) if m else v for k, v in new.items()}}
        kept.update(split)                                   # the file: each split's longer draw
        data.update({k: v[:n] for k, v in split.items()})
    if grow:
        n_kept = {name: len(kept[f"{name}_traj"]) for name, _, _ in splits(cfg)}
        atomic_save_npz(cfg.cache, policy=np.asarray(pid), sampling=np.asarray(
            settings(n_pairs=n_kept["train"], n_test=n_kept["test"])), **kept)
    return data


def label_hard_cases(cfg, path, policy):
    """Rollout labels of one hard case file, cached as <cache stem>_hard_<sha of its arrays>.npz
    (recording the policy), so adding a file to `hard_cases` labels only that file."""
    c = check_cases(read_npz(path), path)
    if "velocity" not in c or "pose" not in c:
        raise DataError(f"{path}: hard cases need 'velocity' and 'pose' (the pose LocoVal's inputs)")
    traj, vel, pose = c["trajectory"], c["velocity"], c["pose"]
    digest = hashlib.sha256(b"".join(np.ascontiguousarray(a, np.float64).tobytes() for a in (traj, vel, pose)))
    cache = f"{os.path.splitext(cfg.cache)[0]}_hard_{digest.hexdigest()[:16]}.npz"
    hard = read_npz(cache) if os.path.exists(cache) else {}
    if not same_policy(hard.get("policy"), policy) or "nopose_velocity_plausibility" not in hard:
        hard = {"policy": np.asarray(policy), "traj": traj, "vel": vel, "pose": pose,
                **rollout_labels(cfg, traj, vel, pose, cfg.seed + 2_000_000)}
        atomic_save_npz(cache, **hard)
    print(f"train_locoval: {len(traj)} hard cases of {path} ({cache}), success rate {hard['success'].mean():.3f}")
    return hard


def add_hard_cases(cfg, data):
    """Append the labelled hard cases to the training pairs as source 'hard'."""
    data = dict(data)
    for path in cfg.hard_cases:
        hard = label_hard_cases(cfg, path, str(data["policy"]))
        for k, v in hard.items():
            if k != "policy":
                data[f"train_{k}"] = np.concatenate([data[f"train_{k}"], np.asarray(v).astype(data[f"train_{k}"].dtype)])
        data["train_source"] = np.concatenate([data["train_source"], np.full(len(hard["traj"]), "hard")])
    return data


# ---------------------------------------------------------------- metrics
def spearman(a, b):
    ra, rb = np.argsort(np.argsort(a)), np.argsort(np.argsort(b))
    return float(np.corrcoef(ra, rb)[0, 1])


def roc_auc(score, positive):
    """Probability that a positive scores above a negative (ties count half)."""
    pos, neg = score[positive], score[~positive]
    if len(pos) == 0 or len(neg) == 0:
        return float("nan")
    order = np.argsort(np.concatenate([pos, neg]), kind="mergesort")
    ranks = np.empty(len(order)); ranks[order] = np.arange(1, len(order) + 1)
    allv = np.concatenate([pos, neg])
    for v in np.unique(allv):                        # average ranks of ties
        m = allv == v
        ranks[m] = ranks[m].mean()
    return float((ranks[:len(pos)].sum() - len(pos) * (len(pos) + 1) / 2) / (len(pos) * len(neg)))


def impossible_edits(traj, rng):
    """Physically impossible versions of real futures (N, 13, 2): x3 speed, a 3 m teleport, a
    reversal at full speed half way, a +-1 m zigzag every 0.4 s (IMPOSSIBLE), and two subtler
    ones an EmLoco predictor's heads drift to: a +-0.3 m zigzag (jitter) and x2 speed."""
    start, disp = traj[:, :1], traj - traj[:, :1]
    k = rng.integers(2, 11, size=len(traj))
    teleport = traj.copy()
    for i, j in enumerate(k):
        a = rng.uniform(0, 2 * np.pi)
        teleport[i, j:] += 3.0 * np.array([np.cos(a), np.sin(a)])
    rev = traj.copy()
    rev[:, 7:] = traj[:, 6:7] - (traj[:, 7:] - traj[:, 6:7]) * 2
    side = sideways(traj)
    return {"x3_speed": start + 3 * disp, "teleport": teleport, "reversal": rev, "zigzag": zigzag(traj, side),
            "zigzag_0.3m": zigzag(traj, side, 0.3), "x2_speed": start + 2 * disp}


IMPOSSIBLE = ("x3_speed", "teleport", "reversal", "zigzag")     # the edits of the AUC 'all'


def eth_edit_test(cfg, model):
    """AUC of the LocoVal separating real ETH/UCY futures of the `eth_role` recordings from
    impossible edits of them."""
    case_cfg = CasesConfig(source="eth_ucy", data=cfg.eth_ucy, role=cfg.eth_role, max_per_scene=500, seed=cfg.seed)
    cases = build_cases(case_cfg)
    traj, vel = cases["trajectory"], cases["velocity"]
    moving = np.linalg.norm(traj[:, -1] - traj[:, 0], axis=-1) > 1.0     # edits of standing are moot
    traj, vel = traj[moving], vel[moving]
    score = lambda t, v: model(torch.as_tensor(t, dtype=torch.float32), torch.as_tensor(v, dtype=torch.float32)).detach().numpy()
    real = score(traj, vel)
    out = {"real_futures": int(len(real)), "real_mean_score": float(real.mean()), "auc": {}, "mean_score": {}}
    auc = lambda fake: roc_auc(np.r_[real, fake], np.r_[np.ones(len(real), bool), np.zeros(len(fake), bool)])
    fakes = {name: score(t, vel) for name, t in impossible_edits(traj, np.random.default_rng(cfg.seed)).items()}
    for name, fake in fakes.items():
        out["auc"][name], out["mean_score"][name] = auc(fake), float(fake.mean())
    out["auc"]["all"] = auc(np.concatenate([fakes[k] for k in IMPOSSIBLE]))
    return out


# ---------------------------------------------------------------- training
def tensors(data, split, variant, label="plausibility", idx=None):
    """A split's inputs and the variant's label `label` (as "plausibility")."""
    t = {k: torch.as_tensor(data[f"{split}_{k}"], dtype=torch.float32) for k in ("traj", "vel", "pose")}
    t["plausibility"] = torch.as_tensor(data[f"{split}_{label_prefix(variant)}{label}"], dtype=torch.float32)
    return t if idx is None else {k: v[idx] for k, v in t.items()}


def train_variant(cfg, variant, data, train_idx, val_idx):
    torch.manual_seed(cfg.seed)
    model = LocoVal(variant, cfg.hidden)
    tr, va = (tensors(data, "train", variant, cfg.label, idx) for idx in (train_idx, val_idx))
    with torch.no_grad():
        f = model.features(tr["traj"], tr["vel"], tr["pose"])
        model.mean.copy_(f.mean(0)); model.std.copy_(f.std(0).clamp_min(1e-3))
    opt = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, cfg.epochs)
    bce = torch.nn.functional.binary_cross_entropy_with_logits
    gen = torch.Generator().manual_seed(cfg.seed)
    best, best_state, rows = float("inf"), None, []
    for epoch in tqdm(range(cfg.epochs), desc=f"LocoVal {variant}"):
        model.train()
        for idx in torch.randperm(len(tr["traj"]), generator=gen).split(cfg.batch):
            loss = bce(model.logits(tr["traj"][idx], tr["vel"][idx], tr["pose"][idx]), tr["plausibility"][idx])
            opt.zero_grad(); loss.backward(); opt.step()
        sched.step()
        model.eval()
        with torch.no_grad():
            val = bce(model.logits(va["traj"], va["vel"], va["pose"]), va["plausibility"]).item()
        rows.append(f"{epoch + 1},{loss.item():.6f},{val:.6f}")
        if val < best:
            best, best_state = val, {k: v.clone() for k, v in model.state_dict().items()}
    model.load_state_dict(best_state)
    return model.eval(), best, rows


def predict(model, data, split):
    t = tensors(data, split, model.variant)
    with torch.no_grad():
        return model(t["traj"], t["vel"], t["pose"]).numpy()


# ---------------------------------------------------------------- figures
def figures(cfg, models, data, states):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(4.5, 4.5))
    bins = range(len(SCORE_BINS) - 1)
    for variant, model in models.items():
        p, y = predict(model, data, "test"), data[f"test_{label_prefix(variant)}{cfg.label}"]
        k = score_bin(p)
        xs = [p[k == b].mean() for b in bins if (k == b).any()]
        ys = [y[k == b].mean() for b in bins if (k == b).any()]
        ax.plot(xs, ys, "o-", label=variant)
    ax.plot([0, 1], [0, 1], "k--", lw=0.8)
    ax.set_xlabel("predicted plausibility (bin mean)"); ax.set_ylabel("measured plausibility")
    ax.set_title(f"LocoVal calibration, {len(y)} held-out pairs (each variant's labels)", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout(); fig.savefig(os.path.join(cfg.out_dir, "locoval_calibration.png"), dpi=110); plt.close(fig)

    # a straight walker: walk-clip pose and velocity along +x; paths of given speed / turn rate
    k = [i for i, (n, _) in enumerate(states.keys) if n == "humanoid3d_walk.txt"][0]
    j0 = torch.as_tensor(states.poses[k], dtype=torch.float32)[None]
    t = np.arange(POINTS) / FPS
    speeds = np.linspace(0, 5, 41)
    rates = np.linspace(0, 120, 41)
    def scores(paths, v):
        tau = torch.as_tensor(np.array(paths), dtype=torch.float32)
        vv = torch.as_tensor(np.array(v), dtype=torch.float32)
        with torch.no_grad():
            return {n: m(tau, vv, j0.expand(len(tau), 24, 3)).numpy() for n, m in models.items()}
    by_speed = scores([np.stack([s * t, 0 * t], -1) for s in speeds], [[s, 0.0] for s in speeds])
    arcs = []
    for r in np.deg2rad(rates):
        yaw = r * t
        step = 1.2 / FPS * np.stack([np.cos(yaw[:-1]), np.sin(yaw[:-1])], -1)
        arcs.append(np.concatenate([[[0.0, 0.0]], np.cumsum(step, 0)]))
    by_turn = scores(arcs, [[1.2, 0.0]] * len(rates))
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for n in models:
        axes[0].plot(speeds, by_speed[n], label=n); axes[1].plot(rates, by_turn[n], label=n)
    axes[0].set_xlabel("path speed [m/s] (v_root0 the same)"); axes[1].set_xlabel("turn rate [deg/s] at 1.2 m/s")
    for ax in axes:
        ax.set_ylabel("LocoVal score"); ax.set_ylim(0, 1); ax.legend(fontsize=8)
    fig.suptitle("LocoVal of a straight walker (walk-clip pose)", fontsize=10)
    fig.tight_layout(); fig.savefig(os.path.join(cfg.out_dir, "locoval_speed_turn.png"), dpi=110); plt.close(fig)


# ---------------------------------------------------------------- main
def main(argv=None):
    cfg = load_config(Config, argv, __doc__.splitlines()[0], "configs/train_locoval.yaml")
    seed_everything(cfg.seed)
    if cfg.ensemble < 1:
        raise DataError(f"ensemble {cfg.ensemble}: needs at least one network per variant")
    if cfg.label not in LABELS:
        raise DataError(f"label '{cfg.label}': expected one of {list(LABELS)}")
    if cfg.eth_ucy and cfg.eth_role not in RECORDING_ROLES:
        raise DataError(f"eth_role '{cfg.eth_role}': expected one of {list(RECORDING_ROLES)}")
    bad = set(cfg.variants) - set(VARIANTS)
    if bad:
        raise DataError(f"unknown LocoVal variant(s) {sorted(bad)}; known: {list(VARIANTS)}")
    data = add_hard_cases(cfg, build_cache(cfg))
    source = data["train_source"]
    rng = np.random.default_rng(cfg.seed)
    val_mask = np.zeros(len(source), bool)
    for s in np.unique(source):                     # validation split within each source
        idx = np.flatnonzero(source == s)
        val_mask[rng.choice(idx, max(1, int(cfg.val_fraction * len(idx))), replace=False)] = True
    train_idx, val_idx = np.flatnonzero(~val_mask), np.flatnonzero(val_mask)
    os.makedirs(cfg.out_dir, exist_ok=True)
    report = {"policy": str(data["policy"]), "label": cfg.label, "pairs": int(len(source)), "test_pairs": int(len(data["test_traj"])),
              "label_success_rate": float(data["train_success"].mean()),
              "nopose_label_success_rate": float(data["train_nopose_success"].mean()), "variants": {}}
    models = {}
    for variant in cfg.variants:
        y, success = (data[f"test_{label_prefix(variant)}{k}"] for k in (cfg.label, "success"))
        if cfg.ensemble == 1:
            model, best, rows = train_variant(cfg, variant, data, train_idx, val_idx)
            weights, header = {"model": model.state_dict()}, "epoch,train_bce,val_bce"
        else:                                       # members differ by seed (init, batch order)
            members, rows = [], []
            for i in range(cfg.ensemble):
                member, _, member_rows = train_variant(dataclasses.replace(cfg, seed=cfg.seed + i), variant,
                                                       data, train_idx, val_idx)
                members.append(member); rows += [f"{i},{r}" for r in member_rows]
            model = LocoValEnsemble(members).eval()
            va = tensors(data, "train", variant, cfg.label, val_idx)
            with torch.no_grad():
                best = torch.nn.functional.binary_cross_entropy(
                    model(va["traj"], va["vel"], va["pose"]), va["plausibility"]).item()
            weights, header = {"members": [m.state_dict() for m in members]}, "member,epoch,train_bce,val_bce"
        p = predict(model, data, "test")
        m = {"val_bce": best, "test_spearman": spearman(p, y), "test_auc_success": roc_auc(p, success),
             "test_mae": float(np.abs(p - y).mean())}
        report["variants"][variant] = m
        path = os.path.join(cfg.out_dir, f"locoval_{variant}.pt")
        atomic_torch_save({"kind": "locoval", "variant": variant, "hidden": list(cfg.hidden), **weights,
                           "policy": str(data["policy"]), "config": dataclasses.asdict(cfg), "metrics": m}, path)
        atomic_write_text(path + ".csv", header + "\n" + "\n".join(rows) + "\n")
        save_config(cfg, path)
        models[variant] = model
        print(f"  {variant}: held-out Spearman {m['test_spearman']:.3f}, AUC(success) "
              f"{m['test_auc_success']:.3f}, MAE {m['test_mae']:.3f} -> {path}")
    if cfg.eth_ucy and "traj_vel" in models:
        report["eth_ucy_real_vs_impossible"] = {"role": cfg.eth_role, **eth_edit_test(cfg, models["traj_vel"])}
        e = report["eth_ucy_real_vs_impossible"]
        print(f"  ETH/UCY {cfg.eth_role} futures vs impossible edits (traj_vel): AUC {e['auc']['all']:.3f}, "
              f"real mean score {e['real_mean_score']:.3f}")
    figures(cfg, models, data, InitialStates())
    atomic_write_text(os.path.join(cfg.out_dir, "locoval_report.json"), json.dumps(report, indent=1))
    atomic_write_text(os.path.join(cfg.out_dir, "locoval_report.md"), report_markdown(report))
    return report


def report_markdown(report):
    n_test, succ, free = report["test_pairs"], report["label_success_rate"], report["nopose_label_success_rate"]
    lines = [f"{report['pairs']:,} pairs labelled ({report['label']}) by `{os.path.relpath(report['policy'].split()[0])}` "
             f"({' '.join(report['policy'].split()[1:])}); {n_test:,} held-out pairs of another seed. The pose "
             f"variant learns the rollouts from j0 (success rate {100 * succ:.2f} %), the others the rollouts "
             f"from the pose-less start (success rate {100 * free:.2f} %).", "",
             "| variant | held-out Spearman | held-out ROC AUC (success) | held-out MAE | best val BCE |",
             "| --- | --- | --- | --- | --- |"]
    for v, m in report["variants"].items():
        lines.append(f"| {v} | {m['test_spearman']:.3f} | {m['test_auc_success']:.3f} | {m['test_mae']:.3f} | {m['val_bce']:.4f} |")
    e = report.get("eth_ucy_real_vs_impossible")
    if e:
        lines += ["", f"ETH/UCY futures of the {e['role']} recordings ({', '.join(RECORDING_ROLES[e['role']])}; up to 500 "
                  f"each, {e['real_futures']:,} moving > 1 m) vs impossible "
                  f"edits, traj_vel variant: real futures' mean score {e['real_mean_score']:.3f}; ROC AUC "
                  + ", ".join(f"{k} {v:.3f}" for k, v in e["auc"].items()) + " ('all': the first four); mean score "
                  + ", ".join(f"{k} {v:.3f}" for k, v in e["mean_score"].items()) + "."]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    try:
        main()
    except DataError as e:
        raise SystemExit(f"train_locoval: error: {e}")
