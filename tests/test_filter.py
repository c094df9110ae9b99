import json

import numpy as np
import pytest

import filter_poses
from common.io import DataError
from common.schema import load, save
from common.skeletons import IDX


def _poses(walk, n_people=2, split="train"):
    """A poses dict: each person plays the walk clip's poses (pelvis-relative) for its frames."""
    T = len(walk)
    rel = (walk - walk[:, :1]).astype(np.float32)
    n = n_people * T
    return {"person": np.repeat(np.arange(n_people), T), "frame": np.tile(np.arange(T), n_people),
            "root": np.zeros((n, 2), np.float32), "scene": np.full(n, "s"), "split": np.full(n, split),
            "fps": np.float64(30.0), "joint_format": np.asarray("smpl24"),
            "pose": np.tile(rel, (n_people, 1, 1)), "pelvis": np.zeros((n, 3), np.float32),
            "rotations": np.tile(np.float32([1, 0, 0, 0]), (n, 24, 1)),
            "skeleton_person": np.arange(n_people), "skeleton_offsets": np.zeros((n_people, 24, 3), np.float32),
            "derived": np.zeros(24, bool), "fit_error": np.zeros((n, 24), np.float32),
            "swap_fixed": np.zeros(n, bool), "pose_valid": np.ones(n, bool)}


def test_rule_filter_hand_cases(walk_smpl):
    p = (walk_smpl[:1] - walk_smpl[:1, :1]).repeat(4, 0)
    p[1, IDX["head"], 2] = p[1, IDX["left_knee"], 2] - 0.01          # head below a knee
    p[2, IDX["right_ankle"], 2] = 0.05                                # ankle above the pelvis
    p[3, IDX["left_shoulder"], 2] = -0.01                             # shoulder below the pelvis
    assert list(filter_poses.rule_filter(p, 0.0)) == [False, True, True, True]
    q = p[:1].copy(); q[0, IDX["head"], 2] = 0.05                     # head 5 cm above the pelvis
    assert filter_poses.rule_filter(q, 0.0)[0] == False and filter_poses.rule_filter(q, 0.1)[0] == True


def test_consistency_filter_finds_a_jittered_frame(walk_smpl):
    d = _poses(walk_smpl, 1)
    rng = np.random.default_rng(0)
    d["pose"][17] += rng.normal(0, 0.1, size=(24, 3)).astype(np.float32)
    removed = filter_poses.consistency_filter(d["pose"], d["person"], d["frame"], 5, 2.0, 3)
    assert removed[17] and removed.sum() <= 2


def _jittered(walk, frames=(9, 17, 26)):
    d = _poses(walk, 1)
    rng = np.random.default_rng(0)
    for i in frames:
        d["pose"][i] += rng.normal(0, 0.1, size=(24, 3)).astype(np.float32)
    return d


def test_causal_consistency_filter_ignores_later_frames(walk_smpl):
    """val/test: the decision at frame t stays when the frames after t change (train's centred
    window and whole-sequence z-score look ahead)."""
    d = _jittered(walk_smpl)
    pose, person, frame = d["pose"], d["person"], d["frame"]
    causal = filter_poses.consistency_filter(pose, person, frame, 5, 2.0, 3, causal=True)
    plain = filter_poses.consistency_filter(pose, person, frame, 5, 2.0, 3)
    assert list(np.flatnonzero(causal)) == [9, 17, 26]
    rng = np.random.default_rng(1)
    plain_moved = 0
    for t in range(len(pose) - 1):
        later = pose.copy()
        later[t + 1:] += rng.normal(0, 0.1, size=later[t + 1:].shape).astype(np.float32)
        assert np.array_equal(filter_poses.consistency_filter(later, person, frame, 5, 2.0, 3, causal=True)[:t + 1],
                              causal[:t + 1])
        plain_moved += (filter_poses.consistency_filter(later, person, frame, 5, 2.0, 3)[:t + 1]
                        != plain[:t + 1]).any()
    assert plain_moved > 0


def test_filter_keeps_the_whole_sequence_rule_on_train_only(tmp_path, walk_smpl):
    d = _jittered(walk_smpl, frames=(4, 17, 26))        # frame 4: too early to judge causally
    pose, person, frame = d["pose"], d["person"], d["frame"]
    plain = filter_poses.consistency_filter(pose, person, frame, 5, 2.0, 3)
    causal = filter_poses.consistency_filter(pose, person, frame, 5, 2.0, 3, causal=True)
    assert plain[4] and not causal[4]
    three = _poses(walk_smpl, 3)
    three["pose"] = np.tile(pose, (3, 1, 1))
    three["split"] = np.array(["train", "val", "test"])[three["person"]]
    inp, out = tmp_path / "p.npz", tmp_path / "f.npz"
    save(inp, three, "poses")
    filter_poses.main(["--input", str(inp), "--out", str(out), "--filters", "[consistency]", "--figure", ""])
    assert np.array_equal(load(out, "poses")["removed_consistency"], np.r_[plain, causal, causal])


def test_action_filter_csv_json_and_report(tmp_path, walk_smpl, chdir_repo):
    d = _poses(walk_smpl, 2)
    inp = tmp_path / "p.npz"
    save(inp, d, "poses")
    csv = tmp_path / "a.csv"
    csv.write_text("scene,person,frame,action\ns,0,3,sitting\ns,0,4,walking\ns,1,,lying\n")
    js = tmp_path / "a.json"
    js.write_text(json.dumps([{"scene": "s", "person": 0, "frame": 3, "action": "sitting"},
                              {"scene": "s", "person": 1, "action": "lying"}]))
    for labels in (csv, js):
        out = tmp_path / "f.npz"
        rep = filter_poses.main(["--input", str(inp), "--out", str(out), "--actions", str(labels),
                                 "--filters", "[action]", "--figure", str(tmp_path / "pca.png")])
        f = load(out, "poses")
        expect = np.zeros(len(f["person"]), bool); expect[3] = True; expect[f["person"] == 1] = True
        assert np.array_equal(f["removed_action"], expect) and np.array_equal(f["pose_valid"], ~expect)
        assert rep["per_split"]["train"]["removed_action_pct"] == pytest.approx(100 * expect.mean())
        assert (tmp_path / "pca.png").stat().st_size > 10000


@pytest.mark.parametrize("case,msg", [("empty_split", "split 'val' has no valid pose"),
                                      ("missing_key", "missing key"), ("bad_actions", "expected columns"),
                                      ("unknown_filter", "unknown filter")])
def test_bad_input(tmp_path, walk_smpl, case, msg):
    d = _poses(walk_smpl, 2)
    argv_extra = []
    if case == "empty_split":
        d["split"] = np.where(d["person"] == 1, "val", "train"); d["pose_valid"][d["person"] == 1] = False
    if case == "unknown_filter":
        argv_extra = ["--filters", "[rule, magic]"]
    inp = tmp_path / "p.npz"
    np.savez(inp, **({k: v for k, v in d.items() if k != "pelvis"} if case == "missing_key" else d))
    actions = tmp_path / "a.csv"
    actions.write_text("who,when\n1,2\n" if case == "bad_actions" else "scene,person,frame,action\n")
    out = tmp_path / "f.npz"
    out.write_bytes(b"good")
    with pytest.raises(DataError, match=msg):
        filter_poses.main(["--input", str(inp), "--out", str(out), "--actions", str(actions),
                           "--figure", ""] + argv_extra)
    assert out.read_bytes() == b"good"
