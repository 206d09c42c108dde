"""The numba training and evaluation loops of the shooting task (paper, section 4).

One robot, the ball and the goal it attacks (+x, yellow) in the training world of
:mod:`robocup97.learning.trainworld`; the robot sees through the vision engineer's
shooting-state kernel (:mod:`robocup97.learning.senses`), holds each primitive until
that state changes (:mod:`robocup97.learning.qlearning`), and starts its episodes from
the sets of a LEM schedule (:mod:`robocup97.learning.lem`).

Rewards follow the paper: 1 when the ball enters the goal (terminal), else 0. An own
goal ends the episode with 0. An episode that runs out of time is cut without an
update (a truncation, not a failure the robot caused).

The loops are ``@njit(cache=True)`` but inline kernels of other modules, which numba's
cache does not track; :mod:`robocup97.jitcache` drops this module's cache
when any of those sources changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from numba import njit
from tqdm import tqdm

from robocup97 import jitcache
from robocup97.field import ATTACKER, WORLD, RobotSpec, World
from robocup97.learning.lem import ANYWHERE, SET_NAMES, LemCriterion, delta_q_step, schedule, set_value
from robocup97.learning.qlearning import (
    N_ACTIONS,
    LearningSettings,
    cut_trace,
    greedy_action,
    is_greedy,
    new_trace,
    q_lambda_update,
    select_action,
)
from robocup97.learning.qtable import QTable, make_meta
from robocup97.learning.senses import (
    BALL_UNSEEN,
    BALL_VISIBLE,
    GOAL_UNSEEN,
    SHOOTING_STATES,
    goal_set,
    shooting_state,
    start_sets,
    state_fingerprint,
)
from robocup97.learning.trainworld import (
    GOAL_SCORED,
    PLAYING,
    TrainParams,
    place_uniform,
    shot_decided,
    train_params,
    world_step,
)

# These kernels inline kernels of other modules (physics, vision, Q-learning), which
# numba's cache does not track: drop our cache when any of them changed.
jitcache.guard(__file__)

#: The robot attacks the goal at +x in the training world.
TARGET_SIGN = 1.0
#: Policies of :func:`run_episodes`.
GREEDY, RANDOM = 0, 1


@njit(cache=True)
def observe(robot: np.ndarray, ball: np.ndarray, memory: np.ndarray) -> int:
    """The robot's shooting state now; ``memory`` holds the previous ball and goal substates."""
    state, ball_sub, goal_sub = shooting_state(
        robot[0], robot[1], robot[2], ball[0], ball[1], TARGET_SIGN, memory[0], memory[1]
    )
    memory[0] = ball_sub
    memory[1] = goal_sub
    return state


@njit(cache=True)
def start_episode(
    robot: np.ndarray,
    ball: np.ndarray,
    memory: np.ndarray,
    code: int,
    p: TrainParams,
    rng: np.random.Generator,
) -> int:
    """Place robot and ball for a new episode starting in set ``code``; returns the first state.

    Draws uniform placements until the goal's apparent size is that of the set
    (rejection sampling, so every start of the set is as likely as on the field).
    """
    while True:
        place_uniform(robot, ball, p, rng)
        memory[0] = BALL_UNSEEN
        memory[1] = GOAL_UNSEEN
        state = observe(robot, ball, memory)
        if code == ANYWHERE or (memory[0] < BALL_VISIBLE and goal_set(memory[1]) == code):
            return state


#: Slots of the integer carry of :func:`train_loop` (loop state kept between chunks).
C_PHASE, C_PHASE_START, C_COUNT, C_STATE, C_ACTION, C_HOLD, C_CLOCK, C_STEPS, C_STARTED = range(9)
N_CARRY = 9


def new_carry(span: int) -> tuple[np.ndarray, ...]:
    """Fresh loop state for :func:`train_loop`: ints, the criterion's history, robot, ball,
    vision memory and the eligibility trace (states, actions, weights)."""
    return (
        np.zeros(N_CARRY, dtype=np.int64),
        np.zeros(span),
        np.zeros(6),
        np.zeros(4),
        np.zeros(2, dtype=np.int64),
        *new_trace(),
    )


