import contextlib
import os

import numpy as np
import pytest

import convert_poses
from common import cases
from common.io import DataError
from common.readers import (deepmimic_fk, load_deepmimic_frames, read_bvh, read_eth_ucy,
                            read_jta_json, read_ndjson, read_sdd, read_sdd_scales, read_source,
                            shipped_motion)
from common.schema import check, load
from common.skeletons import DEEPMIMIC_MOTION_DOFS, LAYOUTS
from common.windows import build_windows
from conftest import shared
from fixtures import smpl_to, two_walkers, write_jta_json, write_ndjson


# ---------------------------------------------------------------- ETH / UCY
@pytest.mark.parametrize("scene,count", [("eth", 364), ("hotel", 1197), ("zara1", 2356), ("zara2", 5910)])
def test_eth_ucy_real_test_windows(scene, count):
    t = read_eth_ucy(shared("eth_ucy", scene, "test"))
    assert set(t["split"]) == {"test"} and float(t["fps"]) == 2.5
    w = build_windows(t, 8, 12, 2.5)
    assert len(w["obs"]) == count          # the Social-GAN sample counts (data README)


def test_eth_ucy_real_splits():
    t = read_eth_ucy(shared("eth_ucy", "zara1"))
    assert set(t["split"]) == {"train", "val", "test"}
    assert "crowds_zara01" in set(t["scene"][t["split"] == "test"])


def test_eth_ucy_fixture(tmp_path):
    f = tmp_path / "scene.txt"
    f.write_text("".join(f"{10 * k}\t1\t{0.5 * k}\t1.0\n{10 * k}\t2\t0.0\t{0.4 * k}\n" for k in range(25)))
    t = read_eth_ucy(str(f))
    assert list(np.unique(t["frame"])) == list(range(25))
    assert np.allclose(t["root"][t["person"] == t["person"][0]][:3, 0], [0, 0.5, 1.0])


def test_eth_ucy_cases_read_a_file_shared_by_two_scene_folders_once(tmp_path):
    walk = "".join(f"{10 * k}\t1\t{0.5 * k}\t1.0\n" for k in range(25))
    for scene, own in (("a", "x_val.txt"), ("b", "y_val.txt")):   # leave-one-out val folders
        (tmp_path / scene / "val").mkdir(parents=True)
        (tmp_path / scene / "val" / own).write_text(walk)
        (tmp_path / scene / "val" / "z_val.txt").write_text(walk.replace("\t1.0", "\t3.0"))
    cfg = cases.CasesConfig(source="eth_ucy", data=str(tmp_path), scenes=("a", "b"), split="val",
                               max_per_scene=0)
    out = cases.build_cases(cfg)
    assert sorted(set(out["scene"])) == ["x_val", "y_val", "z_val"]
    assert len(out["scene"]) == 3 * (25 - 20 + 1)             # z_val's windows once, not twice


@pytest.mark.parametrize("text,msg", [("0 1 2\n10 1 2\n", "4 columns"), ("", "empty"),
                                      ("0 1 nan 2\n", "NaN"), ("0 1 a b\n", "not a")])
def test_eth_ucy_bad_input(tmp_path, text, msg):
    f = tmp_path / "bad.txt"
    f.write_text(text)
    with pytest.raises(DataError, match=msg) as e:
        read_eth_ucy(str(f))
    assert "bad.txt" in str(e.value)


# ---------------------------------------------------------------- JTA json / ndjson
def test_jta_json_camera_to_ground(tmp_path, walk_smpl):
    a, b = two_walkers(walk_smpl)
    path = tmp_path / "seq_1.json"
    write_jta_json(path, [a, b])
    t = read_jta_json(str(path))
    assert str(t["joint_format"]) == "jta22" and t["joints"].shape == (2 * len(a), 22, 3)
    true = smpl_to("jta22", a)
    got = t["joints"][t["person"] == 0]
    # heights come back up to the ankle-plane offset; distances are kept
    dz = got[..., 2] - true[..., 2]
    assert np.abs(dz - np.median(dz)).max() < 0.03
    assert np.allclose(np.linalg.norm(got[:, 0] - got[:, 21], axis=-1),
                       np.linalg.norm(true[:, 0] - true[:, 21], axis=-1), atol=1e-4)
    assert (got[..., 0, 2] > got[..., 21, 2] + 1.0).all()        # head top well above the ankle


