"""``python -m robocup97.study.calibrate``: fit the knobs to the paper's Table 1 and ship the result.

The knobs (:func:`robocup97.calibration.knobs`: the ``robocup97`` link's share of spoilt
frames and spell length, and each scripted team's strength settings, each inside a
plausible range) are searched with Optuna's TPE sampler to minimise a stated loss over
seeded replays of Table 1 (:func:`loss`):

* the **negative log-likelihood of the five 1997 scores** under the simulated score
  distribution of each fixture, each probability smoothed towards a Poisson fit of the
  same replays (:func:`score_probability`: ``(count + KAPPA * poisson) / (replays +
  KAPPA)``, so a score never seen in a few replays is unlikely, not impossible), plus
* **penalties for the aggregate targets** of a Table 1 (five matches): own goals 20-38 %
  of all goals (as the referee credits them), the Trackies' own goals for (opponents' own
  goals) 1.5-3, all goals 5.5-8.5.
  A value outside its band costs ``PENALTY * (distance / band width) ** 2``.

Common random numbers: every trial plays the same match seeds (the tournament's
``SeedSequence(root, (fixture, replay))``), so trials differ by their settings alone.
The Trackies' two matches with USC Dreamteam are the same fixture (same teams, same
settings): it is played once per replay and scored against both 1997 results.

Cheap enough to rerun: each trial first plays ``--replays`` (4) replays, then twice and
four times as many while Optuna's successive-halving pruner keeps it among the better
half at each rung; the ``--finalists`` best trials (and the priors, for the "before")
are then replayed ``--final-replays`` times and the best of them is shipped. Matches
run on local worker processes (a Dask ``LocalCluster``, ``--workers``) or an existing
Dask scheduler (``--scheduler``).

Output: ``robocup97/data/calibration.json`` (:mod:`robocup97.calibration`: the defaults
of the teams and of the ``robocup97`` profile; ``--data PATH`` writes elsewhere), and in
``--out DIR`` the search history (``history.csv``, ``finalists.csv``), the trials'
results folders and ``timing.json``. The same command with the same seed writes the
same calibration file and history (only ``timing.json`` differs).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import shutil
import sys
import tempfile
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import robocup97_teams

import robocup97
from robocup97 import __version__, calibration
from robocup97.atomic import atomic_write_text
from robocup97.match import play_match
from robocup97.teams import load_team
from robocup97.tournament import run
from robocup97.tournament import schedule as sched_mod
from robocup97.tournament.schedule import Fixture, Schedule
from robocup97.tournament.store import ResultsFolder
from robocup97.vision import noise

#: The default budget: Optuna trials and replays of a finalist. 16 and 16 are what the
#: shipped calibration was fitted with (704 ten-minute matches, 29.4 min on the 2-core build
#: machine, docs/fidelity.md); 40 trials and 24 final replays would take over an hour there.
#: The shipped file predates the goal-credit rule and the tightened bands (docs/fidelity.md,
#: section 1b): the plain command now writes the refit measured there, not the shipped file.
TRIALS: int = 16
FINAL_REPLAYS: int = 16
#: The schedule the calibration fits: the paper's Table 1.
SCHEDULE = "robocup97"
#: The root seed of the match seeds the fit plays (the report uses another: see
#: :mod:`robocup97.study.fidelity`).
FIT_SEED = 7
#: Pseudo-count of the Poisson fit in a smoothed score probability.
KAPPA = 1.0
#: Cost of an aggregate one band width outside its band.
PENALTY = 5.0
#: The aggregate targets of a Table 1 (five matches): name -> (low, high).
TARGETS: dict[str, tuple[float, float]] = {
    "own goal share": (0.20, 0.38),
    "Trackies own goals for": (1.5, 3.0),
    "goals": (5.5, 8.5),
}
#: The team whose own goals for the second target counts (the home team of Table 1).
TRACKIES = "trackies"
#: Name prefix of a trial's noise profile (registered in the process that plays it).
PROFILE_PREFIX = "robocup97~"


# --- playing a match with given settings ----------------------------------------------------


@dataclass(frozen=True)
class SettingsPlay:
    """Plays a :class:`robocup97.tournament.MatchTask` with knob ``settings`` (name -> value):
    each team built with the knobs it declares, the ``robocup97`` profile with the link
    knobs (a ``clean`` match stays clean). Picklable, for worker processes and Dask."""

    settings: tuple[tuple[str, float], ...]

    @classmethod
    def of(cls, settings: Mapping[str, float]) -> SettingsPlay:
        checked = calibration.check_values(settings, "SettingsPlay")
        return cls(tuple(sorted(checked.items())))

    def noise(self, name: str) -> str:
        """The profile to play instead of ``name`` (registered in this process)."""
        if name != "robocup97":
            return name

        values = dict(self.settings)
        base = noise.robocup97_profile(values)
        digest = hashlib.sha256(json.dumps(sorted(asdict(base.link).items())).encode()).hexdigest()[:12]
        return noise.register(replace(base, name=PROFILE_PREFIX + digest))

    def __call__(self, task: Any) -> Any:
        values = dict(self.settings)
        # Each team built with the knobs it declares (none for a team that declares none).
        teams = [load_team(ref, **calibration.team_settings(ref, values)) for ref in (task.home, task.away)]
        s = task.settings
        try:
            return play_match(
                teams[0],
                teams[1],
                seed=task.seed,
                rules=s.rules(),
                noise=self.noise(s.noise),
                vision_path=s.vision,
                record=task.log_path is not None,
            )
        finally:
            for team in teams:
                team.close()


# --- Table 1 and the loss ---------------------------------------------------------------------


def distinct(schedule: Schedule) -> tuple[Schedule, tuple[int, ...]]:
    """The schedule's distinct fixtures (same home and away teams: same match), and for each
    fixture of ``schedule`` the index of the distinct fixture that stands for it."""
    firsts: dict[tuple[str, str], int] = {}
    fixtures: list[Fixture] = []
    stands_for = []
    for f in schedule.fixtures:
        key = (f.home, f.away)
        if key not in firsts:
            firsts[key] = len(fixtures)
            fixtures.append(replace(f, index=len(fixtures)))
        stands_for.append(firsts[key])
    text = schedule.text + f"\n# calibration: the distinct fixtures, standing for {stands_for}\n"
    return replace(schedule, fixtures=tuple(fixtures), text=text), tuple(stands_for)


def _poisson(k: int, lam: float) -> float:
    return math.exp(-lam) * lam**k / math.factorial(k)


def score_probability(home: int, away: int, scores: np.ndarray) -> float:
    """P(home-away) from simulated scores ``(n, 2)``: the share of replays with that score,
    smoothed towards the product of two Poisson fits of the same replays (pseudo-count
    :data:`KAPPA`), so that a score the replays happened not to show keeps a little weight.
    Each Poisson rate is the posterior mean under a Gamma(1/2, 1) prior,
    ``(goals + 1/2) / (replays + 1)``: never zero, and the sample mean once replays are many."""
    n = len(scores)
    lam = (scores.sum(axis=0) + 0.5) / (n + 1.0)
    prior = _poisson(home, float(lam[0])) * _poisson(away, float(lam[1]))
    count = int(((scores[:, 0] == home) & (scores[:, 1] == away)).sum()) if n else 0
    return (count + KAPPA * prior) / (n + KAPPA)


@dataclass
class Loss:
    """The loss of one set of settings and its terms."""

    total: float
    nll: float
    penalty: float
    #: Smoothed P(1997 score) per fixture of Table 1.
    p_scores: tuple[float, ...]
    #: The aggregates of a Table 1 (five matches) and their penalties.
    aggregates: dict[str, float] = field(default_factory=dict)
    penalties: dict[str, float] = field(default_factory=dict)
    replays: int = 0

    def as_dict(self) -> dict[str, Any]:
        return {
            "total": self.total,
            "nll": self.nll,
            "penalty": self.penalty,
            "p_1997_scores": list(self.p_scores),
            "aggregates": self.aggregates,
            "penalties": self.penalties,
            "replays": self.replays,
        }


def loss(matches: pd.DataFrame, schedule: Schedule, stands_for: Sequence[int]) -> Loss:
    """The loss (module docstring) of played ``matches`` of the distinct fixtures of ``schedule``
    (:func:`distinct`): fixture ``stands_for[i]`` of the matches stands for fixture ``i``."""
    nll, p_scores = 0.0, []
    per = {}
    for f_index in sorted(set(stands_for)):
        m = matches[matches["fixture"] == f_index]
        per[f_index] = m
    for f, d in zip(schedule.fixtures, stands_for, strict=True):
        if f.played_1997 is None:
            continue
        m = per[d]
        scores = m[["home_goals", "away_goals"]].to_numpy(dtype=int)
        p = score_probability(f.played_1997.home_goals, f.played_1997.away_goals, scores)
        p_scores.append(p)
        nll -= math.log(p)
    goals = own = trackies_own = 0.0
    for f, d in zip(schedule.fixtures, stands_for, strict=True):
        m = per[d]
        goals += float((m["home_goals"] + m["away_goals"]).mean())
        own += float((m["home_own_goals"] + m["away_own_goals"]).mean())
        if f.home == TRACKIES:
            trackies_own += float(m["home_own_goals"].mean())
        elif f.away == TRACKIES:
            trackies_own += float(m["away_own_goals"].mean())
    aggregates = {
        "own goal share": own / goals if goals else 0.0,
        "Trackies own goals for": trackies_own,
        "goals": goals,
    }
    penalties = {}
    for name, (lo, hi) in TARGETS.items():
        v = aggregates[name]
        outside = max(lo - v, v - hi, 0.0) / (hi - lo)
        penalties[name] = PENALTY * outside * outside
    penalty = sum(penalties.values())
    replays = int(matches["replay"].nunique()) if len(matches) else 0
    return Loss(nll + penalty, nll, penalty, tuple(p_scores), aggregates, penalties, replays)


# --- evaluating settings ---------------------------------------------------------------------


#: Modules of the package that play no part in a match (left out of :func:`fingerprint`).
NOT_IN_PLAY = ("study", "bench")


def fingerprint() -> str:
    """A digest of the code and data that make a match (the package, the shipped teams and
    their tables; not the analysis and reporting modules :data:`NOT_IN_PLAY`), so a
    results folder is never resumed across changes to play."""
    digest = hashlib.sha256()
    for root in (Path(robocup97.__file__).parent, Path(robocup97_teams.__file__).parent):
        for path in sorted(root.rglob("*")):
            if path.relative_to(root).parts[0] in NOT_IN_PLAY:
                continue
            if path.is_file() and path.suffix in (".py", ".npz", ".toml") and "__pycache__" not in path.parts:
                digest.update(path.relative_to(root).as_posix().encode())
                digest.update(path.read_bytes())
    return digest.hexdigest()


class Evaluator:
    """Plays settings on the distinct fixtures of Table 1 and scores them.

    Each evaluation has a name (``trial-0007``, ``prior``) and a results folder under
    ``root``; asking for more replays of a name plays only the new ones (the tournament
    runner resumes its folder). ``client``: a ``distributed.Client`` (None: in this process).
    """

    def __init__(
        self,
        root: Path,
        seed: int,
        client: Any = None,
        match_seconds: float | None = None,
        schedule: str | Path | Schedule = SCHEDULE,
        play: Callable[[Mapping[str, float]], Any] | None = None,
    ) -> None:
        full = schedule if isinstance(schedule, Schedule) else sched_mod.load(schedule)
        full = full.with_settings(match_seconds=match_seconds)
        self.schedule = full
        self.distinct, self.stands_for = distinct(full)
        self.root, self.seed, self.client = root, seed, client
        #: Builds the picklable match player of some settings (default :meth:`SettingsPlay.of`).
        self.play = play or SettingsPlay.of
        self.matches_played = 0

    def __call__(self, name: str, settings: Mapping[str, float], replays: int) -> tuple[Loss, pd.DataFrame]:
        folder = self.root / name
        # The knobs stay beside the results folder, which holds only the runner's files.
        knobs = self.root / f"{name}.knobs.json"
        wanted = json.dumps(sorted(calibration.check_values(settings, name).items()))
        if folder.exists() and not (knobs.is_file() and knobs.read_text() == wanted):
            shutil.rmtree(folder)  # another search's trial of the same name: start afresh
        self.root.mkdir(parents=True, exist_ok=True)
        atomic_write_text(knobs, wanted)
        # A rerun of the search asks again for a trial's first rung, whose folder may already
        # hold a later rung's replays: keep them (the runner refuses to drop them) and score
        # the first ``replays``, the same seeds as the first time.
        held = max((r + 1 for _, r in ResultsFolder(folder).done()), default=0)
        res = run(
            self.distinct,
            replays=max(replays, held),
            seed=self.seed,
            scheduler=self.client,
            out=folder,
            play=self.play(settings),
            command=["robocup97.study.calibrate", name],
            # Without a cluster the search plays its trials in this process: a supervised match
            # process would cost an interpreter start for each of the search's many short runs.
            isolate=self.client is not None,
        )
        self.matches_played += res.played
        matches = res.matches[res.matches["replay"] < replays].reset_index(drop=True)
        return loss(matches, self.schedule, self.stands_for), matches


# --- the search ------------------------------------------------------------------------------


def suggest(trial: Any) -> dict[str, float]:
    """One trial's knob values, each inside its range."""
    out: dict[str, float] = {}
    for k in calibration.knobs():
        if k.integer:
            out[k.name] = trial.suggest_int(k.name, int(k.low), int(k.high))
        else:
            out[k.name] = trial.suggest_float(k.name, k.low, k.high, log=k.log)
    return out


