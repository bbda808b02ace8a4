"""The command line, in-process and as a subprocess."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import pytest

import jawopt
from jawopt.cli import main

from .conftest import INSTANCES, ROOT

SQUARE = next(p for p in INSTANCES if p.stem == "square")


def test_version(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"jawopt {jawopt.__version__}"


def test_help_lists_the_commands(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    for cmd in ("validate", "poses", "schema"):
        assert cmd in out


def test_no_command_prints_help_and_fails(capsys):
    assert main([]) == 2
    assert "usage: jawopt" in capsys.readouterr().out


def test_validate_all_bundled(capsys):
    assert main(["validate", *map(str, INSTANCES)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == len(INSTANCES)
    assert all(line.startswith("ok ") for line in out)


def test_validate_reports_bad_files(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text(
        json.dumps(
            {
                "vertices": [[0, 0], [1, 0], [1, 1], [0, 1]],
                "initial_edge": 0,
                "rotation_deg": 30,
                "friction": {"jaw_min": 0.2, "jaw_max": 0.1},
            }
        )
    )
    code = main(["validate", str(SQUARE), str(bad), str(tmp_path / "missing.json")])
    out = capsys.readouterr().out
    assert code == 1
    assert "friction.jaw_max: must be ≥ jaw_min, got 0.1 < 0.2" in out
    assert "cannot read" in out
    assert out.startswith("ok ")


def test_poses_table_and_json(capsys):
    assert main(["poses", str(SQUARE)]) == 0
    out = capsys.readouterr().out
    assert "4 stable poses" in out and "<- initial" in out
    assert main(["poses", "--json", str(SQUARE)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [r["edge"] for r in data["stable_poses"]] == [0, 3, 2, 1]
    assert [r["rotation_deg"] for r in data["stable_poses"]] == pytest.approx([0, 90, 180, -90])


def test_user_mistake_is_one_line_no_traceback(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    assert main(["poses", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "not valid JSON" in err and "Traceback" not in err


def test_schema_command(capsys):
    assert main(["schema"]) == 0
    assert "vertices" in json.loads(capsys.readouterr().out)["properties"]


def test_unknown_option_exits_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["poses", "--bogus", str(SQUARE)])
    assert info.value.code == 2


def test_console_script_as_subprocess(tmp_path):
    ok = subprocess.run(
        [sys.executable, "-m", "jawopt", "poses", str(SQUARE)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert ok.returncode == 0, ok.stderr
    assert "4 stable poses" in ok.stdout
    bad = tmp_path / "bad.json"
    bad.write_text('{"vertices": [[0,0],[1,1],[1,0],[0,1]], "initial_edge": 0, "rotation_deg": 10}')
    fail = subprocess.run(
        [sys.executable, "-m", "jawopt", "validate", str(bad)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert fail.returncode == 1
    assert "intersects itself" in fail.stdout
    assert "Traceback" not in fail.stdout + fail.stderr


@pytest.mark.slow
def test_closure_compare_prints_agreement_and_latency(capsys):
    assert main(["closure-compare", "--n", "10", "--m", "6", "--degenerate", "--seed", "2"]) == 0
    out = capsys.readouterr().out
    assert "70 contact sets" in out
    assert "disagreements (status): 0" in out
    for name in ("lp", "lp-cvxpy", "lp-inradius", "hull", "concurrent", "rank2", "median µs"):
        assert name in out


def test_closure_compare_rejects_bad_numbers(capsys):
    with pytest.raises(SystemExit) as info:
        main(["closure-compare", "--n", "0"])
    assert info.value.code == 2
    assert "expected a positive whole number, got 0" in capsys.readouterr().err


def test_topple_prints_pairs_and_plots(tmp_path, capsys):
    out_png = tmp_path / "h.png"
    assert (
        main(
            [
                "topple",
                str(SQUARE),
                "--theta-deg",
                "0",
                "20",
                "--plot",
                str(out_png),
                "--theta-step-deg",
                "3",
                "--z-samples",
                "5",
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "θ_t = 45.000°" in out and "A′ on e_3, A on e_1: feasible" in out
    assert "θ = 20°: H_j =" in out
    assert out_png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_topple_explains_no_design(capsys):
    obtuse = next(p for p in INSTANCES if p.stem == "triangle-obtuse")
    assert main(["topple", str(obtuse), "--theta-step-deg", "4", "--z-samples", "2"]) == 0
    assert "Thales circle" in capsys.readouterr().out


def test_topple_rejects_bad_options(capsys):
    assert main(["topple", str(SQUARE), "--plot", "out.gif"]) == 2
    assert "--plot: expected a .png, .svg or .pdf" in capsys.readouterr().err
    assert main(["topple", str(SQUARE), "--theta-step-deg", "0"]) == 2


def test_bench_checks_expected_outcomes(tmp_path, capsys):
    obtuse = next(p for p in INSTANCES if p.stem == "triangle-obtuse")
    (tmp_path / "ok.json").write_text(obtuse.read_text())
    assert main(["bench", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[1].startswith("ok ") and out.splitlines()[1].endswith(" ok")
    assert "1 instances, 0 mismatches" in out
    data = json.loads(obtuse.read_text())
    data["expected"]["design_exists"] = True
    (tmp_path / "wrong.json").write_text(json.dumps(data))
    assert main(["bench", str(tmp_path)]) == 1
    assert "MISMATCH" in capsys.readouterr().out


def test_bench_rejects_an_empty_folder(tmp_path, capsys):
    assert main(["bench", str(tmp_path)]) == 2
    assert "expected a folder of instance .json files" in capsys.readouterr().err


def test_the_closure_choices_are_the_closure_backends():
    """`--closure` offers exactly the registered form-closure backends (a new backend in
    closure.METHODS must be offered by the command line too)."""
    from jawopt.cli import _build_parser
    from jawopt.closure import METHODS

    solve = next(
        a
        for a in _build_parser()._subparsers._group_actions[0].choices["solve"]._actions
        if "--closure" in a.option_strings
    )
    assert sorted(solve.choices) == sorted(METHODS)


def test_the_schedule_choices_are_the_named_schedules():
    """`--schedule` offers exactly the named schedules (design.schedule.SCHEDULES)."""
    from jawopt.cli import _build_parser
    from jawopt.design.schedule import SCHEDULES

    solve = next(
        a
        for a in _build_parser()._subparsers._group_actions[0].choices["solve"]._actions
        if "--schedule" in a.option_strings
    )
    assert sorted(solve.choices) == sorted(SCHEDULES)


@pytest.mark.slow
def test_simulate_names_the_design_labels_the_corners_and_exits_1_when_one_fails(
    capsys, monkeypatch
):
    """The simulation is the gate: `jawopt simulate` says which instance and design it ran,
    labels each friction corner, and exits 1 when any corner fails. The 1×2 rectangle's
    best design is certified only above its table range and passes at the friction it
    needs. No bundled design fails any more (the pentagon house's with the pushing tip on
    the pivot vertex did, until the drive went on past θ_f), so for the exit status the
    simulation's verdict at one corner is replaced by a failure: the command must say so
    and exit 1 (what the simulation itself judges is tests/test_simulate.py's business)."""
    import jawopt.simulate as sim

    status = main(["simulate", str(ROOT / "instances" / "rectangle-1x2.json")])
    out = capsys.readouterr().out
    assert out.startswith("rectangle-1x2, design 1 of ")
    assert "run at the table friction it needs" in out and "table needed, jaw" in out
    assert status == 0 and "FAIL" not in out
    real = sim.simulate_design
    top = jawopt.load_instance(ROOT / "instances" / "hexagon-regular.json").friction.mu_t_max

    def failing_at_the_top(result, k=0, *, mu_s, mu_t, options=None):
        run = real(result, k, mu_s=mu_s, mu_t=mu_t, options=options or sim.SimulationOptions())
        if mu_t == top:
            return dataclasses.replace(run, passed=False, reason="made to fail by the test")
        return run

    monkeypatch.setattr(sim, "simulate_design", failing_at_the_top)
    status = main(["simulate", str(ROOT / "instances" / "hexagon-regular.json")])
    out = capsys.readouterr().out
    assert out.startswith("hexagon-regular, design 1 of 5")
    for corner in ("table low, jaw min", "table low, jaw max", "table max, jaw max"):
        assert corner in out
    assert "FAIL" in out and "made to fail by the test" in out and "pass" in out
    assert status == 1


def test_bench_perturb_without_simulate_is_a_usage_error(capsys):
    assert main(["bench", "--perturb"]) == 2
    assert "--perturb: expected with --simulate" in capsys.readouterr().err


def test_the_commands_that_design_take_the_same_design_options(tmp_path, capsys):
    """What `solve --min-clearance …` designs, `export` and `simulate` can make and check:
    the regular hexagon has designs, and none with its tips kept 10 mm off the vertices."""
    hexagon = ROOT / "instances" / "hexagon-regular.json"
    far = ["--min-clearance", "10"]
    assert main(["export", str(hexagon), *far, "--json", str(tmp_path / "d.json")]) == 2
    assert "no design" in capsys.readouterr().err
    out = tmp_path / "d0.json"
    assert main(["export", str(hexagon), "--json", str(out)]) == 0
    assert json.loads(out.read_text())["status"] == "designs"
