"""Throughput for learners: agent-steps per second of the env alone and of SuperSuit's vector envs.

Same run, same random actions, 5 v 5 with every robot in one observation mode (``truth``,
then ``state`` on the geometric path), full-length matches (so resets are as rare as in
a match): the env alone through the Parallel API; SuperSuit's recipe
(``pettingzoo_env_to_vec_env_v1`` then ``concat_vec_envs_v1`` of two envs) in this
process (``num_cpus=0``) and in two worker processes (``num_cpus=2``, each env pickled
into its worker). An agent-step is one robot's step: a 5 v 5 env step is ten. Needs the
``rl`` extra (``pip install -e ".[rl]"``) for the vector envs.

Then the ``shoot`` task three ways, CPU time on one core, random primitives: the pymunk
scenario env alone (one agent, a primitive a step), and the vectorised training world
(:mod:`robocup97.rl.vector`, :data:`VECTOR_WORLDS` worlds a call, a decision held until the
state changes) bare and through its Stable-Baselines3 ``VecEnv``; env-steps are 33 ms world
steps (target: >= 100,000 a second on one core for the vectorised world).
"""

from __future__ import annotations

import statistics
import time

import numpy as np

import robocup97
from robocup97 import Lineup
from robocup97.field import ATTACKER, GOALIE

ROBOTS = (GOALIE,) + (ATTACKER,) * 4
AGENTS = 10
VECTOR_ENVS = 2
#: Worlds a call of the vectorised training world in this benchmark.
VECTOR_WORLDS = 64
SHOOT_TARGET = 100_000


def make_env(mode: str) -> robocup97.RoboCup97Env:
    lineup = Lineup(mode, ROBOTS, (mode,) * 5)
    return robocup97.parallel_env(home=lineup, away=lineup, noise="robocup97")


def env_alone(mode: str, steps: int, seed: int) -> float:
    """Agent-steps/s of one env through the Parallel API."""
    env = make_env(mode)
    env.reset(seed=seed)
    plan = np.random.default_rng(seed).integers(0, 9, size=(steps, AGENTS)).tolist()
    agents = env.possible_agents
    start = time.perf_counter()
    for row in plan:
        env.step(dict(zip(agents, row)))
    return steps * AGENTS / (time.perf_counter() - start)


def vector_env(mode: str, steps: int, seed: int, num_cpus: int) -> float:
    """Agent-steps/s of SuperSuit's concatenated vector env of VECTOR_ENVS envs."""
    import supersuit as ss

    env = make_env(mode)
    env.reset(seed=seed)
    vec = ss.concat_vec_envs_v1(
        ss.pettingzoo_env_to_vec_env_v1(env), VECTOR_ENVS, num_cpus=num_cpus, base_class="gymnasium"
    )
    try:
        vec.reset(seed=seed)
        plan = np.random.default_rng(seed).integers(0, 9, size=(steps, VECTOR_ENVS * AGENTS))
        vec.step(plan[0])  # workers warm (numba caches loaded) before the clock starts
        start = time.perf_counter()
        for row in plan[1:]:
            vec.step(row)
        elapsed = time.perf_counter() - start
    finally:
        vec.close()
    return (steps - 1) * VECTOR_ENVS * AGENTS / elapsed


def shoot_pymunk(steps: int, seed: int) -> float:
    """Env-steps per CPU second of the pymunk ``shoot`` scenario (``state``), random primitives."""
    from robocup97.rl import scenario_env

    env = scenario_env("shoot", observation="state")
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    done = 0
    start = time.process_time()
    while done < steps:
        if not env.agents:
            env.reset()
        env.step({"home_1": int(rng.integers(9))})
        done += 1
    return steps / (time.process_time() - start)


