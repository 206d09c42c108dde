"""Train, reproduce and evaluate the Trackies' learned behaviours from the command line.

Subcommands (``python -m robocup97.train <command> --help`` for every option):

* ``shoot``: learn the shooting behaviour (section 4) with a LEM schedule; writes the
  Q-table (``.npz`` with metadata) and its learning-curve CSV.
* ``figure7``: LEM, no-LEM and LEM with partial knowledge from one seed; writes
  ``figure7.png`` and ``figure7.csv`` (the paper's Figure 7).
* ``evaluate``: success rate and time-to-goal from S1/S2/S3 for a table, the random
  policy and a same-steps no-LEM table, with 95 % intervals.
* ``schedules``: LEM against no-LEM as methods: one learner per training seed and schedule,
  no selection, every table on the same starts; mean success over the seeds with t intervals.
* ``gamma``: the effect of the discount factor (the paper's Figure 6 b/c): time to goal on
  the starts every gamma scores from, first-shot distances, and with ``--figure`` the paths
  of one start.
* ``drift``: the greedy policy's success every N steps of training, from zeros or from the
  hand-written rules (does Q-learning keep a better policy once it has one?).
* ``shoot-avoid``: section 5's coordination from a shooting table; ``keeper``: compare
  the shooting-only and the shoot-and-avoid policies against the goal-keeping opponent.
* ``baselines``: the baselines table: every learner (random, the rules, the paper's Q + LEM,
  PPO, your own ``--entrant``) trained from several seeds and judged on the same tasks
  (docs/baselines.md).
* ``ship``: regenerate every table shipped in ``teams/data/`` with its fixed seeds (the
  shooter: the best of ``SHIPPED_CANDIDATES`` learners in validation matches against the
  Lone Keeper, then on validation starts).
* ``plus``: train the ``trackies_plus`` attacker (PPO, :mod:`robocup97.learning.plus`); with
  ``--ship`` regenerate ``teams/data/trackies_plus.npz`` bit for bit from its seed, with
  ``--runs N`` train N seeds and report success from S1 / S2 / S3 over them.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from robocup97.learning.baselines import DRIFT_STARTS
from robocup97.learning.lem import SCHEDULES, LemCriterion
from robocup97.learning.qlearning import LearningSettings

#: Where the shipped tables live (beside the Trackies team) and the seed they are made with.
SHIPPED_DIR = Path(__file__).resolve().parent.parent / "teams" / "data"
SHIPPED_SEED = 1997
#: The shipped shooter is the best of this many learners (seeds SHIPPED_SEED on) in the
#: validation matches, then on the validation starts (robocup97.learning.evaluate.train_selected).
SHIPPED_CANDIDATES = 10
SHIPPED_SHOOT_STEPS = 6_000_000
SHIPPED_SHOOT_AVOID_STEPS = 15_000_000


def _settings(args: argparse.Namespace) -> LearningSettings:
    base = LearningSettings()
    return replace(
        base,
        gamma=args.gamma if args.gamma is not None else base.gamma,
        alpha=args.alpha if args.alpha is not None else base.alpha,
        epsilon=args.epsilon if args.epsilon is not None else base.epsilon,
    )


def _learning_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--steps", type=int, default=6_000_000, help="training steps of 33 ms (default 6M)")
    parser.add_argument("--seed", type=int, default=SHIPPED_SEED, help="random seed (int >= 0)")
    parser.add_argument("--gamma", type=float, default=None, help="discount per action (default 0.8)")
    parser.add_argument("--alpha", type=float, default=None, help="learning rate (default 0.1)")
    parser.add_argument(
        "--epsilon", type=float, default=None, help="epsilon-greedy exploration (default 0.1)"
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def _eval_seed_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--eval-seed", type=int, default=0, help="first start seed (S1; S2, S3 the next two)")


def cmd_shoot(args: argparse.Namespace) -> int:
    from robocup97.learning.qtable import save_table
    from robocup97.learning.trainer import train_shooting

    run = train_shooting(args.steps, args.seed, args.schedule, _settings(args), progress=not args.quiet)
    out = Path(args.out)
    table_path = save_table(run.table, out / f"{args.name}.npz")
    curve_path = out / f"{args.name}_curve.csv"
    run.curve.to_csv(curve_path, index=False, float_format="%.6g")
    print(f"wrote {table_path} and {curve_path}; switches at {run.switches}")
    return 0


def cmd_figure7(args: argparse.Namespace) -> int:
    from robocup97.learning.figure7 import run_figure7, write_figure7

    figure = run_figure7(args.steps, args.seed, _settings(args), LemCriterion(), progress=not args.quiet)
    png, csv = write_figure7(figure, args.out)
    print(f"wrote {png} and {csv} in {figure.wall_seconds:.1f} s")
    for name, run in figure.runs.items():
        last = run.curve["sum_max_q"].iloc[-1]
        print(f"  {name:<8} final sum max Q over S1+S2+S3 = {last:.3f}; switches at {run.switches}")
    return 0


def cmd_evaluate(args: argparse.Namespace) -> int:
    from robocup97.learning.evaluate import evaluate_shooting, format_table, no_lem_baseline
    from robocup97.learning.policy import load_table
    from robocup97.learning.trainer import SHOOTING_SPACE

    table = load_table(args.table, state_space=SHOOTING_SPACE)
    from robocup97.study.attackers import match_score

    baseline = None if args.no_baseline else no_lem_baseline(table, not args.quiet, match_score)
    frame = evaluate_shooting(table, args.episodes, args.seed, baseline)
    if not args.no_plus:
        frame = _with_plus_rows(frame, args)
    print(f"{args.table}: {table.meta.get('steps')} steps, schedule {table.meta.get('schedule')}, "
          f"gamma {table.meta.get('gamma')}, seed {table.meta.get('seed')}")  # fmt: skip
    if baseline is not None:
        print(f"no-LEM baseline: {baseline.meta.get('steps')} steps, seed {baseline.meta.get('seed')}")
    print(format_table(frame))
    if args.csv:
        frame.to_csv(args.csv, index=False, float_format="%.6g")
    return 0


def _with_plus_rows(frame, args: argparse.Namespace):
    """The evaluation table with the hand-written rules and the plus model (same starts and seeds)."""
    import pandas as pd

    from robocup97.learning.baselines import hand_table
    from robocup97.learning.evaluate import evaluate_shooting
    from robocup97.learning.plus import evaluate_plus, load_plus

    rules = evaluate_shooting(hand_table(), args.episodes, args.seed)
    rules = rules[rules["policy"] == "learned"].assign(policy="rules")
    parts = [frame, rules]
    if args.plus is not None and Path(args.plus).is_file():
        parts.append(evaluate_plus(load_plus(args.plus), args.episodes, args.seed))
    return pd.concat(parts, ignore_index=True)


def cmd_schedules(args: argparse.Namespace) -> int:
    from robocup97.atomic import can_create
    from robocup97.learning.evaluate import (
        METHOD_SEEDS,
        compare_schedules,
        format_schedules,
        schedule_verdicts,
        summarise_schedules,
    )

    runs = len(METHOD_SEEDS) if args.runs is None else args.runs

    unknown = [name for name in args.schedules if name not in SCHEDULES]
    if unknown:
        raise ValueError(f"schedules: unknown schedule(s) {unknown}; expected some of {sorted(SCHEDULES)}")
    if runs < 2:
        raise ValueError(f"schedules: --runs must be >= 2 (an interval over seeds needs 2), got {runs}")
    if args.episodes < 1:
        raise ValueError(f"schedules: --episodes must be >= 1, got {args.episodes}")
    if args.csv is not None and not can_create(args.csv):
        raise ValueError(f"schedules: --csv {args.csv!r} cannot be written (does its folder exist?)")
    seeds = tuple(range(args.seed, args.seed + runs))
    frame = compare_schedules(tuple(args.schedules), seeds, args.steps, args.episodes, args.eval_seed,
                              _settings(args), progress=not args.quiet)  # fmt: skip
    summary = summarise_schedules(frame)
    print(f"{len(args.schedules)} schedules x {runs} learners of {args.steps} steps (seeds "
          f"{seeds[0]}-{seeds[-1]}), {args.episodes} episodes per start set from start seeds "
          f"{args.eval_seed}..")  # fmt: skip
    print(format_schedules(summary))
    if "lem" in args.schedules and "none" in args.schedules:
        print("\n".join(schedule_verdicts(summary)))
    if args.csv:
        frame.to_csv(args.csv, index=False, float_format="%.6g")
        print(f"wrote {args.csv}")
    return 0


def cmd_drift(args: argparse.Namespace) -> int:
    from robocup97.atomic import can_create
    from robocup97.learning.drift import format_drift, learning_drift, mean_success, plot_drift, rules_success

    if args.runs < 1:
        raise ValueError(f"drift: --runs must be >= 1, got {args.runs}")
    if args.episodes < 1:
        raise ValueError(f"drift: --episodes must be >= 1, got {args.episodes}")
    for option, path, suffix in (("--csv", args.csv, ".csv"), ("--figure", args.figure, ".png")):
        if path is None:
            continue
        if not path.endswith(suffix):
            raise ValueError(f"drift: {option} must name a {suffix} file, got {path!r}")
        if not can_create(path):
            raise ValueError(f"drift: {option} {path!r} cannot be written (does its folder exist?)")
    starts = tuple(dict.fromkeys(args.start))
    seeds = tuple(range(args.seed, args.seed + args.runs))
    frame = learning_drift(starts, seeds, args.steps, args.every, args.episodes, args.eval_seed,
                           _settings(args), progress=not args.quiet)  # fmt: skip
    rules = rules_success(args.episodes, args.eval_seed, _settings(args))
    print(f"LEM learners of {args.steps} steps from {' and '.join(starts)} (seeds {seeds[0]}-{seeds[-1]}), "
          f"greedy policy every {args.every} steps, {args.episodes} episodes per start set from start "
          f"seeds {args.eval_seed}..; the hand-written rules: {rules:.1%} mean")  # fmt: skip
    print(format_drift(frame))
    means = mean_success(frame)
    final = means[means["step"] == means["step"].max()].groupby("start_from", sort=False)["success"].mean()
    for start, success in final.items():
        print(f"from {start}: mean success {success:.1%} at the last snapshot, over {len(seeds)} seeds")
    if args.csv:
        frame.to_csv(args.csv, index=False, float_format="%.6g")
        print(f"wrote {args.csv}")
    if args.figure:
        print(f"wrote {plot_drift(frame, args.figure, rules)}")
    return 0


def cmd_gamma(args: argparse.Namespace) -> int:
    from robocup97.atomic import can_create
    from robocup97.learning.figure6 import (
        FIGURE_RULES,
        check_gammas,
        format_study,
        plot_figure6,
        run_gamma_study,
        summarise_study,
        target_verdicts,
        write_csv,
    )

    # Every option is checked before minutes of training, so a typo costs nothing.
    if args.gamma is not None:
        raise ValueError("gamma: --gamma sets one discount; the study takes several with --gammas")
    gammas = check_gammas(args.gammas)
    if args.episodes < 2:
        raise ValueError(f"gamma: --episodes must be >= 2 (an interval needs two), got {args.episodes}")
    if args.runs < 1:
        raise ValueError(f"gamma: --runs must be >= 1 (training runs per gamma), got {args.runs}")
    if args.figure_start not in FIGURE_RULES:
        raise ValueError(
            f"gamma: --figure-start must be one of {', '.join(FIGURE_RULES)}, got {args.figure_start!r}"
        )
    for option, value, suffix in (("--out", args.out, ".csv"), ("--figure", args.figure, ".png")):
        if value is None:
            continue
        if Path(value).suffix.lower() != suffix:
            raise ValueError(f"gamma: {option} must name a {suffix} file, got {value!r}")
        if not can_create(value):
            raise ValueError(f"gamma: {option} {value!r} cannot be written (does its folder exist?)")
    study = run_gamma_study(
        gammas, args.steps, args.seed, args.episodes, args.eval_seed, _settings(args),
        progress=not args.quiet, runs=args.runs,
    )  # fmt: skip
    frame = summarise_study(study)
    seeds = ", ".join(str(s) for s in study.seeds)
    print(f"{len(gammas)} x {args.runs} LEM tables of {args.steps} steps (seeds {seeds}), "
          f"{args.episodes} episodes per start set from start seeds {args.eval_seed}.. ; "
          f"{study.wall_seconds:.1f} s")  # fmt: skip
    print(format_study(frame, gammas))
    print("\n".join(target_verdicts(frame, gammas)))
    print(f"wrote {write_csv(frame, args.out)}")
    if args.figure:
        print(f"wrote {plot_figure6(study, args.figure, args.figure_start)}")
    return 0


def cmd_shoot_avoid(args: argparse.Namespace) -> int:
    from robocup97.learning.coordination import SHOOT_AVOID_SPACE, evaluate_against_keeper, train_shoot_avoid
    from robocup97.learning.policy import load_table
    from robocup97.learning.qtable import save_table
    from robocup97.learning.trainer import SHOOTING_SPACE

    shoot = load_table(args.shoot_table, state_space=SHOOTING_SPACE)
    run = train_shoot_avoid(shoot, args.steps, args.seed, settings=_settings(args))
    out = Path(args.out)
    save_table(run.avoid, out / f"{args.name}_avoid_subtask.npz")
    path = save_table(run.table, out / f"{args.name}.npz")
    print(f"wrote {path}: {run.table.meta['inconsistent_states']} inconsistent states found, "
          f"{run.table.meta['occluded_substates_found']} occluded substates met")  # fmt: skip
    print(run.stages.to_string(index=False))
    coordinated = load_table(path, state_space=SHOOT_AVOID_SPACE)
    print(_keeper_table(evaluate_against_keeper(shoot, coordinated, args.eval_seeds, args.episodes)))
    return 0


def cmd_keeper(args: argparse.Namespace) -> int:
    from robocup97.learning.coordination import SHOOT_AVOID_SPACE, evaluate_against_keeper
    from robocup97.learning.policy import load_table
    from robocup97.learning.trainer import SHOOTING_SPACE

    shoot = load_table(args.shoot_table, state_space=SHOOTING_SPACE)
    coordinated = load_table(args.table, state_space=SHOOT_AVOID_SPACE)
    for skill in args.skills:
        frame = evaluate_against_keeper(shoot, coordinated, args.eval_seeds, args.episodes, skill=skill)
        print(_keeper_table(frame))
    return 0


def _keeper_table(frame) -> str:
    lines = []
    for row in frame.itertuples():
        lines.append(
            f"{row.policy:<16} keeper skill {row.keeper_skill:.1f}: {row.success:6.1%} "
            f"[{row.success_lo:6.1%}, {row.success_hi:6.1%}] "
            f"over {row.seeds} seeds x {row.episodes_per_seed} episodes"
        )
    return "\n".join(lines)


def cmd_ship(args: argparse.Namespace) -> int:
    from robocup97.learning.coordination import train_shoot_avoid
    from robocup97.learning.evaluate import train_selected
    from robocup97.learning.qtable import save_table
    from robocup97.study.attackers import match_score

    out = Path(args.out)
    seeds = tuple(range(SHIPPED_SEED, SHIPPED_SEED + SHIPPED_CANDIDATES))
    run = train_selected(
        SHIPPED_SHOOT_STEPS,
        seeds,
        "lem",
        LearningSettings(),
        progress=not args.quiet,
        label="trackies_shoot",
        match_score=match_score,
    )
    save_table(run.table, out / "trackies_shoot.npz")
    run.curve.to_csv(out / "trackies_shoot_curve.csv", index=False, float_format="%.6g")
    summary = {
        "trackies_shoot": {
            "steps": run.table.meta["steps"],
            "seed": run.table.meta["seed"],
            "switches": run.switches,
            "validation": run.table.meta["selection"]["candidates"],
            "match_goals": run.table.meta["selection"]["match_goals"],
        }
    }
    if not args.shoot_only:
        coordination = train_shoot_avoid(run.table, SHIPPED_SHOOT_AVOID_STEPS, SHIPPED_SEED)
        # trackies_avoid.npz is the combined shoot-and-avoid table the Trackies team plays
        # when an opponent is in view; the avoiding subtask's own table is kept beside it.
        save_table(coordination.avoid, out / "trackies_avoid_subtask.npz")
        save_table(coordination.table, out / "trackies_avoid.npz")
        summary["trackies_avoid"] = {
            "steps": SHIPPED_SHOOT_AVOID_STEPS,
            "inconsistent_states": coordination.table.meta["inconsistent_states"],
            "occluded_substates_found": coordination.table.meta["occluded_substates_found"],
        }
    print(json.dumps(summary, indent=1))
    return 0


def cmd_baselines(args: argparse.Namespace) -> int:
    from robocup97.atomic import can_create
    from robocup97.learning import benchmark as bm

    protocol = bm.QUICK if args.quick else bm.Protocol()
    if args.seeds is not None:
        if args.seeds < 1:
            raise ValueError(f"baselines: --seeds must be >= 1, got {args.seeds}")
        protocol = replace(protocol, seeds=tuple(range(1, 1 + args.seeds)))
    for option, path, suffix in (("--csv", args.csv, ".csv"), ("--figure", args.figure, ".png")):
        if path is not None and (not path.endswith(suffix) or not can_create(path)):
            raise ValueError(
                f"baselines: {option} must name a {suffix} file that can be written, got {path!r}"
            )
    if args.doc is not None and not Path(args.doc).is_file():
        raise ValueError(f"baselines: --doc {args.doc!r} is not a file")
    if args.from_csv is not None:
        import pandas as pd

        frame = pd.concat([pd.read_csv(path, dtype={"training_seed": "Int64"}) for path in args.from_csv])
    else:
        extra = tuple(bm.load_entrant(ref) for ref in args.entrant)
        entrants = bm.select(args.policies, extra)
        frame = bm.run_baselines(entrants, protocol, progress=None if args.quiet else print)
    print(bm.format_markdown(frame))
    if args.csv:
        frame.to_csv(args.csv, index=False, float_format="%.6g")
        print(f"wrote {args.csv}")
    if args.figure:
        print(f"wrote {bm.plot(frame, args.figure)}")
    if args.doc:
        options = [("--quick", args.quick), (f"--seeds {args.seeds}", args.seeds is not None),
                   (f"--policies {' '.join(args.policies or ())}", args.policies),
                   (" ".join(f"--entrant {e}" for e in args.entrant), args.entrant)]  # fmt: skip
        command = " ".join(["python -m robocup97.train baselines", *(text for text, on in options if on)])
        print(f"wrote {bm.write_doc(frame, args.doc, command)}")
    return 0


def cmd_plus(args: argparse.Namespace) -> int:
    from robocup97.atomic import can_create
    from robocup97.learning.evaluate import format_table, t_interval
    from robocup97.learning.plus import SHIPPED_SEED as PLUS_SEED
    from robocup97.learning.plus import evaluate_plus, train_plus

    if args.runs < 1:
        raise ValueError(f"plus: --runs must be >= 1, got {args.runs}")
    if args.ship and (args.runs != 1 or args.seed is not None or args.decisions is not None):
        raise ValueError(
            "plus: --ship trains the shipped seed and budget; it takes no --runs, --seed or --decisions"
        )
    out = Path(args.out if not args.ship else SHIPPED_DIR / "trackies_plus.npz")
    if out.suffix == ".npz":
        out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix != ".npz" or not can_create(out):
        raise ValueError(f"plus: --out must name a writable .npz file, got {str(out)!r}")
    first = PLUS_SEED if args.seed is None else args.seed
    frames = []
    for seed in range(first, first + args.runs):
        model = train_plus(seed, decisions=args.decisions, progress=not args.quiet)
        path = model.save(out if args.runs == 1 else out.with_name(f"{out.stem}_seed{seed}.npz"))
        print(f"wrote {path}: seed {seed}, {model.meta['decisions']:,} decisions, "
              f"{model.meta['cpu_seconds']} s CPU, sha256 {model.digest()[:16]}")  # fmt: skip
        if args.episodes:
            frame = evaluate_plus(model, args.episodes, args.eval_seed).assign(seed=seed)
            print(format_table(frame))
            frames.append(frame)
    if len(frames) > 1:
        import pandas as pd

        every = pd.concat(frames, ignore_index=True)
        for start, group in every.groupby("start", sort=False):
            mean, lo, hi = t_interval(group["success"].to_numpy())
            print(f"{start}: mean success {mean:.1%} [95 % t over {len(group)} seeds: {lo:.1%}, {hi:.1%}]")
        if args.csv:
            every.to_csv(args.csv, index=False, float_format="%.6g")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m robocup97.train", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("shoot", help="learn the shooting behaviour")
    _learning_options(p)
    p.add_argument("--schedule", choices=sorted(SCHEDULES), default="lem", help="LEM schedule (default lem)")
    p.add_argument("--out", default="results/learning", help="output folder")
    p.add_argument("--name", default="shoot", help="file stem of the table and curve")
    p.set_defaults(func=cmd_shoot)

    p = sub.add_parser("figure7", help="reproduce Figure 7 (LEM vs no LEM vs partial)")
    _learning_options(p)
    p.add_argument("--out", default="docs", help="output folder for figure7.png / figure7.csv")
    p.set_defaults(func=cmd_figure7)

    p = sub.add_parser("evaluate", help="success rate and time-to-goal of a shooting table")
    p.add_argument("--table", default=str(SHIPPED_DIR / "trackies_shoot.npz"))
    p.add_argument("--episodes", type=int, default=200, help="episodes per policy and start set (>= 200)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--no-baseline", action="store_true", help="skip training the same-steps no-LEM table")
    p.add_argument(
        "--plus", default=str(SHIPPED_DIR / "trackies_plus.npz"), help="plus model of the plus rows"
    )
    p.add_argument("--no-plus", action="store_true", help="skip the rules and plus rows")
    p.add_argument("--csv", default=None, help="also write the table as CSV")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_evaluate)

    p = sub.add_parser("schedules", help="LEM against no-LEM as methods: one learner per seed, no selection")
    _learning_options(p)
    p.add_argument("--schedules", nargs="+", default=["lem", "none"], help="schedules (default: lem none)")
    p.add_argument("--runs", type=int, default=None, help="learners per schedule, seeds --seed on (>= 2; 20)")
    p.add_argument("--episodes", type=int, default=400, help="episodes per table and start set (default 400)")
    _eval_seed_option(p)
    p.add_argument("--csv", default=None, help="also write one row per schedule, seed and start set")
    p.set_defaults(func=cmd_schedules)

    p = sub.add_parser("drift", help="the greedy policy's success along training, from zeros or the rules")
    _learning_options(p)
    p.set_defaults(seed=1)
    p.add_argument("--start", nargs="+", choices=DRIFT_STARTS, default=list(DRIFT_STARTS),
                   help="what learning starts from: zeros, rules or both (default both)")  # fmt: skip
    p.add_argument("--runs", type=int, default=3, help="learners, seeds --seed on (default 3, seeds 1-3)")
    p.add_argument("--every", type=int, default=1_000_000, help="steps between snapshots (multiple of 50k)")
    p.add_argument("--episodes", type=int, default=400, help="episodes per snapshot and start set (400)")
    _eval_seed_option(p)
    p.add_argument("--csv", default=None, help="also write one row per start, seed, snapshot and start set")
    p.add_argument("--figure", default=None, help="also draw the mean success along training to this .png")
    p.set_defaults(func=cmd_drift)

    p = sub.add_parser("gamma", help="effect of the discount factor (Figure 6 b/c)")
    _learning_options(p)
    p.add_argument("--gammas", type=float, nargs="+", default=[0.5, 0.8, 0.95], help="two or more, in [0, 1)")
    p.add_argument("--episodes", type=int, default=1000, help="episodes per start set (>= 2, default 1000)")
    p.add_argument(
        "--runs", type=int, default=4, help="training runs per gamma, seeds --seed, --seed + 1, ... (4)"
    )
    _eval_seed_option(p)
    p.add_argument("--out", "--csv", dest="out", default="docs/learning_gamma.csv", help="CSV of the figures")
    p.add_argument("--figure", default=None, help="also draw Figure 6 b/c to this .png")
    p.add_argument(
        "--figure-start",
        default="median",
        help="which common start the figure shows: median (a typical time difference, default) or largest",
    )
    p.set_defaults(func=cmd_gamma)

    p = sub.add_parser(
        "shoot-avoid", help="learn shooting while avoiding a goal-keeping opponent (section 5)"
    )
    _learning_options(p)
    p.set_defaults(steps=SHIPPED_SHOOT_AVOID_STEPS)
    p.add_argument("--shoot-table", default=str(SHIPPED_DIR / "trackies_shoot.npz"))
    p.add_argument("--out", default="results/learning")
    p.add_argument("--name", default="shoot_avoid")
    p.add_argument("--eval-seeds", type=int, default=10)
    p.add_argument("--episodes", type=int, default=200)
    p.set_defaults(func=cmd_shoot_avoid)

    p = sub.add_parser("keeper", help="shooting-only vs shoot-and-avoid against the goal-keeping opponent")
    p.add_argument("--shoot-table", default=str(SHIPPED_DIR / "trackies_shoot.npz"))
    p.add_argument("--table", default=str(SHIPPED_DIR / "trackies_avoid.npz"))
    p.add_argument("--skills", type=float, nargs="+", default=[0.3, 1.0])
    p.add_argument("--eval-seeds", type=int, default=10)
    p.add_argument("--episodes", type=int, default=200)
    p.set_defaults(func=cmd_keeper)

    p = sub.add_parser("baselines", help="train and evaluate every learner on the same tasks (the table)")
    p.add_argument("--quick", action="store_true", help="a smoke run: 2 seeds, tiny budgets, 20 s matches")
    p.add_argument("--seeds", type=int, default=None, help="training seeds 1..N of each learner (default 3)")
    p.add_argument("--policies", nargs="+", default=None, help="rows to run (default: all, --entrant's too)")
    p.add_argument("--entrant", action="append", default=[],
                   help="your row: module:attr or file.py:attr naming an Entrant (repeatable)")  # fmt: skip
    p.add_argument("--csv", default=None, help="the tidy table: one row per policy, task and training seed")
    p.add_argument("--figure", default=None, help="a .png of every task's means and intervals")
    p.add_argument("--doc", default=None, help="fill the tables of this Markdown file (docs/baselines.md)")
    p.add_argument("--from-csv", nargs="+", default=None, help="no runs: the tables of these --csv files")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_baselines)

    p = sub.add_parser("ship", help="regenerate the shipped tables in teams/data with their fixed seed")
    p.add_argument("--out", default=str(SHIPPED_DIR))
    p.add_argument("--shoot-only", action="store_true", help="only the shooting table")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_ship)

    p = sub.add_parser(
        "plus", help="train the trackies_plus attacker (--ship: the shipped model, bit for bit)"
    )
    p.add_argument(
        "--ship", action="store_true", help="regenerate teams/data/trackies_plus.npz from its seed"
    )
    p.add_argument("--seed", type=int, default=None, help="first training seed (default the shipped 1)")
    p.add_argument("--decisions", type=int, default=None, help="PPO decisions (default the shipped budget)")
    p.add_argument("--runs", type=int, default=1, help="models, seeds --seed on (intervals over seeds)")
    p.add_argument("--out", default="results/learning/plus.npz", help="model file (.npz)")
    p.add_argument("--episodes", type=int, default=400, help="evaluation episodes per start set (0: none)")
    _eval_seed_option(p)
    p.add_argument("--csv", default=None, help="with --runs > 1: one row per seed and start set")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_plus)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ValueError as exc:  # bad seeds, steps, tables: a clear message, not a traceback
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
