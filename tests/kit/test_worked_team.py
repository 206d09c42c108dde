"""The team written on the kit in docs/teams.md: the listing is the file, and it plays."""

from __future__ import annotations

from pathlib import Path

from robocup97.match import Status, play_match
from robocup97.referee import MatchRules

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "kit_team.py"


def test_the_docs_listing_is_the_example_file():
    doc = (ROOT / "docs" / "teams.md").read_text(encoding="utf-8")
    listing = doc.split("<!-- kit example: begin -->\n```python\n")[1].split(
        "```\n<!-- kit example: end -->"
    )[0]
    assert listing == EXAMPLE.read_text(encoding="utf-8")


def test_the_kit_team_plays_a_match_its_keeper_holding_its_line():
    result = play_match(
        f"{EXAMPLE}:Magpies", "spirit_of_bolivia", seed=3, rules=MatchRules(match_seconds=30.0)
    )
    assert result.home_status is Status.OK and result.away_status is Status.OK, result.error
    keeper, chasers = result.robots[0], result.robots[1:5]
    assert sum(r["touches"] for r in chasers) > 0  # the chasers find and push the ball
    # The chasers run about; the keeper, holding a point of its line, drives far less.
    assert keeper["distance"] < min(r["distance"] for r in chasers)
