"""The baselines table: every learner trained from several seeds and judged on the same tasks.

An :class:`Entrant` is one row of the table: a name, whether it learns, the env it trains
on, its budget, and ``train(seed, steps) -> policy``. The policy (:class:`Policy`) says how it
plays each task; :class:`TablePolicy` plays a table over the 360 shooting states, which is
what the paper's learner, the rules, random play and PPO on the paper's states all are.

Tasks (:data:`TASKS`, the table's columns):

* ``shoot_S1``/``S2``/``S3``: success from LEM's start sets in the training world
  (:func:`robocup97.learning.evaluate.play`: greedy held primitives, 15 s an episode);
* ``shoot_keeper``: success against the training world's goal keeper at full skill (the
  shooting-only episodes of :func:`robocup97.learning.coordination.evaluate_against_keeper`);
* ``goals_<team>``: the entrant's own goals a ten-minute pymunk match (opponents' own
  goals not counted), its four attackers on the policy and the Trackies' rule-based mirror
  goalie in goal, against the Lone Keeper on a clean link (as ``python -m robocup97.bench
  attackers``) and against each of Table 1's four opponents with Table 1's settings (the
  1997 link, geometric vision).

Seeds (:class:`Protocol`): learners train from seeds 1, 2, 3, ...; the evaluation draws
from its own seeds (:data:`SHOOT_SEED`, :data:`KEEPER_SEED`, :data:`MATCH_SEED`), which no
training, selection or calibration in the project uses. Every policy meets the same starts
and match seeds. Intervals are 95 % Student t over training seeds for a learned row, and
over the evaluations (Wilson for a success rate) for a row without training seeds.
"""

from __future__ import annotations

import math
import os
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from typing import Protocol as TypingProtocol

import numpy as np
import pandas as pd

from robocup97.learning.evaluate import play, t95, wilson_interval
from robocup97.learning.lem import S1, S2, S3
from robocup97.learning.qlearning import N_ACTIONS
from robocup97.learning.qtable import QTable, make_meta

#: Start seeds of the shooting evaluation (S1, S2, S3: this and the next two).
SHOOT_SEED = 7000
#: Generator seed of the keeper episodes.
KEEPER_SEED = 7100
#: First match seed; opponent j's matches take seeds MATCH_SEED + 100 j on.
MATCH_SEED = 7200
#: The keeper's skill in ``shoot_keeper`` (1: the strongest keeper of section 5's stages).
KEEPER_SKILL = 1.0
#: The match opponents: the Lone Keeper (clean link), then Table 1's four (its settings).
LONE_KEEPER = "lone_keeper"
SHOOT_TASKS = ("shoot_S1", "shoot_S2", "shoot_S3")


def table1_opponents() -> tuple[str, ...]:
    """Table 1's opponents in order of first appearance (the ``robocup97`` schedule)."""
    from robocup97.tournament.schedule import load

    return tuple(dict.fromkeys(f.away for f in load("robocup97").fixtures))


def tasks() -> tuple[str, ...]:
    """The table's columns."""
    opponents = (LONE_KEEPER, *table1_opponents())
    return (*SHOOT_TASKS, "shoot_keeper", *(f"goals_{team}" for team in opponents))


@dataclass(frozen=True)
class Protocol:
    """How much evaluation and which training seeds (the full table's defaults)."""

    seeds: tuple[int, ...] = (1, 2, 3)
    episodes: int = 400
    keeper_episodes: int = 400
    lone_keeper_matches: int = 3
    opponent_matches: int = 1
    match_seconds: float = 600.0
    #: Train on each entrant's quick budget instead of its full one.
    quick: bool = False

    def __post_init__(self) -> None:
        if not self.seeds or len(set(self.seeds)) != len(self.seeds) or min(self.seeds) < 0:
            raise ValueError(f"Protocol: seeds must be distinct ints >= 0, got {self.seeds!r}")
        counts = (self.episodes, self.keeper_episodes, self.lone_keeper_matches, self.opponent_matches)
        if min(counts) < 1:
            raise ValueError(f"Protocol: episode and match counts must be >= 1, got {counts}")
        if not 0.0 < self.match_seconds <= 600.0:
            raise ValueError(f"Protocol: match_seconds must be in (0, 600], got {self.match_seconds!r}")


