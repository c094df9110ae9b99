import os
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPO)
SHARED = os.environ.get("EMLOCO_SHARED_DATA", os.path.join(REPO, "..", "shared", "data"))


def shared(*parts):
    """Path under ../shared/data, or skip the test with a message when it is absent."""
    path = os.path.join(SHARED, *parts)
    if not os.path.exists(path):
        pytest.skip(f"real data not found at {path} (set EMLOCO_SHARED_DATA): skipped")
    return path


@pytest.fixture(scope="session")
def walk_smpl():
    """SMPL-24 world joints (T, 24, 3) of the shipped DeepMimic walk clip, z-up metres."""
    from common.readers import deepmimic_smpl24, load_deepmimic_frames, shipped_motion
    return deepmimic_smpl24(load_deepmimic_frames(shipped_motion("humanoid3d_walk.txt")))


@pytest.fixture
def chdir_repo(monkeypatch):
    monkeypatch.chdir(REPO)
