"""The match loop: two teams + a seed -> a :class:`~robocup97.match.MatchResult`.

**Forfeit rule.** Play stops at the step where a team faults (see
:mod:`robocup97.match.guard` for the statuses); that team forfeits and loses the match
whatever the score. :attr:`MatchResult.home_goals` and ``away_goals`` stay the goals
actually scored until then (the events agree with them), and :attr:`MatchResult.forfeit`
names the side that forfeited (``"home"``, ``"away"``, or ``"both"`` when both fault in
the same step, which is a loss for both and a win for neither).
:attr:`MatchResult.winner` applies the rule. Both teams are asked for actions every
step, and at a step that cannot be played each side that returned actions has all of
them checked (a missing robot, a value outside its robot's space) before any side is
charged, so neither side's fault hides the other's.
"""

from __future__ import annotations

import contextlib
import math
import operator
import time
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from robocup97.errors import ActionError
from robocup97.lineup import TEAM_SIZE, Lineup
from robocup97.match.guard import DEFAULT_OVERAGE_S, DEFAULT_STEP_BUDGET_S, Guard, Status, Watchdog
from robocup97.match.isolate import DOING, SETUP_LIMIT_S, marker
from robocup97.match.log import Recorder, lineup_to_dict, rules_to_dict
from robocup97.match.result import SIDES, MatchResult
from robocup97.teams import Team, TeamLoadError, lineup_marks, load_team, uses_truth

if TYPE_CHECKING:
    from robocup97.referee import MatchRules

#: The longest match played (s): an hour; longer is a typo (and would not fit in memory).
MAX_MATCH_SECONDS = 3600.0
#: Steps between two ``progress`` calls (ten seconds of match time).
PROGRESS_EVERY = 300


def _team_seed(seed: int, side_index: int) -> int:
    """Each team's reset seed, derived from the match seed (never from hash() or a global RNG)."""
    return int(np.random.SeedSequence(seed, spawn_key=(side_index,)).generate_state(1)[0])


def _check_seed(seed: Any) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"play_match: seed must be an int >= 0, got {seed!r}")
    return int(seed)


def play_match(
    home: Team | str,
    away: Team | str,
    *,
    seed: int,
    rules: MatchRules | None = None,
    noise: str = "robocup97",
    vision_path: str = "geometric",
    record: bool = False,
    step_budget_s: float = DEFAULT_STEP_BUDGET_S,
    overage_s: float = DEFAULT_OVERAGE_S,
    progress: Callable[[int, int], None] | None = None,
    observation_options: Mapping[str, Any] | None = None,
) -> MatchResult:
    """Play one seeded match between two teams and report it; a faulty team forfeits.

    ``home``/``away``: :class:`Team` objects or references for
    :func:`robocup97.teams.load_team` (a bad reference raises
    :class:`robocup97.teams.TeamLoadError` before anything is played). Teams loaded
    here are closed here; a team object passed in is reset but left open for its owner.
    ``seed``: int >= 0; the env is reset with it and each team's ``reset`` seed is
    derived from it. ``rules``: :class:`robocup97.referee.MatchRules` (default: a full
    ten-minute match). ``noise``: transmission-noise profile of the vision link
    (``"robocup97"`` or ``"clean"``); ``vision_path``: ``"geometric"`` or ``"pixels"``
    for the ``state``/``blobs`` modes. ``step_budget_s``/``overage_s``: the time budget
    (module docstring). ``progress(step, total)`` is called every
    :data:`PROGRESS_EVERY` steps and at the end. ``observation_options`` are extra
    options for the observation modes (``vision_path`` is added to them).
    """
    from robocup97.referee import MatchRules

    seed = _check_seed(seed)
    rules = MatchRules() if rules is None else rules
    if not isinstance(rules, MatchRules):
        raise ValueError(f"play_match: rules must be a robocup97.MatchRules, got {rules!r}")
    if not (math.isfinite(rules.match_seconds) and 0 < rules.match_seconds <= MAX_MATCH_SECONDS):
        raise ValueError(
            f"play_match: rules.match_seconds must be seconds of play in (0, {MAX_MATCH_SECONDS:g}], "
            f"got {rules.match_seconds!r}"
        )
    for name, value in (("noise", noise), ("vision_path", vision_path)):
        if not isinstance(value, str):
            raise ValueError(f"play_match: {name} must be a name (str), got {value!r}")
    if progress is not None and not callable(progress):
        raise ValueError(f"play_match: progress must be callable(step, total) or None, got {progress!r}")
    if not (step_budget_s > 0 and math.isfinite(step_budget_s)):
        raise ValueError(f"play_match: step_budget_s must be a finite number > 0, got {step_budget_s!r}")
    if not overage_s >= 0:
        raise ValueError(f"play_match: overage_s must be >= 0, got {overage_s!r}")
    started = time.perf_counter()
    owned = [isinstance(t, str) for t in (home, away)]
    teams = [_load(home, 0)]
    try:
        teams.append(_load(away, 1))
    except BaseException:
        _close(teams, owned)
        raise
    if teams[0] is teams[1]:
        raise ValueError(
            "play_match: home and away must be two team objects (each keeps its own match state)"
        )
    try:
        return _play(
            teams,
            seed,
            rules,
            noise,
            vision_path,
            record,
            step_budget_s,
            overage_s,
            progress,
            observation_options,
            started,
        )
    finally:
        _close(teams, owned)


