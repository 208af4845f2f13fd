"""The README's Python examples run as written, and its quick start keeps exactly two commands."""
import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def _blocks(language):
    return re.findall(rf"```{language}\n(.*?)```", README.read_text(), flags=re.S)


def test_python_examples_run():
    blocks = _blocks("python")
    assert blocks, "README has no python example"
    for block in blocks:
        exec(compile(block, str(README), "exec"), {})


def test_quick_start_has_two_commands_and_names_pytest():
    quick_start = README.read_text().split("## Quick start", 1)[1].split("##", 1)[0]
    commands = [line for block in re.findall(r"```bash\n(.*?)```", quick_start, flags=re.S)
                for line in block.splitlines() if line.strip()]
    assert len(commands) == 2
    assert "python -m compare" in commands[0]
    assert "pytest" in commands[1]
