"""The numba loops of ``trackies_plus``: Watkins's Q(lambda) on the plus states, and its greedy play.

The body, world, primitives, reward (1 for a goal, terminal) and Q(lambda) kernels are
the paper's (:mod:`robocup97.learning.trainworld`, :mod:`robocup97.learning.qlearning`);
what differs from :mod:`robocup97.learning.trainer`:

* the robot sees :func:`robocup97.learning.plus.senses.plus_state`;
* episodes start from S1, S2, S3 (ball in view, goal large / medium / small) *and*
  anywhere on the field (ball possibly out of view), drawn at random each episode with
  the weights of :class:`PlusSettings`; an episode from anywhere lasts longer, so
  finding a lost ball is learnt (a match has no hand-written search reflex);
* a primitive held ``max_hold`` steps without a state change is dropped for the best
  one not yet tried in this visit of the state (:func:`choose`), in training,
  evaluation and matches alike.

Start placements are :func:`robocup97.learning.trainer.start_episode`'s, so an
evaluation of a plus model meets exactly the starts the paper's tables meet.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.learning.plus.senses import MEMORY_SIZE, plus_state, reset_memory, world_blobs
from robocup97.learning.qlearning import cut_trace, q_lambda_update
from robocup97.learning.trainer import TARGET_SIGN, start_episode
from robocup97.learning.trainworld import GOAL_SCORED, PLAYING, shot_decided, world_step
from robocup97.vision import geometry as g

# These loops inline kernels of the world, the vision and Q-learning.
jitcache.guard(__file__)

#: Slots of a controller's int64 record (:func:`choose`): state, primitive held, steps
#: held, bit mask of the primitives timed out in this visit of the state.
K_STATE, K_ACTION, K_HOLD, K_TRIED = range(4)
CONTROL_SIZE = 4
_ALL_TRIED = (1 << 9) - 1


@njit(cache=True)
def _best(q, s, tried, rng):
    """argmax over the primitives outside the mask ``tried``, ties uniformly at random."""
    row = q[s]
    best, count, choice = -np.inf, 0, 0
    for a in range(row.shape[0]):
        if tried & (1 << a):
            continue
        v = row[a]
        if v > best:
            best, count, choice = v, 1, a
        elif v == best:
            count += 1
            if rng.random() * count < 1.0:  # reservoir sampling: each tie kept with 1/count
                choice = a
    return choice


@njit(cache=True)
def choose(q, s, control, max_hold, epsilon, rng):
    """The primitive to drive this step for state ``s``; returns (primitive, decided now?).

    Held until the state changes; held ``max_hold`` steps in one state, the best primitive
    not yet tried in this visit replaces it. A decision is epsilon-greedy (``epsilon`` 0:
    greedy). ``control`` (int64[4], :data:`K_STATE`..) is read and updated.
    """
    control[K_HOLD] += 1
    if s != control[K_STATE]:
        control[K_TRIED] = 0
    elif control[K_HOLD] >= max_hold:
        tried = control[K_TRIED] | (1 << control[K_ACTION])
        control[K_TRIED] = tried if tried != _ALL_TRIED else 1 << control[K_ACTION]
    else:
        return control[K_ACTION], False
    control[K_STATE] = s
    control[K_HOLD] = 0
    if epsilon > 0.0 and rng.random() < epsilon:
        a = min(int(rng.random() * q.shape[1]), q.shape[1] - 1)
    else:
        a = _best(q, s, control[K_TRIED], rng)
    control[K_ACTION] = a
    return a, True


@njit(cache=True)
def reset_control(control):
    """A controller holding nothing (at every kick-off or episode start)."""
    control[K_STATE], control[K_ACTION], control[K_HOLD], control[K_TRIED] = -1, 4, 0, 0


@njit(cache=True)
def _observe(robot, ball, blobs, memory, out):
    world_blobs(robot, ball, TARGET_SIGN, blobs)
    return plus_state(blobs[0], memory, out)


@njit(cache=True)
def _start(robot, ball, blobs, memory, out, code, p, rng):
    """Place a start of set ``code`` (the trainer's draws) and return its first plus state."""
    paper_memory = np.zeros(2, dtype=np.int64)
    start_episode(robot, ball, paper_memory, code, p, rng)
    reset_memory(memory)
    return _observe(robot, ball, blobs, memory, out)


@njit(cache=True)
def _draw_set(weights, rng):
    """A start set drawn with ``weights`` (index = set code: anywhere, S1, S2, S3)."""
    pick = rng.random() * weights.sum()
    for code in range(weights.shape[0]):
        pick -= weights[code]
        if pick < 0.0:
            return code
    return weights.shape[0] - 1


#: Slots of the training loop's carry (kept between chunks): started?, state, action,
#: steps in the episode, the episode's step limit.
C_STARTED, C_STATE, C_ACTION, C_CLOCK, C_LIMIT = range(5)


def new_carry(n_states: int) -> tuple[np.ndarray, ...]:
    """Fresh loop state of :func:`train_loop`: ints, controller, robot, ball, memory, blobs,
    state row and the eligibility trace."""
    from robocup97.learning.plus.senses import fresh_memory
    from robocup97.learning.qlearning import new_trace

    control = np.zeros(CONTROL_SIZE, dtype=np.int64)
    reset_control(control)
    return (
        np.zeros(5, dtype=np.int64),
        control,
        np.zeros(6),
        np.zeros(4),
        fresh_memory(),
        np.zeros((1, g.N_SLOTS, g.BLOB_SIZE)),
        np.zeros(5, dtype=np.int64),
        *new_trace(),
    )


@njit(cache=True)
def train_loop(
    q, p, rng, carry, control, robot, ball, memory, blobs, out, ts, ta, tw,
    steps, weights, set_steps, anywhere_steps, alpha, gamma, lam, epsilon, max_hold, decided,
):  # fmt: skip
    """Q(lambda) for ``steps`` more steps (``q`` and the carry updated in place); returns
    (goals, episodes ended) in them. Call again with the same carry to go on."""
    goals, episodes = 0, 0
    if carry[C_STARTED] == 0:
        carry[C_STARTED] = 1
        code = _draw_set(weights, rng)
        carry[C_LIMIT] = anywhere_steps if code == 0 else set_steps
        carry[C_STATE] = _start(robot, ball, blobs, memory, out, code, p, rng)
        reset_control(control)
        carry[C_ACTION], _ = choose(q, carry[C_STATE], control, max_hold, epsilon, rng)
        carry[C_CLOCK] = 0
    s, a, clock, limit = carry[C_STATE], carry[C_ACTION], carry[C_CLOCK], carry[C_LIMIT]
    for _ in range(steps):
        outcome = world_step(robot, ball, a, TARGET_SIGN, p)
        if decided and outcome == PLAYING and shot_decided(robot, ball, TARGET_SIGN, p):
            outcome = GOAL_SCORED
        clock += 1
        restart = False
        if outcome != PLAYING:
            reward = 1.0 if outcome == GOAL_SCORED else 0.0
            q_lambda_update(q, ts, ta, tw, s, a, reward, s, True, alpha, gamma, lam)
            goals += outcome == GOAL_SCORED
            restart = True
        else:
            s_next = _observe(robot, ball, blobs, memory, out)
            a_next, decided_now = choose(q, s_next, control, max_hold, epsilon, rng)
            if decided_now:
                # A held-out primitive is a transition back into the same state.
                q_lambda_update(q, ts, ta, tw, s, a, 0.0, s_next, False, alpha, gamma, lam)
                if q[s_next, a_next] < q[s_next].max():
                    cut_trace(tw)  # Watkins: an exploratory action ends the trace
                s, a = s_next, a_next
            restart = clock >= limit
        if restart:
            episodes += 1
            cut_trace(tw)
            code = _draw_set(weights, rng)
            limit = anywhere_steps if code == 0 else set_steps
            s = _start(robot, ball, blobs, memory, out, code, p, rng)
            reset_control(control)
            a, _ = choose(q, s, control, max_hold, epsilon, rng)
            clock = 0
    carry[C_STATE], carry[C_ACTION], carry[C_CLOCK], carry[C_LIMIT] = s, a, clock, limit
    return goals, episodes


@njit(cache=True)
def play_loop(q, p, start_rng, rng, code, n_episodes, max_hold, episode_steps):
    """Greedy episodes from set ``code``: starts from ``start_rng`` (the paper's evaluation
    draws), tie-breaks from ``rng``. Returns (scored?, steps) per episode."""
    scored = np.zeros(n_episodes, dtype=np.bool_)
    taken = np.zeros(n_episodes, dtype=np.int64)
    robot, ball = np.zeros(6), np.zeros(4)
    memory = np.zeros(MEMORY_SIZE, dtype=np.int64)
    blobs = np.zeros((1, g.N_SLOTS, g.BLOB_SIZE))
    out = np.zeros(5, dtype=np.int64)
    control = np.zeros(CONTROL_SIZE, dtype=np.int64)
    for e in range(n_episodes):
        s = _start(robot, ball, blobs, memory, out, code, p, start_rng)
        reset_control(control)
        a, _ = choose(q, s, control, max_hold, 0.0, rng)
        taken[e] = episode_steps
        for t in range(episode_steps):
            outcome = world_step(robot, ball, a, TARGET_SIGN, p)
            if outcome != PLAYING:
                scored[e] = outcome == GOAL_SCORED
                taken[e] = t + 1
                break
            s = _observe(robot, ball, blobs, memory, out)
            a, _ = choose(q, s, control, max_hold, 0.0, rng)
    return scored, taken
