"""Stage 2 (seed A.2, B.2, B.4): train the HTP network with the displacement loss + the EmLoco loss.

Reads   windows of a source (`data`: a poses/tracks .npz with a split column, e.g. the demo's
        out/demo_poses_filtered.npz; an ETH/UCY scene folder with train/val/test; trajnet/JTA/JRDB
        files) and, for alpha > 0, a frozen LocoVal checkpoint (train_locoval.py)
Writes  <out>              best-validation checkpoint (what evaluate.py htp loads)
        <out>.resume.pt    the last epoch + optimiser and RNG states, for --resume
        <out>.csv          one row per epoch;  <out>.config.yaml
        with `alphas`: <sweep_dir>/alpha<a>_seed<s>.pt per run and <sweep_dir>/table.{md,json}

Loss (seed A.2):  L = L_T + alpha * L_E
    L_T  displacement: per head the mean L2 distance to the ground truth over the Tp future steps;
         K = 1: that distance; K > 1: its minimum over heads (`loss: min`, the seed's minMSE) or
         its mean over heads (`loss: mean`, meanMSE, Table 9)
    L_E  = mean over heads and batch of (LocoVal(tau_hat, j0, v_root0) - 1)^2, with tau_hat the
         prediction from the last observed position (13 points at 2.5 fps; common/locoval.py
         resamples other fps and rejects a horizon under 4.8 s), j0 the last observed pose and
         v_root0 from the last two observed positions, all from frames the predictor sees. The
         LocoVal is frozen (eval mode, requires_grad False): gradients reach the predictor through
         tau_hat only. Its variant decides the inputs: 'traj_vel_pose' for data with poses (samples
         whose last pose is absent or filtered out are left out of L_E), 'traj_vel' without.
         Optional, not the seed's: `emloco_min_speed` > 0 leaves samples observed slower than it
         (|v_root0| in m/s) out of L_E: a LocoVal learned from a humanoid that cannot hold still
         (checkpoints/README.md) is no judge of a standing person's future.
Data-size ablation, not the seed's: `train_people` n > 0 keeps the training windows of n people of
the train split, drawn with `train_people_seed` (the same people for every run seed and alpha; the
others stay as neighbours). Validation and test are unchanged.

Masking during training (each off at 0; Social-Transmotion): modality level drops a sample's whole
pose modality (the trajectory is always kept), keypoint level drops a joint in every frame, frame
level drops every token of an observed frame (never the last one), location level drops single
trajectory positions (primary and neighbours). `obs_frames: 2` is the momentary observation.
Adam lr 1e-4 (seed), gradient clipping, random rotation about the last observed position.
Several GPUs: `torchrun --nproc_per_node N train_htp.py ...` (DDP; gloo on CPU, nccl on GPU): each
step trains N x `batch` windows, `batch` per rank (the learning rate is not scaled).
"""
import csv
import dataclasses
import io
import json
import os
import time

import numpy as np
import torch
from tqdm import tqdm

from common.config import load_config, save_config
from common.htp import build_model, load_windows, make_inputs, predict, rotate_inputs, validity_masks
from common.io import DataError, atomic_torch_save, atomic_write_text, file_digest, load_torch, seed_everything
from common.locoval import load_locoval, observed_velocity, score_predictions
from common.metrics import filter_report, trajectory_metrics


SATURATED = 0.01     # a LocoVal score within this of 0 or 1 passes almost no gradient (sigmoid' ~ 0)


