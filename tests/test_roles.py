"""One role per ETH/UCY recording (common/cases.py RECORDING_ROLES): the stages that learn from real
paths (the humanoid, the LocoVal) train, choose and measure on disjoint recordings. In the
Social-GAN layout every <recording>_train.txt / _val.txt is a portion of a recording that is another
scene's test file, so these tests build that layout and check that no future crosses roles."""
import os

import numpy as np
import pytest

from common import cases
from common.io import DataError
from conftest import shared


def _walkers(people, frames, seed, step=10):
    """Rows (frame, ped, x, y) of `people` walkers at 0.5-1.5 m/s, `frames` rows each, frame ids
    stepping by `step`, sorted by frame."""
    rng = np.random.default_rng(seed)
    rows = []
    for p in range(people):
        xy = rng.uniform(-5, 5, 2) + np.cumsum(rng.uniform(0.2, 0.6, (frames, 2)), 0)
        rows += [(step * f, p, *xy[f]) for f in range(frames)]
    return np.array(sorted(rows))


def _save(path, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    np.savetxt(path, rows, fmt="%.2f", delimiter="\t")


@pytest.fixture
def layout(tmp_path):
    """The Social-GAN layout in miniature: every recording of RECORDING_ROLES whole in its scene's
    test folder (the two training recordings have none), and cut in time into a _train and a _val
    portion in every other scene's folders, as in the real data: a portion's futures are futures of
    the whole file, so reading one under another role would show up as a shared future."""
    root = tmp_path / "eth_ucy"
    test_of = {"biwi_eth": "eth", "biwi_hotel": "hotel", "students001": "univ", "students003": "univ",
               "crowds_zara01": "zara1", "crowds_zara02": "zara2"}
    for k, rec in enumerate(r for role in cases.RECORDING_ROLES.values() for r in role):
        rows = _walkers(3, 60, k)
        if rec in test_of:
            _save(root / test_of[rec] / "test" / f"{rec}.txt", rows)
        train, val = rows[rows[:, 0] < 300], rows[rows[:, 0] >= 300]           # frames 0-29 | 30-59
        for scene in ("eth", "hotel", "univ", "zara1", "zara2"):
            if test_of.get(rec) != scene:
                _save(root / scene / "train" / f"{rec}_train.txt", train)
                _save(root / scene / "val" / f"{rec}_val.txt", val)
    return str(root)


def _keys(trajectory):
    return {tuple(np.round(t, 4).ravel()) for t in trajectory}


def test_roles_are_disjoint_and_cover_the_recordings():
    recs = [r for role in cases.RECORDING_ROLES.values() for r in role]
    assert len(recs) == len(set(recs)) == 8            # the eight ETH/UCY recordings, one role each


def test_recording_files_whole_file_or_both_portions(layout):
    assert [os.path.basename(f) for f in cases.recording_files(layout, "biwi_hotel")] == ["biwi_hotel.txt"]
    assert [os.path.basename(f) for f in cases.recording_files(layout, "crowds_zara03")] == \
        ["crowds_zara03_train.txt", "crowds_zara03_val.txt"]       # each read once, not once per folder
    with pytest.raises(DataError, match="recording 'nowhere' not found"):
        cases.recording_files(layout, "nowhere")


def test_role_futures_hold_only_their_recordings_and_cross_no_role(layout):
    f = {role: cases.role_futures(layout, role) for role in cases.RECORDING_ROLES}
    for role, recs in cases.RECORDING_ROLES.items():
        assert set(f[role]["scene"]) == set(recs)
        assert f[role]["trajectory"].shape[1:] == (13, 2)
    keys = {role: _keys(v["trajectory"]) for role, v in f.items()}
    assert not keys["train"] & keys["val"] and not keys["train"] & keys["test"] and not keys["val"] & keys["test"]
    # the split-based validation (every scene's val folder) holds futures of the test recordings
    split_val = cases.build_cases(cases.CasesConfig(source="eth_ucy", data=layout, split="val", max_per_scene=0))
    assert _keys(split_val["trajectory"]) & keys["test"]


def test_eth_real_time_axis_resampled(tmp_path, monkeypatch):
    """biwi_eth's rows are 0.24 s apart (TRUE_FPS): a walker at a constant velocity gives 13 points
    0.4 s apart (every 1 2/3 rows, interpolated) and its true speed."""
    path = tmp_path / "eth" / "test" / "biwi_eth.txt"
    os.makedirs(path.parent)
    v = np.array([1.2, 0.5])                                         # m/s on the real time axis
    dt = 1 / cases.TRUE_FPS["biwi_eth"]                               # 0.24 s
    np.savetxt(path, [(10 * f, 0, *(v * dt * f)) for f in range(40)], fmt="%.6f", delimiter="\t")
    monkeypatch.setattr(cases, "RECORDING_ROLES", {"val": ("biwi_eth",)})
    out = cases.role_futures(str(tmp_path), "val")
    t = out["trajectory"]                                             # (N, 13, 2)
    assert len(t) == 40 - cases.ETH_UCY_OBS - 20 + 1                  # 4.8 s = 20 rows of 0.24 s
    assert np.allclose(np.diff(t, axis=1), v * 0.4, atol=1e-5)
    assert np.allclose(out["velocity"], v, atol=1e-4)


def test_cases_by_role_subset_per_recording(layout):
    cfg = cases.CasesConfig(source="eth_ucy", data=layout, role="test", max_per_scene=5, seed=1)
    out = cases.build_cases(cfg)
    names, counts = np.unique(out["scene"], return_counts=True)
    assert list(names) == sorted(cases.RECORDING_ROLES["test"]) and (counts == 5).all()
    again = cases.build_cases(cfg)
    assert np.array_equal(out["trajectory"], again["trajectory"])     # seeded
    with pytest.raises(DataError, match="unknown role 'dev'"):
        cases.build_cases(cases.CasesConfig(source="eth_ucy", data=layout, role="dev"))


def test_real_data_no_future_of_one_role_in_another():
    """On the real ETH/UCY files: every 4.8 s future of each role's recordings, and no future (13
    positions to 0.1 mm) of one role appears in another; the split-based validation (the _val
    portions of every scene) would hold futures of the test recordings."""
    root = shared("eth_ucy")
    f = {role: cases.role_futures(root, role) for role in cases.RECORDING_ROLES}
    keys = {role: _keys(v["trajectory"]) for role, v in f.items()}
    assert all(len(k) > 1000 for k in keys.values())
    assert not keys["train"] & keys["val"] and not keys["train"] & keys["test"] and not keys["val"] & keys["test"]
    old_val = cases.build_cases(cases.CasesConfig(source="eth_ucy", data=root, split="val", max_per_scene=0))
    assert len(_keys(old_val["trajectory"]) & keys["test"]) > 100     # what the roles remove


def test_locomotion_table_has_a_row_per_recording(tmp_path):
    """A summary with per-recording parts (a case file with `scene`) gives its row, then one row per
    recording, in the humanoid's table (evaluate.py table --kind locomotion)."""
    import json
    import evaluate
    part = lambda rate, n: {"cases": n, "success_rate": rate, "no_fall_rate": 1.0, "mean_error_m": 0.1,
                            "mean_plausibility": 0.9}
    real = {**part(0.75, 4), "per_scene": {"biwi_hotel": part(1.0, 2), "students001": part(0.5, 2)}}
    paths = [tmp_path / "gen.json", tmp_path / "real.json"]
    for p, r in zip(paths, (part(0.9, 10), real)):
        p.write_text(json.dumps(r))
    out = tmp_path / "t.md"
    evaluate.main(["table", "--kind", "locomotion", "--mean", "false", "--metrics", f"[{paths[0]}, {paths[1]}]",
                   "--names", "[generated, real]", "--out", str(out)])
    rows = [line.split(" | ")[:2] for line in out.read_text().splitlines()[2:]]
    assert rows == [["| generated", "90.0 %"], ["| real", "75.0 %"], ["| real: biwi_hotel", "100.0 %"],
                    ["| real: students001", "50.0 %"]]
