"""The package's layout and its ``sta`` console script: the script is the command line linked
into the extension, giving the cargo binary's version and output; the package imports from
inside ``python/`` and from the root (the sources are under ``python/python/``, so the
directory ``python/`` does not shadow the installed package)."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from cli_binary import ROOT, run

SCRIPT = [sys.executable, "-m", "sta._console"]


def test_the_console_script_is_the_command_line():
    r = subprocess.run([*SCRIPT, "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout == run("--version").stdout
    args = ["simulate", "--l", "10", "--d", "2", "--tf", "6", "--format", "json"]
    r = subprocess.run([*SCRIPT, *args], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout == run(*args).stdout


def test_the_console_script_has_the_exit_codes_and_one_error_line():
    r = subprocess.run([*SCRIPT, "design", "--l", "1,1", "--m", "1", "--d", "1", "--tf", "2"],
                       capture_output=True, text=True)
    cli = run("design", "--l", "1,1", "--m", "1", "--d", "1", "--tf", "2")
    assert r.returncode == cli.returncode == 2
    assert r.stderr == cli.stderr and len(r.stderr.splitlines()) == 1


def test_an_installed_sta_script_runs_when_on_the_path():
    exe = shutil.which("sta", path=str(Path(sys.executable).parent))
    if exe is None:
        pytest.skip("the package was not installed with its scripts")
    r = subprocess.run([exe, "--version"], capture_output=True, text=True)
    assert r.stdout == run("--version").stdout


@pytest.mark.parametrize("where", [ROOT, ROOT / "python"])
def test_the_package_imports_from_the_root_and_from_python(where):
    r = subprocess.run([sys.executable, "-c", "import sta, sta._sta; print(sta.__file__)"],
                       cwd=where, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "No module named" not in r.stderr