@njit(cache=True)
def train_loop(
    q: np.ndarray,
    p: TrainParams,
    rng: np.random.Generator,
    carry: np.ndarray,
    history: np.ndarray,
    robot: np.ndarray,
    ball: np.ndarray,
    memory: np.ndarray,
    ts: np.ndarray,
    ta: np.ndarray,
    tw: np.ndarray,
    n_windows: int,
    window: int,
    phases: np.ndarray,
    switches: np.ndarray,
    state_set: np.ndarray,
    alpha: float,
    gamma: float,
    lam: float,
    epsilon: float,
    temperature: float,
    max_hold: int,
    episode_steps: int,
    tolerance: float,
    min_steps: int,
    decided: bool,
):
    """Q-learning for ``n_windows * window`` more steps; updates ``q`` and the carry in place.

    Call it repeatedly with the same carry (see :func:`new_carry`) to train in chunks.
    Returns per-window arrays: sum of max Q over S1+S2+S3, Delta Q (sum of |updates|
    to those states in the window, the paper's plotted Delta Q), the start set in use,
    goals, episodes, and the LEM criterion's trend rise of the current set (nan where
    not evaluated). ``switches`` receives the step of each schedule switch.
    """
    sum_q = np.zeros(n_windows)
    delta_q = np.zeros(n_windows)
    phase_of = np.zeros(n_windows, dtype=np.int64)
    goals = np.zeros(n_windows, dtype=np.int64)
    episodes = np.zeros(n_windows, dtype=np.int64)
    phase = carry[C_PHASE]
    if carry[C_STARTED] == 0:
        carry[C_STARTED] = 1
        s = start_episode(robot, ball, memory, phases[phase], p, rng)
        carry[C_STATE] = s
        carry[C_ACTION] = select_action(q, s, epsilon, temperature, rng)
        carry[C_HOLD] = 0
        carry[C_CLOCK] = 0
    s, a, hold, clock = carry[C_STATE], carry[C_ACTION], carry[C_HOLD], carry[C_CLOCK]
    phase_start, done = carry[C_PHASE_START], carry[C_STEPS]
    count = carry[C_COUNT]
    trend = np.full(n_windows, np.nan)
    change = 0.0
    for w in range(n_windows):
        for _ in range(window):
            outcome = world_step(robot, ball, a, TARGET_SIGN, p)
            if decided and outcome == PLAYING and shot_decided(robot, ball, TARGET_SIGN, p):
                outcome = GOAL_SCORED
            hold += 1
            clock += 1
            restart = False
            if outcome != PLAYING:
                reward = 1.0 if outcome == GOAL_SCORED else 0.0
                d = q_lambda_update(q, ts, ta, tw, s, a, reward, s, True, alpha, gamma, lam)
                if state_set[s] > 0:
                    change += d
                if outcome == GOAL_SCORED:
                    goals[w] += 1
                restart = True
            else:
                s_next = observe(robot, ball, memory)
                if s_next != s or hold >= max_hold:
                    # A held-out primitive is a transition back into the same state.
                    d = q_lambda_update(q, ts, ta, tw, s, a, 0.0, s_next, False, alpha, gamma, lam)
                    if state_set[s] > 0:
                        change += d
                    stuck = a if s_next == s else -1
                    s = s_next
                    a = select_action(q, s, epsilon, temperature, rng, stuck)
                    if not is_greedy(q, s, a):
                        cut_trace(tw)  # Watkins: an exploratory action ends the trace
                    hold = 0
                restart = clock >= episode_steps
            if restart:
                episodes[w] += 1
                cut_trace(tw)
                s = start_episode(robot, ball, memory, phases[phase], p, rng)
                a = select_action(q, s, epsilon, temperature, rng)
                hold = 0
                clock = 0
        done += window
        sum_q[w] = set_value(q, state_set, ANYWHERE)
        delta_q[w] = change
        change = 0.0
        phase_of[w] = phases[phase]
        if phase + 1 < phases.shape[0]:
            current = set_value(q, state_set, phases[phase])
            switch, count, trend[w] = delta_q_step(
                history, count, current, done - phase_start, tolerance, min_steps
            )
            if switch:
                switches[phase] = done
                phase += 1
                phase_start = done
                count = 0
                # The next episode starts from the new set.
                cut_trace(tw)
                s = start_episode(robot, ball, memory, phases[phase], p, rng)
                a = select_action(q, s, epsilon, temperature, rng)
                hold = 0
                clock = 0
    carry[C_PHASE], carry[C_PHASE_START], carry[C_STEPS] = phase, phase_start, done
    carry[C_STATE], carry[C_ACTION], carry[C_HOLD], carry[C_CLOCK] = s, a, hold, clock
    carry[C_COUNT] = count
    return sum_q, delta_q, phase_of, goals, episodes, trend