@dataclass
class Search:
    """What :func:`search` found: the chosen settings and the record of how."""

    settings: dict[str, float]
    loss: Loss
    prior_loss: Loss
    history: pd.DataFrame
    finalists: pd.DataFrame
    matches_played: int
    seconds: float


def search(
    evaluate: Evaluator,
    trials: int = TRIALS,
    replays: int = 4,
    rungs: int = 3,
    finalists: int = 3,
    final_replays: int = FINAL_REPLAYS,
    seed: int = FIT_SEED,
    progress: Callable[[str], None] | None = None,
) -> Search:
    """Run the search (module docstring) and return its result."""
    import warnings

    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    # multivariate TPE is marked experimental; it models the knobs jointly.
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    started = time.perf_counter()
    say = progress or (lambda text: None)
    sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=min(10, trials), multivariate=True)
    pruner = optuna.pruners.SuccessiveHalvingPruner(min_resource=replays, reduction_factor=2)
    study = optuna.create_study(direction="minimize", sampler=sampler, pruner=pruner)
    study.enqueue_trial(calibration.priors())  # the hand-set values are the first trial
    losses: dict[int, Loss] = {}

    def objective(trial: Any) -> float:
        settings = suggest(trial)
        for rung in range(rungs):
            n = replays * 2**rung
            result, _ = evaluate(f"trial-{trial.number:04d}", settings, n)
            losses[trial.number] = result
            trial.report(result.total, n)
            if rung < rungs - 1 and trial.should_prune():
                say(f"trial {trial.number}: loss {result.total:.3f} at {n} replays, pruned")
                raise optuna.TrialPruned()
        say(f"trial {trial.number}: loss {result.total:.3f} at {n} replays")
        return result.total

    study.optimize(objective, n_trials=trials)
    rows = []
    for t in study.trials:
        last = losses.get(t.number)
        rows.append(
            {
                "trial": t.number,
                "state": t.state.name.lower(),
                "replays": last.replays if last else 0,
                "loss": last.total if last else math.nan,
                "nll": last.nll if last else math.nan,
                "penalty": last.penalty if last else math.nan,
                **{f"loss@{s}": v for s, v in sorted(t.intermediate_values.items())},
                **{k.name: t.params.get(k.name, math.nan) for k in calibration.knobs()},
            }
        )
    history = pd.DataFrame(rows)
    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    best = sorted(done, key=lambda t: (t.value, t.number))[:finalists]
    final_rows = []
    candidates = []
    for t in best:
        settings = {k.name: t.params[k.name] for k in calibration.knobs()}
        result, _ = evaluate(f"trial-{t.number:04d}", settings, final_replays)
        say(f"finalist trial {t.number}: loss {result.total:.3f} at {final_replays} replays")
        candidates.append((result.total, t.number, settings, result))
        final_rows.append({"trial": t.number, **_loss_row(result), **settings})
    prior_loss, _ = evaluate("trial-0000", calibration.priors(), final_replays)
    say(f"priors: loss {prior_loss.total:.3f} at {final_replays} replays")
    final_rows.append({"trial": "priors", **_loss_row(prior_loss), **calibration.priors()})
    candidates.append((prior_loss.total, -1, calibration.priors(), prior_loss))
    _, _, settings, chosen = min(candidates, key=lambda c: (c[0], c[1]))
    return Search(
        settings={k.name: settings[k.name] for k in calibration.knobs()},
        loss=chosen,
        prior_loss=prior_loss,
        history=history,
        finalists=pd.DataFrame(final_rows),
        matches_played=evaluate.matches_played,
        seconds=time.perf_counter() - started,
    )


