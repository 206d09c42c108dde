"""The house: the package root holds the core, every room imports only rooms below it, and
no import of the project hides in a function (where a cycle or an upward reach would not show)."""

from __future__ import annotations

import ast
from pathlib import Path

import robocup97

PACKAGE = Path(robocup97.__file__).parent

#: The rooms of robocup97, from the ground floor up (README, "Design"). A room imports rooms on
#: its own floor or below; one floor holds rooms that do not import each other.
FLOORS: tuple[tuple[str, ...], ...] = (
    ("field", "errors", "atomic", "knobs", "jitcache"),
    ("calibration", "world"),
    ("observations", "referee", "lineup", "render", "copying"),
    ("vision",),
    ("env",),
    ("__init__", "robocup97_v0"),
    ("teams",),
    ("kit",),
    ("match",),
    ("learning",),
    ("tournament", "rl"),
    ("study",),
    ("bench", "train"),
)
#: The core: the root's modules that a match is made of (everything else is a tool in a room).
CORE = {"field", "errors", "atomic", "knobs", "jitcache", "calibration", "observations", "referee"}
CORE |= {"lineup", "render", "copying", "env", "robocup97_v0", "__init__", "teams", "py.typed"}

#: Imports that reach up a floor, in rooms this change did not rewrite (importer -> imported,
#: and why it is still there). The test fails when one is gone, so the list only shrinks.
NOT_YET: dict[tuple[str, str], str] = {
    ("robocup97.learning.benchmark", "robocup97.train"): "a tool in the learning room (study/ is its place)",
    ("robocup97.learning.benchmark", "robocup97.tournament.schedule"): "likewise",
    ("robocup97.learning.benchmark", "robocup97.rl.ppo"): "likewise",
    # trackies_plus learns with the rl room's PPO on its vector worlds (merged beside the
    # move): a learner above both rooms, its place is rl/ or a room of its own over them.
    ("robocup97.learning.plus", "robocup97.rl.ppo"): "trackies_plus's PPO learner (rl/ is its place)",
    ("robocup97.learning.plus", "robocup97.rl.vector"): "likewise",
    ("robocup97.learning.plus.vector", "robocup97.rl.vector"): "likewise",
}
#: Modules whose function-level imports of the project stay for now: their rooms' engineers
#: own them (match, vision, learning, rl, bench, train), or the import defers a heavy library
#: (``env`` loads OpenCV through ``render`` only when a frame is drawn).
HIDDEN_LEFT: set[str] = {"robocup97.env"}
HIDDEN_LEFT_ROOMS: set[str] = {"match", "vision", "learning", "rl", "bench", "train"}


def _module(module: str, name: str) -> str:
    """The module that ``from module import name`` imports: ``module.name`` when it is one."""
    place = PACKAGE.parent.joinpath(*module.split("."), name)
    return f"{module}.{name}" if place.with_suffix(".py").is_file() or place.is_dir() else module


def _room(module: str) -> str:
    parts = module.split(".")
    return "__init__" if len(parts) == 1 else parts[1]


def _floor(room: str) -> int:
    return next(k for k, rooms in enumerate(FLOORS) if room in rooms)


def _imports() -> list[tuple[str, str, bool, int]]:
    """(importer, imported module, inside a function?, line) for every import of robocup97."""
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        importer = ".".join(parts).removesuffix(".__init__")

        def visit(node: ast.AST, hidden: bool) -> None:
            for child in ast.iter_child_nodes(node):
                inside = hidden or isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef)
                if isinstance(child, ast.ImportFrom) and (child.module or "").split(".")[0] == "robocup97":
                    for alias in child.names:  # ``from robocup97 import jitcache`` imports a module
                        found.append((importer, _module(child.module, alias.name), hidden, child.lineno))  # noqa: B023
                elif isinstance(child, ast.Import):
                    for alias in child.names:
                        if alias.name.split(".")[0] == "robocup97":
                            found.append((importer, alias.name, hidden, child.lineno))  # noqa: B023
                visit(child, inside)

        visit(ast.parse(path.read_text(encoding="utf-8")), False)
    return found


def test_every_room_is_on_a_floor_and_the_root_holds_only_the_core():
    rooms = {p.stem for p in PACKAGE.iterdir() if p.suffix == ".py"}
    rooms |= {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").is_file()}
    on_floors = {room for floor in FLOORS for room in floor}
    assert rooms - on_floors == set()
    root_modules = {p.name.removesuffix(".py") for p in PACKAGE.iterdir() if p.is_file()}
    assert root_modules - CORE == {"train"}  # the learning command, not yet in its room


def test_no_room_imports_a_room_above_it_and_no_project_import_hides_in_a_function():
    upward, hidden = [], []
    for importer, imported, inside, line in _imports():
        if (importer, imported) in NOT_YET:
            continue
        a, b = _room(importer), _room(imported)
        if _floor(b) > _floor(a):
            upward.append(f"{importer}:{line} -> {imported}")
        if inside and importer not in HIDDEN_LEFT and _room(importer) not in HIDDEN_LEFT_ROOMS:
            hidden.append(f"{importer}:{line} -> {imported}")
    assert not upward, upward
    assert not hidden, hidden


def test_the_rooms_on_one_floor_do_not_import_each_other():
    pairs = set()
    for importer, imported, _, _ in _imports():
        a, b = _room(importer), _room(imported)
        if a != b and _floor(a) == _floor(b) and (importer, imported) not in NOT_YET:
            pairs.add((a, b))
    assert not pairs, pairs


def test_what_is_not_yet_in_its_place_is_still_there():
    # An entry of NOT_YET that the code no longer has must leave the list.
    present = {(importer, imported) for importer, imported, _, _ in _imports()}
    assert set(NOT_YET) - present == set()
    hiding = {importer for importer, _, inside, _ in _imports() if inside}
    assert HIDDEN_LEFT - hiding == set()
    assert HIDDEN_LEFT_ROOMS - {_room(m) for m in hiding} == set()
