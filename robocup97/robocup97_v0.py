"""The versioned env id, PettingZoo style: ``from robocup97 import robocup97_v0``.

``robocup97_v0.parallel_env(**kwargs)`` is the Parallel API, ``robocup97_v0.env(**kwargs)``
the AEC view; see :class:`robocup97.env.RoboCup97Env` for the arguments.
"""

from robocup97.env import RoboCup97Env as raw_env
from robocup97.env import env, parallel_env

__all__ = ["env", "parallel_env", "raw_env"]