#: ``--quick``: two seeds, small budgets, 20 s matches (a smoke run of every code path).
QUICK = Protocol(seeds=(1, 2), episodes=20, keeper_episodes=20, lone_keeper_matches=1,
                 opponent_matches=1, match_seconds=20.0, quick=True)  # fmt: skip


class Policy(TypingProtocol):
    """A trained entrant: how it plays each task, and what its training cost."""

    env_steps: int
    wall_seconds: float
    cpu_seconds: float

    def shoot(self, start_set: int, episodes: int, seed: int) -> np.ndarray:
        """Scored? per episode from ``start_set`` (start seed ``seed``)."""

    def keeper(self, episodes: int, seed: int) -> np.ndarray | None:
        """Scored? per episode against the training world's keeper (generator seed ``seed``),
        or None where the policy has no way to play it (its row then shows no value)."""

    def team(self) -> Any:
        """A Team (or team reference) playing the policy in a full match."""


@dataclass
class TablePolicy:
    """A policy over the 360 shooting states as a table: the greedy primitive of a row,
    held until the state changes (the paper's action rule; ties drawn at random)."""

    table: QTable
    env_steps: int = 0
    wall_seconds: float = 0.0
    cpu_seconds: float = 0.0

    def shoot(self, start_set: int, episodes: int, seed: int) -> np.ndarray:
        return play(self.table, start_set, episodes, seed)[0]

    def keeper(self, episodes: int, seed: int) -> np.ndarray:
        # The shooting-only branch of coordination.evaluate_against_keeper, on our seed.
        from robocup97.learning.coordination import DEFAULT_LEARNING, SHOOT_ONLY, _keeper_episodes
        from robocup97.learning.trainworld import train_params

        s = DEFAULT_LEARNING
        return _keeper_episodes(self.table.values, SHOOT_ONLY, train_params(), np.random.default_rng(seed),
                                episodes, KEEPER_SKILL, s.max_hold_steps, s.episode_steps)[0]  # fmt: skip

    def team(self) -> Any:
        from robocup97_teams.trackies import SHOOT_TABLE, Trackies

        from robocup97.learning.qtable import save_table

        with tempfile.TemporaryDirectory(prefix="robocup97-baselines-") as folder:
            save_table(self.table, Path(folder) / SHOOT_TABLE)
            # The table alone on the four attackers: no avoiding table, no search reflex.
            return Trackies(data=folder, avoid_table=None, search_after=None)


@dataclass(frozen=True)
class Entrant:
    """One row of the baselines table.

    ``train(seed, steps)`` returns the trained :class:`Policy`; ``steps`` is ``budget``
    (``quick_budget`` under ``--quick``), in the units ``budget_unit`` names. A row that does
    not learn (``learned=False``) is trained once, with seed 0, and its ``steps`` is 0.
    """

    name: str
    train: Callable[[int, int], Policy]
    learned: bool = True
    env: str = "training world"
    budget: int = 0
    quick_budget: int = 0
    budget_unit: str = "world steps"
    about: str = ""

    def __post_init__(self) -> None:
        if not self.name or not self.name.replace("_", "").isalnum():
            raise ValueError(f"Entrant: name must be letters, digits and '_', got {self.name!r}")
        if not callable(self.train):
            raise ValueError(f"Entrant {self.name!r}: train must be callable as train(seed, steps)")
        if self.learned and min(self.budget, self.quick_budget) < 1:
            raise ValueError(f"Entrant {self.name!r}: a learned entrant needs budget and quick_budget >= 1")


def _timed(make: Callable[[], QTable], env_steps: int) -> TablePolicy:
    wall, cpu = time.perf_counter(), time.process_time()
    table = make()
    return TablePolicy(table, env_steps, time.perf_counter() - wall, time.process_time() - cpu)