@dataclasses.dataclass
class Config:
    data: str = "out/demo_poses_filtered.npz"  # tracks/poses .npz with splits, or a leave-one-out ETH/UCY folder
    format: str = "auto"             # the data's format (common/readers.py read_source; auto = by extension)
    obs_len: int = 9                 # observed frames of a window (8 for ETH/UCY)
    pred_len: int = 12               # predicted frames (4.8 s at 2.5 fps)
    fps: float = 2.5                 # frame rate of the windows [Hz]
    obs_frames: int = 0              # frames the predictor sees (0 = obs_len; 2 = momentary)
    use_pose: bool = True            # pose tokens when the data has poses
    heads: int = 1                   # K futures
    loss: str = "min"                # K > 1: min (minMSE) | mean (meanMSE) over heads
    alpha: float = 0.0               # EmLoco weight
    emloco_min_speed: float = 0.0    # L_E only on samples observed at least this fast [m/s] (0 = all, seed)
    train_people: int = 0            # train on the windows of this many train-split people (0 = all) ...
    train_people_seed: int = 0       # ... drawn with this seed
    locoval: str = ""                # LocoVal checkpoint (needed for alpha > 0; scores val/test)
    lambda_: float = 0.8             # LocoVal filter threshold for the test metrics
    d_model: int = 64                # transformer width
    layers: int = 2                  # cross-modality transformer
    social_layers: int = 2           # social transformer (across people)
    attn_heads: int = 4              # attention heads per layer
    dropout: float = 0.0             # the masking regularises; dropout doubles a CPU step
    p_modality: float = 0.1          # training masks: probability of hiding a whole modality (pose) ...
    p_keypoint: float = 0.1          # ... a keypoint ...
    p_frame: float = 0.1             # ... a frame ...
    p_location: float = 0.1          # ... an observed location
    rotate: bool = True              # random rotation of each training scene about the vertical
    epochs: int = 60                 # passes over the training windows (at most, with patience)
    patience: int = 0                # early stopping: stop when the validation metric has not improved
                                     # for this many epochs (0 = train all epochs)
    batch: int = 64                  # windows per step (DDP: per rank and step)
    lr: float = 1e-4                 # Adam learning rate (the seed's)
    grad_clip: float = 1.0           # gradient norm clip
    precision: str = "fp32"          # fp32 | bf16: the training step's forward pass under torch.autocast in
                                     # bfloat16 (weights, Adam, the losses and validation stay fp32)
    device: str = "auto"             # auto | cpu | cuda
    out: str = "out/htp.pt"          # checkpoint (+ .csv per epoch, .config.yaml, .resume.pt)
    resume: bool = False             # continue from <out>.resume.pt (a finished run is kept)
    seed: int = 0                    # random seed (initialisation, batches, masks)
    alphas: tuple = ()               # sweep: train every (alpha, seed) and write a table
    seeds: tuple = (0, 1, 2)         # sweep: the seeds of every alpha
    sweep_dir: str = "out/htp_sweep" # sweep: folder of its runs and table.md / table.json


# ---------------------------------------------------------------- data and masks
def keep_people(w, n, seed, path):
    """The windows of n of w's people, drawn with `seed` (`train_people`)."""
    people = np.unique(w["person"])
    if not 0 < n <= len(people):
        raise DataError(f"{path}: train_people {n}, but its train split has {len(people)} people")
    keep = np.isin(w["person"], np.random.default_rng(seed).choice(people, n, replace=False))
    return {k: v[keep] if np.ndim(v) else v for k, v in w.items()}


def training_masks(inp, cfg, gen):
    """Validity masks plus the four masking levels (True = token left out)."""
    m = validity_masks(inp)
    B, To = inp["obs"].shape[:2]
    M = inp["nb"].shape[1]
    r = lambda *shape: torch.rand(*shape, generator=gen).to(inp["obs"].device)   # drawn on the CPU
    frame = r(B, To) < cfg.p_frame
    frame[:, -1] = False                                          # the current frame stays
    traj = m["traj"] | frame | (r(B, To) < cfg.p_location)
    traj[:, -1] = m["traj"][:, -1]                              # ... and its position
    pose = m["pose"] | frame[..., None] | (r(B, 1, 24) < cfg.p_keypoint) | (r(B, 1, 1) < cfg.p_modality)
    nb = m["nb"] | frame[:, None] | (r(B, M, To) < cfg.p_location)
    return {"traj": traj, "pose": pose, "nb": nb}


def head_distance(pred, gt):
    """(B, K): mean over future steps of the L2 distance of each head to the ground truth."""
    return (pred - gt[:, None]).norm(dim=-1).mean(-1)


def displacement_loss(pred, gt, kind):
    d = head_distance(pred, gt)                                   # (B, K)
    return (d.min(1).values if kind == "min" else d.mean(1)).mean()


