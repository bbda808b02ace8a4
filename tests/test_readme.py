"""The README opens with the two set-up commands, CI runs the test one, and every Python
snippet runs and prints what the README shows."""

from __future__ import annotations

import ast
import os
import re
import subprocess
import sys

import pytest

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


# Every Python snippet of the README is a script: it runs as it stands, from the checkout,
# and what it prints is shown in its comments, after an arrow: `print(x)  # → 1.5`, or a
# comment line `# → …` for each further line a statement prints.  Issue 22: they were
# REPL-style (bare expressions with their values in comments), and nothing ran them.


def _python_snippets() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return re.findall(r"```python\n(.*?)```", text, re.S)


def _shown_output(code: str) -> list[str]:
    shown = []
    for line in code.splitlines():
        comment = line.find("#")
        if comment >= 0 and "→ " in line[comment:]:
            shown.append(line[comment:].split("→ ", 1)[1].rstrip())
    return shown


def test_the_readme_has_python_snippets_that_show_their_output():
    snippets = _python_snippets()
    assert len(snippets) >= 2
    for code in snippets:
        assert _shown_output(code), code
        assert ">>>" not in code


@pytest.mark.parametrize("n", range(len(_python_snippets())))
def test_every_readme_snippet_is_a_script_that_prints_what_it_shows(n):
    code = _python_snippets()[n]
    # a script: no bare expression whose value only a REPL would show
    for stmt in ast.parse(code).body:
        if isinstance(stmt, ast.Expr):
            assert isinstance(stmt.value, ast.Call), ast.unparse(stmt)
    run = subprocess.run(
        [sys.executable, "-c", code],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "PYTHONIOENCODING": "utf-8"},
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.splitlines() == _shown_output(code)
