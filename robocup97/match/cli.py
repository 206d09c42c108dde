"""``python -m robocup97.match HOME AWAY [--seed N] [--seconds S] ...``: play one match from the shell."""

from __future__ import annotations

import sys
from collections.abc import Sequence

from robocup97.atomic import can_create
from robocup97.errors import OneLineParser, describe
from robocup97.match.play import play_match
from robocup97.match.result import SIDES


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
    parser.add_argument("--record", metavar="LOG.npz", help="write the match log for robocup97.replay")
    parser.add_argument("--list", action="store_true", help="list the team short names and exit")
    args = parser.parse_args(argv)
    if args.list:
        print("\n".join(available_teams()))
        return 0
    if not (args.home and args.away):
        parser.error("give HOME and AWAY team references (or --list)")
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
    print(result.summary())
    for side in SIDES:
        marks = getattr(result, f"{side}_marks") + (("truth",) if result.uses_truth[side] else ())
        note = f" [{', '.join(marks)}]" if marks else ""
        print(f"  {side}: {getattr(result, side)} {result.status(side).value}{note}")
    for event in result.events:
        if event.kind == "goal":
            own = " (own goal)" if event.own_goal else ""
            print(f"  {event.time:6.1f} s  goal for {event.team} by {event.robot}{own}")
    if result.error:
        print(result.error, file=sys.stderr)
    if args.record:
        try:
            result.log.save(args.record)
        except OSError as exc:
            print(f"error: --record {args.record}: {describe(exc)}", file=sys.stderr)
            return 2
        print(f"log written to {args.record}")
    return 0
