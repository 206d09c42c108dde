"""The baselines table: its rows, seeds and intervals, a newcomer's entrant, the command."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from robocup97.learning import benchmark as bm
from robocup97.learning.lem import S1, S2, S3
from robocup97.learning.qtable import QTable, make_meta
from robocup97.train import main
from robocup97.world.drive import PWS_STOP

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "baselines_entrant.py"
#: Two seeds, a handful of episodes, five-second matches.
TINY = bm.Protocol(seeds=(1, 2), episodes=5, keeper_episodes=5, lone_keeper_matches=1, opponent_matches=1,
                   match_seconds=5.0)  # fmt: skip


def standing_table() -> QTable:
    values = np.zeros((360, 9))
    values[:, PWS_STOP] = 1.0
    return QTable(values, make_meta("shooting", values, gamma=0.0, steps=0, seed=0))


class Recording(bm.TablePolicy):
    """A standing robot that notes every evaluation it is asked for."""

    calls: list

    def shoot(self, start_set, episodes, seed):
        self.calls.append(("shoot", start_set, episodes, seed))
        return super().shoot(start_set, episodes, seed)

    def keeper(self, episodes, seed):
        self.calls.append(("keeper", episodes, seed))
        return super().keeper(episodes, seed)


@pytest.fixture(scope="module")
def standing():
    trained: list[tuple[int, int]] = []
    policies: list[Recording] = []

    def train(seed: int, steps: int) -> bm.Policy:
        trained.append((seed, steps))
        policy = Recording(standing_table(), env_steps=steps)
        policy.calls = []
        policies.append(policy)
        return policy

    entrant = bm.Entrant("standing", train, budget=1_000, quick_budget=10)
    return bm.run_baselines([entrant], TINY), trained, policies


def test_a_robot_that_stands_still_scores_nothing_anywhere(standing):
    frame, _, _ = standing
    # Nothing moves the ball: no goal from any start, against the keeper or in any match.
    assert (frame["value"] == 0.0).all()
    assert len(frame) == len(bm.tasks()) * len(TINY.seeds)
    assert list(frame["task"].unique()) == list(bm.tasks())
    counts = frame.set_index("task")["evaluations"].groupby(level=0).first()
    assert counts["shoot_S1"] == 5 and counts["shoot_keeper"] == 5 and counts["goals_lone_keeper"] == 1
    assert set(bm.tasks()) >= {"goals_rmit_raiders", "goals_usc_dreamteam", "goals_uttori_united",
                               "goals_spirit_of_bolivia"}  # fmt: skip


def test_each_seed_trains_once_and_every_policy_meets_the_same_evaluation(standing):
    frame, trained, policies = standing
    assert trained == [(1, 1_000), (2, 1_000)]  # the full budget, seeds as the protocol says
    expected = [("shoot", S1, 5, bm.SHOOT_SEED), ("shoot", S2, 5, bm.SHOOT_SEED + 1),
                ("shoot", S3, 5, bm.SHOOT_SEED + 2), ("keeper", 5, bm.KEEPER_SEED)]  # fmt: skip
    assert [p.calls for p in policies] == [expected, expected]
    evaluation = {bm.SHOOT_SEED, bm.SHOOT_SEED + 1, bm.SHOOT_SEED + 2, bm.KEEPER_SEED}
    assert not evaluation & set(TINY.seeds)
    assert frame["training_seed"].tolist() == [1] * len(bm.tasks()) + [2] * len(bm.tasks())


def test_intervals_over_seeds_and_over_evaluations():
    rows = [
        # A learned row: 20 %, 40 %, 60 % over three seeds -> 40 % +- t(2 df) * 0.2 / sqrt(3).
        *({"policy": "a", "task": "shoot_S1", "value": v, "evaluations": 10, "value_sd": 0.0}
          for v in (0.2, 0.4, 0.6)),
        # One row of 50 of 100 episodes: the Wilson interval [0.4038, 0.5962].
        {"policy": "b", "task": "shoot_S1", "value": 0.5, "evaluations": 100, "value_sd": 0.5},
        # One row of 4 matches, mean 2 goals, sd 1: 2 +- t(3 df) * 1 / 2.
        {"policy": "b", "task": "goals_lone_keeper", "value": 2.0, "evaluations": 4, "value_sd": 1.0},
    ]  # fmt: skip
    summary = bm.summarise(pd.DataFrame(rows)).set_index(["policy", "task"])
    a = summary.loc[("a", "shoot_S1")]
    assert a["mean"] == pytest.approx(0.4)
    assert a.hi - a["mean"] == pytest.approx(4.302653 * 0.2 / math.sqrt(3), rel=1e-5)
    b = summary.loc[("b", "shoot_S1")]
    assert (b.lo, b.hi) == pytest.approx((0.4038, 0.5962), abs=1e-4)
    g = summary.loc[("b", "goals_lone_keeper")]
    assert (g.lo, g.hi) == pytest.approx((2 - 3.182446 / 2, 2 + 3.182446 / 2), rel=1e-5)


def test_bad_entrants_and_protocols_are_named():
    with pytest.raises(ValueError, match="budget"):
        bm.Entrant("x", lambda seed, steps: None)
    with pytest.raises(ValueError, match="name"):
        bm.Entrant("no spaces", lambda seed, steps: None, learned=False)
    with pytest.raises(ValueError, match="seeds"):
        bm.Protocol(seeds=(1, 1))
    with pytest.raises(ValueError, match="unknown policies"):
        bm.select(["nobody"])
    with pytest.raises(ValueError, match=r"not a robocup97\.learning\.benchmark\.Entrant"):
        bm.load_entrant(f"{EXAMPLE}:train")


def test_the_command_runs_a_newcomers_entrant_quick_and_writes_the_tidy_table(tmp_path, capsys):
    csv, png, doc = tmp_path / "t.csv", tmp_path / "t.png", tmp_path / "doc.md"
    doc.write_text(f"before\n{bm.DOC_BEGIN}\nold\n{bm.DOC_END}\nafter\n")
    code = main(["baselines", "--quick", "--quiet", "--entrant", f"{EXAMPLE}:NO_LEM", "--policies", "rules",
                 "no_lem", "--csv", str(csv), "--figure", str(png), "--doc", str(doc)])  # fmt: skip
    assert code == 0
    frame = pd.read_csv(csv)
    # rules: one row a task (it does not learn); no_lem: one a task and quick seed.
    assert len(frame) == len(bm.tasks()) * (1 + len(bm.QUICK.seeds))
    learned = frame[frame["policy"] == "no_lem"]
    assert sorted(learned["training_seed"].unique()) == list(bm.QUICK.seeds)
    assert (learned["env_steps"] == 50_000).all()
    shoot = frame[frame["task"].str.startswith("shoot")]
    assert shoot["value"].between(0, 1).all() and (shoot["evaluations"] == 20).all()
    assert png.stat().st_size > 0
    text = doc.read_text()
    assert text.startswith("before\n") and text.endswith("after\n") and "old" not in text
    assert "| `no_lem` |" in text and "--entrant" in text
    # The doc and the figure again, from the CSV alone.
    assert main(["baselines", "--from-csv", str(csv), "--doc", str(doc)]) == 0


def test_a_bad_option_is_one_line(capsys):
    assert main(["baselines", "--policies", "nobody"]) == 2
    assert "unknown policies" in capsys.readouterr().err