def _loss_row(result: Loss) -> dict[str, Any]:
    row = {"replays": result.replays, "loss": result.total, "nll": result.nll, "penalty": result.penalty}
    row |= {f"P(1997 score) {i}": p for i, p in enumerate(result.p_scores)}
    row |= {f"{name}": v for name, v in result.aggregates.items()}
    return row


def trackies_tables() -> dict[str, str]:
    """sha256 of each shipped Trackies Q-table: what the calibration was fitted against."""
    data = Path(robocup97_teams.__file__).parent / "data"
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(data.glob("*.npz"))}


def calibration_file(found: Search, args: Mapping[str, Any]) -> dict[str, Any]:
    """The contents of the shipped calibration file (no clock, no host: reruns give the same file)."""
    return {
        "format": calibration.FORMAT,
        "about": "Knob values fitted to the paper's Table 1 by python -m robocup97.study.calibrate "
        "(see robocup97.calibration and docs/fidelity.md).",
        "command": "python -m robocup97.study.calibrate " + " ".join(f"--{k} {v}" for k, v in args.items()),
        "fit": dict(args),
        "robocup97": __version__,
        "trackies_tables": trackies_tables(),
        "loss": found.loss.as_dict(),
        "prior_loss": found.prior_loss.as_dict(),
        "settings": found.settings,
    }


