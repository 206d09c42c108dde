"""The match log: everything needed to re-simulate a match without its teams, and check it.

With ``record=True`` :func:`robocup97.match.play_match` returns a :class:`MatchLog`:
the match configuration, seed, package versions, every step's actions as compact numpy
arrays and the env's ``state_hash()`` after ``reset`` and after every step, so the match
can be re-simulated without the teams (:meth:`MatchLog.make_env`,
:meth:`MatchLog.actions`) and checked hash by hash (:mod:`robocup97.match.replay`). Pymunk
snapshots are not exact, so a log re-simulates rather than restores.
"""

from __future__ import annotations

import dataclasses
import enum
import importlib.metadata
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from robocup97.atomic import atomic_write
from robocup97.errors import describe
from robocup97.field import Drive, RobotSpec
from robocup97.lineup import TEAM_SIZE, Lineup
from robocup97.world.drive import PWS_PRIMITIVES

if TYPE_CHECKING:
    from robocup97.referee import MatchRules

#: Packages whose versions a log records (a replay on other versions may diverge).
LOGGED_PACKAGES = (
    "robocup97",
    "numpy",
    "pymunk",
    "pettingzoo",
    "gymnasium",
    "opencv-python-headless",
    "numba",
)
#: Format version of :class:`MatchLog` files.
LOG_FORMAT = 1


# --- line-ups and rules as JSON ------------------------------------------------------------


def lineup_to_dict(lineup: Lineup) -> dict[str, Any]:
    """A JSON-able description of a line-up (enums as their values)."""
    robots = []
    for spec in lineup.robots:
        robots.append({f.name: (v.value if isinstance(v, enum.Enum) else v) for f, v in _fields(spec)})
    return {"name": lineup.name, "robots": robots, "observations": list(lineup.observations)}


def _fields(obj: Any) -> list[tuple[dataclasses.Field, Any]]:
    return [(f, getattr(obj, f.name)) for f in dataclasses.fields(obj)]


def lineup_from_dict(data: Mapping[str, Any]) -> Lineup:
    """The line-up :func:`lineup_to_dict` described."""
    defaults = RobotSpec()
    robots = []
    for entry in data["robots"]:
        kwargs = {}
        for f, default in _fields(defaults):
            value = entry[f.name]
            kwargs[f.name] = type(default)(value) if isinstance(default, enum.Enum) else value
        robots.append(RobotSpec(**kwargs))
    return Lineup(data["name"], tuple(robots), tuple(data["observations"]))


def rules_to_dict(rules: MatchRules) -> dict[str, Any]:
    return {f.name: (v.value if isinstance(v, enum.Enum) else v) for f, v in _fields(rules)}


#: Rules a log written before they existed was played by (their old behaviour).
_BEFORE: dict[str, Any] = {"stuck_spots": "quarter"}


def rules_from_dict(data: Mapping[str, Any]) -> MatchRules:
    from robocup97.referee import MatchRules

    defaults = MatchRules()
    kwargs = {}
    data = {**_BEFORE, **data}
    for f, default in _fields(defaults):
        if f.name in data:
            value = data[f.name]
            kwargs[f.name] = type(default)(value) if isinstance(default, enum.Enum) else value
    return MatchRules(**kwargs)


def package_versions() -> dict[str, str]:
    """Installed versions of :data:`LOGGED_PACKAGES` (``"absent"`` when not installed)."""
    out = {}
    for name in LOGGED_PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "absent"
    return out