def emloco_loss(locoval, inp, pred, fps, min_speed=0.0):
    """L_E = mean over heads and batch of (LocoVal - 1)^2; pose variant: samples with a last pose
    only; min_speed > 0: samples whose v_root0 (last two observed positions) is at least that fast
    only. -> (L_E, the share of those heads' scores that are saturated)."""
    pose = inp["pose"] if locoval.variant == "traj_vel_pose" else None
    s = score_predictions(locoval, inp["obs"], pred, fps, pose)  # (B, K)
    w = torch.ones(s.shape[0], dtype=s.dtype, device=s.device)   # (B,) samples in L_E
    if pose is not None:
        w = w * inp["pose_valid"][:, -1].to(s.dtype)
    if min_speed > 0:
        w = w * (observed_velocity(inp["obs"], fps).norm(dim=-1) >= min_speed).to(s.dtype)
    saturated = ((s.detach() < SATURATED) | (s.detach() > 1 - SATURATED)).to(s.dtype)
    share = float((w[:, None] * saturated).sum() / (w.sum() * s.shape[1]).clamp_min(1))
    if pose is None and min_speed <= 0:
        return ((s - 1) ** 2).mean(), share
    return (w[:, None] * (s - 1) ** 2).sum() / (w.sum() * s.shape[1]).clamp_min(1), share


# ---------------------------------------------------------------- distributed
def distributed(device=None):
    """(rank, world size); under torchrun starts the process group for `device` (nccl on a GPU, else gloo)."""
    world = int(os.environ.get("WORLD_SIZE", "1"))
    if world > 1 and not torch.distributed.is_initialized():
        torch.distributed.init_process_group("nccl" if device is not None and device.type == "cuda" else "gloo")
    return int(os.environ.get("RANK", "0")), world


def pick_device(name):
    if name == "auto":
        name = "cuda" if torch.cuda.is_available() else "cpu"
    if name == "cuda":
        return torch.device("cuda", int(os.environ.get("LOCAL_RANK", "0")))
    return torch.device(name)


# ---------------------------------------------------------------- evaluation of a split
def split_metrics(model, w, cfg, locoval=None):
    """(ADE/FDE over heads and min over heads of windows w, with the mean LocoVal score when given;
    predictions (W, K, Tp, 2); scores (W, K) or None)."""
    obs_frames = cfg.obs_frames or cfg.obs_len
    pred = predict(model, w, obs_frames)                          # (W, K, Tp, 2)
    out = trajectory_metrics(pred, w["pred"])
    if locoval is not None:
        device = next(locoval.parameters()).device
        t = lambda a: torch.as_tensor(a, dtype=torch.float32, device=device)
        pose = t(w["obs_pose"][:, -obs_frames:]) if "obs_pose" in w else None
        with torch.no_grad():
            scores = score_predictions(locoval, t(w["obs"][:, -obs_frames:]), t(pred), cfg.fps, pose).cpu().numpy()
        out["score"] = float(scores.mean())
        return out, pred, scores
    return out, pred, None


# ---------------------------------------------------------------- one training run
def selection_metric(cfg):
    """The validation metric the best epoch is chosen on: minADE for heads trained with the
    minimum-over-heads loss, else ADE."""
    return "minADE" if cfg.heads > 1 and cfg.loss == "min" else "ADE"


