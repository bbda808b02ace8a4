"""No request makes `jawopt serve` write to disk (issue 9), checked from inside every
process it runs.

The real server runs as a subprocess with a fresh home, temporary directory and working
directory; a ``sitecustomize`` on its ``PYTHONPATH`` installs a Python audit hook in the
server, its solver fork server and every per-request solver process.  The hook reports
each file opened for writing and each mkdir / rename / remove / chmod / utime.  What the
server does while it starts (the fork server's private socket directory under TMPDIR,
matplotlib's and ezdxf's font caches when the machine has none, numba's compile cache of
the kernels) is allowed; after it answers /api/health, every endpoint is called — the
page, static files, examples, part, design, every export format, the errors — and not one
write may be reported, and the fresh directories must hold exactly what they held after
the start.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from ..conftest import ROOT

HOOK = """
import os, sys
_W = os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_APPEND | os.O_TRUNC
_PATHS = {"os.mkdir", "os.rename", "os.remove", "os.rmdir", "os.truncate", "os.symlink",
          "os.link", "os.chmod", "os.utime", "shutil.copyfile", "shutil.move", "shutil.rmtree"}
def _report(*what):
    os.write(2, ("DISK-WRITE %d %s\\n" % (os.getpid(), " ".join(map(repr, what)))).encode())
def _hook(event, args):
    if event == "open":
        path, mode, flags = args
        if not isinstance(path, int) and (flags or 0) & _W and not str(path).startswith("/dev/"):
            _report("open", path, mode)
    elif event in _PATHS:
        if event == "os.mkdir" and os.path.isdir(args[0]):
            return  # exist_ok: nothing is written
        _report(event, args[0])
sys.addaudithook(_hook)
"""

SQUARE = json.loads((ROOT / "instances" / "square.json").read_text(encoding="utf-8"))
HEXAGON = json.loads((ROOT / "instances" / "hexagon-regular.json").read_text(encoding="utf-8"))


def _tree(root: Path) -> dict[str, tuple[int, int]]:
    return {
        str(p.relative_to(root)): (p.stat().st_size, p.stat().st_mtime_ns)
        for p in sorted(root.rglob("*"))
    }


def _request(url: str, path: str, body=None) -> int:
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(
        url + path, data=data, headers={"Content-Type": "application/json"}
    )
    try:
        with urllib.request.urlopen(req, timeout=120) as r:
            r.read()
            return r.status
    except urllib.error.HTTPError as e:
        e.read()
        return e.code


@pytest.mark.slow
def test_no_request_writes_to_disk(tmp_path):
    site, home, tmp, cwd = (tmp_path / d for d in ("site", "home", "tmp", "cwd"))
    for d in (site, home, tmp, cwd):
        d.mkdir()
    (site / "sitecustomize.py").write_text(HOOK, encoding="utf-8")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    url = f"http://127.0.0.1:{port}"
    env = dict(
        os.environ,
        PYTHONPATH=str(site),
        HOME=str(home),
        TMPDIR=str(tmp),
        XDG_CACHE_HOME=str(home / ".cache"),
        XDG_CONFIG_HOME=str(home / ".config"),
        PYTHONDONTWRITEBYTECODE="1",  # the interpreter's bytecode cache is not the server's
    )
    env.pop("MPLCONFIGDIR", None)
    log = tmp_path / "stderr.txt"
    with log.open("wb") as err:
        server = subprocess.Popen(
            [sys.executable, "-m", "jawopt", "serve", "--port", str(port)],
            cwd=cwd,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=err,
        )
        try:
            deadline = time.monotonic() + 60
            while True:
                try:
                    assert _request(url, "/api/health") == 200
                    break
                except OSError:
                    assert server.poll() is None, log.read_text()
                    assert time.monotonic() < deadline, "the server did not start in 60 s"
                    time.sleep(0.1)
            started = log.stat().st_size
            before = {d.name: _tree(d) for d in (home, tmp, cwd)}
            triangle = json.loads(
                (ROOT / "instances" / "triangle-obtuse.json").read_text(encoding="utf-8")
            )
            calls = [
                ("/", None, 200),
                ("/static/app.js", None, 200),
                ("/static/style.css", None, 200),
                ("/api/examples", None, 200),
                ("/api/examples/square", None, 200),
                ("/api/examples/../../etc/passwd", None, 404),
                ("/openapi.json", None, 200),
                ("/api/part", {"vertices": SQUARE["vertices"]}, 200),
                ("/api/part", {"vertices": [[0, 0], [1, 0]]}, 422),
                ("/api/design", {"instance": SQUARE}, 200),
                ("/api/design", {"instance": triangle}, 200),
                ("/api/design", {"instance": {"vertices": "x"}}, 422),
                *[
                    ("/api/export", {"instance": HEXAGON, "format": f}, 200)
                    for f in ("dxf", "stl", "svg", "png")
                ],
                ("/api/export", {"instance": triangle, "format": "dxf"}, 422),
                ("/api/nothing", None, 404),
            ]
            for path, body, status in calls:
                assert _request(url, path, body) == status, path
        finally:
            server.terminate()
            server.wait(timeout=20)
    after = {d.name: _tree(d) for d in (home, tmp, cwd)}
    text = log.read_bytes()
    at_start = [x for x in text[:started].decode().splitlines() if x.startswith("DISK-WRITE")]
    writes = [x for x in text[started:].decode().splitlines() if x.startswith("DISK-WRITE")]
    assert writes == [], "\n".join(writes)
    # the start-up writes are the known ones, and nothing else changed under the fresh dirs
    # numba's compile cache of the mechanics' kernels (beside the module, like Python's
    # own .pyc files; a user-wide one under ~/.cache where that is not writable), which
    # the server loads, probing the directory, or fills while it starts
    kernels_cache = str(ROOT / "src" / "jawopt" / "mechanics" / "__pycache__")
    allowed = (str(tmp), str(home / ".cache"), str(home / ".config"), kernels_cache)
    assert at_start and all(any(a in x for a in allowed) for x in at_start), "\n".join(at_start)
    assert before["cwd"] == after["cwd"] == {}
    assert before["home"] == after["home"]
    assert set(after["tmp"]) <= set(before["tmp"])  # the socket directory may be gone
