"""The Team protocol: how a team of five robots plugs into a match, and how teams are loaded.

A team is written against three things only: :class:`Team` (this module),
:class:`robocup97.lineup.Lineup` (its five robot bodies and the observation mode each
robot wants) and the observation/action spaces of :mod:`robocup97.observations` and
:mod:`robocup97.world.drive`; the team kit (:mod:`robocup97.kit`) adds building blocks
(eyes, localisation, memory, skills, compiled brains). The shipped teams in ``teams/``
use nothing else, so each doubles as an example.

Writing a team
--------------
Subclass :class:`Team` and implement :meth:`Team.lineup` and :meth:`Team.act`::

    from robocup97.teams import Team
    from robocup97.lineup import Lineup
    from robocup97.field import ATTACKER, GOALIE

    class Spinners(Team):
        name = "Spinners"

        def lineup(self) -> Lineup:
            return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, ("state",) * 5)

        def act(self, observations, infos):
            return [2] * 5          # PWS primitive 2: spin left on the spot

The life of a team in a match (see :func:`robocup97.match.play_match`):

1. ``lineup()`` is read once, before the env is built.
2. ``reset(seed)`` starts a match. **Every** piece of per-match state (memories, held
   primitives, random generators) must be (re)made here, from ``seed`` only. Learned
   data (Q-tables, parameters) is loaded once in ``__init__`` and never written during a
   match, so one team object can play any number of matches and the same seed always
   gives the same match.
3. ``act(observations, infos)`` is called once per step (1/30 s). ``observations`` is a
   tuple of five, indexed by the robot's number in the line-up (0-4); ``infos`` is the
   matching tuple of the env's info dicts (``step``, ``time``, ``half``, ``score``,
   ``events``, and the observation mode's extras such as ``frame_corrupted``). A team is
   never told whether it plays home or away: observations are in the robot's own frame
   (or, for ``truth``, in the team's attacking frame).
   It returns five actions, either as a sequence in robot order or as a mapping
   ``{robot number: action}``. A PWS robot's action is an int in ``[0, 9)`` (a
   primitive of :data:`robocup97.world.drive.PWS_PRIMITIVES`); a holonomic robot's is
   three floats in ``[-1, 1]`` (forward, leftward, turn fractions, robot frame).
4. ``close()`` releases resources when the team object is no longer needed.

A policy that is only a function needs no class: :class:`PolicyTeam` wraps it.

A team that raises, returns an invalid action, or is too slow loses its match by
forfeit (see :mod:`robocup97.match`); it never crashes the caller.

Loading
-------
:func:`load_team` resolves a reference, in this order:

* a short name of a shipped team (``"trackies"``, ``"usc_dreamteam"``, ...: see
  :func:`available_teams`),
* ``"package.module:attr"``,
* ``"path/to/file.py:attr"`` (the file is imported as a module, never ``exec``-ed; its
  folder goes at the end of ``sys.path``, so a helper module beside it imports by name),
* the name of a ``robocup97.teams`` entry point, so a team in its own distribution
  plugs in with ``[project.entry-points."robocup97.teams"] myteam = "mypkg.team:MyTeam"``.
  The shipped teams are registered the same way (robocup97's own ``pyproject.toml``):
  the short names are entry-point names, the shipped ones listed first.

``attr`` may be a :class:`Team` subclass (built with no arguments, or with the keyword
``params`` given to :func:`load_team`), a zero-argument factory returning a team, or a
team instance. The result is checked (:func:`check_team`) so a broken team fails at load
time, naming the reference, before any match runs. :func:`unbuilt_lineup` reads a
reference's line-up without building the team (a first run's warm-up does, to compile
vision's kernels beside the team's own).
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.metadata
import importlib.util
import inspect
import sys
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, ClassVar

from robocup97.field import VisionLink
from robocup97.knobs import Knob
from robocup97.lineup import TEAM_SIZE, Lineup
from robocup97.observations import available_modes

#: Entry-point group under which distributions (robocup97 itself too) register teams.
ENTRY_POINT_GROUP = "robocup97.teams"
#: The distribution whose entry points are the shipped teams.
SHIPPED_DISTRIBUTION = "robocup97"

#: An RGB colour, 0-255 per channel.
RGB = tuple[int, int, int]


class TeamLoadError(ValueError):
    """A team reference that cannot be turned into a working team.

    ``reference`` is what was asked for; the message says why and what exists.
    """

    def __init__(self, reference: str, reason: str) -> None:
        self.reference, self.reason = reference, reason
        super().__init__(f"cannot load team {reference!r}: {reason}")


class Team(ABC):
    """A team of five robots: its line-up and a policy from observations to actions.

    Compulsory: :attr:`name`, :meth:`lineup`, :meth:`act`. Optional: :meth:`reset`,
    :meth:`close`, :attr:`colours`, :attr:`marks`, :attr:`positions`, :attr:`knobs`.
    """

    #: Display name, used in results and as the line-up's name. Required: a team without
    #: one (or with an empty one) is refused at load time.
    name: str
    #: Marker colours (primary, secondary) for drawings; the 1997 robots themselves are black.
    colours: ClassVar[tuple[RGB, RGB]] = ((255, 255, 255), (0, 0, 0))
    #: What each robot plays (robots 0-4, e.g. ``("keeper", "defender", ...)``), for
    #: analyses such as :mod:`robocup97.study.forensics`; None: not said.
    positions: ClassVar[tuple[str, ...] | None] = None
    #: The tunable settings (constructor keywords) a calibration may fit: each its meaning,
    #: unit, range and prior (:class:`robocup97.knobs.Knob`). Found by
    #: :mod:`robocup97.calibration` through the team's entry point; a team module takes
    #: their defaults from :func:`robocup97.calibration.team_defaults`.
    knobs: ClassVar[tuple[Knob, ...]] = ()

    @abstractmethod
    def lineup(self) -> Lineup:
        """The five robots: body (role, drive, vision link, plate) and observation mode of each."""

    def reset(self, seed: int) -> None:  # noqa: B027 (optional hook: a stateless team needs nothing)
        """Start a match: rebuild every piece of per-match state from ``seed`` (an int >= 0)."""

    @abstractmethod
    def act(
        self, observations: Sequence[Any], infos: Sequence[Mapping[str, Any]]
    ) -> Sequence[Any] | Mapping[int, Any]:
        """This step's actions of robots 0-4 (see the module docstring for the forms)."""

    def close(self) -> None:  # noqa: B027 (optional hook)
        """Release resources (files, processes); the team is not used again."""

    @property
    def marks(self) -> tuple[str, ...]:
        """Notes that results must carry about this team, e.g. ``("stand-in attackers",)``.

        A team whose line-up uses the privileged ``truth`` mode, or a camera on board, is
        marked by the match itself (:func:`lineup_marks`); this is for anything else a reader
        of the results must know.
        """
        return ()

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {getattr(self, 'name', None)!r}>"