# --- the log -------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class MatchLog:
    """Everything needed to re-simulate a match without its teams, and check it.

    ``config`` is JSON-able: ``home``/``away`` (line-ups, see :func:`lineup_to_dict`),
    ``home_team``/``away_team`` (names), ``rules``, ``noise``, ``observation_options``.
    Actions: ``pws_actions[k, j]`` is the primitive of agent ``pws_agents[j]`` at step
    ``k`` (int8); ``holonomic_actions[k, j]`` the (3,) float64 command of
    ``holonomic_agents[j]``. ``hashes[0]`` is ``env.state_hash()`` after reset and
    ``hashes[k + 1]`` after step ``k``; ``len(hashes) == steps + 1``.
    """

    config: dict[str, Any]
    seed: int
    versions: dict[str, str]
    pws_agents: tuple[str, ...]
    holonomic_agents: tuple[str, ...]
    pws_actions: np.ndarray
    holonomic_actions: np.ndarray
    hashes: tuple[str, ...]

    @property
    def steps(self) -> int:
        return int(self.pws_actions.shape[0])

    def actions(self, step: int) -> dict[str, Any]:
        """The env action dict of step ``step`` (0-based)."""
        out: dict[str, Any] = {
            a: int(v) for a, v in zip(self.pws_agents, self.pws_actions[step].tolist(), strict=True)
        }
        for j, agent in enumerate(self.holonomic_agents):
            out[agent] = self.holonomic_actions[step, j].copy()
        return out

    def env_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of :func:`robocup97.parallel_env` that rebuild this match's env."""
        c = self.config
        return {
            "home": lineup_from_dict(c["home"]),
            "away": lineup_from_dict(c["away"]),
            "rules": rules_from_dict(c["rules"]),
            "noise": c["noise"],
            "observation_options": dict(c["observation_options"]),
        }

    def make_env(self, **overrides: Any) -> Any:
        """A fresh env of this match (not yet reset: call ``reset(seed=log.seed)``)."""
        from robocup97 import parallel_env

        return parallel_env(**{**self.env_kwargs(), **overrides})

    def check(self, source: str = "<log>") -> None:
        """Raise :class:`MatchLogError` unless the log can be replayed: its configuration builds
        an env, its arrays have one row per step for exactly the line-ups' robots, every
        action is in its robot's space and there is one hash more than steps."""
        try:
            kwargs = self.env_kwargs()
            drives = [spec.drive for lineup in (kwargs["home"], kwargs["away"]) for spec in lineup.robots]
        except Exception as exc:  # a damaged config fails anywhere in building the dataclasses
            raise MatchLogError(source, f"its configuration is damaged ({describe(exc)})") from exc
        agents = [f"{side}_{k}" for side in ("home", "away") for k in range(TEAM_SIZE)]
        pws = tuple(a for a, d in zip(agents, drives) if d is Drive.PWS)
        if (self.pws_agents, self.holonomic_agents) != (pws, tuple(a for a in agents if a not in pws)):
            raise MatchLogError(source, "its robots do not match the line-ups of its configuration")
        n, p, h = self.steps, self.pws_actions, self.holonomic_actions
        if p.ndim != 2 or p.shape[1] != len(pws) or p.dtype.kind not in "iu":
            raise MatchLogError(
                source, f"PWS actions of shape {p.shape} {p.dtype}; expected ({n}, {len(pws)}) int"
            )
        if h.shape != (n, len(self.holonomic_agents), 3) or h.dtype.kind != "f":
            raise MatchLogError(
                source, f"holonomic actions of shape {h.shape}; expected ({n}, {len(agents) - len(pws)}, 3)"
            )
        if p.size and not ((p >= 0).all() and (p < len(PWS_PRIMITIVES)).all()):
            raise MatchLogError(source, f"a PWS action outside [0, {len(PWS_PRIMITIVES)})")
        if h.size and not (np.isfinite(h).all() and np.abs(h).max() <= 1.0):
            raise MatchLogError(source, "a holonomic action that is not finite or outside [-1, 1]")
        if len(self.hashes) != n + 1:
            raise MatchLogError(source, f"{len(self.hashes)} hashes for {n} steps; expected steps + 1")

    def save(self, path: str | Path) -> Path:
        """Write the log as one ``.npz`` file (no pickles), atomically (:mod:`robocup97.atomic`)."""
        path = Path(path)
        header = {
            "format": LOG_FORMAT,
            "config": self.config,
            "seed": self.seed,
            "versions": self.versions,
            "pws_agents": list(self.pws_agents),
            "holonomic_agents": list(self.holonomic_agents),
        }

        def write(tmp: Path) -> None:
            with tmp.open("wb") as fh:
                np.savez_compressed(
                    fh,
                    header=np.array(json.dumps(header)),
                    pws_actions=self.pws_actions,
                    holonomic_actions=self.holonomic_actions,
                    hashes=_pack_hashes(self.hashes),
                )

        atomic_write(path, write)
        return path

    @classmethod
    def load(cls, path: str | Path) -> MatchLog:
        """Read a log written by :meth:`save` and :meth:`check` it.

        Raises :class:`MatchLogError` (a ``ValueError``) naming the file for anything that is
        not a whole, readable log: a missing or unreadable file, a damaged or truncated one,
        another format.
        """
        source = str(path)
        try:
            with np.load(path, allow_pickle=False) as data:
                header = json.loads(str(data["header"]))
                pws, holo, hashes = data["pws_actions"], data["holonomic_actions"], data["hashes"]
        except OSError as exc:
            raise MatchLogError(source, describe(exc)) from exc
        except Exception as exc:  # damage shows in zipfile, zlib, numpy or json, as any of their errors
            raise MatchLogError(source, f"not a robocup97 match log ({describe(exc)})") from exc
        if not isinstance(header, dict) or header.get("format") != LOG_FORMAT:
            found = header.get("format") if isinstance(header, dict) else None
            raise MatchLogError(source, f"log format {found!r}; this robocup97 reads format {LOG_FORMAT}")
        try:
            log = cls(
                config=header["config"],
                seed=int(header["seed"]),
                versions=dict(header["versions"]),
                pws_agents=tuple(header["pws_agents"]),
                holonomic_agents=tuple(header["holonomic_agents"]),
                pws_actions=pws,
                holonomic_actions=holo,
                hashes=_unpack_hashes(hashes),
            )
        except Exception as exc:
            raise MatchLogError(source, f"its header is damaged ({describe(exc)})") from exc
        log.check(source)
        return log


