"""Check bundled instances' design outcomes by an independent method, and record them.

For each instance the design engine runs twice: with the closed-form mechanics (the
default) and with the contact-mode LPs of docs/model.md §4.1 (``FeasibilityOptions(backend=
"lp")``, 50–150× slower: minutes per instance).  When both agree on whether a design
exists and on the best objective (to 1e-6 relative), the outcome is written into the
instance's ``expected`` block (``design_exists``, ``best_objective`` or
``no_design_reason``, and a note naming the check); otherwise the disagreement is printed
and nothing is written.

    .venv/bin/python scripts/verify_expected.py instances/square.json ... [--write]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from jawopt.design import DesignOptions, design_jaws
from jawopt.io import load_instance, save_instance
from jawopt.mechanics.feasible import FeasibilityOptions

NOTE = "design outcome checked against the LP mechanics backend (scripts/verify_expected.py)"


def verify(path: Path, write: bool) -> bool:
    inst = load_instance(path)
    t0 = time.perf_counter()
    fast = design_jaws(inst, top=1)
    t1 = time.perf_counter()
    slow = design_jaws(
        inst, top=1, options=DesignOptions(feasibility=FeasibilityOptions(backend="lp"))
    )
    t2 = time.perf_counter()
    best = [r.designs[0].objective if r.designs else None for r in (fast, slow)]
    agree = fast.found == slow.found and (
        not fast.found or abs(best[0] - best[1]) <= 1e-6 * max(best[0], 1e-12)
    )
    print(
        f"{path.stem}: closed form {best[0]} ({t1 - t0:.2f} s), LP {best[1]} ({t2 - t1:.1f} s)"
        f" -> {'agree' if agree else 'DISAGREE'}",
        flush=True,
    )
    if not agree:
        print(f"  closed form: {fast.diagnosis()}\n  LP: {slow.diagnosis()}", flush=True)
        return False
    if write:
        exp = dict(inst.expected or {})
        exp["design_exists"] = fast.found
        exp.pop("best_objective", None)
        exp.pop("no_design_reason", None)
        if fast.found:
            exp["best_objective"] = round(best[0], 6)
        else:
            exp["no_design_reason"] = fast.diagnosis()
        notes = [n for n in (exp.get("notes") or "").split("; ") if n and n != NOTE]
        exp["notes"] = "; ".join([*notes, NOTE])
        save_instance(inst.replace(expected=exp), path)
    return True


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="+", type=Path)
    parser.add_argument("--write", action="store_true", help="record agreed outcomes")
    args = parser.parse_args(argv)
    ok = [verify(p, args.write) for p in args.files]
    return 0 if all(ok) else 1


if __name__ == "__main__":
    sys.exit(main())
