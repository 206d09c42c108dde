"""The README's code is real: its example team plays a match."""

from __future__ import annotations

import re
from pathlib import Path

from robocup97.match import Status, play_match
from robocup97.referee import MatchRules

README = Path(__file__).resolve().parents[1] / "README.md"


def python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_the_readme_team_plays_a_match():
    (source,) = [block for block in python_blocks() if "class Chasers(Team)" in block]
    namespace: dict = {}
    exec(compile(source, str(README), "exec"), namespace)
    result = play_match(
        namespace["Chasers"](), "spirit_of_bolivia", seed=3, rules=MatchRules(match_seconds=4.0)
    )
    assert result.home_status is Status.OK and result.away_status is Status.OK, result.error
    assert result.steps == 120
