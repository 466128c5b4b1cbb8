"""The layering of DESIGN.md holds: import-linter's contracts in pyproject.toml are all kept."""

import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def test_import_contracts_are_kept():
    lint_imports = shutil.which("lint-imports") or str(Path(sys.executable).parent / "lint-imports")
    result = subprocess.run([lint_imports, "--config", str(REPO / "pyproject.toml")], cwd=REPO,
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Contracts: 3 kept, 0 broken." in result.stdout, result.stdout


def test_the_command_line_parser_loads_no_numerics_library():
    """`drake-lfd --help` and every subcommand's parser come up without scipy's numerics or
    pydrake (together ~1 s to import): the library imports them where it computes."""
    script = ("import sys; from drake_lfd.cli import build_parser; build_parser(); "
              "print(sorted(m for m in ('scipy.stats', 'scipy.signal', 'scipy.interpolate', 'scipy.optimize', "
              "'scipy.cluster', 'pydrake') if m in sys.modules))")
    result = subprocess.run([sys.executable, "-c", script], cwd=REPO, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]", result.stdout