def test_ndjson_variants(tmp_path, walk_smpl):
    a, b = two_walkers(walk_smpl[::12])
    for variant, fmt in (("trajnet", "none"), ("jta", "jta22"), ("jrdb", "blazepose33")):
        p = tmp_path / f"{variant}.ndjson"
        write_ndjson(p, [a, b], variant)
        t = read_ndjson(str(p), variant)
        assert str(t["joint_format"]) == fmt and float(t["fps"]) == 2.5
        assert list(np.unique(t["frame"])) == list(range(len(a)))      # frame step 12 removed
        if variant == "jrdb":
            assert t["pose_valid"].sum() == len(t["pose_valid"]) - 2    # null keypoints at f=1
    bad = tmp_path / "bad.ndjson"
    bad.write_text('{"track": {"f": 0, "p": 1, "x": 1.0}}\n')
    with pytest.raises(DataError, match="lacks field 'y'"):
        read_ndjson(str(bad))


# ---------------------------------------------------------------- BVH
def test_bvh_real_cmu():
    t = read_bvh(shared("cmu_mocap", "07_01.bvh"))
    assert abs(float(t["fps"]) - 120) < 0.01 and len(t["frame"]) == 316       # frame 0 skipped
    r = t["root"]
    speed = np.linalg.norm(r[-1] - r[0]) / (len(r) / float(t["fps"]))
    assert abs(speed - 1.37) < 0.05                                            # data README
    hips = t["joints"][:, 0, 2].mean()
    assert 0.8 < hips < 1.05
    head = LAYOUTS["cmu31"].index("Head")
    assert (t["joints"][:, head, 2] > hips + 0.3).all()


