"""One config system for every stage: a dataclass of defaults <- a YAML file <- the command line.

    python stage.py --config configs/stage.yaml --set key=value --key value

Every dataclass field is also a flag (`--key value`); values on the command line are parsed as
YAML, so `--set fps=2.5`, `--set filters=[rule,action]` and `--input path` all work. Unknown keys
are an error. `save_config` writes the resolved config beside an output so every result can be
rerun exactly.
"""
import argparse
import dataclasses
import os
import sys

import yaml

from common.io import DataError, atomic_write_text


def _parse_value(text):
    return yaml.safe_load(text) if text != "" else ""


def load_config(cfg_cls, argv=None, description=None, default_yaml=None):
    """Build a `cfg_cls` instance from defaults, an optional YAML file and command-line overrides."""
    names = [f.name for f in dataclasses.fields(cfg_cls)]
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--config", default=default_yaml, help="YAML file with config values")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override one config value (repeatable)")
    for name in names:
        parser.add_argument("--" + name.replace("_", "-"), dest="flag_" + name, default=None,
                            metavar="VALUE", help=f"config value {name}")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)

    values = {}
    if args.config:
        if not os.path.isfile(args.config):
            raise DataError(f"{args.config}: config file not found")
        with open(args.config) as f:
            loaded = yaml.safe_load(f) or {}
        if not isinstance(loaded, dict):
            raise DataError(f"{args.config}: a config file must hold a mapping of key: value")
        values.update(loaded)
    defaults = {f.name: f.default for f in dataclasses.fields(cfg_cls)}
    # a text field keeps the text as typed ('a: b' would be a mapping to YAML)
    parse = lambda key, text: text if isinstance(defaults.get(key), str) else _parse_value(text)
    for item in args.set:
        if "=" not in item:
            raise DataError(f"--set {item}: expected KEY=VALUE")
        key, text = item.split("=", 1)
        values[key.strip()] = parse(key.strip(), text)
    for name in names:
        text = getattr(args, "flag_" + name)
        if text is not None:
            values[name] = parse(name, text)
    unknown = sorted(set(values) - set(names))
    if unknown:
        raise DataError(f"unknown config key(s) {unknown}; known keys: {names}")
    for key, value in values.items():   # '5e-5' is a string to YAML 1.1: coerce to the field's type
        kind = type(defaults[key])
        if kind is tuple and isinstance(value, str):                 # one path for a list of paths
            values[key] = (value,) if value else ()
        elif kind in (int, float) and isinstance(value, (str, int, float)) and not isinstance(value, bool):
            try:
                values[key] = kind(value) if kind is float else int(value)
            except ValueError:
                raise DataError(f"config key {key}: expected a number, got {value!r}") from None
    return cfg_cls(**values)


def save_config(cfg, out_path):
    """Write the resolved config next to `out_path` as `<out_path>.config.yaml`."""
    text = yaml.safe_dump(dataclasses.asdict(cfg), sort_keys=False)
    atomic_write_text(str(out_path) + ".config.yaml", text)