def train(cfg):
    device = pick_device(cfg.device)
    if device.type == "cuda":
        torch.cuda.set_device(device)
    rank, world = distributed(device)
    seed_everything(cfg.seed)
    if cfg.epochs < 1:
        raise DataError(f"epochs {cfg.epochs}: needs at least 1")
    if cfg.heads > 1 and cfg.loss not in ("min", "mean"):
        raise DataError(f"loss '{cfg.loss}': expected min or mean")
    if cfg.precision not in ("fp32", "bf16"):
        raise DataError(f"precision '{cfg.precision}': expected fp32 or bf16")
    obs_frames = cfg.obs_frames or cfg.obs_len
    if not 2 <= obs_frames <= cfg.obs_len:
        raise DataError(f"obs_frames {cfg.obs_frames}: needs 2 <= obs_frames <= obs_len ({cfg.obs_len})")
    w = {s: load_windows(cfg.data, s, cfg.obs_len, cfg.pred_len, cfg.fps, cfg.format) for s in ("train", "val")}
    if cfg.train_people:
        w["train"] = keep_people(w["train"], cfg.train_people, cfg.train_people_seed, cfg.data)
    use_pose = cfg.use_pose and "obs_pose" in w["train"]
    locoval = None
    if cfg.locoval:
        locoval = load_locoval(cfg.locoval).to(device)             # frozen: eval, no grad
        if locoval.variant == "traj_vel_pose" and not use_pose:
            raise DataError(f"{cfg.locoval}: a pose LocoVal, but {cfg.data} has no poses (use traj_vel)")
    elif cfg.alpha > 0:
        raise DataError("alpha > 0 needs a LocoVal checkpoint (--locoval)")
    locoval_sha = file_digest(cfg.locoval) if cfg.locoval else ""

    model_cfg = dataclasses.replace(cfg, use_pose=use_pose, obs_frames=obs_frames)
    model = build_model(model_cfg).to(device)
    opt = torch.optim.Adam(model.parameters(), lr=cfg.lr)
    gen = torch.Generator().manual_seed(cfg.seed)
    start, best, best_state, rows, best_epoch, stopped, finished = 0, float("inf"), None, [], 0, False, False
    resume_path = cfg.out + ".resume.pt"
    if cfg.resume and os.path.exists(resume_path):
        ck = load_torch(resume_path)
        if ck.get("kind") != "htp_resume":
            raise DataError(f"{resume_path}: not a train_htp.py resume checkpoint")
        if ck.get("world", 1) != world:
            raise DataError(f"{resume_path}: trained on {ck.get('world', 1)} DDP ranks, not {world} (a step's "
                            f"batch is ranks x batch); resume with as many, or delete it to retrain")
        if cfg.alpha > 0 and ck.get("locoval_sha") != locoval_sha:   # alpha = 0 trains without it
            raise DataError(f"{resume_path}: trained against another LocoVal (sha256 {ck.get('locoval_sha')}), "
                            f"not {cfg.locoval} (sha256 {locoval_sha}); delete it to retrain")
        try:
            model.load_state_dict(ck["model"]); opt.load_state_dict(ck["opt"])
        except (RuntimeError, ValueError, KeyError) as e:
            raise DataError(f"{resume_path}: does not fit this run's model ({e}); delete it to retrain") from None
        gen.set_state(ck["gen"]); torch.set_rng_state(ck["torch_rng"])
        start, best, best_state, rows = ck["epoch"], ck["best"], ck["best_state"], ck["rows"]
        best_epoch = ck.get("best_epoch", start)          # (older files: patience counts from the resume)
        stopped = cfg.patience > 0 and start - best_epoch >= cfg.patience   # with this run's patience
        if (stopped or start >= cfg.epochs) and os.path.exists(cfg.out):     # finished: kept as it is
            saved = load_torch(cfg.out)                                         # (if it is this run's end)
            finished = saved.get("epochs") == len(rows) and saved.get("best_epoch") == best_epoch
        if rank == 0:
            print(f"train_htp: resuming {resume_path} at epoch {start}")
    # DDP: each rank trains its share of every batch (cfg.batch samples), the gradients averaged (so
    # a weighted L_E, pose LocoVal or emloco_min_speed, is the mean of the ranks' weighted means);
    # find_unused_parameters: the pose input layer sits idle when the data have no poses
    net = (torch.nn.parallel.DistributedDataParallel(model, device_ids=[device.index] if device.type == "cuda" else None,
                                                      find_unused_parameters=not use_pose) if world > 1 else model)

    n = len(w["train"]["obs"])
    header = ["epoch", "loss", "L_T", "L_E", "L_E_saturated", "val_ADE", "val_FDE", "val_minADE", "val_minFDE",
              "val_score", "seconds"]
    bar = tqdm(range(start, start if stopped else cfg.epochs), desc=f"HTP alpha={cfg.alpha:g} seed={cfg.seed}",
               disable=rank != 0, initial=start, total=cfg.epochs)
    for epoch in bar:
        t0 = time.time()
        net.train()
        perm = torch.randperm(n, generator=gen)[:n - n % world]    # DDP: as many samples for every rank
        sums = np.zeros(4)                                        # loss, L_T, L_E, saturated share
        batches = perm.split(cfg.batch * world)
        # DDP: every rank draws the rotations and masks of the whole batch, then keeps its share
        # (the generators stay in step, and no two samples share draws)
        for idx in batches:
            inp = {k: v.to(device) for k, v in make_inputs(w["train"], idx.numpy(), obs_frames, use_pose).items()}
            if cfg.rotate:
                inp = rotate_inputs(inp, torch.rand(len(idx), generator=gen).to(device) * 2 * np.pi)
            masks = training_masks(inp, cfg, gen)
            if world > 1:
                inp, masks = ({k: v[rank::world] for k, v in d.items()} for d in (inp, masks))
            with torch.autocast(device.type, torch.bfloat16, enabled=cfg.precision == "bf16"):
                pred = net(inp, masks).float()                    # (B, K, Tp, 2)
            l_t = displacement_loss(pred, inp["gt"], cfg.loss)
            l_e, saturated = (emloco_loss(locoval, inp, pred, cfg.fps, cfg.emloco_min_speed) if cfg.alpha > 0
                              else (torch.zeros(()), float("nan")))
            loss = l_t + cfg.alpha * l_e
            opt.zero_grad(); loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), cfg.grad_clip)
            opt.step()
            sums += [loss.item(), l_t.item(), l_e.item(), saturated]
        if world > 1:                                             # the logged losses: every rank's share
            t = torch.as_tensor(sums, device=device)
            torch.distributed.all_reduce(t)
            sums = t.cpu().numpy() / world
        model.eval()
        val = split_metrics(model, w["val"], model_cfg, locoval)[0]
        key = val[selection_metric(cfg)]
        if world > 1:                                             # rank 0's, so that every rank stops together
            t = torch.tensor([key], dtype=torch.float64, device=device)
            torch.distributed.broadcast(t, 0)
            key = float(t)
        if key < best:
            best, best_epoch = key, epoch + 1
            best_state = {k: v.detach().cpu().clone() for k, v in model.state_dict().items()}
        stopped = cfg.patience > 0 and epoch + 1 - best_epoch >= cfg.patience   # no gain for `patience` epochs
        rows.append([epoch + 1, *[round(float(x), 5) for x in sums / len(batches)],
                     *[round(val[k], 5) for k in ("ADE", "FDE", "minADE", "minFDE")], round(val.get("score", float("nan")), 5),
                     round(time.time() - t0, 2)])
        if cfg.alpha > 0:       # where the LocoVal saturates, L_E pushes no head (e.g. out-of-range poses)
            bar.set_postfix(L_E_saturated=f"{sums[3] / len(batches):.1%}")
        if rank == 0:
            atomic_torch_save({"kind": "htp_resume", "model": model.state_dict(), "opt": opt.state_dict(),
                               "gen": gen.get_state(), "torch_rng": torch.get_rng_state(), "epoch": epoch + 1,
                               "best": best, "best_state": best_state, "rows": rows, "best_epoch": best_epoch,
                               "locoval_sha": locoval_sha, "world": world}, resume_path)
            buf = io.StringIO(); csv.writer(buf).writerows([header, *rows])
            atomic_write_text(cfg.out + ".csv", buf.getvalue())
        if stopped:
            break
    if rank == 0 and not finished:
        atomic_torch_save({"kind": "htp", "config": dataclasses.asdict(model_cfg), "model": best_state,
                           "best_val": best, "best_epoch": best_epoch, "epochs": len(rows), "locoval": cfg.locoval,
                           "locoval_sha": locoval_sha}, cfg.out)
        save_config(cfg, cfg.out)
    if world > 1:
        torch.distributed.barrier()                               # the checkpoint is written for every rank
    model.load_state_dict(best_state)
    return model.eval(), model_cfg, locoval


