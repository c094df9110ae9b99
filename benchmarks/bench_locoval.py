"""Benchmark (not a test): LocoVal scoring throughput (trajectories/s, batched, CPU) for each
variant, and training time per epoch, side by side in one run.

    python benchmarks/bench_locoval.py [--pairs 12000] [--batch 4096]
"""
import argparse
import os
import sys
import time

import torch

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from common.locoval import VARIANTS, LocoVal  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=12000)
    ap.add_argument("--batch", type=int, default=4096)
    a = ap.parse_args()
    torch.manual_seed(0)
    tau = torch.cumsum(torch.randn(a.batch, 13, 2) * 0.4, 1)
    v, j0 = torch.randn(a.batch, 2), torch.randn(a.batch, 24, 3) * 0.3
    print("| variant | scoring, trajectories/s (batch %d) | training, s per epoch of %d pairs |" % (a.batch, a.pairs))
    print("| --- | --- | --- |")
    rates = {}
    for variant in VARIANTS:
        model = LocoVal(variant).eval()
        with torch.no_grad():
            model(tau, v, j0)
            t0 = time.perf_counter()
            for _ in range(10):
                model(tau, v, j0)
            rates[variant] = 10 * a.batch / (time.perf_counter() - t0)
        model.train()
        opt = torch.optim.AdamW(model.parameters(), lr=1e-3)
        n = a.pairs
        T, V, J = torch.cumsum(torch.randn(n, 13, 2) * 0.4, 1), torch.randn(n, 2), torch.randn(n, 24, 3)
        y = torch.rand(n)
        t0 = time.perf_counter()
        for idx in torch.randperm(n).split(256):
            loss = torch.nn.functional.binary_cross_entropy_with_logits(model.logits(T[idx], V[idx], J[idx]), y[idx])
            opt.zero_grad(); loss.backward(); opt.step()
        print(f"| {variant} | {rates[variant]:.0f} | {time.perf_counter() - t0:.2f} |")


if __name__ == "__main__":
    main()
