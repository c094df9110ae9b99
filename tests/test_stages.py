"""The stages as a user copies them: no stage imports another, each runs from its own file and
`common/` alone, `--help` exits 0 with every option explained, and bad configs are one line."""
import ast
import dataclasses
import os
import shutil
import subprocess
import sys

import pytest

from conftest import REPO

STAGES = ["convert_poses", "filter_poses", "train_locomotion", "train_locoval", "train_htp", "evaluate"]
EVALUATE_SUBS = ["cases", "locomotion", "score", "metrics", "htp", "table"]


def imported_modules(path):
    """Top-level names of every module a file imports (also inside functions)."""
    names = set()
    for node in ast.walk(ast.parse(open(path).read())):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


@pytest.mark.parametrize("stage", STAGES)
def test_no_stage_imports_another(stage):
    others = imported_modules(os.path.join(REPO, stage + ".py")) & set(STAGES)
    assert not others, f"{stage}.py imports the stage(s) {sorted(others)}: move what they share to common/"


def test_common_imports_no_stage():
    for name in os.listdir(os.path.join(REPO, "common")):
        if name.endswith(".py"):
            assert not imported_modules(os.path.join(REPO, "common", name)) & set(STAGES), name


def stage_configs():
    import importlib
    from common.cases import CasesConfig
    out = [CasesConfig]
    for stage in STAGES:
        module = importlib.import_module(stage)
        out += [v for v in vars(module).values()
                if dataclasses.is_dataclass(v) and isinstance(v, type) and v.__module__ == stage]
    return out


def test_every_option_has_a_help_text_from_its_comment():
    from common.config import field_help
    configs = stage_configs()
    assert len(configs) >= 11                                  # 5 stage Configs + evaluate's 6
    for cfg_cls in configs:
        helps = field_help(cfg_cls)
        assert set(helps) == {f.name for f in dataclasses.fields(cfg_cls)}
        missing = [name for name, text in helps.items() if len(text) < 8]
        assert not missing, f"{cfg_cls.__module__}.{cfg_cls.__name__}: fields without a comment: {missing}"


def run(args, cwd, check=True):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["OMP_NUM_THREADS"] = "1"          # tiny runs: one thread each is faster on a shared machine
    r = subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    if check:
        assert r.returncode == 0, f"{args} in {cwd}:\n{r.stdout[-2000:]}\n{r.stderr[-3000:]}"
    return r


def test_help_exits_0_for_every_stage_and_subcommand():
    for stage in STAGES:
        r = run([stage + ".py", "--help"], REPO)
        assert "--seed" in r.stdout or stage == "evaluate", stage
    assert "cases" in run(["evaluate.py", "--help"], REPO).stdout
    for sub in EVALUATE_SUBS:
        r = run(["evaluate.py", sub, "--help"], REPO)
        assert "--out" in r.stdout and "config value out" not in r.stdout, sub


@pytest.mark.parametrize("text,msg", [("epochs: [1\n", "not valid YAML (line 2"),
                                      ("- 1\n- 2\n", "must hold a mapping"),
                                      ("epochs: many\n", "config key epochs: expected a number"),
                                      ("epoch: 3\n", "unknown config key(s) ['epoch']"),
                                      ("rotate: maybe\n", "config key rotate: expected true or false")])
def test_a_bad_config_is_one_line_naming_the_file(tmp_path, text, msg):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    r = run(["train_htp.py", "--config", str(bad)], REPO, check=False)
    assert r.returncode != 0 and "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and str(bad) in lines[0] and msg in lines[0], r.stderr


def test_a_bad_command_line_value_is_one_line_naming_the_flag():
    r = run(["train_htp.py", "--alphas", "[0, 1"], REPO, check=False)
    assert r.returncode != 0 and r.stderr.strip().splitlines() == [
        "train_htp: error: --alphas: '[0, 1' is not a valid YAML value"]


@pytest.fixture(scope="module")
def demo_poses(tmp_path_factory):
    """Converted and filtered demo poses, made by the stages in the repository."""
    d = tmp_path_factory.mktemp("demo")
    run(["convert_poses.py", "--input", "demo/demo_tracks.npz", "--fit-iters", "5", "--out", str(d / "p.npz")], REPO)
    run(["filter_poses.py", "--input", str(d / "p.npz"), "--out", str(d / "f.npz"), "--figure", ""], REPO)
    return d


def smallest_runs(stage, data):
    """The commands of a stage's smallest real run, from a folder holding only it and common/."""
    demo, ck = os.path.join(REPO, "demo"), os.path.join(REPO, "checkpoints")
    return {
        "convert_poses": [["--input", f"{demo}/demo_tracks.npz", "--fit-iters", "5", "--out", "out/p.npz"]],
        "filter_poses": [["--input", f"{data}/p.npz", "--actions", f"{demo}/demo_actions.csv",
                          "--out", "out/f.npz", "--figure", "out/pca.png"]],
        "train_locomotion": [["--out", "out/l.pt", "--workers", "1", "--steps-per-worker", "16",
                              "--minibatch", "16", "--iterations", "1"]],
        "train_locoval": [["--policy", f"{ck}/locomotion.pt", "--n-pairs", "16", "--n-test", "8",
                           "--epochs", "1", "--workers", "1", "--variants", "[traj_vel]"]],
        "train_htp": [["--data", f"{data}/f.npz", "--epochs", "1", "--heads", "2"]],
        "evaluate": [["cases", "--n", "2"],
                     ["locomotion", "--checkpoint", f"{ck}/locomotion.pt", "--workers", "1", "--film", "-1"],
                     ["score", "--checkpoint", f"{ck}/locoval_traj_vel.pt"]],
    }[stage]


@pytest.mark.parametrize("stage", STAGES)
def test_a_stage_runs_from_its_file_and_common_alone(stage, tmp_path, demo_poses):
    shutil.copy(os.path.join(REPO, stage + ".py"), tmp_path)
    shutil.copytree(os.path.join(REPO, "common"), tmp_path / "common",
                    ignore=shutil.ignore_patterns("__pycache__"))
    run([stage + ".py", "--help"], tmp_path)
    for args in smallest_runs(stage, demo_poses):
        run([stage + ".py", *args], tmp_path)
    written = [f for f in os.listdir(tmp_path / "out") if not f.endswith(".config.yaml")]
    assert written, f"{stage} wrote nothing under out/"
    assert sorted(os.listdir(tmp_path)) == sorted([stage + ".py", "common", "out"])   # default outputs under out/