class PolicyTeam(Team):
    """A team made from a plain policy function, e.g. one trained on the PettingZoo env.

    ``policy(observations, infos) -> actions`` gets and returns the same forms as
    :meth:`Team.act`; ``reset(seed)`` (optional) is called at every match start and
    must rebuild whatever per-match state the policy keeps. ``lineup`` names the team::

        team = PolicyTeam(Lineup("My RL", robots, ("state",) * 5), my_policy)
    """

    def __init__(
        self,
        lineup: Lineup,
        policy: Callable[[Sequence[Any], Sequence[Mapping[str, Any]]], Any],
        reset: Callable[[int], None] | None = None,
    ) -> None:
        if not isinstance(lineup, Lineup):
            raise ValueError(f"PolicyTeam: lineup must be a robocup97.lineup.Lineup, got {lineup!r}")
        if not callable(policy):
            raise ValueError(f"PolicyTeam: policy must be callable(observations, infos), got {policy!r}")
        if reset is not None and not callable(reset):
            raise ValueError(f"PolicyTeam: reset must be callable(seed) or None, got {reset!r}")
        self._lineup, self._policy, self._reset = lineup, policy, reset
        self.name = lineup.name

    def lineup(self) -> Lineup:
        return self._lineup

    def reset(self, seed: int) -> None:
        if self._reset is not None:
            self._reset(seed)

    def act(self, observations: Sequence[Any], infos: Sequence[Mapping[str, Any]]) -> Any:
        return self._policy(observations, infos)