def shoot_vector(decisions: int, seed: int, sb3: bool) -> tuple[float, float]:
    """(world steps, decisions) per CPU second of the vectorised training world, random primitives."""
    from robocup97.rl.vector import ShootVector, sb3_vec_env

    vector = ShootVector(VECTOR_WORLDS)
    env = sb3_vec_env(vector, seed) if sb3 else vector
    env.reset() if sb3 else env.reset(seed)
    rng = np.random.default_rng(seed)
    calls = max(decisions // VECTOR_WORLDS, 1)
    plan = rng.integers(0, 9, size=(calls, VECTOR_WORLDS))
    first = vector.world_steps
    start = time.process_time()
    for row in plan:
        env.step(row)
    cpu = time.process_time() - start
    return (vector.world_steps - first) / cpu, calls * VECTOR_WORLDS / cpu


def copy_cost(mode: str, played: int, seed: int = 0) -> tuple[float, int, float, float]:
    """(dumps s, bytes, loads s, seconds the original took to play those steps) ``played`` steps in."""
    import pickle

    env = make_env(mode)
    env.reset(seed=seed)
    plan = np.random.default_rng(seed).integers(0, 9, size=(played, AGENTS)).tolist()
    agents = env.possible_agents
    start = time.perf_counter()
    for row in plan:
        env.step(dict(zip(agents, row)))
    playing = time.perf_counter() - start
    start = time.perf_counter()
    data = pickle.dumps(env)
    dumps = time.perf_counter() - start
    start = time.perf_counter()
    pickle.loads(data)
    loads = time.perf_counter() - start
    return dumps, len(data), loads, playing


def run(quick: bool = False) -> None:
    steps = 600 if quick else 3000
    repeats = 1 if quick else 3
    try:
        import supersuit
    except ImportError:
        supersuit = None
    print(f"agent-steps/s, 5 v 5, random actions, 1997 link noise; medians of {repeats} of {steps} env steps")
    for mode in ("truth", "state"):
        env_alone(mode, 50, 0)  # compile and load kernels outside the clock
        alone = statistics.median(env_alone(mode, steps, r) for r in range(repeats))
        print(f"  {mode:<6} env alone (Parallel API)                 {alone:9.0f}")
        if supersuit is None:
            print("         (SuperSuit vector envs: pip install -e '.[rl]')")
            continue
        for cpus, label in ((0, "in this process"), (2, "2 worker processes")):
            rate = statistics.median(vector_env(mode, steps, r, cpus) for r in range(repeats))
            ratio = rate / alone
            print(
                f"  {mode:<6} SuperSuit {VECTOR_ENVS} envs, {label:<20} {rate:9.0f} {ratio:5.2f} x env alone"
            )
    print("the shoot task, CPU time on one core, random primitives (env-steps = 33 ms world steps)")
    shoot_pymunk(100, 0)
    pymunk = statistics.median(shoot_pymunk(steps, r) for r in range(repeats))
    print(f"  pymunk shoot scenario, env alone               {pymunk:9.0f} env-steps/s")
    shoot_vector(VECTOR_WORLDS, 0, False)  # compile and load kernels outside the clock
    for sb3, label in ((False, "bare"), (True, "as an SB3 VecEnv")):
        if sb3 and supersuit is None:
            continue
        runs = [shoot_vector(20 * steps, r, sb3) for r in range(repeats)]
        world = statistics.median(r[0] for r in runs)
        decisions = statistics.median(r[1] for r in runs)
        print(f"  vectorised training world ({VECTOR_WORLDS} worlds), {label:<17} {world:9.0f} env-steps/s "
              f"({world / pymunk:5.1f} x pymunk; target >= {SHOOT_TARGET:,}: "
              f"{'met' if world >= SHOOT_TARGET else 'NOT met'}), {decisions:7.0f} decisions/s")  # fmt: skip
    print("copies (pickle round trip: the copy replays the episode so far)")
    for mode in ("truth", "state"):
        for played in (300, 600 if quick else 9000):
            dumps, size, loads, playing = copy_cost(mode, played)
            print(
                f"  {mode:<6} after {played:5d} steps: dumps {dumps * 1e3:6.2f} ms, {size / 1e3:6.1f} kB; "
                f"loads {loads:6.3f} s = {loads / playing:4.2f} x the time the original took to play them"
            )