def write_json(path: Path, data: Mapping[str, Any]) -> None:
    atomic_write_text(path, json.dumps(data, indent=2, sort_keys=False) + "\n")


# --- command line ----------------------------------------------------------------------------


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m robocup97.study.calibrate", description=__doc__.split("\n")[0].split(": ", 1)[1]
    )
    p.add_argument("--seed", type=int, default=FIT_SEED, help=f"root seed of the fit (default {FIT_SEED})")
    p.add_argument("--trials", type=int, default=TRIALS, help=f"Optuna trials (default {TRIALS})")
    p.add_argument("--replays", type=int, default=4, help="replays of a trial's first rung (default 4)")
    p.add_argument("--rungs", type=int, default=3, help="rungs: each doubles the replays (default 3)")
    p.add_argument("--finalists", type=int, default=3, help="best trials replayed at the end (default 3)")
    p.add_argument(
        "--final-replays",
        type=int,
        default=FINAL_REPLAYS,
        help=f"replays of a finalist (default {FINAL_REPLAYS})",
    )
    p.add_argument("--workers", type=int, default=2, help="local worker processes (default 2)")
    p.add_argument("--scheduler", help="address of a Dask scheduler to use instead of local workers")
    p.add_argument("--out", help="folder for the history and the trials' results (default: a temporary one)")
    p.add_argument("--data", help=f"where to write the calibration (default: {calibration.DATA_FILE})")
    p.add_argument("--match-seconds", type=float, help="shorter matches, for trying the command out")
    return p


