"""The README opens with the two commands of a fresh machine, and CI runs exactly the second."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _shell_blocks(text: str) -> list[str]:
    return [b.strip() for b in re.findall(r"```sh\n(.*?)```", text, flags=re.S)]


def test_readme_opens_with_install_and_run_then_the_test_command():
    blocks = _shell_blocks((ROOT / "README.md").read_text(encoding="utf-8"))
    assert len(blocks) >= 2
    install_and_run, tests = blocks[0], blocks[1]
    assert "pip install" in install_and_run and install_and_run.endswith("bridgedyn run")
    assert tests == "python -m pytest"


def test_ci_runs_exactly_the_readme_test_command():
    blocks = _shell_blocks((ROOT / "README.md").read_text(encoding="utf-8"))
    ci_text = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    ci_lines = [ln.strip() for ln in ci_text.splitlines()]
    assert blocks[1] in ci_lines