def bvh_text(scale, frames=3, seed=None):
    """A CMU-skeleton BVH with leg offsets of a 0.85 m leg, lengths multiplied by 1/scale;
    with a seed, smooth random joint rotations (+-25 deg)."""
    names = LAYOUTS["cmu31"]
    kids = {"Hips": ["LHipJoint", "RHipJoint", "LowerBack"], "LHipJoint": ["LeftUpLeg"],
            "LeftUpLeg": ["LeftLeg"], "LeftLeg": ["LeftFoot"], "LeftFoot": ["LeftToeBase"],
            "RHipJoint": ["RightUpLeg"], "RightUpLeg": ["RightLeg"], "RightLeg": ["RightFoot"],
            "RightFoot": ["RightToeBase"], "LowerBack": ["Spine"], "Spine": ["Spine1"],
            "Spine1": ["Neck", "LeftShoulder", "RightShoulder"], "Neck": ["Neck1"], "Neck1": ["Head"],
            "LeftShoulder": ["LeftArm"], "LeftArm": ["LeftForeArm"], "LeftForeArm": ["LeftHand"],
            "LeftHand": ["LeftFingerBase", "LThumb"], "LeftFingerBase": ["LeftHandIndex1"],
            "RightShoulder": ["RightArm"], "RightArm": ["RightForeArm"], "RightForeArm": ["RightHand"],
            "RightHand": ["RightFingerBase", "RThumb"], "RightFingerBase": ["RightHandIndex1"]}
    off = {"LeftUpLeg": (0.1, -0.05, 0), "LeftLeg": (0, -0.43, 0), "LeftFoot": (0, -0.42, 0),
           "RightUpLeg": (-0.1, -0.05, 0), "RightLeg": (0, -0.43, 0), "RightFoot": (0, -0.42, 0),
           "Spine": (0, 0.12, 0), "Spine1": (0, 0.15, 0), "Neck1": (0, 0.2, 0), "Head": (0, 0.1, 0),
           "LeftArm": (0.18, 0.0, 0), "LeftForeArm": (0.27, 0, 0), "LeftHand": (0.25, 0, 0),
           "RightArm": (-0.18, 0, 0), "RightForeArm": (-0.27, 0, 0), "RightHand": (-0.25, 0, 0)}
    lines = ["HIERARCHY"]

    def emit(n, depth):
        o = np.array(off.get(n, (0.0, 0.0, 0.05))) / scale
        lines.append("  " * depth + ("ROOT " if n == "Hips" else "JOINT ") + n)
        lines.append("  " * depth + "{")
        lines.append("  " * depth + f"  OFFSET {o[0]:.5f} {o[1]:.5f} {o[2]:.5f}")
        lines.append("  " * depth + ("  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation"
                                     if n == "Hips" else "  CHANNELS 3 Zrotation Yrotation Xrotation"))
        for k in kids.get(n, []):
            emit(k, depth + 1)
        if n not in kids:
            lines.append("  " * depth + "  End Site\n" + "  " * depth + "  {\n" + "  " * depth
                         + "    OFFSET 0 0.05 0\n" + "  " * depth + "  }")
        lines.append("  " * depth + "}")
    emit("Hips", 0)
    width = 6 + 3 * (len(names) - 1)
    lines += ["MOTION", f"Frames: {frames}", "Frame Time: 0.0333333"]
    for f in range(frames):
        row = np.zeros(width)
        row[:3] = np.array([0.0, 0.9, 0.05 * f]) / scale
        if seed is not None:
            phase = np.random.default_rng(seed).uniform(0, 2 * np.pi, width - 3)
            row[3:] = 25 * np.sin(phase + 0.2 * f)
        lines.append(" ".join(f"{v:.5f}" for v in row))
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("scale,units", [(1.0, "m"), (0.01, "cm"), (0.0254, "inch"), (0.0254 / 0.45, "cmu")])
def test_bvh_units_detected(tmp_path, scale, units):
    p = tmp_path / "x.bvh"
    p.write_text(bvh_text(scale))
    t = read_bvh(str(p), skip_first=False)
    assert abs(t["joints"][0, 0, 2] - 0.9) < 1e-3            # hips 0.9 m up whatever the units
    assert abs(float(t["fps"]) - 30) < 0.01


def test_bvh_folder_one_person_and_scene_per_clip(tmp_path, chdir_repo):
    for name, seed in (("a", 1), ("b", 2)):
        (tmp_path / f"{name}.bvh").write_text(bvh_text(1.0, frames=5, seed=seed))
    t = read_source(str(tmp_path))
    assert sorted(set(t["scene"].tolist())) == ["a", "b"] and len(np.unique(t["person"])) == 2
    assert len(t["frame"]) == 2 * 4                                  # frame 0 (T-pose) of each skipped
    # convert_poses assigns held-out clips by scene
    out = tmp_path / "poses.npz"
    convert_poses.main(["--input", str(tmp_path), "--scene-splits", "[b=test]", "--fit-iters", "5",
                        "--out", str(out)])
    p = load(str(out), "poses")
    assert set(p["split"][p["scene"] == "b"].tolist()) == {"test"}
    assert set(p["split"][p["scene"] == "a"].tolist()) == {"train"}
    with pytest.raises(DataError, match="scene_splits item 'c=test'"):
        convert_poses.main(["--input", str(tmp_path), "--scene-splits", "[c=test]", "--out", str(out)])


def test_bvh_bad_input(tmp_path):
    p = tmp_path / "other.bvh"
    p.write_text(bvh_text(1.0).replace("LeftToeBase", "LeftToe"))
    with pytest.raises(DataError, match="unknown joint format"):
        read_bvh(str(p))
    p.write_text("HIERARCHY\nROOT Hips\n")
    with pytest.raises(DataError, match="not a BVH"):
        read_bvh(str(p))