def uses_truth(lineup: Lineup) -> bool:
    """True if any robot of the line-up observes the privileged ``truth`` mode."""
    return "truth" in lineup.observations


#: The results' mark of a line-up with a camera on board (:attr:`VisionLink.ONBOARD`): its
#: frames never cross the noisy 1997 radio link, which is worth a lot (issue 23: 11-0 on
#: board against 8-2 over the link for one team), so a reader of a table must see it.
ONBOARD_MARK = "onboard"


def lineup_marks(lineup: Lineup) -> tuple[str, ...]:
    """The marks a line-up's own choices put on the results, beside the team's
    :attr:`Team.marks` (``truth`` is marked from :func:`uses_truth`): :data:`ONBOARD_MARK`
    when any robot sees on board."""
    return (ONBOARD_MARK,) if any(spec.vision is VisionLink.ONBOARD for spec in lineup.robots) else ()


# --- checking ----------------------------------------------------------------------------


def _accepts(method: Any, n_args: int) -> bool:
    """True if a bound method can be called with ``n_args`` positional arguments."""
    try:
        inspect.signature(method).bind(*range(n_args))
    except TypeError:
        return False
    except ValueError:  # builtins without a signature: let the call itself decide
        return True
    return True


def check_team(team: Any, reference: str | None = None) -> Team:
    """Check that ``team`` keeps the protocol (methods, signatures, a valid line-up).

    Returns the team; raises :class:`TeamLoadError` naming ``reference`` otherwise.
    Duck-typed teams (not subclasses of :class:`Team`) are accepted if they keep it.
    """
    ref = reference or repr(team)
    for method, n_args in (("lineup", 0), ("reset", 1), ("act", 2), ("close", 0)):
        fn = getattr(team, method, None)
        if not callable(fn):
            raise TeamLoadError(ref, f"{type(team).__name__} has no method {method}()")
        if not _accepts(fn, n_args):
            expected = {
                "lineup": "lineup(self)",
                "reset": "reset(self, seed)",
                "act": "act(self, observations, infos)",
                "close": "close(self)",
            }[method]
            raise TeamLoadError(
                ref,
                f"{type(team).__name__}.{method} has signature {inspect.signature(fn)}; expected {expected}",
            )
    name = getattr(team, "name", None)
    if not isinstance(name, str) or not name:
        raise TeamLoadError(ref, f"{type(team).__name__}.name must be a non-empty string, got {name!r}")
    try:
        lineup = team.lineup()
    except Exception as exc:  # a team's own code: report whatever it raised
        raise TeamLoadError(ref, f"{type(team).__name__}.lineup() raised {exc!r}") from exc
    if not isinstance(lineup, Lineup):
        raise TeamLoadError(
            ref, f"lineup() must return a robocup97.lineup.Lineup, got {type(lineup).__name__}"
        )
    if len(lineup.robots) != TEAM_SIZE:  # Lineup checks this too; kept for duck-typed look-alikes
        raise TeamLoadError(ref, f"line-up has {len(lineup.robots)} robots; expected {TEAM_SIZE}")

    for k, mode in enumerate(lineup.observations):
        if mode not in available_modes():
            raise TeamLoadError(
                ref,
                f"robot {k} wants observation mode {mode!r}; expected one of {', '.join(available_modes())}",
            )
    return team


# --- loading -----------------------------------------------------------------------------


def entry_point_teams() -> dict[str, importlib.metadata.EntryPoint]:
    """Name -> entry point of every team registered under :data:`ENTRY_POINT_GROUP`."""
    return {ep.name: ep for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP)}


def _shipped(ep: importlib.metadata.EntryPoint) -> bool:
    return ep.dist is not None and ep.dist.name == SHIPPED_DISTRIBUTION


def shipped_teams() -> dict[str, str]:
    """Short name -> ``module:attr`` of every team robocup97 itself registers (its entry points)."""
    return {name: ep.value for name, ep in sorted(entry_point_teams().items()) if _shipped(ep)}