def random_table() -> QTable:
    """All zeros: every primitive tied in every state, so the greedy draw is uniform at random."""
    values = np.zeros((360, N_ACTIONS))
    return QTable(values, make_meta("shooting", values, gamma=0.0, steps=0, seed=0, task="shoot",
                                    policy="random"))  # fmt: skip


def _train_random(seed: int, steps: int) -> Policy:
    return _timed(random_table, 0)


def _train_rules(seed: int, steps: int) -> Policy:
    from robocup97.learning.baselines import hand_table

    return _timed(hand_table, 0)


def _train_shipped(seed: int, steps: int) -> Policy:
    from robocup97.learning.policy import load_table
    from robocup97.train import SHIPPED_DIR, SHIPPED_SHOOT_STEPS

    table = load_table(SHIPPED_DIR / "trackies_shoot.npz", state_space="shooting")
    # The shipped table's cost: the best of ten learners of 6 M steps (train ship).
    return TablePolicy(table, 10 * SHIPPED_SHOOT_STEPS)


def _train_paper(seed: int, steps: int) -> Policy:
    from robocup97.learning.trainer import train_shooting

    return _timed(lambda: train_shooting(steps, seed, "lem").table, steps)


@dataclass
class PlusPolicy:
    """``trackies_plus``'s learned attacker (:mod:`robocup97.learning.plus`): its own states,
    so its own play in the training world and its own team; it offers no keeper episodes."""

    model: Any
    env_steps: int = 0
    wall_seconds: float = 0.0
    cpu_seconds: float = 0.0

    def shoot(self, start_set: int, episodes: int, seed: int) -> np.ndarray:
        from robocup97.learning.plus import play_plus

        return play_plus(self.model, start_set, episodes, seed)[0]

    def keeper(self, episodes: int, seed: int) -> None:
        return None

    def team(self) -> Any:
        from robocup97.learning.plus import plus_team

        return plus_team(self.model)


def _train_plus(seed: int, decisions: int) -> Policy:
    from robocup97.learning.plus import train_plus

    wall, cpu = time.perf_counter(), time.process_time()
    model = train_plus(seed, decisions=decisions)
    return PlusPolicy(model, model.meta["steps"], time.perf_counter() - wall, time.process_time() - cpu)


def _train_ppo(train: Callable[[int, int], Any]) -> Callable[[int, int], Policy]:
    def run(seed: int, decisions: int) -> Policy:
        r = train(seed, decisions)
        return TablePolicy(r.table, r.env_steps, r.wall_seconds, r.cpu_seconds)

    return run


def _ppo_vector(seed: int, decisions: int) -> Any:
    from robocup97.rl.ppo import train_ppo_vector

    return train_ppo_vector(seed, decisions)


def _ppo_pymunk(seed: int, decisions: int) -> Any:
    from robocup97.rl.ppo import train_ppo_pymunk

    return train_ppo_pymunk(seed, decisions)


def _plus_budget() -> int:
    from robocup97.learning.plus import SHIPPED_DECISIONS

    return SHIPPED_DECISIONS


#: The shipped entrants, in the table's order (``python -m robocup97.train baselines``).
ENTRANTS: tuple[Entrant, ...] = (
    Entrant("random", _train_random, learned=False, env="-",
            about="a uniformly random primitive at every state change"),
    Entrant("rules", _train_rules, learned=False, env="-",
            about="the hand-written controller on the paper's states (robocup97.learning.baselines)"),
    Entrant("paper_shipped", _train_shipped, learned=False, env="training world",
            about="the shipped Q + LEM table (best of ten learners of 6 M steps, train ship)"),
    Entrant("paper", _train_paper, env="training world", budget=6_000_000, quick_budget=100_000,
            about="the paper's Q(lambda) + LEM, one learner a seed, nothing selected"),
    Entrant("plus", _train_plus, env="vector training world", budget=_plus_budget(), quick_budget=1_024,
            budget_unit="decisions",
            about="trackies_plus: SB3 PPO on the plus states, anywhere and S1-S3 (robocup97.learning.plus)"),
    Entrant("ppo", _train_ppo(_ppo_vector), env="vector training world", budget=300_000,
            quick_budget=1_024, budget_unit="decisions",
            about="SB3 PPO on the paper's states, primitives held until the state changes"),
    Entrant("ppo_pymunk", _train_ppo(_ppo_pymunk), env="pymunk shoot", budget=30_000, quick_budget=256,
            budget_unit="decisions",
            about="SB3 PPO on the paper's states in the full env, 4 frames a decision"),
)  # fmt: skip