# ---------------------------------------------------------------- AMASS
def write_amass(path, frames=6, seed=None, joints=52):
    """An AMASS-format .npz (SMPL-H: 52 joints): z-up root orientation (+90 deg about x), walking +x."""
    poses = np.zeros((frames, 3 * joints))
    if seed is not None:
        poses[:, 3:] = np.random.default_rng(seed).uniform(-0.5, 0.5, (frames, 3 * joints - 3))
    poses[:, 0] = np.pi / 2
    trans = np.stack([0.05 * np.arange(frames), np.zeros(frames), np.full(frames, 0.95)], -1)
    np.savez(path, poses=poses, trans=trans, betas=np.zeros(16), gender="neutral", mocap_framerate=120.0)


def test_amass_rest_pose_is_z_up(tmp_path):
    from common.skeletons import IDX
    write_amass(tmp_path / "a.npz")
    t = read_source(str(tmp_path / "a.npz"))
    assert str(t["joint_format"]) == "smpl24" and float(t["fps"]) == 120.0 and len(t["frame"]) == 6
    rel = t["joints"][0] - t["joints"][0, 0]
    assert abs(rel[IDX["head"], 2] - 0.60) < 1e-5 and abs(rel[IDX["left_ankle"], 2] + 0.90) < 1e-5
    assert abs(rel[IDX["left_hip"], 0] - 0.085) < 1e-5                 # SMPL's left is +x at rest
    assert np.allclose(t["root"][:, 0], 0.05 * np.arange(6), atol=1e-6)


def test_amass_folder_bones_and_bad_input(tmp_path, chdir_repo):
    from common.skeletons import SMPL24_PARENTS, TEMPLATE_OFFSETS
    write_amass(tmp_path / "a.npz", seed=1); write_amass(tmp_path / "b.npz", seed=2, joints=24)
    t = read_source(str(tmp_path))
    assert len(np.unique(t["person"])) == 2 and sorted(set(t["scene"].tolist())) == ["a", "b"]
    bones = np.linalg.norm(t["joints"][:, 1:] - t["joints"][:, SMPL24_PARENTS[1:]], axis=-1)
    assert np.allclose(bones, np.linalg.norm(TEMPLATE_OFFSETS[1:], axis=-1), atol=1e-5)
    out = tmp_path / "poses.npz"
    convert_poses.main(["--input", str(tmp_path / "a.npz"), "--fit-iters", "5", "--out", str(out)])
    assert load(str(out), "poses")["pose"].shape == (6, 24, 3)
    np.savez(tmp_path / "bad.npz", poses=np.zeros((4, 66)))
    with pytest.raises(DataError, match="missing \\['trans', 'mocap_framerate'\\]"):
        read_source(str(tmp_path / "bad.npz"), "amass")


# ---------------------------------------------------------------- DeepMimic clips
def test_deepmimic_fk_matches_pybullet():
    import pybullet as pb
    import pybullet_data
    from common.kinematics import Y_UP_TO_Z_UP
    frames = load_deepmimic_frames(shipped_motion("humanoid3d_walk.txt"))[::7]
    ours, _ = deepmimic_fk(frames)
    cid = pb.connect(pb.DIRECT)
    try:
        body = pb.loadURDF(os.path.join(pybullet_data.getDataPath(), "humanoid/humanoid.urdf"),
                           globalScaling=0.25, useFixedBase=True, physicsClientId=cid)
        link = {pb.getJointInfo(body, j, physicsClientId=cid)[1].decode(): j
                for j in range(pb.getNumJoints(body, physicsClientId=cid))}
        names = LAYOUTS["deepmimic"]
        for k, fr in enumerate(frames):
            w, x, y, z = fr[4:8]
            pb.resetBasePositionAndOrientation(body, fr[1:4], [x, y, z, w], physicsClientId=cid)
            col = 8
            for j, dof in DEEPMIMIC_MOTION_DOFS:
                v = fr[col:col + dof]
                pb.resetJointStateMultiDof(body, link[names[j]],
                                           [v[1], v[2], v[3], v[0]] if dof == 4 else [v[0]],
                                           physicsClientId=cid)
                col += dof
            for j in range(15):
                pos = np.array(pb.getLinkState(body, link[names[j]], computeForwardKinematics=True,
                                               physicsClientId=cid)[4])
                assert np.allclose(pos @ Y_UP_TO_Z_UP.T, ours[k, j], atol=2e-3), (k, names[j])
    finally:
        pb.disconnect(cid)


