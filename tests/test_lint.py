"""The code's floor plan and style, as the project states them in pyproject.toml:
import-linter's contracts (engine/ is headless; the method's steps are layers) and ruff's
rules. Both tools are in the test extras, so a missing one fails here, not skips."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent


def _run(*cmd):
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)


def test_import_contracts_are_kept():
    out = _run(str(BIN / "lint-imports"), "--no-cache")
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-2000:]
    assert "2 kept, 0 broken" in out.stdout


def test_ruff_finds_nothing():
    out = _run(sys.executable, "-m", "ruff", "check", "--no-cache", ".")
    assert out.returncode == 0, out.stdout[-4000:] + out.stderr[-2000:]


def test_a_bare_pytest_finds_the_real_engine_not_the_tests_folder():
    # tests/engine/ mirrors engine/; without the checkout on sys.path (pyproject's
    # pythonpath) a bare `pytest` imported it as a namespace package "engine".
    out = _run(str(BIN / "pytest"), "--collect-only", "-q", "-p", "no:cacheprovider",
               "tests/engine/panels/test_panels_batch.py")
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-2000:]
