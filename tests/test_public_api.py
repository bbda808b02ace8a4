"""The curated public namespace."""

from __future__ import annotations

import importlib
import pkgutil

import jawopt


def test_all_is_sorted_and_complete():
    assert jawopt.__all__ == sorted(jawopt.__all__)
    public = {
        n
        for n in dir(jawopt)
        if not n.startswith("_") and not isinstance(getattr(jawopt, n), type(jawopt))
    }
    assert public <= set(jawopt.__all__) | {"annotations"}
    for name in jawopt.__all__:
        assert hasattr(jawopt, name), name


def test_every_module_imports_and_declares_all():
    for info in pkgutil.walk_packages(jawopt.__path__, "jawopt."):
        if info.name.endswith("__main__"):
            continue
        mod = importlib.import_module(info.name)
        if not info.name.split(".")[-1].startswith("_"):
            assert hasattr(mod, "__all__"), info.name
            assert list(mod.__all__) == sorted(mod.__all__), info.name


def test_errors_refine_builtins():
    assert issubclass(jawopt.InvalidPartError, ValueError)
    assert issubclass(jawopt.SolverError, RuntimeError)
    assert issubclass(jawopt.NonConvexPartError, jawopt.InvalidPartError)
