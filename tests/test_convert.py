import numpy as np
import pytest

import convert_poses
from common.io import DataError, atomic_save_npz
from common.kinematics import axis_rotation
from common.readers import make_tracks
from common.schema import load
from common.skeletons import LR, SMPL24
from conftest import shared
from fixtures import smpl_to
from test_readers import bvh_text


def _run(tmp_path, inp, **over):
    out = str(tmp_path / "poses.npz")
    argv = ["--input", str(inp), "--out", out] + sum([[f"--{k.replace('_', '-')}", str(v)]
                                                       for k, v in over.items()], [])
    report = convert_poses.main(argv)
    return load(out, "poses"), report


def _walker_tracks(walk, fmt, path):
    """The walk clip (30 fps) as one person of a tracks file in source layout `fmt`."""
    j = walk if fmt == "smpl24" else smpl_to(fmt, walk)
    make = make_tracks(np.zeros(len(j)), np.arange(len(j)), walk[:, 0, :2], "s", "train", 30.0, fmt, j)
    atomic_save_npz(path, **make)
    return path


@pytest.mark.parametrize("fmt", ["h36m17", "jta22"])
def test_fit_reproduces_source_joints(tmp_path, walk_smpl, fmt):
    poses, report = _run(tmp_path, _walker_tracks(walk_smpl, fmt, tmp_path / "t.npz"))
    assert report["fit_error_mean_m"]["source_joints"] < 0.02
    assert poses["pose"].shape == (len(walk_smpl), 24, 3) and poses["derived"].sum() > 0
    assert np.allclose(poses["pose"][:, 0], 0)                       # pelvis-relative
    assert np.allclose(np.linalg.norm(poses["rotations"], axis=-1), 1, atol=1e-5)


def test_fit_on_bvh_fixture_and_real_cmu(tmp_path):
    p = tmp_path / "rot.bvh"
    p.write_text(bvh_text(0.0254 / 0.45, frames=40, seed=1))
    _, report = _run(tmp_path, p)
    assert report["fit_error_mean_m"]["source_joints"] < 0.02
    _, report = _run(tmp_path, shared("cmu_mocap", "16_41.bvh"))
    assert report["fit_error_mean_m"]["source_joints"] < 0.02
    per_joint = report["fit_error_per_joint_m"]
    assert set(per_joint) == set(SMPL24) and per_joint["spine2"]["derived"]


def test_swap_fix_finds_planted_swaps(tmp_path, walk_smpl):
    # 4 cycles of the walk clip along +x, then turned to walk along a 60 deg heading
    cyc = walk_smpl[:-1]
    step = walk_smpl[-1, 0, :2] - walk_smpl[0, 0, :2]
    seq = np.concatenate([cyc + np.r_[k * step, 0] for k in range(4)])
    seq = seq @ axis_rotation("z", np.deg2rad(60)).T
    rng = np.random.default_rng(0)
    planted = rng.choice(np.arange(2, len(seq) - 2), size=12, replace=False)
    bad = seq.copy()
    groups = [list(LR.values()), [LR["knee"], LR["ankle"], LR["foot"]], [LR["elbow"], LR["wrist"], LR["hand"]]]
    for k, i in enumerate(planted):
        for l, r in groups[k % 3]:
            bad[i, [l, r]] = bad[i, [r, l]]
    path = tmp_path / "t.npz"
    atomic_save_npz(path, **make_tracks(np.zeros(len(seq)), np.arange(len(seq)), seq[:, 0, :2], "s",
                                        "train", 30.0, "smpl24", bad))
    poses, report = _run(tmp_path, path, fit_iters=50)
    assert set(np.flatnonzero(poses["swap_fixed"])) == set(planted)
    assert report["swaps_fixed"] == 12


# ---------------------------------------------------------------- bad input
def _good_output(tmp_path):
    out = tmp_path / "poses.npz"
    out.write_bytes(b"earlier good output")
    return out


@pytest.mark.parametrize("case", ["missing", "unknown_format", "nan_joints", "truncated", "no_joints"])
def test_bad_input_is_one_clear_error_and_keeps_output(tmp_path, walk_smpl, case):
    out = _good_output(tmp_path)
    src = tmp_path / "in.npz"
    t = make_tracks(np.zeros(5), np.arange(5), walk_smpl[:5, 0, :2], "s", "train", 30.0, "smpl24",
                    walk_smpl[:5])
    expect = {"missing": "not found", "unknown_format": "unknown joint format 'foo'",
              "nan_joints": "NaN", "truncated": "truncated or corrupt", "no_joints": "no 3D joints"}[case]
    if case == "unknown_format":
        t["joint_format"] = np.asarray("foo")
    if case == "nan_joints":
        t["joints"] = t["joints"].copy(); t["joints"][2, 3, 1] = np.nan
    if case == "no_joints":
        t = {k: v for k, v in t.items() if k != "joints"}; t["joint_format"] = np.asarray("none")
    if case != "missing":
        np.savez(src, **t)
    if case == "truncated":
        src.write_bytes(src.read_bytes()[:200])
    with pytest.raises(DataError, match=expect) as e:
        convert_poses.main(["--input", str(src), "--out", str(out)])
    assert "in.npz" in str(e.value)
    assert out.read_bytes() == b"earlier good output"
