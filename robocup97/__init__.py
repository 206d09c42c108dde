"""robocup97: RoboCup-97 middle-size league matches after the Osaka 'Trackies' paper.

``parallel_env(**kwargs)`` builds the PettingZoo ParallelEnv (see
:class:`robocup97.env.RoboCup97Env`); teams plug in through :mod:`robocup97.teams`, and
``python -m robocup97.tournament`` replays the paper's Table 1.

The AEC (turn-by-turn) constructor ``env(**kwargs)`` lives where PettingZoo keeps it, in
the versioned module (``from robocup97 import robocup97_v0``: ``robocup97_v0.env()``,
``robocup97_v0.parallel_env()``, ``robocup97_v0.raw_env``), not on this package: here
``robocup97.env`` is the module :mod:`robocup97.env`, so ``import robocup97.env as e``
reaches ``e.RoboCup97Env`` (a package attribute cannot be both the module and a function).
"""

from __future__ import annotations

from robocup97.env import ENV_ID, RoboCup97Env, parallel_env
from robocup97.errors import ActionError
from robocup97.lineup import Lineup
from robocup97.referee import Event, EventKind, MatchRules

__version__ = "0.1.0"

__all__ = [
    "ENV_ID",
    "ActionError",
    "Event",
    "EventKind",
    "Lineup",
    "MatchRules",
    "RoboCup97Env",
    "__version__",
    "parallel_env",
]
