"""Teams benchmark: each shipped team's ``act`` cost per step, and what the teams add to a match.

For each of the paper's five fixtures (Trackies against each 1997 opponent) it times

* the env alone: the same line-ups and observation modes, the env built, reset and
  stepped with pre-drawn random actions (so no policy runs at all), and
* the match: :func:`robocup97.match.play_match` with both teams (its wall time, which
  also holds loading both teams),

in the same run, and reports the median of ``repeats`` runs of each, the ratio of the
two (the target: teams must not double the env-alone time, ratio < 2) and each team's
mean ``act`` time per step inside the match (all five robots). It also times each
shipped team's ``act`` alone, replaying observations recorded from a match, which is
what the team itself costs without the env's cache traffic around it, and so the team
written on the kit in ``examples/kit_team.py`` (a user's team: the kit's compiled path is
public), when the source tree is at hand. ``python -m robocup97.bench teams [--quick]``.
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np

from robocup97 import parallel_env
from robocup97.match import play_match
from robocup97.referee import MatchRules
from robocup97.teams import Team, load_team, shipped_teams
from robocup97.world.drive import action_space

OPPONENTS = ("rmit_raiders", "usc_dreamteam", "uttori_united", "spirit_of_bolivia")
#: A team written on the kit outside the package, as a user writes one (docs/teams.md).
KIT_EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "kit_team.py"


def env_alone_seconds(home: str, away: str, rules: MatchRules, seed: int, noise: str) -> float:
    """Wall time of one match of the env alone (built, reset, stepped with pre-drawn random
    actions): what :func:`robocup97.match.play_match` would cost if teams were free."""
    lineups = [load_team(home).lineup(), load_team(away).lineup()]
    specs = lineups[0].robots + lineups[1].robots
    agents = [f"{side}_{k}" for side in ("home", "away") for k in range(5)]
    rng = np.random.default_rng(seed)
    steps = rules.match_steps
    # Pre-draw every action so the timed part holds nothing but the env.
    columns = []
    for spec in specs:
        space = action_space(spec)
        if hasattr(space, "n"):
            columns.append([int(a) for a in rng.integers(0, space.n, size=steps)])
        else:
            columns.append(list(rng.uniform(-1.0, 1.0, size=(steps, 3))))
    plan = [dict(zip(agents, row, strict=True)) for row in zip(*columns, strict=True)]
    start = time.perf_counter()
    env = parallel_env(
        home=lineups[0],
        away=lineups[1],
        rules=rules,
        noise=noise,
        observation_options={"vision_path": "geometric"},
        info_mode="rich",  # as play_match builds it
    )
    env.reset(seed=seed)
    for actions in plan:
        env.step(actions)
    return time.perf_counter() - start


def recorded_frames(name: str, opponent: str, steps: int, seed: int = 0) -> tuple[Team, list[tuple]]:
    """A fresh team and the (observations, infos) it saw in ``steps`` steps of a match."""
    team, other = load_team(name), load_team(opponent)
    env = parallel_env(
        home=team.lineup(), away=other.lineup(), rules=MatchRules(), noise="robocup97", info_mode="rich"
    )
    observations, infos = env.reset(seed=seed)
    team.reset(seed)
    other.reset(seed + 1)
    home = [f"home_{k}" for k in range(5)]
    away = [f"away_{k}" for k in range(5)]
    frames = []
    for _ in range(steps):
        mine = (tuple(observations[a] for a in home), tuple(infos[a] for a in home))
        frames.append(mine)
        actions = dict(zip(home, team.act(*mine), strict=True))
        theirs = other.act([observations[a] for a in away], [infos[a] for a in away])
        actions.update(zip(away, theirs, strict=True))
        observations, _, _, _, infos = env.step(actions)
    return team, frames


def act_alone_us(name: str, steps: int, repeats: int) -> float:
    """Median over ``repeats`` replays of the team's mean ``act`` time per step (us)."""
    opponent = "spirit_of_bolivia" if name != "spirit_of_bolivia" else "trackies"
    team, frames = recorded_frames(name, opponent, steps)
    runs = []
    for r in range(repeats):
        team.reset(r)
        start = time.perf_counter()
        for observations, infos in frames:
            team.act(observations, infos)
        runs.append((time.perf_counter() - start) / len(frames) * 1e6)
    return statistics.median(runs)


def run(quick: bool = False) -> None:
    seconds = 60.0 if quick else 600.0
    repeats = 3
    rules = MatchRules(match_seconds=seconds)
    noise = "robocup97"
    print(
        f"teams: {seconds:.0f} s matches ({rules.match_steps} steps), noise {noise!r}, geometric vision, "
        f"median of {repeats}"
    )
    header = ("env alone s", "match s", "ratio", "home act us", "away act us")
    print(f"{'fixture':38s} " + " ".join(f"{h:>11s}" for h in header))
    act_cost: dict[str, list[float]] = {}
    ratios = []
    for opponent in OPPONENTS:
        env_times, match_times, home_us, away_us = [], [], [], []
        for r in range(repeats):
            env_times.append(env_alone_seconds("trackies", opponent, rules, seed=r, noise=noise))
            result = play_match("trackies", opponent, seed=r, rules=rules, noise=noise)
            match_times.append(result.wall_time)
            home_us.append(result.home_act_seconds / result.steps * 1e6)
            away_us.append(result.away_act_seconds / result.steps * 1e6)
            act_cost.setdefault(result.home, []).append(home_us[-1])
            act_cost.setdefault(result.away, []).append(away_us[-1])
        e, m = statistics.median(env_times), statistics.median(match_times)
        ratios.append(m / e)
        print(
            f"{'Trackies v ' + result.away:38s} {e:11.2f} {m:11.2f} {m / e:11.2f} "
            f"{statistics.median(home_us):11.0f} {statistics.median(away_us):11.0f}"
        )
    print(f"worst match/env-alone ratio {max(ratios):.2f} (target < 2)")
    print("mean act cost per step (five robots): in the matches above | alone, replaying recorded frames")
    alone_steps = 300 if quick else 1800
    kit_example = [f"{KIT_EXAMPLE}:Magpies"] if KIT_EXAMPLE.is_file() else []
    for name in [*shipped_teams(), *kit_example]:
        team_name = load_team(name).name
        in_match = statistics.median(act_cost[team_name]) if team_name in act_cost else float("nan")
        alone = act_alone_us(name, alone_steps, repeats=3 if quick else 5)
        print(f"  {team_name:24s} {in_match:7.0f} us | {alone:7.1f} us")