def _client(workers: int, scheduler: str | None) -> Any:
    if scheduler:
        from distributed import Client

        return Client(scheduler, set_as_default=False)
    if workers <= 1:
        return None
    import logging

    from distributed import Client, LocalCluster

    cluster = LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
    )
    return Client(cluster, set_as_default=False)


def main(argv: Sequence[str] | None = None) -> int:
    started = time.perf_counter()
    args = _parser().parse_args(argv)
    for name in ("trials", "replays", "rungs", "finalists", "final_replays", "workers"):
        if getattr(args, name) < 1:
            print(f"error: --{name.replace('_', '-')} must be >= 1", file=sys.stderr)
            return 2
    if args.seed < 0:
        print("error: --seed must be >= 0", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="robocup97-calibrate-"))
    out.mkdir(parents=True, exist_ok=True)
    stamp = out / "fingerprint"
    code = fingerprint()
    if stamp.is_file() and stamp.read_text() != code and (out / "trials").exists():
        shutil.rmtree(out / "trials")  # the code changed: no trial's matches can be reused
    stamp.write_text(code)
    fit = {
        "seed": args.seed,
        "trials": args.trials,
        "replays": args.replays,
        "rungs": args.rungs,
        "finalists": args.finalists,
        "final-replays": args.final_replays,
    }
    if args.match_seconds:
        fit["match-seconds"] = args.match_seconds
    client = _client(args.workers, args.scheduler)
    try:
        evaluate = Evaluator(out / "trials", args.seed, client, args.match_seconds)
        found = search(
            evaluate,
            trials=args.trials,
            replays=args.replays,
            rungs=args.rungs,
            finalists=args.finalists,
            final_replays=args.final_replays,
            seed=args.seed,
            progress=lambda text: print(text, flush=True),
        )
    finally:
        if client is not None:
            cluster = getattr(client, "cluster", None)
            client.close()
            if cluster is not None:
                cluster.close()
    found.history.to_csv(out / "history.csv", index=False)
    found.finalists.to_csv(out / "finalists.csv", index=False)
    data = Path(args.data) if args.data else calibration.data_path()
    write_json(data, calibration_file(found, fit))
    total = time.perf_counter() - started
    write_json(
        out / "timing.json",
        {
            "seconds": round(total, 1),
            "search_seconds": round(found.seconds, 1),
            "matches_played": found.matches_played,
            "workers": args.workers,
        },
    )
    print(
        f"calibration written to {data}: loss {found.loss.total:.3f} (priors {found.prior_loss.total:.3f}) "
        f"over {found.loss.replays} replays; {found.matches_played} matches, {total:.0f} s in all; "
        f"history in {out}"
    )
    return 0


if __name__ == "__main__":
    # Run with ``python -m`` this file is ``__main__``, whose SettingsPlay the workers cannot
    # unpickle (they import ``robocup97.study.calibrate``): run the importable module's main.
    from robocup97.study import calibrate

    raise SystemExit(calibrate.main())
