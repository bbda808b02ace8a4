"""The layering of the package: the engine never reaches up into its front ends.

The core (geometry, the part and its poses, instances, tolerances, errors, mechanics,
closure, design, io, generate) is what ``pip install jawopt`` installs without extras.
It must not import the command line, the web app, the exports, the simulation, the
plots or the existence map — not at the top of a module and not inside a function
either — so the core runs without fastapi, matplotlib, ezdxf, numpy-stl, pymunk or dask,
and a front end can change without touching the engine.
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parent.parent / "src"
PACKAGE = SRC / "jawopt"

CORE = (
    "jawopt.geometry",
    "jawopt.part",
    "jawopt.poses",
    "jawopt.instance",
    "jawopt.tolerances",
    "jawopt.errors",
    "jawopt.mechanics",
    "jawopt.closure",
    "jawopt.design",
    "jawopt.io",
    "jawopt.generate",
    "jawopt.rotations",
    "jawopt.suggest",
)
FRONT_ENDS = (
    "jawopt.cli",
    "jawopt.web",
    "jawopt.exports",
    "jawopt.simulate",
    "jawopt.plots",
    "jawopt.rotation_plot",
    "jawopt.existence",
)
# the third-party libraries of the extras ([web], [export], [sim], [dask]): importing
# the core must load none of them
EXTRAS = (
    "fastapi",
    "uvicorn",
    "starlette",
    "matplotlib",
    "ezdxf",
    "stl",
    "pymunk",
    "dask",
    "distributed",
)


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _core_files() -> list[Path]:
    files = []
    for name in CORE:
        base = PACKAGE.joinpath(*name.split(".")[1:])
        if base.is_dir():
            files += sorted(base.rglob("*.py"))
        else:
            files.append(base.with_suffix(".py"))
    return files


def _imported(module: str, is_package: bool, node: ast.Import | ast.ImportFrom) -> list[str]:
    """Every module an import statement may load, absolute (``from a import b`` names
    both ``a`` and ``a.b``, since b may be a submodule)."""
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names]
    if node.level:  # relative: resolve against the importing module's package
        package = module.split(".") if is_package else module.split(".")[:-1]
        base = package[: len(package) - (node.level - 1)]
        target = ".".join(base + ([node.module] if node.module else []))
    else:
        target = node.module or ""
    return [target] + [f"{target}.{alias.name}" for alias in node.names]


def _forbidden(name: str) -> str | None:
    for front in FRONT_ENDS:
        if name == front or name.startswith(front + "."):
            return front
    return None


def test_the_core_lists_real_modules():
    files = _core_files()
    assert files and all(f.is_file() for f in files), [str(f) for f in files if not f.is_file()]


def test_the_core_never_imports_a_front_end():
    problems = []
    for path in _core_files():
        module = _module_name(path)
        text = path.read_text(encoding="utf-8")
        tree = ast.parse(text, filename=str(path))
        for node in ast.walk(tree):  # every import, inside functions too
            if not isinstance(node, ast.Import | ast.ImportFrom):
                continue
            for name in _imported(module, path.name == "__init__.py", node):
                front = _forbidden(name)
                if front is not None:
                    line = ast.get_source_segment(text, node)
                    problems.append(
                        f"{module} imports {front}: {path.relative_to(SRC.parent)}:"
                        f"{node.lineno}: {line}"
                    )
                    break
    assert not problems, "the core imports a front end:\n" + "\n".join(problems)


def test_the_import_check_sees_relative_and_from_imports():
    def names(code: str, module: str, is_package: bool = False) -> list[str]:
        node = ast.parse(code).body[0]
        assert isinstance(node, ast.Import | ast.ImportFrom)
        return _imported(module, is_package, node)

    assert _forbidden("jawopt.web.app") == "jawopt.web"
    assert _forbidden("jawopt.website") is None
    assert "jawopt.web" in names("from .. import web", "jawopt.design.engine")
    assert "jawopt.plots" in names("from ..plots import plot_tip_intervals", "jawopt.io.schema")
    assert "jawopt.cli" in names("from jawopt import cli", "jawopt.part")
    assert "jawopt.exports.cad" in names("from .exports import cad", "jawopt", True)
    assert "jawopt.simulate" in names("import jawopt.simulate as sim", "jawopt.poses")


@pytest.mark.parametrize(
    "modules",
    [
        ("jawopt", "jawopt.design", "jawopt.mechanics", "jawopt.closure"),
        tuple(CORE),
    ],
    ids=["public", "every-core-package"],
)
def test_importing_the_core_loads_no_extra(modules):
    code = (
        "import importlib, json, sys\n"
        f"for name in {list(modules)!r}:\n"
        "    importlib.import_module(name)\n"
        "print(json.dumps(sorted(sys.modules)))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False, timeout=120
    )
    assert out.returncode == 0, out.stderr
    loaded = json.loads(out.stdout)
    extras = [m for m in loaded if m.split(".")[0] in EXTRAS]
    fronts = [m for m in loaded if _forbidden(m)]
    assert not extras, f"importing {', '.join(modules)} loads the extras' libraries: {extras}"
    assert not fronts, f"importing {', '.join(modules)} loads front ends: {fronts}"