def test_read_source_dispatch(tmp_path):
    t = read_source(shipped_motion("humanoid3d_walk.txt"))
    assert str(t["joint_format"]) == "deepmimic" and abs(float(t["fps"]) - 30) < 0.01
    with pytest.raises(DataError, match="not found"):
        read_source(str(tmp_path / "missing.bvh"))
    (tmp_path / "x.weird").write_text("1")
    with pytest.raises(DataError, match="unknown input format"):
        read_source(str(tmp_path / "x.weird"))


# ---------------------------------------------------------------- Stanford Drone Dataset
SDD_SCALES = "gates:\n  video0:\n    scale: 0.04\n    certainty: 1.0\n  video1:\n    scale: 0.05\n    certainty: 0.0\n"


def sdd_box(track, x, y, frame, label="Pedestrian", lost=0, w=20, h=30):
    """An annotations.txt row whose box is centred on pixel (x, y)."""
    return (f"{track} {x - w / 2:g} {y - h / 2:g} {x + w / 2:g} {y + h / 2:g} {frame} {lost} 0 "
            f"{frame % 2} \"{label}\"\n")


def write_sdd(root, scales=SDD_SCALES, frames=60):
    """Two videos of 'gates' at 30 fps. video0: pedestrian 0 walks +x at 1 px/frame (lost at frame
    24), pedestrian 1 walks +y at 1.5 px/frame, biker 2 rides -y at 4 px/frame; video1: pedestrian 0
    (the same track id) walks -x at 2 px/frame."""
    v0 = "".join(sdd_box(0, 100 + f, 200, f, lost=int(f == 24)) + sdd_box(1, 300, 50 + 1.5 * f, f)
                 + sdd_box(2, 500, 900 - 4 * f, f, "Biker") for f in range(frames))
    v1 = "".join(sdd_box(0, 800 - 2 * f, 400, f) for f in range(frames))
    for video, text in (("video0", v0), ("video1", v1)):
        (root / "annotations" / "gates" / video).mkdir(parents=True)
        (root / "annotations" / "gates" / video / "annotations.txt").write_text(text)
    if scales is not None:
        (root / "estimated_scales.yaml").write_text(scales)
    return root


def test_sdd_fixture_metres_frames_and_filters(tmp_path):
    root = write_sdd(tmp_path / "sdd")
    t = read_sdd(str(root))
    check(t, "tracks", "sdd")
    assert float(t["fps"]) == 2.5 and str(t["joint_format"]) == "none"
    assert set(t["scene"]) == {"gates_video0", "gates_video1"} and set(t["split"]) == {"train"}
    # pedestrians only (no biker), one person per (video, track id) though both videos have id 0
    persons = {(str(s), int(p)) for s, p in zip(t["scene"], t["person"])}
    assert len(persons) == 3 and len(set(t["person"])) == 3
    got = {}
    for p in np.unique(t["person"]):
        m = t["person"] == p
        got[(str(t["scene"][m][0]), round(float(t["root"][m][0, 0]), 3))] = (t["frame"][m], t["root"][m])
    # every 12th frame (0, 12, 24, 36, 48 -> 0..4); pedestrian 0 of video0 lost at frame 24
    frames, root0 = got[("gates_video0", 4.0)]                    # (100 px) x 0.04 m/px
    assert list(frames) == [0, 1, 3, 4]
    assert np.allclose(root0, [[(100 + 12 * k) * 0.04, 200 * 0.04] for k in (0, 1, 3, 4)], atol=1e-5)
    frames, root1 = got[("gates_video0", 12.0)]                   # (300 px) x 0.04 m/px
    assert list(frames) == [0, 1, 2, 3, 4]
    assert np.allclose(root1, [[300 * 0.04, (50 + 18 * k) * 0.04] for k in range(5)], atol=1e-5)
    frames, root2 = got[("gates_video1", 40.0)]                   # (800 px) x 0.05 m/px
    assert list(frames) == [0, 1, 2, 3, 4]
    assert np.allclose(root2, [[(800 - 24 * k) * 0.05, 400 * 0.05] for k in range(5)], atol=1e-5)
    # the known pixel speeds come back in m/s: px/frame x 30 fps x scale
    speed = lambda r: np.linalg.norm(np.diff(r, axis=0), axis=-1) * 2.5
    assert np.allclose(speed(root1), 1.5 * 30 * 0.04) and np.allclose(speed(root2), 2 * 30 * 0.05)