def available_teams() -> tuple[str, ...]:
    """Every short name :func:`load_team` resolves: the shipped teams, then every other
    distribution's, each in alphabetical order."""
    teams = entry_point_teams()
    return tuple(sorted(teams, key=lambda name: (not _shipped(teams[name]), name)))


def _is_file_reference(reference: str) -> bool:
    path = reference.rsplit(":", 1)[0]
    return path.endswith(".py") or "/" in path or "\\" in path


def _import_file(reference: str, path_text: str) -> Any:
    path = Path(path_text).expanduser()
    if not path.is_file():
        raise TeamLoadError(reference, f"no such file {str(path)!r}")
    path = path.resolve()
    # As a script's folder is for the script: helper modules beside the team file import by
    # name. At the end, so that a helper never shadows an installed module.
    if str(path.parent) not in sys.path:
        sys.path.append(str(path.parent))
    known = _importable_name(path)
    if known is not None:  # one file, one module: the module route's (and its numba cache's)
        return _import_module(reference, known)
    # A stable, collision-free module name: two user files both called team.py must not
    # replace each other in sys.modules.
    digest = hashlib.sha1(str(path).encode()).hexdigest()[:12]
    module_name = f"robocup97_user_team_{path.stem}_{digest}"
    if module_name in sys.modules:
        return sys.modules[module_name]
    spec = importlib.util.spec_from_file_location(module_name, path)
    if spec is None or spec.loader is None:
        raise TeamLoadError(reference, f"{str(path)!r} is not an importable Python file")
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module
    try:
        spec.loader.exec_module(module)
    except SyntaxError as exc:
        del sys.modules[module_name]
        raise TeamLoadError(reference, _syntax_error(exc)) from exc
    except Exception as exc:
        del sys.modules[module_name]
        raise TeamLoadError(reference, f"importing {str(path)!r} raised {exc!r}") from exc
    return module


def _importable_name(path: Path) -> str | None:
    """The module name that already leads to the file ``path``: a registered team's module,
    or the file's stem from its folder on ``sys.path``; None when none does (a second
    ``team.py``). numba's cached kernels name the module that compiled them, so a file
    imported under a name of its own would leave kernels no other process can load."""
    names = [ep.value.partition(":")[0] for ep in entry_point_teams().values()]
    for name in [*names, path.stem] if path.stem.isidentifier() else names:
        try:
            spec = importlib.util.find_spec(name)
        except (ImportError, ValueError):  # a registered package that no longer imports
            continue
        if spec is not None and spec.origin and Path(spec.origin).resolve() == path:
            return name
    return None


def _import_module(reference: str, module_name: str) -> Any:
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name and module_name.startswith(exc.name):
            raise TeamLoadError(reference, f"no module named {module_name!r}") from exc
        raise TeamLoadError(reference, f"importing {module_name!r} raised {exc!r}") from exc
    except SyntaxError as exc:
        raise TeamLoadError(reference, _syntax_error(exc)) from exc
    except Exception as exc:
        raise TeamLoadError(reference, f"importing {module_name!r} raised {exc!r}") from exc


def _syntax_error(exc: SyntaxError) -> str:
    """Where a syntax error is and the line as its author wrote it."""
    text = (exc.text or "").rstrip("\n").strip()
    shown = f": {text}" if text else ""
    return f"syntax error in {exc.filename} line {exc.lineno}: {exc.msg}{shown}"


def _team_attributes(module: Any) -> list[str]:
    """Names in ``module`` that look like teams, for error messages."""
    out = []
    for name, value in vars(module).items():
        if name.startswith("_"):
            continue
        if (isinstance(value, type) and issubclass(value, Team) and value is not Team) or isinstance(
            value, Team
        ):
            out.append(name)
    return sorted(out)


