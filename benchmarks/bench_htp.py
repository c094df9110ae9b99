"""Benchmark (not a test): HTP training samples/s (K = 1 and 20, without and with the EmLoco loss)
and inference latency per sample, side by side in one run, on the demo windows; then the peak
memory (max RSS) of each stage, each run as its own process on the demo data.

    python benchmarks/bench_htp.py [--data out/demo_poses_filtered.npz] [--eth-ucy DIR] [--steps 20] [--rounds 5] [--no-memory]
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import torch

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPO)
import common.htp  # noqa: E402
import train_htp  # noqa: E402
from common.htp import HTPModel, load_windows, make_inputs  # noqa: E402
from common.locoval import load_locoval  # noqa: E402

FIRST_TOKEN = common.htp.first_token


def training_rate(w, obs_len, heads, locoval, steps, batch, plain=False, precision="fp32"):
    """Training samples/s of the train_htp.py step on windows w. plain: PyTorch's encoder layers,
    every token through the last one (common/htp.py first_token_plain, the code before issue 34)."""
    common.htp.first_token = common.htp.first_token_plain if plain else FIRST_TOKEN
    try:
        return _rate(w, obs_len, heads, locoval, steps, batch, precision)
    finally:
        common.htp.first_token = FIRST_TOKEN


def _rate(w, obs_len, heads, locoval, steps, batch, precision):
    torch.manual_seed(0)
    model = HTPModel(obs_len, 12, heads=heads, use_pose="obs_pose" in w)
    opt = torch.optim.Adam(model.parameters(), lr=1e-4)
    cfg, gen = train_htp.Config(), torch.Generator().manual_seed(0)
    order = np.random.default_rng(0).permutation(len(w["obs"]))
    idx = [order[np.arange(i * batch, (i + 1) * batch) % len(order)] for i in range(steps + 2)]
    for k, ix in enumerate(idx):
        if k == 2:                                                   # two warm-up steps
            t0 = time.perf_counter()
        inp = make_inputs(w, ix, obs_len)
        inp = train_htp.rotate_inputs(inp, torch.rand(len(ix), generator=gen) * 2 * np.pi)
        with torch.autocast("cpu", torch.bfloat16, enabled=precision == "bf16"):
            pred = model(inp, train_htp.training_masks(inp, cfg, gen)).float()
        loss = train_htp.displacement_loss(pred, inp["gt"], "min")
        if locoval is not None:
            loss = loss + train_htp.emloco_loss(locoval, inp, pred, 2.5)[0]
        opt.zero_grad(); loss.backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
        opt.step()
    return steps * batch / (time.perf_counter() - t0)


def latency(w, heads, batch):
    model = HTPModel(9, 12, heads=heads).eval()
    inp = make_inputs(w, np.arange(batch) % len(w["obs"]), 9)
    with torch.no_grad():
        model(inp)
        t0 = time.perf_counter()
        for _ in range(10):
            model(inp)
    return (time.perf_counter() - t0) / 10 / batch * 1e3


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=os.path.join(REPO, "out", "demo_poses_filtered.npz"))
    ap.add_argument("--locoval", default=os.path.join(REPO, "checkpoints", "locoval_traj_vel_pose.pt"))
    ap.add_argument("--eth-ucy", default=os.path.join(REPO, "..", "shared", "data", "eth_ucy", "zara1"),
                    help="a leave-one-out ETH/UCY folder for the ETH/UCY row (left out when absent)")
    ap.add_argument("--steps", type=int, default=20, help="timed steps at a row's old batch (new: as many samples)")
    ap.add_argument("--rounds", type=int, default=5, help="old and new measured in turn this many times; each round's "
                    "ratio kept, the median reported with the lowest and highest (one round's rate moves by up to 20 %% here)")
    ap.add_argument("--no-memory", action="store_true")
    a = ap.parse_args()
    if not os.path.exists(a.data):
        raise SystemExit(f"bench_htp: {a.data} not found: run bash run_all.sh first")
    demo = load_windows(a.data, "train", 9, 12, 2.5)
    locoval = load_locoval(a.locoval)
    print(f"HTP training step (train_htp.py: inputs, rotation, masks, forward, L_T (+ alpha L_E), backward, "
          f"clip, Adam), {torch.get_num_threads()} threads; old = PyTorch's encoder layers, every token through "
          f"the last one (the code before issue 34); new = the first token only there (common/htp.py first_token; "
          f"in bf16 its layers written out), same weights and outputs; old is always fp32 at the row's first batch:\n")
    print(f"| data, setting | old samples/s | new samples/s | new / old, median of {a.rounds} rounds | lowest - highest round |")
    print("| --- | --- | --- | --- | --- |")
    runs = [(f"demo ({len(demo['obs'])} windows, 9 + 12, poses), batch 64, K = {k}, {name}", demo, 9, k, lv, 64, 64, "fp32")
            for k in (1, 20) for name, lv in (("L_T", None), ("L_T + alpha L_E", locoval))]
    if os.path.isdir(a.eth_ucy):
        eth = load_windows(a.eth_ucy, "train", 8, 12, 2.5)
        name = f"ETH/UCY {os.path.basename(a.eth_ucy)} ({len(eth['obs'])} windows, 8 + 12, no poses), K = 20, L_T"
        runs += [(f"{name}, batch 128 (configs/htp_eth_ucy.yaml)", eth, 8, 20, None, 128, 128, "fp32"),
                 (f"{name}, new: bf16, batch 512 (configs/htp_eth_ucy_bf16.yaml)", eth, 8, 20, None, 128, 512, "bf16")]
    else:
        print(f"(no {a.eth_ucy}: the ETH/UCY row is left out)")
    for name, w, obs_len, heads, lv, batch_old, batch, precision in runs:
        old, new = [], []
        for _ in range(a.rounds):                  # in turn, so that a slow spell of the machine hits both
            old.append(training_rate(w, obs_len, heads, lv, a.steps, batch_old, plain=True))
            new.append(training_rate(w, obs_len, heads, lv, max(1, a.steps * batch_old // batch), batch,
                                     precision=precision))
        ratio = np.array(new) / np.array(old)                       # one per round
        print(f"| {name} | {np.median(old):.0f} | {np.median(new):.0f} | {np.median(ratio):.2f} | "
              f"{ratio.min():.2f} - {ratio.max():.2f} |")
    w = demo
    print("\n| inference | ms per sample (batch 1) | ms per sample (batch 256) |")
    print("| --- | --- | --- |")
    for heads in (1, 20):
        print(f"| K = {heads} | {latency(w, heads, 1):.2f} | {latency(w, heads, 256):.3f} |")
    if a.no_memory:
        return
    with tempfile.TemporaryDirectory() as tmp:
        py = sys.executable
        stages = [
            ("convert_poses", [py, "convert_poses.py", "--input", "demo/demo_tracks.npz", "--out", f"{tmp}/p.npz"]),
            ("filter_poses", [py, "filter_poses.py", "--input", f"{tmp}/p.npz", "--out", f"{tmp}/f.npz",
                              "--actions", "demo/demo_actions.csv"]),
            ("", [py, "evaluate.py", "cases", "--n", "20", "--out", f"{tmp}/c.npz"]),
            ("evaluate locomotion (20 cases, 2 workers)", [py, "evaluate.py", "locomotion", "--cases", f"{tmp}/c.npz", "--out", f"{tmp}/l.npz", "--film", "-1"]),
            ("train_locomotion (2 iterations, 2 workers)", [py, "train_locomotion.py", "--iterations", "2",
                                                           "--steps-per-worker", "256", "--out", f"{tmp}/loco.pt"]),
            ("train_locoval (40 + 20 pairs labelled by rollouts, 2 workers; 5 epochs)",
             [py, "train_locoval.py", "--cache", f"{tmp}/pairs.npz", "--out-dir", tmp, "--n-pairs", "40",
              "--n-test", "20", "--epochs", "5", "--real-paths", "demo/demo_tracks.npz"]),
            ("train_htp (2 epochs, K = 20, EmLoco)", [py, "train_htp.py", "--data", f"{tmp}/f.npz", "--epochs", "2",
                                                     "--heads", "20", "--alpha", "1", "--locoval", a.locoval,
                                                     "--out", f"{tmp}/h.pt"]),
            ("evaluate htp", [py, "evaluate.py", "htp", "--checkpoint", f"{tmp}/h.pt", "--out", f"{tmp}/pr.npz"]),
        ]
        print("\n| stage (demo data) | peak memory: max RSS of its largest process [MiB] | wall [s] |")
        print("| --- | --- | --- |")
        # each stage runs under a small launcher process, so that its max RSS is its own (a child
        # forked straight from this process would start with this process's pages counted)
        launcher = ("import resource, subprocess, sys; r = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL); "
                    "print(r.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
        for name, cmd in stages:
            t0 = time.perf_counter()
            r = subprocess.run([py, "-c", launcher, *cmd], cwd=REPO, capture_output=True, text=True)
            code, rss = r.stdout.split()[-2:]
            if int(code):
                raise SystemExit(f"bench_htp: {' '.join(cmd)} failed:\n{r.stderr[-1500:]}")
            if name:
                print(f"| {name} | {int(rss) / 1024:.0f} | {time.perf_counter() - t0:.1f} |")

if __name__ == "__main__":
    main()