def entrant_names(entrants: Sequence[Entrant] = ENTRANTS) -> tuple[str, ...]:
    return tuple(e.name for e in entrants)


def _goals(policy: Policy, opponent: str, seeds: Sequence[int], seconds: float) -> np.ndarray:
    from robocup97.match import play_match
    from robocup97.referee import MatchRules
    from robocup97.tournament.schedule import load

    settings = load("robocup97").settings
    noise = "clean" if opponent == LONE_KEEPER else settings.noise
    rules = MatchRules(match_seconds=seconds, halves=settings.halves)
    goals = []
    for seed in seeds:
        result = play_match(policy.team(), opponent, seed=seed, noise=noise, rules=rules,
                            vision_path=settings.vision)  # fmt: skip
        goals.append(sum(e.kind == "goal" and e.team == "home" and not e.own_goal for e in result.events))
    return np.array(goals, dtype=float)


def evaluate_policy(policy: Policy, protocol: Protocol) -> list[dict]:
    """One row per task: ``task``, ``value`` (a success rate or goals a match),
    ``evaluations`` (episodes or matches) and ``value_sd`` (over them)."""
    rows = []

    def add(task: str, values: np.ndarray | None) -> None:
        if values is None:
            rows.append({"task": task, "value": math.nan, "evaluations": 0, "value_sd": math.nan})
            return
        values = np.asarray(values, dtype=float)
        sd = float(np.std(values, ddof=1)) if len(values) > 1 else math.nan
        rows.append({"task": task, "value": float(values.mean()), "evaluations": len(values), "value_sd": sd})

    for k, (task, code) in enumerate(zip(SHOOT_TASKS, (S1, S2, S3))):
        add(task, policy.shoot(code, protocol.episodes, SHOOT_SEED + k))
    add("shoot_keeper", policy.keeper(protocol.keeper_episodes, KEEPER_SEED))
    for j, opponent in enumerate((LONE_KEEPER, *table1_opponents())):
        n = protocol.lone_keeper_matches if opponent == LONE_KEEPER else protocol.opponent_matches
        seeds = range(MATCH_SEED + 100 * j, MATCH_SEED + 100 * j + n)
        add(f"goals_{opponent}", _goals(policy, opponent, seeds, protocol.match_seconds))
    return rows


def run_baselines(
    entrants: Sequence[Entrant] = ENTRANTS,
    protocol: Protocol = Protocol(),
    progress: Callable[[str], None] | None = None,
) -> pd.DataFrame:
    """The tidy table: one row per entrant, task and training seed (module docstring)."""
    names = entrant_names(entrants)
    if len(set(names)) != len(names):
        raise ValueError(f"run_baselines: entrant names must be distinct, got {names}")
    rows = []
    for entrant in entrants:
        seeds = protocol.seeds if entrant.learned else (0,)
        steps = (entrant.quick_budget if protocol.quick else entrant.budget) if entrant.learned else 0
        for seed in seeds:
            load = os.getloadavg()[0]
            started = time.perf_counter()
            policy = entrant.train(seed, steps)
            for row in evaluate_policy(policy, protocol):
                rows.append({
                    "policy": entrant.name, **row, "training_seed": seed if entrant.learned else pd.NA,
                    "learned": entrant.learned, "env": entrant.env, "budget": steps,
                    "budget_unit": entrant.budget_unit if entrant.learned else "",
                    "env_steps": policy.env_steps,
                    "train_wall_s": policy.wall_seconds, "train_cpu_s": policy.cpu_seconds,
                    "load": load,
                })  # fmt: skip
            if progress is not None:
                progress(f"{entrant.name} seed {seed}: trained and evaluated in "
                         f"{time.perf_counter() - started:.0f} s (load {load:.1f})")  # fmt: skip
    frame = pd.DataFrame(rows)
    frame["training_seed"] = frame["training_seed"].astype("Int64")
    return frame