def _build(reference: str, target: Any, params: Mapping[str, Any]) -> Team:
    """Turn what a reference names (class, factory or instance) into a checked team."""
    if isinstance(target, type):
        if inspect.isabstract(target):
            missing = ", ".join(sorted(target.__abstractmethods__))
            raise TeamLoadError(reference, f"{target.__name__} does not implement {missing}")
        try:
            team = target(**params)
        except TypeError as exc:
            raise TeamLoadError(reference, f"{target.__name__}(**{dict(params)!r}) failed: {exc}") from exc
        except Exception as exc:
            raise TeamLoadError(reference, f"building {target.__name__} raised {exc!r}") from exc
    elif callable(target) and not hasattr(target, "act"):
        try:
            team = target(**params)
        except Exception as exc:
            raise TeamLoadError(reference, f"calling the factory {target!r} raised {exc!r}") from exc
    else:
        if params:
            raise TeamLoadError(reference, "parameters were given but the reference names a team instance")
        team = target
    return check_team(team, reference)


def _resolve_attr(reference: str, module: Any, attr: str, where: str) -> Any:
    target = module
    for part in attr.split("."):
        if not hasattr(target, part):
            found = _team_attributes(module)
            hint = f"; teams defined there: {', '.join(found)}" if found else "; it defines no Team"
            raise TeamLoadError(reference, f"{where} has no attribute {attr!r}{hint}")
        target = getattr(target, part)
    return target


def load_team(reference: str | Team, **params: Any) -> Team:
    """A ready team from a reference (see the module docstring for the routes).

    ``params`` are passed to the team's constructor (e.g. a strength setting of a
    shipped scripted team). A :class:`Team` object is checked and returned as it is.
    """
    if not isinstance(reference, str):
        if params:
            raise TeamLoadError(repr(reference), "parameters can only be given with a reference string")
        return check_team(reference)
    return _resolved(reference, lambda target: _build(reference, target, params))


def unbuilt_lineup(reference: str) -> Lineup | None:
    """The line-up a reference's team declares, read without building the team (so none of
    its kernels compile): a :class:`Team` subclass's ``lineup()`` called on an instance
    whose ``__init__`` has not run, or a team instance's own. None when that cannot be
    read so (a factory, or a ``lineup()`` that needs what the constructor sets); a bad
    reference raises :class:`TeamLoadError` as :func:`load_team` does."""

    def read(target: Any) -> Lineup | None:
        if isinstance(target, type) and issubclass(target, Team) and not inspect.isabstract(target):
            target = target.__new__(target)
        elif not isinstance(target, Team):
            return None
        try:
            lineup = target.lineup()
        except Exception:  # it needs its constructor (or is broken: load_team says which)
            return None
        return lineup if isinstance(lineup, Lineup) else None

    return _resolved(reference, read)


def _resolved(reference: str, use: Callable[[Any], Any]) -> Any:
    """``use(target)`` of what ``reference`` names (a class, factory or instance), found by
    the routes of the module docstring; a reference that names nothing raises."""
    ref = reference.strip()
    if not ref:
        raise TeamLoadError(
            reference, "the reference is empty; expected a short name, module:attr or file.py:attr"
        )
    if ":" in ref:
        where, attr = ref.rsplit(":", 1)
        if not attr:
            raise TeamLoadError(reference, "nothing after ':'; expected module:attr or path/to/file.py:attr")
        if _is_file_reference(ref):
            module = _import_file(reference, where)
            return use(_resolve_attr(reference, module, attr, f"file {where!r}"))
        module = _import_module(reference, where)
        return use(_resolve_attr(reference, module, attr, f"module {where!r}"))
    if _is_file_reference(ref):
        raise TeamLoadError(reference, "a file reference needs the attribute: path/to/file.py:attr")
    entry_points = entry_point_teams()
    if ref in entry_points:
        ep = entry_points[ref]
        module, _, attr = ep.value.partition(":")
        try:  # through the module:attr route, for its messages; name what the caller asked for
            imported = _import_module(reference, module)
            return use(_resolve_attr(reference, imported, attr, f"module {module!r}") if attr else imported)
        except TeamLoadError as exc:
            raise TeamLoadError(reference, f"{exc.reason} (entry point {ep.value!r})") from exc
    known = ", ".join(available_teams())
    raise TeamLoadError(
        reference, f"no such team; known short names: {known} (or use module:attr / path/to/file.py:attr)"
    )
