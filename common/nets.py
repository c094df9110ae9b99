"""The multilayer perceptron every network of the project is built of (the locomotion actor and
critic, common/policy.py; LocoVal, common/locoval.py)."""
from torch import nn


def mlp(sizes):
    """Linear layers sizes[0] -> sizes[1] -> ... -> sizes[-1] with a ReLU after each but the last,
    as one nn.Sequential (so its parameters are named 0.weight, 0.bias, 2.weight, ...: the names in
    the committed checkpoints)."""
    layers = []
    for a, b in zip(sizes, sizes[1:]):
        layers += [nn.Linear(a, b), nn.ReLU()]
    return nn.Sequential(*layers[:-1])