#: Columns of a recorded path (:func:`run_episode`): the robot's x, y, heading, vx, vy,
#: omega, then the ball's x, y, vx, vy (the world's state arrays side by side).
PATH_COLUMNS = 10


@njit(cache=True)
def _next_action(q: np.ndarray, s: int, policy: int, rng: np.random.Generator, stuck: int) -> int:
    if policy == GREEDY:
        return greedy_action(q, s, rng, stuck)
    return int(rng.random() * q.shape[1])


@njit(cache=True)
def run_episode(
    q: np.ndarray,
    p: TrainParams,
    rng: np.random.Generator,
    robot: np.ndarray,
    ball: np.ndarray,
    memory: np.ndarray,
    s: int,
    policy: int,
    max_hold: int,
    episode_steps: int,
    path: np.ndarray,
) -> tuple[int, int, int, float]:
    """One evaluation episode from state ``s`` (robot, ball and vision memory already placed).

    The held-primitive policy (greedy on ``q``, or random) plays until a goal, an own goal
    or ``episode_steps``. Returns (outcome: GOAL_SCORED, OWN_GOAL or PLAYING at the time
    limit; steps taken; the step of the first settled shot, -1 if none; the ball's
    distance to the centre of the attacked goal mouth at that step, nan if none). A
    settled shot is :func:`~robocup97.learning.trainworld.shot_decided`, only watched
    here: evaluation waits for the ball to enter. ``path``, if it has rows (at least
    ``episode_steps + 1``), receives robot and ball at the start (row 0) and after
    every step.
    """
    recording = path.shape[0] > 0
    if recording:
        path[0, :6] = robot
        path[0, 6:] = ball
    a = _next_action(q, s, policy, rng, -1)
    hold = 0
    shot_step = -1
    shot_distance = np.nan
    for t in range(episode_steps):
        outcome = world_step(robot, ball, a, TARGET_SIGN, p)
        hold += 1
        if recording:
            path[t + 1, :6] = robot
            path[t + 1, 6:] = ball
        if outcome != PLAYING:
            return outcome, t + 1, shot_step, shot_distance
        if shot_step < 0 and shot_decided(robot, ball, TARGET_SIGN, p):
            shot_step = t + 1
            shot_distance = math.hypot(ball[0] - TARGET_SIGN * p.half_length, ball[1])
        s_next = observe(robot, ball, memory)
        if s_next != s or hold >= max_hold:
            stuck = a if s_next == s else -1
            s = s_next
            a = _next_action(q, s, policy, rng, stuck)
            hold = 0
    return PLAYING, episode_steps, shot_step, shot_distance


