"""Score convert_poses.py and filter_poses.py against what demo/make_demo_data.py planted.

    python demo/score_demo.py --poses out/demo_poses.npz --filtered out/demo_poses_filtered.npz

Swap fix: planted swaps found (recall) and false fixes (frames fixed without a planted swap), over
all unswapped frames and over clean frames (no planted bad pose). Filters: planted bad poses
removed and clean poses kept. Prints the numbers and returns them as a dict.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from common.io import DataError, read_npz  # noqa: E402
from common.schema import load  # noqa: E402


def score(poses_path, filtered_path, planted_path):
    poses, filt, planted = load(poses_path, "poses"), load(filtered_path, "poses"), read_npz(planted_path)
    for d, p in ((poses, poses_path), (filt, filtered_path)):
        if not (np.array_equal(d["person"], planted["person"]) and np.array_equal(d["frame"], planted["frame"])):
            raise DataError(f"{p}: rows do not match {planted_path}")
    swap, bad = planted["swap"] != "", planted["bad"] != ""
    fixed, removed = poses["swap_fixed"], ~filt["pose_valid"]
    s = {"planted_swaps": int(swap.sum()), "swaps_found": int((fixed & swap).sum()),
         "false_fixes": int((fixed & ~swap).sum()), "unswapped_frames": int((~swap).sum()),
         "false_fixes_clean": int((fixed & ~swap & ~bad).sum()), "clean_frames": int((~swap & ~bad).sum()),
         "planted_bad": int(bad.sum()), "bad_removed": int((removed & bad).sum()),
         "clean_poses": int((~bad).sum()), "clean_kept": int((~removed & ~bad).sum())}
    s["swap_recall_pct"] = 100.0 * s["swaps_found"] / max(s["planted_swaps"], 1)
    s["false_fix_pct"] = 100.0 * s["false_fixes"] / s["unswapped_frames"]
    s["false_fix_clean_pct"] = 100.0 * s["false_fixes_clean"] / s["clean_frames"]
    s["bad_removed_pct"] = 100.0 * s["bad_removed"] / max(s["planted_bad"], 1)
    s["clean_kept_pct"] = 100.0 * s["clean_kept"] / s["clean_poses"]
    s["bad_removed_by_kind"] = {k: f"{int((removed & (planted['bad'] == k)).sum())}/{int((planted['bad'] == k).sum())}"
                                for k in ("jitter", "lying", "sitting")}
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--poses", default="out/demo_poses.npz")
    ap.add_argument("--filtered", default="out/demo_poses_filtered.npz")
    ap.add_argument("--planted", default="demo/demo_planted.npz")
    a = ap.parse_args()
    s = score(a.poses, a.filtered, a.planted)
    print(f"demo score: swap fix found {s['swaps_found']}/{s['planted_swaps']} planted swaps "
          f"({s['swap_recall_pct']:.1f} %), false fixes {s['false_fixes']}/{s['unswapped_frames']} "
          f"({s['false_fix_pct']:.2f} %; on clean frames {s['false_fix_clean_pct']:.2f} %)")
    print(f"demo score: filters removed {s['bad_removed']}/{s['planted_bad']} planted bad poses "
          f"({s['bad_removed_pct']:.1f} %: {s['bad_removed_by_kind']}), kept {s['clean_kept']}/"
          f"{s['clean_poses']} clean ones ({s['clean_kept_pct']:.1f} %)")
    return s


if __name__ == "__main__":
    try:
        main()
    except DataError as e:
        raise SystemExit(f"score_demo: error: {e}")
