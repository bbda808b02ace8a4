"""The README opens with the two set-up commands, and CI runs the test one."""

from __future__ import annotations

import re

from .conftest import ROOT


def _first_commands() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = re.search(r"```bash\n(.*?)```", text, re.S)
    assert block, "README.md must open with a bash block"
    assert text.index("```bash") < 400, "the commands must come first"
    return [line for line in block.group(1).splitlines() if line.strip()]


def test_readme_opens_with_main_job_and_tests():
    main, tests = _first_commands()
    assert "setup.sh" in main and "jawopt" in main
    assert "pytest" in tests


def test_ci_runs_the_readme_test_command():
    _, tests = _first_commands()
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    assert tests in ci
