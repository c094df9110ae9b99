import numpy as np
import pytest

import convert_poses
from common.io import DataError, atomic_save_npz
from common.kinematics import axis_rotation
from common.readers import make_tracks
from common.schema import load
from common.skeletons import LR, SMPL24, SMPL24_PARENTS, TEMPLATE_OFFSETS, map_to_smpl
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


def _planted_walk(walk):
    """4 cycles of the walk clip along +x, turned to a 60 deg heading, with 12 planted swaps
    (whole body, legs, arms). Returns the swapped joints (T, 24, 3) and the planted frames."""
    cyc = walk[:-1]
    step = walk[-1, 0, :2] - walk[0, 0, :2]
    seq = np.concatenate([cyc + np.r_[k * step, 0] for k in range(4)])
    seq = seq @ axis_rotation("z", np.deg2rad(60)).T
    rng = np.random.default_rng(0)
    planted = rng.choice(np.arange(2, len(seq) - 2), size=12, replace=False)
    bad = seq.copy()
    groups = [list(LR.values()), [LR["knee"], LR["ankle"], LR["foot"]], [LR["elbow"], LR["wrist"], LR["hand"]]]
    for k, i in enumerate(planted):
        for l, r in groups[k % 3]:
            bad[i, [l, r]] = bad[i, [r, l]]
    return bad, planted


def test_swap_fix_finds_planted_swaps(tmp_path, walk_smpl):
    bad, planted = _planted_walk(walk_smpl)
    path = tmp_path / "t.npz"
    atomic_save_npz(path, **make_tracks(np.zeros(len(bad)), np.arange(len(bad)), bad[:, 0, :2], "s",
                                        "train", 30.0, "smpl24", bad))
    poses, report = _run(tmp_path, path, fit_iters=50)
    assert set(np.flatnonzero(poses["swap_fixed"])) == set(planted)
    assert report["swaps_fixed"] == 12


def _fix(t, root, causal, direct=np.ones(24, bool)):
    """fix_swaps on one person's track at 30 fps, on a copy; swapped (T,) bool."""
    n = len(t)
    return convert_poses.fix_swaps(t.copy(), np.zeros(n, int), np.arange(n), root, 30.0, direct,
                                   1.0, 0.2, 0.1, causal)


def test_causal_facing_labels_are_the_whole_track_rule_on_the_track_cut_there():
    # random costs with gaps: the forward argmin at t = the backtracked labelling of frames <= t at t
    rng = np.random.default_rng(0)
    T = 40
    unary, last = rng.uniform(0, 1, (T, 2)), rng.uniform(0, 1, (T, 2))
    agree, same = rng.uniform(-1, 1, T), rng.random(T) > 0.1
    causal = convert_poses.label_facing(unary, agree, same, 1.0, last)
    plain = [convert_poses.label_facing(np.r_[unary[:t], last[t:t + 1]], agree[:t + 1], same[:t + 1], 1.0)[-1]
             for t in range(T)]
    assert np.array_equal(causal, plain)


def test_causal_swap_fix_ignores_later_frames(walk_smpl):
    """val/test: the decision at frame t stays when the frames after t change; the whole-track
    rule (train) is the same as the causal one on the track cut at t, at t."""
    bad, planted = _planted_walk(walk_smpl)
    root = bad[:, 0, :2].astype(np.float64)
    no_feet = np.ones(24, bool)
    no_feet[list(LR["foot"])] = False                   # a source without feet: the walking cue only
    for direct in (np.ones(24, bool), no_feet):
        causal, plain = _fix(bad, root, True, direct), _fix(bad, root, False, direct)
        assert np.array_equal(causal, [_fix(bad[:t + 1], root[:t + 1], False, direct)[t] for t in range(len(bad))])
        plain_moved = 0
        for t in range(3, len(bad) - 1, 5):
            later, moved_root = bad.copy(), root.copy()
            moved_root[t + 1:] = 2 * root[t] - root[t + 1:]   # walks back after t ...
            assert np.array_equal(_fix(later, moved_root, True, direct)[:t + 1], causal[:t + 1])
            plain_moved += (_fix(later, moved_root, False, direct)[:t + 1] != plain[:t + 1]).any()
            for l, r in LR.values():                           # ... with its labels swapped
                later[t + 1:, [l, r]] = later[t + 1:, [r, l]]
            assert np.array_equal(_fix(later, moved_root, True, direct)[:t + 1], causal[:t + 1])
        assert set(np.flatnonzero(causal)) == set(planted) or not direct.all()
    assert plain_moved > 0                                     # the train rule looks ahead


