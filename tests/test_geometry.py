"""The shared 2-D geometry: one rotation and one body facing for numpy and torch callers."""
import numpy as np
import torch

from common.skeletons import body_facing, body_forward
from common.trajectories import rotate, rotate_xy


def test_rotate_is_the_plain_form_of_rotate_xy_and_works_on_tensors():
    rng = np.random.default_rng(0)
    for shape in [(2,), (13, 2), (7, 13, 2)]:
        xy, yaw = rng.normal(0, 5, shape), rng.uniform(-7, 7)
        plain = rotate(xy, np.cos(yaw), np.sin(yaw))
        assert np.allclose(rotate_xy(xy, yaw), plain, atol=1e-12, rtol=0)
        assert torch.allclose(rotate(torch.as_tensor(xy), np.cos(yaw), np.sin(yaw)), torch.as_tensor(plain))
    assert np.allclose(rotate(np.array([1.0, 0.0]), 0.0, 1.0), [0.0, 1.0])            # +90 deg: x -> y
    c, s = torch.tensor([[1.0], [0.0]]), torch.tensor([[0.0], [-1.0]])                 # per-row angles 0, -90 deg
    assert torch.allclose(rotate(torch.tensor([[[0.0, 1.0]], [[0.0, 1.0]]]), c, s),
                          torch.tensor([[[0.0, 1.0]], [[1.0, 0.0]]]))


def test_body_facing_is_left_cross_up_in_numpy_and_torch(walk_smpl):
    f = body_facing(walk_smpl)                                           # the walk clip walks along +x
    assert (f[:, 0] > 0).mean() > 0.95
    assert np.allclose(torch.as_tensor(f), body_facing(torch.as_tensor(walk_smpl)))
    unit = body_forward(walk_smpl)
    assert np.allclose(np.linalg.norm(unit, axis=-1), 1.0) and np.allclose(unit, f / np.linalg.norm(f, axis=-1, keepdims=True))
    hidden = walk_smpl.copy()
    hidden[:, :, :] = np.nan                                             # NaN joints count as zero
    assert np.array_equal(body_facing(hidden), np.zeros((len(hidden), 2)))