def test_sdd_options(tmp_path):
    root = write_sdd(tmp_path / "sdd")
    full = read_sdd(str(root), fps=None)                          # 30 fps: every frame but the lost one
    assert float(full["fps"]) == 30 and len(full["frame"]) == 3 * 60 - 1
    assert list(np.unique(full["frame"])) == list(range(60))
    every = read_sdd(str(root), labels=None)                      # + the biker
    assert len(set(every["person"])) == 4
    with pytest.warns(UserWarning, match="video1.*no rows in view"):   # video1 has no biker
        bikers = read_sdd(str(root), labels=["biker"], fps=10)
    assert len(set(bikers["person"])) == 1 and float(bikers["fps"]) == 10
    assert np.allclose(np.linalg.norm(np.diff(bikers["root"], axis=0), axis=-1) * 10, 4 * 30 * 0.04)
    t = read_sdd(str(root), splits={"gates_video1": "test"}, split="val")
    assert {(str(s), str(p)) for s, p in zip(t["scene"], t["split"])} == {
        ("gates_video0", "val"), ("gates_video1", "test")}
    (tmp_path / "splits.yaml").write_text("train: [gates_video0]\ntest: [gates_video1]\n")
    t = read_sdd(str(root), splits=str(tmp_path / "splits.yaml"))
    assert set(t["split"][t["scene"] == "gates_video1"]) == {"test"}
    # one video's file; the scale file found three folders up; a text and a JSON scale file
    one = read_sdd(str(root / "annotations" / "gates" / "video1" / "annotations.txt"))
    assert set(one["scene"]) == {"gates_video1"} and np.isclose(one["root"][0, 0], 40.0)
    (tmp_path / "s.txt").write_text("# scene video m/px\ngates video0 0.1\ngates video1 0.1\n")
    t = read_sdd(str(root), scales=str(tmp_path / "s.txt"))
    assert np.isclose(t["root"][t["scene"] == "gates_video1"][0, 0], 80.0)
    (tmp_path / "s.json").write_text('{"gates": {"video0": 0.02, "video1": {"scale": 0.02}}}')
    assert read_sdd_scales(str(tmp_path / "s.json")) == {("gates", "video0"): 0.02, ("gates", "video1"): 0.02}
    # read_source: auto-detected from the root, a scene folder and an annotations.txt
    for p in (root, root / "annotations" / "gates", root / "annotations" / "gates" / "video0" / "annotations.txt"):
        assert float(read_source(str(p))["fps"]) == 2.5
    assert set(read_source(str(root), "sdd", split="test")["split"]) == {"test"}
    (tmp_path / "eth").mkdir()                                    # an ETH/UCY folder stays ETH/UCY
    (tmp_path / "eth" / "scene.txt").write_text("".join(f"{10 * k}\t1\t{0.5 * k}\t1.0\n" for k in range(5)))
    assert set(read_source(str(tmp_path / "eth"))["scene"]) == {"scene"}