@njit(cache=True)
def run_outcomes(
    q: np.ndarray,
    p: TrainParams,
    start_rng: np.random.Generator,
    rng: np.random.Generator,
    code: int,
    n_episodes: int,
    policy: int,
    max_hold: int,
    episode_steps: int,
    record: int,
    path: np.ndarray,
):
    """Play ``n_episodes`` from set ``code`` (:func:`run_episode` each); starts come from
    ``start_rng``, the policy's draws (greedy ties, random primitives) from ``rng``.

    With two generators every table meets the same starts: the policy's draws depend on
    the table and would shift the start draws if they shared one stream. Passing one
    generator twice is :func:`run_episodes`. Returns per episode: scored?, steps, first
    settled shot's step (-1) and distance to the goal mouth's centre (nan), and the
    start (``PATH_COLUMNS`` values). Episode ``record`` (-1: none) is written into ``path``.
    """
    scored = np.zeros(n_episodes, dtype=np.bool_)
    steps = np.zeros(n_episodes, dtype=np.int64)
    shot_step = np.full(n_episodes, -1, dtype=np.int64)
    shot_distance = np.full(n_episodes, np.nan)
    starts = np.zeros((n_episodes, PATH_COLUMNS))
    robot = np.zeros(6)
    ball = np.zeros(4)
    memory = np.zeros(2, dtype=np.int64)
    no_path = np.zeros((0, PATH_COLUMNS))
    for e in range(n_episodes):
        s = start_episode(robot, ball, memory, code, p, start_rng)
        starts[e, :6] = robot
        starts[e, 6:] = ball
        traced = path if e == record else no_path
        outcome, steps[e], shot_step[e], shot_distance[e] = run_episode(
            q, p, rng, robot, ball, memory, s, policy, max_hold, episode_steps, traced
        )
        scored[e] = outcome == GOAL_SCORED
    return scored, steps, shot_step, shot_distance, starts


@njit(cache=True)
def run_episodes(
    q: np.ndarray,
    p: TrainParams,
    rng: np.random.Generator,
    code: int,
    n_episodes: int,
    policy: int,
    max_hold: int,
    episode_steps: int,
):
    """Play ``n_episodes`` from set ``code`` with the greedy held-primitive policy or a random one.

    Returns (scored?, steps taken) per episode; an episode ends at a goal, an own goal
    or after ``episode_steps``. One generator draws starts and the policy's choices
    (:func:`run_outcomes` with ``rng`` twice).
    """
    scored, steps, _, _, _ = run_outcomes(
        q, p, rng, rng, code, n_episodes, policy, max_hold, episode_steps, -1, np.zeros((0, PATH_COLUMNS))
    )
    return scored, steps


# --- the Python face of the trainer ------------------------------------------------------

DEFAULT_SETTINGS = LearningSettings()
DEFAULT_CRITERION = LemCriterion()
#: Name of the state numbering the shooting tables use (rows = the vision's shooting ids).
SHOOTING_SPACE = "shooting"


@dataclass
class TrainingRun:
    """A trained table, its learning curve (one row per window) and the schedule's switch steps."""

    table: QTable
    curve: pd.DataFrame
    switches: list[int]
    #: (step, copy of the values) every ``snapshot_every`` steps, if asked for.
    snapshots: list[tuple[int, np.ndarray]] = field(default_factory=list)


