"""The command line's rough edges (issue 22): bad output paths, a full disk, the serve
port, topple's angles, render's frame limit and the schema's rotation rule."""

from __future__ import annotations

import errno
import io
import json
import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from jawopt.cli import main
from jawopt.io import load_instance_text
from jawopt.io.schema import instance_json_schema

from .conftest import INSTANCES

HEXAGON = next(p for p in INSTANCES if p.stem == "hexagon-regular")


def _one_message(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


# 1. output paths and a full disk


@pytest.mark.parametrize(
    "argv",
    [
        ["render", str(HEXAGON), "-o", "/nonexistent/dir/x.png"],
        ["export", str(HEXAGON), "--json", "/nonexistent/x.json"],
        ["export", str(HEXAGON), "--dxf", "/nonexistent/x.dxf"],
        ["export", str(HEXAGON), "--stl", "/nonexistent/x.stl"],
        ["export", str(HEXAGON), "--svg", "/nonexistent/x.svg"],
        ["topple", str(HEXAGON), "--plot", "/nonexistent/x.png"],
        ["simulate", str(HEXAGON), "--trajectory", "/nonexistent/x.json"],
    ],
)
def test_an_output_in_a_missing_directory_is_one_message_before_any_work(argv, capsys):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == ""  # refused before the solve prints anything
    line = _one_message(err)
    flag = next(a for a in argv if a.startswith("-"))
    assert f"{flag}: cannot write /nonexistent/" in line
    assert "the directory /nonexistent" in line and "does not exist" in line
    assert "give a path in an existing directory" in line


@pytest.mark.skipif(not Path("/proc/self").exists(), reason="needs Linux /proc")
def test_an_output_in_a_directory_that_takes_no_files_is_one_message(capsys):
    assert main(["export", str(HEXAGON), "--dxf", "/proc/x.dxf"]) == 2
    line = _one_message(capsys.readouterr().err)
    assert line.startswith("jawopt export: --dxf: cannot write /proc/x.dxf: ")
    assert "give a path in a directory you can write to" in line


def test_an_output_that_is_a_directory_is_refused(tmp_path, capsys):
    (tmp_path / "x.json").mkdir()
    assert main(["export", str(HEXAGON), "--json", str(tmp_path / "x.json")]) == 2
    line = _one_message(capsys.readouterr().err)
    assert "is a directory" in line and "give a file name" in line


def _full(*args, **kwargs):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def test_a_full_disk_while_writing_a_file_leaves_no_partial_file(tmp_path, capsys, monkeypatch):
    target = tmp_path / "x.json"
    target.write_text("old")
    real = Path.write_text

    def half_then_full(self, data, *args, **kwargs):
        real(self, data[:10], *args, **kwargs)
        _full()

    monkeypatch.setattr(Path, "write_text", half_then_full)
    assert main(["export", str(HEXAGON), "--json", str(target)]) == 1
    line = _one_message(capsys.readouterr().err)
    assert f"--json: cannot write {target}: " in line and "no space left" in line
    monkeypatch.undo()
    assert target.read_text() == "old"  # the old file stands, no half-written one
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.json"]  # no temporary left


def test_outputs_are_written_and_nothing_else_is_left(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["export", str(HEXAGON), "--json", str(out)]) == 0
    assert json.loads(out.read_text())["designs"]
    assert f"wrote {out}" in capsys.readouterr().out
    assert [p.name for p in tmp_path.iterdir()] == ["r.json"]


class _FullStdout(io.TextIOBase):
    def write(self, text):
        _full()

    def flush(self):
        pass


def test_a_full_standard_output_is_one_message_and_status_1(capsys, monkeypatch):
    monkeypatch.setattr(sys, "stdout", _FullStdout())
    assert main(["solve", str(HEXAGON), "--json"]) == 1
    line = _one_message(capsys.readouterr().err)
    assert line.startswith("jawopt solve: cannot write the output: no space left")


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_solve_into_dev_full_as_a_subprocess():
    with open("/dev/full", "w") as full:
        run = subprocess.run(
            [sys.executable, "-m", "jawopt", "solve", str(HEXAGON), "--json"],
            stdout=full,
            stderr=subprocess.PIPE,
            text=True,
            check=False,
        )
    assert run.returncode == 1, run.stderr
    line = _one_message(run.stderr)
    assert "no space left" in line and "Exception ignored" not in run.stderr


# 2. serve's port


def test_serve_rejects_a_port_out_of_range_at_parsing(capsys):
    for port in ("99999", "0", "-1", "http"):
        with pytest.raises(SystemExit) as info:
            main(["serve", "--port", port])
        assert info.value.code == 2
        err = capsys.readouterr().err
        assert "--port" in err and "from 1 to 65535" in err and "Traceback" not in err


def test_serve_says_which_port_is_taken_before_serving(capsys, monkeypatch):
    started = []
    # were the check missing, no server starts (the test would not hang)
    monkeypatch.setattr("jawopt.web.app.serve", lambda *a, **k: started.append(a))
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen(1)
        port = busy.getsockname()[1]
        code = main(["serve", "--host", "127.0.0.1", "--port", str(port)])
    out, err = capsys.readouterr()
    assert code == 2 and not started
    assert "serving" not in out
    line = _one_message(err)
    assert f"--port: expected a free port, got {port}, which is already in use" in line


# 3. topple's angles


@pytest.mark.parametrize("value", ["nan", "inf", "500", "-181", "x"])
def test_topple_checks_theta_deg_first_in_degrees(value, capsys):
    with pytest.raises(SystemExit) as info:
        main(["topple", str(HEXAGON), "--theta-deg", "10", value])
    assert info.value.code == 2
    out, err = capsys.readouterr()
    assert out == ""  # no analysis printed before the error
    assert "--theta-deg" in err and "degrees" in err and "radians" not in err


def test_topple_accepts_the_ends_of_the_angle_range(capsys):
    assert main(["topple", str(HEXAGON), "--theta-deg", "-180", "180"]) == 0
    assert "θ = 180°" in capsys.readouterr().out


# 4. render's frames


def test_render_help_states_the_frame_limits(capsys):
    with pytest.raises(SystemExit):
        main(["render", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "2 to 200" in text and "2 to 24" in text


@pytest.mark.parametrize(
    ("out", "frames", "limit"),
    [("x.gif", "100000", "200"), ("x.png", "25", "24"), ("x.gif", "1", "200")],
)
def test_render_refuses_more_frames_than_the_limit(tmp_path, capsys, out, frames, limit):
    target = tmp_path / out
    assert main(["render", str(HEXAGON), "-o", str(target), "--frames", frames]) == 2
    out_, err = capsys.readouterr()
    line = _one_message(err)
    assert f"--frames: expected 2 to {limit}" in line and f"got {frames}" in line
    assert out_ == "" and not target.exists()


def test_render_gif_says_how_many_frames_it_wrote(tmp_path, capsys):
    target = tmp_path / "x.gif"
    assert main(["render", str(HEXAGON), "-o", str(target), "--frames", "3"]) == 0
    assert f"wrote {target} (3 frames)" in capsys.readouterr().out
    assert target.stat().st_size > 0


# 5. the schema's rotation rule


def _branch_holds(branch: dict, doc: dict) -> bool:
    """Enough of JSON Schema for the rotation rule: required names and property types."""
    if not all(k in doc for k in branch.get("required", [])):
        return False
    for k, sub in branch.get("properties", {}).items():
        if k in doc and "type" in sub:
            kinds = {"number": (int, float), "integer": int, "null": type(None)}
            if isinstance(doc[k], bool) or not isinstance(doc[k], kinds[sub["type"]]):
                return False
    return True


def _rotation_rule_holds(schema: dict, doc: dict) -> bool:
    if "oneOf" in schema:
        return sum(_branch_holds(b, doc) for b in schema["oneOf"]) == 1
    return any(_branch_holds(b, doc) for b in schema["anyOf"])


def test_schema_requires_rotation_deg_or_target_edge(capsys):
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    rule = schema.get("oneOf") or schema.get("anyOf")
    assert rule, "the schema says nothing of rotation_deg / target_edge"
    assert sorted(n for b in rule for n in b.get("required", [])) == [
        "rotation_deg",
        "target_edge",
    ]
    assert schema == instance_json_schema()


BASE = {"vertices": [[0, 0], [2, 0], [2, 1], [0, 1]], "initial_edge": 0}


@pytest.mark.parametrize(
    "extra",
    [
        {"rotation_deg": 90},
        {"rotation_deg": -90.0},
        {"target_edge": 1, "target_direction": "cw"},
        {"target_edge": 3, "rotation_deg": None},
        {"rotation_deg": 90, "target_edge": None},
    ],
)
def test_documents_the_schema_accepts_load(extra):
    doc = {**BASE, **extra}
    assert _rotation_rule_holds(instance_json_schema(), doc)
    load_instance_text(json.dumps(doc))


@pytest.mark.parametrize("extra", [{}, {"rotation_deg": 90, "target_edge": 1}])
def test_documents_the_schema_refuses_do_not_load(extra):
    doc = {**BASE, **extra}
    assert not _rotation_rule_holds(instance_json_schema(), doc)
    with pytest.raises(ValueError):
        load_instance_text(json.dumps(doc))
