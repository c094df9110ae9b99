"""The README's pipeline figure: python docs/pipeline.py [--out docs/pipeline.png] (matplotlib only)."""
import argparse

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyBboxPatch  # noqa: E402

# (x, y) centre, title, two lines of what it does
BOXES = {
    "poses": ((1.6, 5.0), "3D poses", "JTA, JRDB, H36M, BVH, AMASS,\nDeepMimic clips, demo"),
    "convert": ((1.6, 3.6), "convert_poses.py  (A.1)", "any joints -> SMPL-24,\nleft/right swap fix"),
    "filter": ((1.6, 2.2), "filter_poses.py  (A.3)", "rule / consistency / action\nfilters -> plausible poses"),
    "loco": ((5.0, 5.0), "train_locomotion.py  (A.2)", "PyBullet humanoid + PPO:\nfollow tau_f from h0"),
    "locoval": ((5.0, 3.6), "train_locoval.py  (A.2)", "label (tau_f, v_root0, j0) by p = mean exp(-2 d^2),\nlearn LocoVal -> plausibility in [0, 1]"),
    "tracks": ((8.6, 5.0), "pedestrian tracks", "ETH/UCY, trajnet++, demo\n(+ poses where there are)"),
    "htp": ((8.6, 3.6), "train_htp.py  (A.2, B.2)", "HTP net, L_T + alpha * L_E,\nL_E = mean((LocoVal(pred) - 1)^2)"),
    "eval": ((8.6, 2.2), "evaluate.py  (B.3, B.4)", "ADE/FDE, minADE/minFDE, chi-square,\nLocoVal filter: keep score >= lambda_"),
}
ARROWS = [("poses", "convert", ""), ("convert", "filter", ""), ("filter", "locoval", "j0"),
          ("loco", "locoval", "frozen policy: rollouts give p"), ("tracks", "htp", ""),
          ("locoval", "htp", "frozen"), ("htp", "eval", "predictions"), ("filter", "htp", "poses (last observed = j0)")]
# diagonal arrows: (start, end) points
ROUTES = {("filter", "locoval"): ((3.1, 2.45), (4.3, 3.075)), ("filter", "htp"): ((3.1, 2.0), (7.1, 3.3))}
W, H = 3.0, 1.05


def draw(out):
    fig, ax = plt.subplots(figsize=(10.2, 4.6))
    ax.set_xlim(0, 10.2); ax.set_ylim(1.45, 5.75); ax.axis("off")
    for key, ((x, y), title, text) in BOXES.items():
        data = key in ("poses", "tracks")
        ax.add_patch(FancyBboxPatch((x - W / 2, y - H / 2), W, H, boxstyle="round,pad=0.03",
                                    fc="#f2f2f2" if data else "#dbe9f6", ec="#555555" if data else "#1f4e79", lw=1.2))
        ax.text(x, y + 0.24, title, ha="center", va="center", fontsize=9.5, weight="bold",
                family="monospace" if not data else None)
        ax.text(x, y - 0.17, text, ha="center", va="center", fontsize=8)
    for a, b, label in ARROWS:
        (xa, ya), (xb, yb) = BOXES[a][0], BOXES[b][0]
        if ya == yb:                                   # side by side
            sa, sb = (xa + W / 2, ya), (xb - W / 2, yb)
        elif xa == xb:                                 # one above the other
            sa, sb = (xa, ya - H / 2), (xb, yb + H / 2)
        else:                                          # diagonal
            sa, sb = ROUTES[(a, b)]
        ax.annotate("", sb, sa, arrowprops=dict(arrowstyle="-|>", color="#333333", lw=1.2,
                                                connectionstyle="arc3,rad=0" if ya == yb or xa == xb else "arc3,rad=0.08"))
        if label:
            lx, ly = (sa[0] + sb[0]) / 2, (sa[1] + sb[1]) / 2
            if (a, b) == ("filter", "htp"):
                lx, ly = 5.6, 2.35
            ax.text(lx + 0.08, ly + (0.1 if ya == yb else 0), label, fontsize=7.5, style="italic",
                    ha="left" if xa == xb or (a, b) == ("filter", "locoval") else "center", va="center")
    ax.set_title("EmLoco pipeline: stage files (seed sections); every stage shares only common/", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", default="out/pipeline.png", help="PNG written (docs/pipeline.png: the README's)")
    draw(p.parse_args().out)
