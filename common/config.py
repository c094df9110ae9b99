"""One config system for every stage: a dataclass of defaults <- a YAML file <- the command line.

    python stage.py --config configs/stage.yaml --set key=value --key value

Every dataclass field is also a flag (`--key value`) whose help is the field's comment in the
dataclass source; values on the command line are parsed as YAML, so `--set fps=2.5`,
`--set filters=[rule,action]` and `--input path` all work. The stage's default YAML file
(configs/<stage>.yaml) is read when it exists, so a stage copied without configs/ runs on its
defaults. Unknown keys, malformed YAML and values of the wrong type are one-line errors naming
the file. `save_config` writes the resolved config beside an output so every result can be rerun
exactly.
"""
import argparse
import ast
import dataclasses
import inspect
import io
import os
import sys
import textwrap
import tokenize

import yaml

from common.io import DataError, atomic_write_text


def _parse_value(text):
    return yaml.safe_load(text) if text != "" else ""


def field_help(cfg_cls):
    """{field name: its comment} from the dataclass source: the comment on the field's line and the
    comment lines below it indented past the field (a comment at the field's indentation heads the
    next field and is not part of the previous one's help)."""
    src = textwrap.dedent(inspect.getsource(cfg_cls))
    body = ast.parse(src).body[0].body
    fields = [(node.lineno, node.col_offset, node.target.id) for node in body
              if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name)]
    comments = [(tok.start[0], tok.start[1], tok.string.lstrip("#").strip())
                for tok in tokenize.generate_tokens(io.StringIO(src).readline) if tok.type == tokenize.COMMENT]
    helps = {}
    for k, (line, col, name) in enumerate(fields):
        end = fields[k + 1][0] if k + 1 < len(fields) else float("inf")
        text, last = [], line
        for c_line, c_col, c_text in comments:
            if c_line == line or (c_line == last + 1 and c_line < end and c_col > col):
                text.append(c_text)
                last = c_line
        helps[name] = " ".join(text)
    return helps


def read_yaml(path):
    """A YAML file's mapping; a one-line DataError naming the file when it is not one."""
    try:
        with open(path) as f:
            loaded = yaml.safe_load(f) or {}
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        raise DataError(f"{path}: not valid YAML{where}: {getattr(e, 'problem', None) or e}") from None
    if not isinstance(loaded, dict):
        raise DataError(f"{path}: a config file must hold a mapping of key: value")
    return loaded


def load_config(cfg_cls, argv=None, description=None, default_yaml=None):
    """Build a `cfg_cls` instance from defaults, a YAML file (`--config`, else `default_yaml` when it
    exists) and command-line overrides."""
    names = [f.name for f in dataclasses.fields(cfg_cls)]
    defaults = {f.name: f.default for f in dataclasses.fields(cfg_cls)}
    helps = field_help(cfg_cls)
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--config", default=None, help="YAML file of config values (default: "
                        f"{default_yaml or 'none'}, when it exists)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override one config value (repeatable)")
    for name in names:
        text = helps.get(name) or name
        text = text if "default" in text else f"{text} (default: {defaults[name]!r})"   # a comment may say it
        parser.add_argument("--" + name.replace("_", "-"), dest="flag_" + name, default=None, metavar="VALUE",
                            help=text.replace("%", "%%"))
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)

    values, origin = {}, {}                     # origin: where each value came from, for errors
    config = args.config or (default_yaml if default_yaml and os.path.isfile(default_yaml) else None)
    if config:
        if not os.path.isfile(config):
            raise DataError(f"{config}: config file not found")
        values.update(read_yaml(config))
        origin.update({key: config for key in values})

    def parse(key, text, flag):                 # a text field keeps the text as typed ('a: b' is a mapping to YAML)
        origin[key] = flag
        if isinstance(defaults.get(key), str):
            return text
        try:
            return _parse_value(text)
        except yaml.YAMLError:
            raise DataError(f"{flag}: {text!r} is not a valid YAML value") from None
    for item in args.set:
        if "=" not in item:
            raise DataError(f"--set {item}: expected KEY=VALUE")
        key, text = item.split("=", 1)
        values[key.strip()] = parse(key.strip(), text, f"--set {key.strip()}")
    for name in names:
        text = getattr(args, "flag_" + name)
        if text is not None:
            values[name] = parse(name, text, "--" + name.replace("_", "-"))
    return make_config(cfg_cls, values, origin)


def make_config(cfg_cls, values, origin):
    """`cfg_cls(**values)` after checking the keys and coercing each value to its field's type;
    origin[key] (or origin itself, a string) names where a value came from, for the errors."""
    names = [f.name for f in dataclasses.fields(cfg_cls)]
    defaults = {f.name: f.default for f in dataclasses.fields(cfg_cls)}
    values = dict(values)
    where = (lambda key: origin) if isinstance(origin, str) else origin.get
    unknown = sorted(set(values) - set(names))
    if unknown:
        raise DataError(f"{where(unknown[0])}: unknown config key(s) {unknown}; known keys: {names}")
    for key, value in values.items():   # '5e-5' is a string to YAML 1.1: coerce to the field's type
        kind, bad = type(defaults[key]), f"{where(key)}: config key {key}"
        if kind is tuple and isinstance(value, str):                 # one path for a list of paths
            values[key] = (value,) if value else ()
        elif kind is tuple and not isinstance(value, (list, tuple)):
            raise DataError(f"{bad}: expected a list, got {value!r}")
        elif kind is tuple:
            values[key] = tuple(value)
        elif kind is bool and not isinstance(value, bool):
            raise DataError(f"{bad}: expected true or false, got {value!r}")
        elif kind in (int, float) and isinstance(value, (str, int, float)) and not isinstance(value, bool):
            try:
                values[key] = kind(value) if kind is float else int(value)
            except ValueError:
                raise DataError(f"{bad}: expected a number, got {value!r}") from None
    return cfg_cls(**values)


def save_config(cfg, out_path):
    """Write the resolved config next to `out_path` as `<out_path>.config.yaml`."""
    text = yaml.safe_dump(dataclasses.asdict(cfg), sort_keys=False)
    atomic_write_text(str(out_path) + ".config.yaml", text)