def _judge(guards: list[Guard], got: list[dict[str, Any] | None], exc: ActionError | None = None) -> None:
    """At a step that cannot be played, find every side's fault: each side that returned actions
    has them checked as the env would, so that both teams faulting in one step both forfeit."""
    for guard, actions in zip(guards, got):
        if actions is not None:
            guard.judge(actions)
    if exc is not None and all(g.status is Status.OK for g in guards):
        # The env refused something no robot's own check refuses: charge the robot it names.
        side = exc.agent.split("_", 1)[0] if isinstance(exc.agent, str) else ""
        guard = guards[SIDES.index(side)] if side in SIDES else guards[0]
        guard.fault(Status.INVALID, f"{guard.side} team {guard.team.name!r}: {exc}")


def _load(ref: Team | str, side_index: int) -> Team:
    """:func:`load_team`, marked as the side's code: a team module that exits while it is
    imported fails to load (:class:`TeamLoadError`) instead of ending the caller."""
    if not isinstance(ref, str):
        return load_team(ref)
    mark = marker()
    mark.enter(side_index, DOING.index("loading"), SETUP_LIMIT_S)
    try:
        return load_team(ref)
    except TeamLoadError:
        raise
    except mark.team_faults as exc:
        raise TeamLoadError(ref, f"loading it raised {exc!r}") from exc
    finally:
        mark.leave()


def _close(teams: list[Team], owned: list[bool]) -> None:
    """Close the teams this module loaded (a caller's own team objects stay open)."""
    mark = marker()
    for k, (team, own) in enumerate(zip(teams, owned, strict=False)):
        if own:
            # A team that fails to clean up has still played its match.
            mark.enter(k, DOING.index("close()"), SETUP_LIMIT_S)
            with contextlib.suppress(*mark.team_faults):
                team.close()
            mark.leave()