def check_seed(seed: object) -> int:
    """A seed must be a non-negative int (bools and floats are refused)."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed must be an int >= 0, got {seed!r}")
    return int(seed)


def train_shooting(
    steps: int,
    seed: int,
    schedule_name: str = "lem",
    settings: LearningSettings = DEFAULT_SETTINGS,
    criterion: LemCriterion = DEFAULT_CRITERION,
    robot: RobotSpec = ATTACKER,
    world: World = WORLD,
    progress: bool = False,
    label: str | None = None,
    initial: np.ndarray | None = None,
    snapshot_every: int | None = None,
) -> TrainingRun:
    """Learn the shooting behaviour for ``steps`` 33 ms steps (rounded up to whole windows).

    Learning starts from zeros, or from a copy of ``initial`` (SHOOTING_STATES x
    N_ACTIONS values: the drift study starts from the hand-written rules). With
    ``snapshot_every`` (a multiple of the criterion's window) the run keeps a copy of the
    values at step 0 and every that many steps. Every random draw comes from
    ``numpy.random.default_rng(seed)``, so the same arguments give the same table, bit for bit.
    """
    seed = check_seed(seed)
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 1:
        raise ValueError(f"steps must be an int >= 1, got {steps!r}")
    window = criterion.window
    snap_windows = 0
    if snapshot_every is not None:
        if (
            isinstance(snapshot_every, bool)
            or not isinstance(snapshot_every, int | np.integer)
            or (snapshot_every < window or snapshot_every % window)
        ):
            raise ValueError(f"snapshot_every must be a multiple of {window} steps, got {snapshot_every!r}")
        snap_windows = int(snapshot_every) // window
    phases = schedule(schedule_name)
    params = train_params(robot, world)
    state_set = start_sets(SHOOTING_STATES)
    if initial is None:
        q = np.zeros((SHOOTING_STATES, N_ACTIONS))
    else:
        q = np.array(initial, dtype=np.float64)  # a copy: the caller's array is left alone
        if q.shape != (SHOOTING_STATES, N_ACTIONS) or not np.isfinite(q).all():
            shape = (SHOOTING_STATES, N_ACTIONS)
            raise ValueError(f"initial values must be finite, of shape {shape}; got shape {q.shape}")
    rng = np.random.default_rng(seed)
    n_windows = -(-int(steps) // window)
    snapshots = [(0, q.copy())] if snap_windows else []
    switches = np.full(max(len(phases) - 1, 0), -1, dtype=np.int64)
    carry = new_carry(criterion.span)
    parts = []
    chunk = max(1, n_windows // 40)
    bar = tqdm(
        total=n_windows * window,
        unit="step",
        unit_scale=True,
        desc=label or schedule_name,
        disable=not progress,
    )
    done = 0
    while done < n_windows:
        todo = min(chunk, n_windows - done)
        if snap_windows:  # end the chunk at the next snapshot
            todo = min(todo, snap_windows - done % snap_windows)
        parts.append(
            train_loop(
                q, params, rng, *carry, todo, window, phases, switches, state_set,
                settings.alpha, settings.gamma, settings.trace_decay, settings.epsilon, settings.temperature,
                settings.max_hold_steps, settings.episode_steps,
                criterion.tolerance, criterion.min_steps, settings.decided_shots,
            )
        )  # fmt: skip
        done += todo
        bar.update(todo * window)
        if snap_windows and done % snap_windows == 0:
            snapshots.append((done * window, q.copy()))
    bar.close()
    sum_q, delta_q, phase_of, goals, episodes, trend = (np.concatenate(cols) for cols in zip(*parts))
    curve = pd.DataFrame(
        {
            "step": (np.arange(n_windows) + 1) * window,
            "sum_max_q": sum_q,
            "delta_q": delta_q,
            "start_set": [SET_NAMES[int(c)] for c in phase_of],
            "goals": goals,
            "episodes": episodes,
            "set_trend_rise": trend,
        }
    )
    switch_steps = [int(x) for x in switches if x >= 0]
    meta = make_meta(
        SHOOTING_SPACE,
        q,
        gamma=settings.gamma,
        steps=n_windows * window,
        seed=seed,
        task="shoot",
        schedule=schedule_name,
        schedule_sets=[SET_NAMES[int(c)] for c in phases],
        switches=switch_steps,
        settings=settings.as_dict(),
        criterion=criterion.as_dict(),
        robot=robot.role.value,
        state_definitions=state_fingerprint(),
        # Only a run that did not start from zeros says so (the shipped tables' metadata stays as it was).
        **({} if initial is None else {"initial": "given"}),
    )
    return TrainingRun(QTable(q, meta), curve, switch_steps, snapshots)


@njit(cache=True)
def run_from(
    q: np.ndarray,
    p: TrainParams,
    rng: np.random.Generator,
    robot: np.ndarray,
    ball: np.ndarray,
    max_hold: int,
    episode_steps: int,
) -> tuple[bool, int]:
    """One greedy episode from the given robot pose and ball (both updated in place)."""
    memory = np.zeros(2, dtype=np.int64)
    memory[0] = BALL_UNSEEN
    memory[1] = GOAL_UNSEEN
    s = observe(robot, ball, memory)
    outcome, steps, _, _ = run_episode(
        q, p, rng, robot, ball, memory, s, GREEDY, max_hold, episode_steps, np.zeros((0, PATH_COLUMNS))
    )
    return outcome == GOAL_SCORED, steps
