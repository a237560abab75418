"""The README's primary-position table is the code's."""

from pathlib import Path

import eyesim
from eyesim.cli import primary_position_table


def test_readme_table_matches_code():
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    assert primary_position_table(eyesim.Model.upat()) in readme


def test_readme_python_example_runs(tmp_path, monkeypatch):
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    code = readme.split("## Python in ten lines")[1].split("```python")[1].split("```")[0]
    assert len(code.strip().splitlines()) <= 10
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "saccade.csv").is_file()