def test_metrics(model, model_cfg, locoval):
    """Test-split metrics of a trained model, with the LocoVal filter at lambda_ when scored."""
    w = load_windows(model_cfg.data, "test", model_cfg.obs_len, model_cfg.pred_len, model_cfg.fps, model_cfg.format)
    out, pred, scores = split_metrics(model, w, model_cfg, locoval)
    if scores is not None:
        out["filter"] = filter_report(pred.astype(np.float64), w["pred"].astype(np.float64), scores, model_cfg.lambda_)
    return out


# ---------------------------------------------------------------- alpha sweep (seed Table 7)
def sweep(cfg):
    runs = []
    for alpha in cfg.alphas:
        for seed in cfg.seeds:
            out = os.path.join(cfg.sweep_dir, f"alpha{alpha:g}_seed{seed}.pt")
            run = dataclasses.replace(cfg, alpha=float(alpha), seed=int(seed), out=out, alphas=())
            model, model_cfg, locoval = train(run)
            runs.append({"alpha": float(alpha), "seed": int(seed), "checkpoint": out,
                         "val": float(load_torch(out)["best_val"]), **test_metrics(model, model_cfg, locoval)})
    table = sweep_table(cfg, runs)
    if distributed()[0] != 0:
        return runs
    os.makedirs(cfg.sweep_dir, exist_ok=True)
    atomic_write_text(os.path.join(cfg.sweep_dir, "table.json"), json.dumps({"config": dataclasses.asdict(cfg), "runs": runs}, indent=1))
    atomic_write_text(os.path.join(cfg.sweep_dir, "table.md"), table)
    save_config(cfg, os.path.join(cfg.sweep_dir, "table.md"))
    print(table)
    return runs