def test_convert_keeps_the_whole_track_rule_on_train_only(tmp_path, walk_smpl):
    bad, _ = _planted_walk(walk_smpl)
    n = len(bad)
    root = bad[:, 0, :2].astype(np.float64)
    root = np.r_[root[:n // 2], 2 * root[n // 2] - root[n // 2:]]    # walks back halfway
    joints = smpl_to("h36m17", bad)                                  # no feet: the walking cue only
    person = np.repeat([0, 1, 2], n)
    path = tmp_path / "t.npz"
    atomic_save_npz(path, **make_tracks(person, np.tile(np.arange(n), 3), np.tile(root, (3, 1)), "s",
                                        np.array(["train", "val", "test"])[person], 30.0, "h36m17",
                                        np.tile(joints, (3, 1, 1))))
    poses, _ = _run(tmp_path, path, fit_iters=5)
    target, direct = map_to_smpl(joints.astype(np.float64), "h36m17")
    plain, causal = _fix(target, root, False, direct), _fix(target, root, True, direct)
    assert not np.array_equal(plain, causal)
    assert np.array_equal(poses["swap_fixed"], np.r_[plain, causal, causal])   # train, val, test


def _noisy_walks(walk, splits, frames=20):
    """One person per split, each the walk clip's first frames (30 fps) with its own 1 cm noise on
    the joints, so that bone lengths vary from frame to frame: a tracks dict."""
    rng = np.random.default_rng(1)
    joints = np.concatenate([walk[:frames] + rng.normal(0, 0.01, (frames, 24, 3)) for _ in splits])
    person = np.repeat(np.arange(len(splits)), frames)
    return make_tracks(person, np.tile(np.arange(frames), len(splits)), joints[:, 0, :2], "s",
                       np.asarray(splits)[person], 30.0, "smpl24", joints)


def _convert_tracks(tmp_path, tracks, name):
    path = tmp_path / f"{name}.npz"
    atomic_save_npz(path, **tracks)
    return convert_poses.convert(convert_poses.Config(input=str(path), fit_iters=50))[0]


def _bones(joints):
    """Bone lengths |joint - parent| (N, 23) of joints (N, 24, 3)."""
    return np.linalg.norm(joints[:, 1:] - joints[:, SMPL24_PARENTS[1:]], axis=-1)


def test_causal_fit_ignores_later_frames(tmp_path, walk_smpl):
    """val/test: a row's fitted pose is the same when the val/test tracks are cut right after it,
    also when the cut removes a whole val/test person (one that starts later) and with train rows."""
    tracks = _noisy_walks(walk_smpl, ["train", "val", "test"])
    tracks["frame"] = tracks["frame"] + np.where(tracks["split"] == "test", 10, 0)   # test person: frames 10-29
    whole = _convert_tracks(tmp_path, tracks, "whole")
    for t in (0, 4, 11, 15):
        keep = (tracks["frame"] <= t) | (tracks["split"] == "train")
        cut = _convert_tracks(tmp_path, {k: v[keep] if np.ndim(v) else v for k, v in tracks.items()}, f"cut{t}")
        for key in ("pose", "pelvis", "rotations"):
            assert np.allclose(cut[key], whole[key][keep], atol=1e-5), (t, key)


def test_fit_offsets_fitted_per_person_on_train_running_median_on_val_test(tmp_path, walk_smpl):
    tracks = _noisy_walks(walk_smpl, ["train", "val", "test"])
    poses = _convert_tracks(tmp_path, tracks, "mixed")
    assert not poses["swap_fixed"].any()                    # the fit's targets are the joints
    target, fitted = _bones(tracks["joints"].astype(np.float64)), _bones(poses["pose"])
    lengths = np.linalg.norm(poses["skeleton_offsets"][:, 1:], axis=-1)   # (P, 23)
    for p in range(3):
        rows = tracks["person"] == p
        if p == 0:   # train: the person's offsets, fitted from its whole-track median bone lengths
            assert np.allclose(fitted[rows], lengths[p], atol=1e-5)
            assert np.abs(lengths[p] - np.median(target[rows], 0)).max() > 1e-3
        else:        # val/test: fixed, the median over the frames up to each row
            running = [np.median(target[rows][:i + 1], 0) for i in range(rows.sum())]
            assert np.allclose(fitted[rows], running, atol=1e-5)
            assert np.allclose(lengths[p], running[-1], atol=1e-6)
    # train rows are fitted as when the file holds them alone: nothing of val/test reaches them
    rows = tracks["person"] == 0
    train = _convert_tracks(tmp_path, {k: v[rows] if np.ndim(v) else v for k, v in tracks.items()}, "train")
    for key in ("pose", "pelvis", "rotations"):
        assert np.allclose(poses[key][rows], train[key], atol=1e-12), key
    assert np.allclose(poses["skeleton_offsets"][0], train["skeleton_offsets"][0], atol=1e-12)


def _dirs(offsets):
    """Unit bone directions (..., 23, 3) of skeleton offsets (..., 24, 3)."""
    o = np.asarray(offsets, np.float64)[..., 1:, :]
    return o / np.linalg.norm(o, axis=-1, keepdims=True)


def test_val_test_directions_come_from_the_train_persons(tmp_path, walk_smpl):
    tracks = _noisy_walks(walk_smpl, ["train", "train", "val"])
    poses = _convert_tracks(tmp_path, tracks, "base")
    off = poses["skeleton_offsets"].astype(np.float64)
    mean = _dirs(off[:2].mean(0)[None])[0]              # the mean of the train persons' offsets
    assert np.allclose(_dirs(off[2]), mean, atol=1e-5)
    assert np.abs(_dirs(off[2]) - _dirs(TEMPLATE_OFFSETS)).max() > 1e-2
    # other train data: other val/test directions, same running-median lengths
    moved = tracks["joints"].copy()
    moved[tracks["person"] == 0, SMPL24.index("spine1")] += np.float32([0.03, 0.0, 0.0])
    other = _convert_tracks(tmp_path, {**tracks, "joints": moved}, "moved")
    val = tracks["person"] == 2
    assert np.abs(_dirs(other["skeleton_offsets"][2]) - _dirs(off[2])).max() > 1e-3
    assert np.allclose(np.linalg.norm(other["skeleton_offsets"][2], axis=-1),
                       np.linalg.norm(off[2], axis=-1), atol=1e-6)
    assert np.abs(other["pose"][val] - poses["pose"][val]).max() > 1e-3
    # no train rows (zero-shot): the template directions
    alone = _convert_tracks(tmp_path, {k: v[val] if np.ndim(v) else v for k, v in tracks.items()}, "alone")
    assert np.allclose(_dirs(alone["skeleton_offsets"][0]), _dirs(TEMPLATE_OFFSETS), atol=1e-5)


def test_fit_running_median_in_frame_order(walk_smpl):
    """fit_skeleton: val/test rows in any order give the same per-row fit (medians by frame)."""
    tracks = _noisy_walks(walk_smpl, ["train", "val"], frames=12)
    target = tracks["joints"].astype(np.float64)
    held, cfg = tracks["split"] == "val", convert_poses.Config(fit_iters=20)
    perm = np.r_[np.flatnonzero(~held), np.flatnonzero(held)[::-1]]   # val rows last frame first

    def fit(order):
        return convert_poses.fit_skeleton(target[order], tracks["person"][order], 2, held[order],
                                          tracks["frame"][order], np.ones(24), cfg)

    a, b = fit(np.arange(len(held))), fit(perm)
    for x, y in zip(a[:2], b[:2]):
        assert np.allclose(x[perm], y, atol=1e-9)
    assert np.allclose(a[2], b[2], atol=1e-12)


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
