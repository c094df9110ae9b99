import os
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPO)
SHARED = os.environ.get("EMLOCO_SHARED_DATA", os.path.join(REPO, "..", "shared", "data"))


def under_ci():
    """True when the environment says it is CI (CI=true, as GitHub Actions, GitLab CI and most others set it)."""
    return os.environ.get("CI", "").strip().lower() in ("true", "1", "yes")


def shared(*parts):
    """Path under ../shared/data. When it is absent: skip the test with a message, but under CI
    (CI=true) fail it, so that the real-data tests cannot pass there by not running."""
    path = os.path.join(SHARED, *parts)
    if not os.path.exists(path):
        if under_ci():
            pytest.fail(f"real data not found at {path} (set EMLOCO_SHARED_DATA): CI=true, "
                        "where the real-data tests must run", pytrace=False)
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
