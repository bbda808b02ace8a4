"""The optional dependencies: the core installs without the front ends' libraries, and a
command that needs a missing extra says which to install (exit 2, no traceback)."""

from __future__ import annotations

import importlib.util
import re

import pytest

from jawopt import cli
from jawopt.cli import main

from .conftest import INSTANCES, ROOT

tomllib = pytest.importorskip("tomllib")  # Python 3.11+

SQUARE = str(next(p for p in INSTANCES if p.stem == "square"))
# numba: the mechanics' compiled kernels (jawopt.mechanics.kernels), part of the engine
CORE = {"numpy", "scipy", "shapely", "networkx", "cvxpy", "clarabel", "pydantic", "numba"}


def _project() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]


def _name(requirement: str) -> str:
    return re.match(r"[A-Za-z0-9_.-]+", requirement).group(0).lower()


def test_the_core_dependencies_are_the_engines_only():
    assert {_name(r) for r in _project()["dependencies"]} == CORE


def test_every_extra_the_command_line_names_exists_and_dev_has_them_all():
    extras = _project()["optional-dependencies"]
    assert set(cli._EXTRA_OF.values()) <= set(extras)
    dev = next(r for r in extras["dev"] if r.startswith("jawopt["))
    assert set(dev[len("jawopt[") : -1].split(",")) == set(extras) - {"all", "dev"}


@pytest.mark.parametrize(
    ("argv", "absent", "extra"),
    [
        (["render", SQUARE, "-o", "out.svg"], "matplotlib", "plot"),
        (["topple", SQUARE, "--plot", "out.png"], "matplotlib", "plot"),
        (["existence", "triangle", "-o", "map.png"], "matplotlib", "plot"),
        (
            ["existence", "triangle", "-o", "map.png", "--scheduler", "tcp://h:1"],
            "distributed",
            "dask",
        ),
        (["export", SQUARE, "--dxf", "out.dxf"], "ezdxf", "export"),
        (["export", SQUARE, "--stl", "out.stl"], "stl", "export"),
        (["export", SQUARE, "--svg", "out.svg"], "matplotlib", "export"),
        (["simulate", SQUARE], "pymunk", "sim"),
        (["bench", str(ROOT / "instances"), "--simulate"], "pymunk", "sim"),
        (["serve"], "fastapi", "web"),
    ],
)
def test_a_missing_extra_is_named_before_any_work(
    monkeypatch, capsys, tmp_path, argv, absent, extra
):
    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == absent else real(name, *a)
    )
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert f"pip install 'jawopt[{extra}]'" in err, err
    assert "Traceback" not in err and err.count("\n") == 1, err
    assert not any(tmp_path.iterdir())  # stopped before writing anything


def test_the_json_export_needs_no_extra(monkeypatch, tmp_path):
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None)
    assert cli._extras_needed(
        cli._build_parser().parse_args(["export", SQUARE, "--json", str(tmp_path / "d.json")])
    ) == [("export", ())]
    hexagon = str(next(p for p in INSTANCES if p.stem == "hexagon-regular"))
    assert main(["export", hexagon, "--json", str(tmp_path / "d.json")]) == 0


def test_an_unforeseen_missing_extra_is_still_named(monkeypatch, capsys):
    def run(args):
        raise ModuleNotFoundError("No module named 'pymunk'", name="pymunk")

    monkeypatch.setattr(cli._inspect, "_cmd_poses", run)
    assert main(["poses", SQUARE]) == 2
    assert "pip install 'jawopt[sim]'" in capsys.readouterr().err


def test_a_missing_module_that_is_no_extra_is_a_bug(monkeypatch):
    def run(args):
        raise ModuleNotFoundError("No module named 'nonesuch'", name="nonesuch")

    monkeypatch.setattr(cli._inspect, "_cmd_poses", run)
    with pytest.raises(ModuleNotFoundError):
        main(["poses", SQUARE])