@pytest.mark.parametrize("where,text,msg", [
    ("ann", "", "empty file"),
    ("ann", "0 1 2 3 4 5 0 0 0\n", "expected 10 columns"),
    ("ann", '0 1 2 3 4 5 0 0 0 "Pedestrian"\n0 1 2 3 x 6 0 0 0 "Pedestrian"\n', ":2: not a number"),
    ("ann", '0 1 2 3 4 5 0 0 0 "Pedestrian"\n0 1 nan 3 4 6 0 0 0 "Pedestrian"\n', ":2: NaN"),
    ("ann", '0 1 2 3 4 5.5 0 0 0 "Pedestrian"\n', "integers"),
    ("ann", '0 1 2 3 4 12 0 0 0 "Pedestrian"\n0 1 2 3 4 12 0 0 0 "Pedestrian"\n', "twice in one frame"),
    ("ann", '0 1 2 3 4 12 1 0 0 "Pedestrian"\n1 1 2 3 4 12 0 0 0 "Biker"\n', "no rows in view"),
    ("scales", "coupa:\n  video0: {scale: 0.027}\n", "no scale for scene 'gates' video 'video0'"),
    ("scales", "gates:\n  video0: {scale: .nan}\n  video1: {scale: 0.05}\n", "scale of gates/video0"),
    ("scales", "gates:\n  video0: -1\n  video1: 0.05\n", "positive number"),
    ("scales", "", "empty scale file"),
    ("scales", "gates: [1, 2]\n", "scene -> video -> scale"),
    ("scales", "gates: {video0: [\n", "not a YAML"),
])
def test_sdd_bad_input(tmp_path, where, text, msg):
    root = write_sdd(tmp_path / "sdd")
    bad = root / ("estimated_scales.yaml" if where == "scales" else "annotations/gates/video0/annotations.txt")
    bad.write_text(text)
    with pytest.warns(UserWarning) if msg == "no rows in view" else contextlib.nullcontext():
        with pytest.raises(DataError, match=msg) as e:
            read_sdd(str(root / "annotations" / "gates" / "video0"))
    assert str(bad) in str(e.value)


def test_sdd_bad_setup(tmp_path):
    root = write_sdd(tmp_path / "sdd", scales=None)
    with pytest.raises(DataError, match="no scale file") as e:
        read_sdd(str(root))
    assert "annotations.txt" in str(e.value)
    with pytest.raises(DataError, match="not 30 fps divided"):
        read_sdd(str(root), scales={"gates": {"video0": 0.04, "video1": 0.05}}, fps=4)
    (root / "annotations" / "nowhere").mkdir()
    with pytest.raises(DataError, match="no annotations.txt"):
        read_sdd(str(root / "annotations" / "nowhere"))
    with pytest.raises(DataError, match="splits must be one of"):
        read_sdd(str(root), scales={"gates": {"video0": 0.04, "video1": 0.05}}, splits={"gates": "dev"})


def test_sdd_label_with_space_and_blank_lines(tmp_path):
    video = tmp_path / "annotations" / "quad" / "video3"
    video.mkdir(parents=True)
    (video / "annotations.txt").write_text(
        "\n" + sdd_box(5, 40, 60, 0, "Golf Cart") + "\n" + sdd_box(6, 10, 20, 0) + sdd_box(6, 10, 32, 12))
    scales = {"quad": {"video3": {"scale": 0.5, "certainty": 1.0}}}
    t = read_sdd(str(video / "annotations.txt"), scales=scales, labels=("golf cart",))
    assert np.allclose(t["root"], [[20, 30]]) and set(t["scene"]) == {"quad_video3"}
    t = read_sdd(str(video / "annotations.txt"), scales=scales)
    assert list(t["frame"]) == [0, 1] and np.allclose(t["root"], [[5, 10], [5, 16]])
