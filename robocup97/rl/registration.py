"""The Gymnasium ids of robocup97's single-robot envs, registered by ``import robocup97.rl``.

=============================  ==============================================================
id                             env
=============================  ==============================================================
``robocup97/Match-v0``         one robot of a full match (:func:`robocup97.rl.single.match_env`);
                               it observes in ``state`` by default (the mode its teammates'
                               line-up, the Trackies', gives ``home_1``): pass ``observation=``
``robocup97/Shoot-v0``         the ``shoot`` scenario (:mod:`robocup97.rl.scenarios`)
``robocup97/ShootKeeper-v0``   the ``shoot_keeper`` scenario
=============================  ==============================================================

Keywords given to ``gymnasium.make`` go to the factory (``observation=``, ``noise=``,
``start_sets=``, ...). Episodes end by the env's own rules (time limit, goal), so no
Gymnasium ``TimeLimit`` is added. ``gymnasium.make("robocup97.rl:robocup97/Shoot-v0")``
imports robocup97.rl itself. Every id's infos have the same keys
(:data:`robocup97.rl.single.INFO_DEFAULTS`).
"""

from __future__ import annotations

from functools import partial

import gymnasium

from robocup97.rl.scenarios import scenario_gym

#: id -> (entry point, keyword arguments bound to it).
ENVS: dict[str, tuple[str, dict]] = {
    "robocup97/Match-v0": ("robocup97.rl.single:match_env", {}),
    "robocup97/Shoot-v0": ("robocup97.rl.registration:shoot", {}),
    "robocup97/ShootKeeper-v0": ("robocup97.rl.registration:shoot_keeper", {}),
}

shoot = partial(scenario_gym, "shoot")
shoot_keeper = partial(scenario_gym, "shoot_keeper")


def register_envs() -> None:
    """Register every id of :data:`ENVS` (again registering an id is a no-op)."""
    for env_id, (entry_point, kwargs) in ENVS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(env_id, entry_point=entry_point, kwargs=kwargs, disable_env_checker=False)
