"""Hash `jawopt solve --json` on every bundled instance and on generated ones.

A refactor that must not change behaviour is checked by running this before and after and
comparing the two files (``--compare OLD.json``): every instance's SHA-256 must match.

    python scripts/result_hashes.py -o before.json
    python scripts/result_hashes.py -o after.json --compare before.json

Generated instances: ``random_instance(3 + k % 8, seed=k, rotation_fraction=f)`` for
k = 0..N-1 with f cycling through 0.25, 0.5, 0.75 (the paper's 10° friction).
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import io
import json
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _solve_hash(path: str) -> str:
    from jawopt.cli import main

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = main(["solve", path, "--json"])
    text = out.getvalue()
    return f"{status}:{hashlib.sha256(text.encode()).hexdigest()}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", type=Path, required=True)
    ap.add_argument("--generated", type=int, default=100)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--compare", type=Path)
    args = ap.parse_args(argv)

    from jawopt.generate import random_instance
    from jawopt.io import save_instance

    jobs: dict[str, str] = {p.name: str(p) for p in sorted((ROOT / "instances").glob("*.json"))}
    with tempfile.TemporaryDirectory() as tmp:
        fractions = (0.25, 0.5, 0.75)
        for k in range(args.generated):
            inst = random_instance(3 + k % 8, seed=k, rotation_fraction=fractions[k % 3])
            path = Path(tmp) / f"generated-{k:03d}.json"
            save_instance(inst, path)
            jobs[path.name] = str(path)
        with ProcessPoolExecutor(args.workers) as pool:
            hashes = dict(zip(jobs, pool.map(_solve_hash, jobs.values()), strict=True))
    args.output.write_text(json.dumps(hashes, indent=1, sort_keys=True) + "\n")
    print(f"{len(hashes)} results hashed into {args.output}")
    if args.compare:
        old = json.loads(args.compare.read_text())
        diff = sorted(k for k in old.keys() | hashes.keys() if old.get(k) != hashes.get(k))
        for k in diff:
            print(f"DIFFERS: {k}: {old.get(k)} -> {hashes.get(k)}")
        print(f"{len(hashes) - len(diff)} of {len(hashes)} identical")
        return 1 if diff else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