def summarise(frame: pd.DataFrame) -> pd.DataFrame:
    """Per policy and task: mean, 95 % interval (module docstring), seeds and evaluations."""
    rows = []
    for (name, task), group in frame.groupby(["policy", "task"], sort=False):
        values = group["value"].to_numpy(dtype=float)
        n_eval = int(group["evaluations"].sum())
        if n_eval == 0:
            mean = lo = hi = math.nan
        elif len(group) >= 2:
            mean = float(values.mean())
            half = t95(len(values)) * float(values.std(ddof=1)) / math.sqrt(len(values))
            lo, hi = mean - half, mean + half
        elif task.startswith("shoot"):
            mean = float(values[0])
            lo, hi = wilson_interval(round(mean * n_eval), n_eval)
        else:
            mean, sd = float(values[0]), float(group["value_sd"].iloc[0])
            half = t95(n_eval) * sd / math.sqrt(n_eval) if n_eval > 1 else math.nan
            lo, hi = mean - half, mean + half
        if task.startswith("shoot"):
            lo, hi = max(lo, 0.0), min(hi, 1.0)
        rows.append({"policy": name, "task": task, "mean": mean, "lo": max(lo, 0.0), "hi": hi,
                     "seeds": len(group), "evaluations": n_eval})  # fmt: skip
    return pd.DataFrame(rows)


def costs(frame: pd.DataFrame) -> pd.DataFrame:
    """Per policy: env, budget, env steps and training minutes per seed (mean), the load seen."""
    per_seed = frame.drop_duplicates(["policy", "training_seed"])
    grouped = per_seed.groupby("policy", sort=False)
    return pd.DataFrame({
        "env": grouped["env"].first(), "seeds": grouped.size(), "budget": grouped["budget"].first(),
        "unit": grouped["budget_unit"].first(), "env_steps": grouped["env_steps"].mean(),
        "train_wall_min": grouped["train_wall_s"].mean() / 60.0,
        "train_cpu_min": grouped["train_cpu_s"].mean() / 60.0, "load": grouped["load"].mean(),
    }).reset_index()  # fmt: skip


def format_markdown(frame: pd.DataFrame) -> str:
    """The results (mean [95 % interval] per task) and the costs, as two Markdown tables."""
    summary = summarise(frame)
    order = list(dict.fromkeys(frame["task"]))
    lines = ["| policy | " + " | ".join(order) + " |", "|---" * (len(order) + 1) + "|"]
    for name, group in summary.groupby("policy", sort=False):
        cells = group.set_index("task").reindex(order)  # a task a row has no value for shows "-"
        fmt = [_cell(task, row) for task, row in cells.iterrows()]
        lines.append(f"| `{name}` | " + " | ".join(fmt) + " |")
    lines += ["", "| policy | trains on | seeds | budget | env steps a seed | training min a seed "
              "(wall / CPU) | load |", "|---|---|---|---|---|---|---|"]  # fmt: skip
    for row in costs(frame).itertuples():
        budget = f"{row.budget:,} {row.unit}" if isinstance(row.unit, str) and row.unit else "-"
        lines.append(f"| `{row.policy}` | {row.env} | {row.seeds} | {budget} | {row.env_steps:,.0f} | "
                     f"{row.train_wall_min:.2f} / {row.train_cpu_min:.2f} | {row.load:.1f} |")  # fmt: skip
    return "\n".join(lines)


