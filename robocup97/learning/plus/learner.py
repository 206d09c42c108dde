"""The numba kernels of ``trackies_plus``'s play: the held decision rule, episodes, the match attacker.

A plus policy is a table of action probabilities over the plus states (learnt by PPO,
:mod:`robocup97.learning.plus`). The body, world, primitives and goal are the paper's
(:mod:`robocup97.learning.trainworld`); the robot sees
:func:`robocup97.learning.plus.senses.plus_state` every 33 ms step, and a decision is
taken when that state changes or the primitive has been held ``max_hold`` steps
(:func:`choose`): the same rule in training (:mod:`robocup97.learning.plus.vector`),
evaluation (:func:`play_loop`) and matches (:func:`act_on_blobs`). A decision samples
the state's row with the robot's own generator, or takes its most likely primitive.

Start placements are :func:`robocup97.learning.trainer.start_episode`'s, so an
evaluation of a plus model meets exactly the starts the paper's tables meet.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.learning.plus.senses import MEMORY_SIZE, plus_state, reset_memory, world_blobs
from robocup97.learning.trainer import TARGET_SIGN, start_episode
from robocup97.learning.trainworld import GOAL_SCORED, PLAYING, world_step
from robocup97.vision import geometry as g

# These loops inline kernels of the world and the vision.
jitcache.guard(__file__)

#: Slots of a controller's int64 record (:func:`choose`): state, primitive held, steps held.
K_STATE, K_ACTION, K_HOLD = range(3)
CONTROL_SIZE = 3


@njit(cache=True)
def draw(weights, rng):
    """An index drawn with relative ``weights`` (a start set, a sampled primitive)."""
    pick = rng.random() * weights.sum()
    for k in range(weights.shape[0]):
        pick -= weights[k]
        if pick < 0.0:
            return k
    return weights.shape[0] - 1


@njit(cache=True)
def decide(row, sample, rng):
    """A primitive from one state's action probabilities: drawn from them (``sample``), or
    the most likely one, ties uniformly at random."""
    if sample:
        return draw(row, rng)
    best, count, choice = -np.inf, 0, 0
    for a in range(row.shape[0]):
        v = row[a]
        if v > best:
            best, count, choice = v, 1, a
        elif v == best:
            count += 1
            if rng.random() * count < 1.0:  # reservoir sampling: each tie kept with 1/count
                choice = a
    return choice


@njit(cache=True)
def choose(policy, s, control, max_hold, sample, rng):
    """The primitive to drive this step for state ``s``; returns (primitive, decided now?).

    Held until the state changes or for ``max_hold`` steps, then :func:`decide` on
    ``policy[s]``. ``control`` (int64[3], :data:`K_STATE`..) is read and updated.
    """
    control[K_HOLD] += 1
    if s == control[K_STATE] and control[K_HOLD] < max_hold:
        return control[K_ACTION], False
    control[K_STATE] = s
    control[K_HOLD] = 0
    a = decide(policy[s], sample, rng)
    control[K_ACTION] = a
    return a, True


@njit(cache=True)
def reset_control(control):
    """A controller holding nothing (at every kick-off or episode start)."""
    control[K_STATE], control[K_ACTION], control[K_HOLD] = -1, 4, 0


@njit(cache=True)
def act_on_blobs(observation, divisors, memory, control, out, policy, max_hold, sample, rng):
    """A match attacker's primitive from its ``blobs`` observation (78 normalised
    values; ``divisors`` undo the normalisation, :func:`~robocup97.learning.plus.senses.pixel_blobs`):
    :func:`~robocup97.learning.plus.senses.plus_state` then :func:`choose`, in one compiled call."""
    blobs = np.empty((g.N_SLOTS, g.BLOB_SIZE))
    for slot in range(g.N_SLOTS):
        for f in range(g.BLOB_SIZE):
            blobs[slot, f] = observation[slot * g.BLOB_SIZE + f] * divisors[f]
    s = plus_state(blobs, memory, out)
    a, _ = choose(policy, s, control, max_hold, sample, rng)
    return a


@njit(cache=True)
def sense(robot, ball, blobs, memory, out):
    """The training world robot's plus state this step (its geometric blobs, then :func:`plus_state`)."""
    world_blobs(robot, ball, TARGET_SIGN, blobs)
    return plus_state(blobs[0], memory, out)


@njit(cache=True)
def place_start(robot, ball, blobs, memory, out, code, p, rng):
    """Place a start of set ``code`` (the trainer's draws) and return its first plus state."""
    paper_memory = np.zeros(2, dtype=np.int64)
    start_episode(robot, ball, paper_memory, code, p, rng)
    reset_memory(memory)
    return sense(robot, ball, blobs, memory, out)


@njit(cache=True)
def play_loop(policy, p, start_rng, rng, code, n_episodes, max_hold, episode_steps, sample):
    """Episodes of ``policy`` from set ``code``: starts from ``start_rng`` (the paper's
    evaluation draws), decisions (draws or tie-breaks) from ``rng``. Returns (scored?,
    steps) per episode."""
    scored = np.zeros(n_episodes, dtype=np.bool_)
    taken = np.zeros(n_episodes, dtype=np.int64)
    robot, ball = np.zeros(6), np.zeros(4)
    memory = np.zeros(MEMORY_SIZE, dtype=np.int64)
    blobs = np.zeros((1, g.N_SLOTS, g.BLOB_SIZE))
    out = np.zeros(5, dtype=np.int64)
    control = np.zeros(CONTROL_SIZE, dtype=np.int64)
    for e in range(n_episodes):
        s = place_start(robot, ball, blobs, memory, out, code, p, start_rng)
        reset_control(control)
        a, _ = choose(policy, s, control, max_hold, sample, rng)
        taken[e] = episode_steps
        for t in range(episode_steps):
            outcome = world_step(robot, ball, a, TARGET_SIGN, p)
            if outcome != PLAYING:
                scored[e] = outcome == GOAL_SCORED
                taken[e] = t + 1
                break
            s = sense(robot, ball, blobs, memory, out)
            a, _ = choose(policy, s, control, max_hold, sample, rng)
    return scored, taken