class MatchLogError(ValueError):
    """A file that is not a whole, readable match log (missing, damaged, truncated, another format)."""

    def __init__(self, source: str, reason: str) -> None:
        self.source, self.reason = source, reason
        super().__init__(f"{source}: could not be read: {reason}")


def _pack_hashes(hashes: Sequence[str]) -> np.ndarray:
    """Hex digests as a (n, bytes) uint8 array (half the size of the text, and it cannot
    compress); anything that is not equal-length hex is kept as text."""
    try:
        raw = [bytes.fromhex(h) for h in hashes]
    except ValueError:
        return np.array(hashes, dtype=np.str_)
    if not raw or len({len(r) for r in raw}) != 1:
        return np.array(hashes, dtype=np.str_)
    return np.frombuffer(b"".join(raw), dtype=np.uint8).reshape(len(raw), -1)


def _unpack_hashes(stored: np.ndarray) -> tuple[str, ...]:
    if stored.dtype == np.uint8 and stored.ndim == 2:
        return tuple(row.tobytes().hex() for row in stored)
    return tuple(str(h) for h in stored.tolist())


class Recorder:
    """Collects actions and hashes step by step into preallocated arrays."""

    def __init__(self, agents: Sequence[str], specs: Sequence[RobotSpec], max_steps: int) -> None:
        self.pws = tuple(a for a, s in zip(agents, specs, strict=True) if s.drive is Drive.PWS)
        self.holo = tuple(a for a, s in zip(agents, specs, strict=True) if s.drive is not Drive.PWS)
        self.pws_actions = np.zeros((max_steps, len(self.pws)), dtype=np.int8)
        self.holo_actions = np.zeros((max_steps, len(self.holo), 3), dtype=np.float64)
        self.hashes: list[str] = []
        self.steps = 0

    def add(self, actions: Mapping[str, Any], state_hash: str) -> None:
        k = self.steps
        if k >= len(self.pws_actions):  # a rules object whose match_steps undercounts: grow
            self.pws_actions = np.concatenate([self.pws_actions, np.zeros_like(self.pws_actions)])
            self.holo_actions = np.concatenate([self.holo_actions, np.zeros_like(self.holo_actions)])
        for j, agent in enumerate(self.pws):
            self.pws_actions[k, j] = int(actions[agent])
        for j, agent in enumerate(self.holo):
            self.holo_actions[k, j] = np.asarray(actions[agent], dtype=np.float64)
        self.hashes.append(state_hash)
        self.steps += 1

    def log(self, config: dict[str, Any], seed: int) -> MatchLog:
        n = self.steps
        return MatchLog(
            config=config,
            seed=seed,
            versions=package_versions(),
            pws_agents=self.pws,
            holonomic_agents=self.holo,
            pws_actions=self.pws_actions[:n].copy(),
            holonomic_actions=self.holo_actions[:n].copy(),
            hashes=tuple(self.hashes),
        )