def _cell(task: str, row: pd.Series) -> str:
    if math.isnan(row["mean"]):
        return "-"
    if task.startswith("shoot"):
        return f"{row['mean']:.1%} [{row.lo:.1%}, {row.hi:.1%}]".replace("%", " %")
    if math.isnan(row.hi):
        return f"{row['mean']:.2f}"
    return f"{row['mean']:.2f} [{row.lo:.2f}, {row.hi:.2f}]"


#: Markers in docs/baselines.md between which :func:`write_doc` puts the tables.
DOC_BEGIN, DOC_END = "<!-- baselines:begin -->", "<!-- baselines:end -->"


def write_doc(frame: pd.DataFrame, path: str | Path, command: str) -> Path:
    """Replace the tables between :data:`DOC_BEGIN` and :data:`DOC_END` in ``path``."""
    from robocup97.atomic import atomic_write_text

    path = Path(path)
    text = path.read_text()
    if DOC_BEGIN not in text or DOC_END not in text:
        raise ValueError(f"baselines: {str(path)!r} has no {DOC_BEGIN} ... {DOC_END} block to fill")
    head, rest = text.split(DOC_BEGIN, 1)
    tail = rest.split(DOC_END, 1)[1]
    block = f"{DOC_BEGIN}\n`{command}`\n\n{format_markdown(frame)}\n{DOC_END}"
    atomic_write_text(path, head + block + tail)
    return path


def plot(frame: pd.DataFrame, path: str | Path) -> Path:
    """One panel per task: each policy's mean and 95 % interval."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summary = summarise(frame)
    order = list(dict.fromkeys(frame["task"]))
    names = list(dict.fromkeys(frame["policy"]))
    columns = 3
    fig, axes = plt.subplots(
        math.ceil(len(order) / columns), columns, figsize=(12, 3.0 * math.ceil(len(order) / columns))
    )
    for ax, task in zip(np.ravel(axes), order):
        rows = summary[summary["task"] == task].set_index("policy").reindex(names)
        err = np.vstack([rows["mean"] - rows["lo"], rows["hi"] - rows["mean"]])
        err = np.clip(np.nan_to_num(err), 0.0, None)  # rounding may leave -1e-19
        ax.bar(range(len(names)), rows["mean"], yerr=err, capsize=3, color="#4c72b0")
        ax.set_xticks(range(len(names)), names, rotation=30, ha="right", fontsize=8)
        ax.set_title(task, fontsize=10)
        ax.set_ylabel("success" if task.startswith("shoot") else "goals a match", fontsize=8)
    for ax in np.ravel(axes)[len(order) :]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)


def load_entrant(reference: str) -> Entrant:
    """An :class:`Entrant` from ``module:attr`` or ``path/file.py:attr`` (``--entrant``)."""
    from robocup97.teams import TeamLoadError, _import_file, _import_module, _is_file_reference

    where, _, attr = reference.rpartition(":")
    if not where or not attr:
        raise ValueError(f"baselines: --entrant must be module:attr or path/file.py:attr, got {reference!r}")
    try:
        module = (
            _import_file(reference, where)
            if _is_file_reference(reference)
            else _import_module(reference, where)
        )
    except TeamLoadError as exc:
        raise ValueError(f"baselines: cannot load entrant {reference!r}: {exc.reason}") from exc
    entrant = getattr(module, attr, None)
    if not isinstance(entrant, Entrant):
        raise ValueError(f"baselines: {reference!r} is not a robocup97.learning.benchmark.Entrant")
    return entrant


def select(names: Sequence[str] | None, extra: Sequence[Entrant] = ()) -> tuple[Entrant, ...]:
    """The shipped entrants and ``extra``, those named in ``names`` (all if None), in order."""
    pool = {e.name: e for e in (*ENTRANTS, *extra)}
    if names is None:
        return tuple(pool.values())
    unknown = [n for n in names if n not in pool]
    if unknown:
        raise ValueError(f"baselines: unknown policies {unknown}; expected some of {sorted(pool)}")
    return tuple(pool[n] for n in dict.fromkeys(names))
