"""The README's primary-position table is the code's."""

from pathlib import Path

import eyesim
from eyesim.cli import primary_position_table


def test_readme_table_matches_code():
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    assert primary_position_table(eyesim.Model.upat()) in readme