def _play(
    teams: list[Team],
    seed: int,
    rules: MatchRules,
    noise: str,
    vision_path: str,
    record: bool,
    step_budget_s: float,
    overage_s: float,
    progress: Callable[[int, int], None] | None,
    observation_options: Mapping[str, Any] | None,
    started: float,
) -> MatchResult:
    from robocup97 import parallel_env

    mark = marker()
    guards = [
        Guard(side, team, step_budget_s, overage_s, marker=mark)
        for side, team in zip(SIDES, teams, strict=True)
    ]
    lineups = [guard.call("lineup()", guard.team.lineup) for guard in guards]
    for guard, lineup in zip(guards, lineups):
        if lineup is not None and not isinstance(lineup, Lineup):
            guard.fault(
                Status.INVALID,
                f"{guard.side} team {guard.team.name!r}: lineup() returned {type(lineup).__name__}; "
                "expected a robocup97.lineup.Lineup",
            )
    mark.teams(teams[0].name, teams[1].name)
    if any(g.status is not Status.OK for g in guards):  # no line-up, no match: the faulty side forfeits
        return _unplayed(guards, seed, rules, noise, vision_path, started)
    options = {**(observation_options or {}), "vision_path": vision_path}
    env = parallel_env(  # rich infos: teams read the events (kick-offs) and the score
        home=lineups[0],
        away=lineups[1],
        rules=rules,
        noise=noise,
        observation_options=options,
        info_mode="rich",
    )
    for guard, lineup in zip(guards, lineups):
        guard.agents = tuple(f"{guard.side}_{k}" for k in range(TEAM_SIZE))
        guard.specs = lineup.robots
    all_agents = guards[0].agents + guards[1].agents
    specs = lineups[0].robots + lineups[1].robots
    total = int(rules.match_steps)
    recorder = Recorder(all_agents, specs, total) if record else None
    steps = 0
    try:
        observations, infos = env.reset(seed=seed)
        if recorder is not None:
            recorder.hashes.append(env.state_hash())
        for side_index, guard in enumerate(guards):
            guard.reset(_team_seed(seed, side_index))
        # Each side's five entries of the env's dicts, as a tuple, in one C call.
        views = [operator.itemgetter(*guard.agents) for guard in guards]
        with Watchdog(guards):
            ok = Status.OK
            while env.agents and guards[0].status is ok and guards[1].status is ok:
                got = [guard.act(view(observations), view(infos)) for guard, view in zip(guards, views)]
                if got[0] is None or got[1] is None:  # a side faulted in act: judge the other's actions too
                    _judge(guards, got)
                    break
                actions = got[0] | got[1]
                try:
                    observations, _, _, _, infos = env.step(actions)
                except ActionError as exc:  # the env stops at the first bad action: judge both sides
                    _judge(guards, got, exc)
                    break
                steps += 1
                score = env.score
                mark.step(steps, score["home"], score["away"])
                if recorder is not None:
                    recorder.add(actions, env.state_hash())
                if progress is not None and steps % PROGRESS_EVERY == 0:
                    progress(steps, total)
        if progress is not None:
            progress(steps, total)
        score = env.score
        stats = env.robot_stats()
        corrupted = stats["frames_corrupted"]
        events = list(env.events)
    finally:
        env.close()

    robots = []
    for j, agent in enumerate(all_agents):
        side_index, number = divmod(j, TEAM_SIZE)
        spec, mode = specs[j], lineups[side_index].observations[number]
        robots.append(
            {
                "agent": agent,
                "team": teams[side_index].name,
                "side": SIDES[side_index],
                "number": number,
                "role": spec.role.value,
                "drive": spec.drive.value,
                "vision": spec.vision.value,
                "observation": mode,
                "distance": float(stats["distance"][j]),
                "touches": int(stats["touches"][j]),
                "shots": int(stats["shots"][j]),
                "frames_corrupted": int(corrupted[j]),
                "dropout": float(corrupted[j] / steps) if steps else 0.0,
            }
        )
    log = None
    if recorder is not None:
        config = {
            "home": lineup_to_dict(lineups[0]),
            "away": lineup_to_dict(lineups[1]),
            "home_team": teams[0].name,
            "away_team": teams[1].name,
            "rules": rules_to_dict(rules),
            "noise": noise,
            "observation_options": options,
        }
        log = recorder.log(config, seed)
    return _result(
        guards,
        seed,
        rules,
        noise,
        vision_path,
        started,
        score=score,
        events=events,
        robots=robots,
        steps=steps,
        truth=(uses_truth(lineups[0]), uses_truth(lineups[1])),
        marks=(lineup_marks(lineups[0]), lineup_marks(lineups[1])),
        log=log,
    )


def _unplayed(
    guards: list[Guard], seed: int, rules: MatchRules, noise: str, vision_path: str, started: float
) -> MatchResult:
    """The result of a match that never started because a team gave no line-up."""
    return _result(guards, seed, rules, noise, vision_path, started)


def _result(
    guards: list[Guard],
    seed: int,
    rules: MatchRules,
    noise: str,
    vision_path: str,
    started: float,
    *,
    score: Mapping[str, int] | None = None,
    events: list[Any] | None = None,
    robots: list[dict[str, Any]] | None = None,
    steps: int = 0,
    truth: tuple[bool, bool] = (False, False),
    marks: tuple[tuple[str, ...], tuple[str, ...]] = ((), ()),
    log: Any = None,
) -> MatchResult:
    """The :class:`MatchResult`, with the forfeit rule applied to the guards' statuses."""
    faulted = [g.side for g in guards if g.status is not Status.OK]
    forfeit = "both" if len(faulted) == 2 else (faulted[0] if faulted else None)
    errors = [g.error for g in guards if g.error]
    score = score or {"home": 0, "away": 0}
    teams = [g.team for g in guards]
    return MatchResult(
        home=teams[0].name,
        away=teams[1].name,
        seed=seed,
        home_goals=int(score["home"]),
        away_goals=int(score["away"]),
        home_status=guards[0].status,
        away_status=guards[1].status,
        forfeit=forfeit,
        error="\n".join(errors) if errors else None,
        events=events or [],
        robots=robots or [],
        steps=steps,
        wall_time=time.perf_counter() - started,
        home_uses_truth=truth[0],
        away_uses_truth=truth[1],
        home_marks=(*teams[0].marks, *marks[0]),
        away_marks=(*teams[1].marks, *marks[1]),
        home_act_seconds=guards[0].act_seconds,
        away_act_seconds=guards[1].act_seconds,
        noise=noise,
        vision_path=vision_path,
        match_seconds=float(rules.match_seconds),
        log=log,
    )
