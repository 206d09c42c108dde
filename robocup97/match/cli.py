"""``python -m robocup97.match HOME AWAY [--seed N] [--seconds S] ...``: play one match from the shell."""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Sequence

from robocup97.atomic import can_create
from robocup97.errors import OneLineParser, describe
from robocup97.field import STEP_SECONDS
from robocup97.match.play import MAX_MATCH_SECONDS, play_match
from robocup97.match.result import SIDES, MatchResult


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m robocup97.match HOME AWAY [--seed N] [--seconds S] ...``: play one match."""
    from robocup97.referee import MatchRules
    from robocup97.teams import TeamLoadError, available_teams

    parser = OneLineParser(
        prog="python -m robocup97.match",
        description="Play one robocup97 match.",
        epilog="Exit status: 0 the match was played (whatever its result, forfeits included); 2 bad input "
        "(a team that cannot be loaded, an option, a --record file that cannot be written); 130 interrupted.",
    )
    parser.add_argument(
        "home", nargs="?", help="team reference: short name, module:attr or path/file.py:attr"
    )
    parser.add_argument("away", nargs="?", help="team reference")
    parser.add_argument("--seed", type=int, default=0, help="match seed, an int >= 0 (default: %(default)s)")
    parser.add_argument("--seconds", type=float, default=600.0, help="playing time (default: %(default)s)")
    parser.add_argument("--noise", default="robocup97", help="link noise profile (default: %(default)s)")
    parser.add_argument("--vision", default="geometric", help="vision path: geometric or pixels")
    parser.add_argument("--record", metavar="LOG.npz", help="write the match log for robocup97.match.replay")
    parser.add_argument("--list", action="store_true", help="list the team short names and exit")
    args = parser.parse_args(argv)
    if args.list:
        print("\n".join(available_teams()))
        return 0
    if not (args.home and args.away):
        parser.error("give HOME and AWAY team references (or --list)")
    if not (math.isfinite(args.seconds) and 0 < args.seconds <= MAX_MATCH_SECONDS):
        parser.error(
            f"--seconds: expected seconds of play in (0, {MAX_MATCH_SECONDS:g}], got {args.seconds:g}"
        )
    if args.record is not None and not can_create(args.record):
        print(
            f"error: --record {args.record}: cannot write a file there (no such folder, or not writable)",
            file=sys.stderr,
        )
        return 2
    try:
        result = play_match(
            args.home,
            args.away,
            seed=args.seed,
            rules=MatchRules(match_seconds=args.seconds),
            noise=args.noise,
            vision_path=args.vision,
            record=args.record is not None,
        )
    except (TeamLoadError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    if args.record:
        try:
            result.log.save(args.record)
        except OSError as exc:
            print(f"error: --record {args.record}: {describe(exc)}", file=sys.stderr)
            return 2
    try:
        _report(result)
        if args.record:
            print(f"log written to {args.record}")
        sys.stdout.flush()
    except BrokenPipeError:  # `... | head`: the reader has all it wants
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - so that the exit's flush does not complain
    return 0


def _report(result: MatchResult) -> None:
    """The score, each side's status, the goals and, for a forfeit, who, when and why."""
    print(result.summary())
    for side in SIDES:
        marks = getattr(result, f"{side}_marks") + (("truth",) if result.uses_truth[side] else ())
        note = f" [{', '.join(marks)}]" if marks else ""
        print(f"  {side}: {getattr(result, side)} {result.status(side).value}{note}")
    for event in result.events:
        if event.kind == "goal":
            own = " (own goal)" if event.own_goal else ""
            print(f"  {event.time:6.1f} s  goal for {event.team} by {event.robot}{own}")
    if result.forfeit:
        minutes, seconds = divmod(result.steps * STEP_SECONDS, 60)
        culprits = SIDES if result.forfeit == "both" else (result.forfeit,)
        who = " and ".join(
            f"{side} ({getattr(result, side)}, {result.status(side).value})" for side in culprits
        )
        last = (result.error or "").strip().splitlines()
        print(
            f"  forfeit by {who} at step {result.steps} ({int(minutes)}:{seconds:04.1f} of play): "
            f"{last[-1] if last else 'no message'}"
        )
    if result.error:
        print(result.error, file=sys.stderr)
