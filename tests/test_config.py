import dataclasses

import pytest
import yaml

from common.config import load_config, save_config
from common.io import DataError


@dataclasses.dataclass
class Cfg:
    alpha: float = 0.5
    name: str = "a"
    items: tuple = ("x",)


def test_yaml_then_set_then_flags(tmp_path):
    f = tmp_path / "c.yaml"
    f.write_text("alpha: 2.0\nname: from_yaml\n")
    cfg = load_config(Cfg, ["--config", str(f), "--set", "alpha=3", "--items", "[p, q]"])
    assert cfg.alpha == 3 and cfg.name == "from_yaml" and list(cfg.items) == ["p", "q"]


def test_numbers_are_coerced_to_the_field_type():
    assert load_config(Cfg, ["--alpha", "5e-5"]).alpha == 5e-5
    with pytest.raises(DataError, match="expected a number"):
        load_config(Cfg, ["--alpha", "fast"])


def test_unknown_key_is_an_error():
    with pytest.raises(DataError, match="unknown config key"):
        load_config(Cfg, ["--set", "beta=1"])


def test_missing_config_file(tmp_path):
    with pytest.raises(DataError, match="config file not found"):
        load_config(Cfg, ["--config", str(tmp_path / "nope.yaml")])


def test_saved_beside_output(tmp_path):
    out = tmp_path / "result.npz"
    save_config(Cfg(alpha=7.0), out)
    assert yaml.safe_load(open(str(out) + ".config.yaml"))["alpha"] == 7.0


def test_text_fields_keep_the_text_and_one_path_is_a_list():
    cfg = load_config(Cfg, ["--name", "Demo: baseline, EmLoco", "--items", "only/one.npz"])
    assert cfg.name == "Demo: baseline, EmLoco" and cfg.items == ("only/one.npz",)