def sweep_table(cfg, runs):
    """Markdown: per alpha, mean +- std over seeds of the test metrics (and with the filter), and
    the validation metric the checkpoints were chosen on (choose alpha on it, not on test)."""
    val_key = selection_metric(cfg)
    keys = ["ADE", "FDE"] + (["minADE", "minFDE"] if cfg.heads > 1 else []) + (["score"] if cfg.locoval else [])
    fkeys = ["ADE", "FDE"] + (["minADE", "minFDE"] if cfg.heads > 1 else []) + ["rejected_ADE", "rejected_FDE"]
    ms = lambda v: "—" if np.isnan(v).all() else f"{np.nanmean(v):.3f} ± {np.nanstd(v):.3f}"
    lines = [f"Test split of `{cfg.data}`, K = {cfg.heads}, obs {cfg.obs_frames or cfg.obs_len} frames, "
             + (f"training windows of {cfg.train_people} train-split people (draw {cfg.train_people_seed}), " if cfg.train_people else "")
             + (f"up to {cfg.epochs} epochs (stopped {cfg.patience} epochs after the best validation), " if cfg.patience
                else f"{cfg.epochs} epochs, ") + f"seeds {list(cfg.seeds)} (mean ± std over seeds).", "",
             "| alpha | " + " | ".join(k.replace("score", "mean LocoVal score") for k in keys) + f" | validation {val_key} |",
             "|" + " --- |" * (len(keys) + 2)]
    for a in cfg.alphas:
        rs = [r for r in runs if r["alpha"] == float(a)]
        lines.append(f"| {a:g} | " + " | ".join(ms([r[k] for r in rs]) for k in keys) + f" | {ms([r['val'] for r in rs])} |")
    if cfg.locoval and cfg.heads > 1:                             # K = 1: the filter keeps the head
        lines += ["", f"With the LocoVal filter (lambda_ = {cfg.lambda_:g}; a sample with no head passing keeps its best-scored head):", "",
                  "| alpha | " + " | ".join(k.replace("_", " ") for k in fkeys) + " | rejected heads |",
                  "|" + " --- |" * (len(fkeys) + 2)]
        for a in cfg.alphas:
            rs = [r["filter"] for r in runs if r["alpha"] == float(a)]
            lines.append(f"| {a:g} + filter | " + " | ".join(ms([r[k] for r in rs]) for k in fkeys)
                         + f" | {np.mean([r['rejected_share'] for r in rs]) * 100:.1f} % |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    cfg = load_config(Config, argv, __doc__.splitlines()[0], "configs/train_htp.yaml")
    if cfg.alphas:
        return sweep(cfg)
    model, model_cfg, locoval = train(cfg)
    if distributed()[0] == 0:
        print(f"train_htp: best validation {cfg.out}: {json.dumps(test_metrics(model, model_cfg, locoval))}")
    return model


if __name__ == "__main__":
    try:
        main()
    except DataError as e:
        raise SystemExit(f"train_htp: error: {e}")
