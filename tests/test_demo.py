"""The embedded demo data: made by its script, and convert + filter meet the acceptance numbers."""
import os
import sys

import numpy as np
import pytest

import convert_poses
import filter_poses
from common.io import DataError, read_npz
from conftest import REPO

sys.path.insert(0, os.path.join(REPO, "demo"))
import make_demo_data  # noqa: E402
import score_demo  # noqa: E402


def test_committed_demo_is_what_the_script_makes(tmp_path):
    make_demo_data.main(["--out-dir", str(tmp_path)])
    for name in ("demo_tracks.npz", "demo_planted.npz"):
        a, b = read_npz(tmp_path / name), read_npz(os.path.join(REPO, "demo", name))
        assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a), name
    assert (tmp_path / "demo_actions.csv").read_text() == open(os.path.join(REPO, "demo", "demo_actions.csv")).read()


def test_demo_swap_fix_and_filters_meet_targets(tmp_path, chdir_repo):
    poses, filt = str(tmp_path / "p.npz"), str(tmp_path / "f.npz")
    convert_poses.main(["--input", "demo/demo_tracks.npz", "--out", poses])
    filter_poses.main(["--input", poses, "--out", filt, "--figure", str(tmp_path / "pca.png")])
    s = score_demo.score(poses, filt, "demo/demo_planted.npz")
    assert s["swap_recall_pct"] >= 95 and s["false_fix_pct"] < 1
    assert s["bad_removed_pct"] >= 90 and s["clean_kept_pct"] >= 95


def test_bayes_bound_beats_constant_velocity_and_knows_its_data(tmp_path, chdir_repo):
    import bayes_bound
    out = str(tmp_path / "bound.md")
    args = ["--data", "demo/demo_tracks.npz", "--sweep-dir", "", "--samples", "200", "--out", out,
            "--locovals", "[checkpoints/locoval_traj_vel.pt]", "--figure", str(tmp_path / "bound.png")]
    r = bayes_bound.main(args)
    bound, cv = r["Bayes bound (latent state known)"], r["constant velocity"]
    assert bound["ADE"][0] < 0.8 * cv["ADE"][0] and bound["FDE"][0] < cv["FDE"][0]
    assert bound["ADE stander"][0] < 0.1                        # a stander's future is its place
    assert r["ground truth"]["ADE"][0] == 0 and os.path.isfile(out + ".json") and (tmp_path / "bound.png").is_file()
    tracks = read_npz(os.path.join(REPO, "demo", "demo_tracks.npz"))
    tracks["root"] = tracks["root"] + 1.0                       # not the demo's paths any more
    np.savez(tmp_path / "moved.npz", **tracks)
    with pytest.raises(DataError, match="not the demo data"):
        bayes_bound.main(args[:1] + [str(tmp_path / "moved.npz")] + args[2:])
