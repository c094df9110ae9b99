import numpy as np
import pytest

from common.io import DataError
from common.readers import make_tracks
from common.windows import build_windows


def _tracks(fps=2.5, n=30):
    """Person 0 walks along x for n frames; person 1 is there from the start; person 2 appears
    only after frame 12."""
    person, frame, root = [], [], []
    for f in range(n):
        person += [0, 1]; frame += [f, f]; root += [(0.5 * f, 0.0), (0.5 * f, 1.0)]
        if f >= 12:
            person.append(2); frame.append(f); root.append((0.5 * f, 0.2))
    return make_tracks(person, frame, root, "s", "train", fps)


def test_shapes_and_content():
    w = build_windows(_tracks(), 9, 12, 2.5, max_neighbours=4)
    assert w["obs"].shape[1:] == (9, 2) and w["pred"].shape[1:] == (12, 2)
    assert w["neighbours"].shape[1:] == (4, 9, 2)
    first = np.flatnonzero((w["person"] == 0) & (w["start_frame"] == 0))[0]
    assert np.allclose(w["obs"][first, :, 0], 0.5 * np.arange(9))
    assert np.allclose(w["pred"][first, :, 0], 0.5 * np.arange(9, 21))


def test_neighbours_come_from_observed_frames_only():
    t = _tracks()
    w = build_windows(t, 9, 12, 2.5)
    # person 2 appears at frame 12: it is in the future of the window starting at 0 (obs 0..8)
    i = np.flatnonzero((w["person"] == 0) & (w["start_frame"] == 0))[0]
    nb = w["neighbours"][i][w["neighbours_valid"][i].any(-1)]
    assert len(nb) == 1 and np.allclose(nb[0, :, 1], 1.0)          # only person 1
    # changing every future row of the scene changes no input of that window
    t2 = {k: v.copy() if hasattr(v, "copy") else v for k, v in t.items()}
    t2["root"][t2["frame"] >= 9] += 100.0
    w2 = build_windows(t2, 9, 12, 2.5)
    j = np.flatnonzero((w2["person"] == 0) & (w2["start_frame"] == 0))[0]
    for k in ("obs", "neighbours", "neighbours_valid"):
        assert np.array_equal(w[k][i], w2[k][j])


def test_resampling_and_bad_rates():
    w = build_windows(_tracks(fps=7.5, n=80), 9, 12, 2.5)
    i = np.flatnonzero(w["person"] == 0)[0]
    assert np.allclose(np.diff(w["obs"][i, :, 0]), 1.5)             # every 3rd frame
    with pytest.raises(DataError, match="integer frame step"):
        build_windows(_tracks(fps=7.0, n=80), 9, 12, 2.5)
    with pytest.raises(DataError, match="consecutive frames"):
        build_windows(_tracks(n=10), 9, 12, 2.5)


def test_real_futures_from_one_or_several_sources(chdir_repo):
    from common.windows import real_futures
    one = real_futures("demo/demo_tracks.npz")
    two = real_futures(["demo/demo_tracks.npz", "demo/demo_tracks.npz"])
    assert one.shape[1:] == (13, 2) and np.allclose(one[:, 0], 0)
    assert np.array_equal(two, np.concatenate([one, one]))
