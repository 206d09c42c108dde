"""Shooting while avoiding an opponent (paper, section 5): combining two learnt behaviours.

The method of section 5.1, step by step:

1. **Subtasks.** The shooting behaviour ``Q1`` over the 360 shooting states (section 4)
   and an avoiding behaviour ``Q2`` over the opponent substates (the ball's layout:
   3 positions x 3 sizes + unseen/lost-left/lost-right = 12), learnt here against the
   goal-keeping opponent with a small negative reward when the robot runs into it
   (terminal, :attr:`CoordinationSettings.avoid_penalty`), else 0.
2. **Combined state space** (a): ``(ball, goal, opponent)`` substates, 12 x 30 x 12.
3. **Inconsistent states** (b): combined states whose ball substate says "unseen" or
   "lost" while the ball is really hidden behind the opponent (the vision kernel's
   *occluded* situation: the ball vanished where the opponent now stands, estimated
   from the previous state). :func:`find_inconsistent_states` counts them in play.
4. **New substates** (c): an *occluded* ball substate for each of the 9 seen ball
   substates the ball was last seen in, so the combined space is
   ``BALL_EXTENDED (21) x 30 x 12 = 7560`` states; :func:`combined_state` numbers them.
5. **Initial Q** (equations 3-4): ``Q(s, a) = Q1(s1, a) + Q2(s2, a)`` for the normal
   states and, for an occluded substate, the original summed value of the state in which
   the ball is where it was last seen (:func:`initial_q`).
6. **Learning on** with *conservative* exploration (small epsilon) in normal states and
   *high* exploration in the new substates (:class:`CoordinationSettings`), against a
   keeper whose skill rises from weak to strong (LEM-style, in equal stages).

:func:`evaluate_against_keeper` compares the coordinated policy with the shooting-only
policy against the keeper, with 95 % intervals over evaluation seeds (measured figures
in ``docs/learning.md``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd
from numba import njit

from robocup97 import jitcache
from robocup97.learning.evaluate import t95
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
    BALL_STATES,
    BALL_UNSEEN,
    BALL_VISIBLE,
    GOAL_STATES,
    GOAL_UNSEEN,
    GOAL_VISIBLE,
    OPP_UNSEEN,
    OPPONENT_STATES,
    avoid_state,
    state_fingerprint,
)
from robocup97.learning.trainer import TARGET_SIGN, check_seed
from robocup97.learning.trainworld import (
    GOAL_SCORED,
    PLAYING,
    inside_walls,
    place_uniform,
    train_params,
    world_step_keeper,
)

# These kernels inline kernels of other modules (physics, vision, Q-learning), which
# numba's cache does not track: drop our cache when any of them changed.
jitcache.guard(__file__)

#: Ball substates of the combined space: the vision's 12, then 9 "occluded, last seen as k".
OCCLUDED_BASE: int = BALL_STATES
BALL_EXTENDED: int = BALL_STATES + BALL_VISIBLE
SHOOT_AVOID_STATES: int = BALL_EXTENDED * GOAL_STATES * OPPONENT_STATES
AVOID_SPACE, SHOOT_AVOID_SPACE = "avoid", "shoot_avoid"

# Slots of the per-robot vision memory used by the kernels below.
M_BALL, M_GOAL, M_OPP, M_OCC, M_LAST_BALL = range(5)


@dataclass(frozen=True)
class CoordinationSettings:
    """Settings of section 5's learning (all L: the paper gives none)."""

    #: Exploration in normal states: conservative, the summed Q is already a good guess.
    epsilon_normal: float = 0.05
    #: Exploration in the new occluded substates: mostly random, nothing is known there.
    epsilon_new: float = 0.5
    #: Reward of the avoiding subtask for touching the opponent. Small against the goal's
    #: 1: the keeper stands in front of the goal, and with -0.1 or -0.01 the summed Q
    #: (equation 3) made the robot shy away from the goal itself (measured: the initial
    #: combined policy then scored 0.1-0.5 % against the keeper, the shooter 3.3-3.8 %).
    avoid_penalty: float = -0.001
    #: Learning rate while learning on in the combined space. Learning on first degrades
    #: the summed prior (greedy values it inherited are corrected one action at a time)
    #: and recovers only with enough steps: measured against the keeper, 3 M steps gave
    #: 1.6-1.8 % success, 15 M steps at this rate 9.4-10.1 % (the shooter: 3.3-3.9 %), with
    #: an early shooter; from the shooters since (settled shots), 15 M steps reach 62-69 %.
    alpha: float = 0.05
    #: Keeper skills (fraction of top speed) of the weak-to-strong schedule, equal stages.
    keeper_skills: tuple[float, ...] = (0.0, 0.3, 0.6, 1.0)

    def __post_init__(self) -> None:
        for name in ("epsilon_normal", "epsilon_new", "alpha"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"{name} must be in [0, 1], got {getattr(self, name)!r}")
        if not self.keeper_skills or any(not 0.0 <= k <= 1.0 for k in self.keeper_skills):
            raise ValueError(
                f"keeper_skills must be a non-empty tuple of values in [0, 1], got {self.keeper_skills}"
            )

    def as_dict(self) -> dict:
        return asdict(self)


DEFAULT_COORDINATION = CoordinationSettings()
DEFAULT_LEARNING = LearningSettings()


@njit(cache=True)
def combined_state(ball_ext: int, goal_sub: int, opp_sub: int) -> int:
    """Index of a combined state: ``(ball_ext * 30 + goal_sub) * 12 + opp_sub``."""
    return (ball_ext * GOAL_STATES + goal_sub) * OPPONENT_STATES + opp_sub


@njit(cache=True)
def extended_ball(ball_sub: int, occluded: bool, last_seen_ball: int) -> int:
    """The combined space's ball substate: the occluded one when the ball is hidden behind the opponent."""
    if occluded and 0 <= last_seen_ball < BALL_VISIBLE:
        return OCCLUDED_BASE + last_seen_ball
    return ball_sub


def split_combined(state: int) -> tuple[int, int, int]:
    """``(ball_ext, goal_sub, opp_sub)`` of a combined state id."""
    if not 0 <= state < SHOOT_AVOID_STATES:
        raise ValueError(f"combined state must be in [0, {SHOOT_AVOID_STATES}), got {state!r}")
    rest, opp = divmod(state, OPPONENT_STATES)
    ball, goal = divmod(rest, GOAL_STATES)
    return ball, goal, opp


def new_memory() -> np.ndarray:
    """Vision memory at the start of an episode: everything unseen, nothing occluded."""
    return np.array([BALL_UNSEEN, GOAL_UNSEEN, OPP_UNSEEN, 0, -1], dtype=np.int64)


@njit(cache=True)
def observe_keeper(robot, ball, keeper, memory):
    """Vision with the keeper in view: returns (shooting state id, combined state id, occluded)."""
    state, b, g, o, occ = avoid_state(
        robot[0],
        robot[1],
        robot[2],
        ball[0],
        ball[1],
        TARGET_SIGN,
        keeper[0],
        keeper[1],
        keeper[2],
        memory[M_BALL],
        memory[M_GOAL],
        memory[M_OPP],
        memory[M_OCC] != 0,
    )
    memory[M_BALL], memory[M_GOAL], memory[M_OPP], memory[M_OCC] = b, g, o, 1 if occ else 0
    if b < BALL_VISIBLE:
        memory[M_LAST_BALL] = b
    ext = extended_ball(b, occ, memory[M_LAST_BALL])
    return state, combined_state(ext, g, o), occ


@njit(cache=True)
def _reset_memory(memory):
    memory[M_BALL], memory[M_GOAL], memory[M_OPP], memory[M_OCC], memory[M_LAST_BALL] = (
        BALL_UNSEEN,
        GOAL_UNSEEN,
        OPP_UNSEEN,
        0,
        -1,
    )


@njit(cache=True)
def start_vs_keeper(robot, ball, keeper, memory, skill, p, rng):
    """A start in the attacking half with ball and goal in view and the keeper at its post.

    Returns (shooting state, combined state) of the first frame.
    """
    clear = 2.0 * (p.robot_core + p.robot_half_width) + 0.05
    while True:
        place_uniform(robot, ball, p, rng)
        if robot[0] * TARGET_SIGN < 0.0:
            robot[0] = -robot[0]
            robot[2] = math.pi - robot[2]
        if ball[0] * TARGET_SIGN < 0.0:
            ball[0] = -ball[0]
        keeper[:] = 0.0
        keeper[1] = 0.0
        world_step_keeper(
            robot.copy(), ball.copy(), keeper, 4, TARGET_SIGN, skill, p
        )  # put the keeper in place
        keeper[1] = min(max(ball[1], -p.goal_half_width), p.goal_half_width) * 0.5
        if math.hypot(robot[0] - keeper[0], robot[1] - keeper[1]) < clear:
            continue
        if math.hypot(ball[0] - keeper[0], ball[1] - keeper[1]) < p.robot_half_width + p.ball_radius + 0.1:
            continue
        if not inside_walls(ball[0], ball[1], p.ball_radius, p):
            continue
        _reset_memory(memory)
        s, c, _ = observe_keeper(robot, ball, keeper, memory)
        if memory[M_BALL] < BALL_VISIBLE and memory[M_GOAL] < GOAL_VISIBLE:
            return s, c


# --- 1. the avoiding subtask --------------------------------------------------------------------


@njit(cache=True)
def _avoid_loop(q2, p, rng, steps, skill, penalty, alpha, gamma, lam, epsilon, max_hold, episode_steps):
    robot, ball, keeper = np.zeros(6), np.zeros(4), np.zeros(6)
    ts, ta, tw = new_trace()
    memory = np.zeros(5, dtype=np.int64)
    collisions = 0
    start_vs_keeper(robot, ball, keeper, memory, skill, p, rng)
    o = memory[M_OPP]
    a = select_action(q2, o, epsilon, 0.0, rng, -1)
    hold, clock = 0, 0
    for _ in range(steps):
        outcome, touched = world_step_keeper(robot, ball, keeper, a, TARGET_SIGN, skill, p)
        hold += 1
        clock += 1
        restart = False
        if touched:
            q_lambda_update(q2, ts, ta, tw, o, a, penalty, o, True, alpha, gamma, lam)
            collisions += 1
            restart = True
        elif outcome != PLAYING:
            restart = True  # the ball went in: not this subtask's business
        else:
            observe_keeper(robot, ball, keeper, memory)
            o_next = memory[M_OPP]
            if o_next != o or hold >= max_hold:
                q_lambda_update(q2, ts, ta, tw, o, a, 0.0, o_next, False, alpha, gamma, lam)
                stuck = a if o_next == o else -1
                o = o_next
                a = select_action(q2, o, epsilon, 0.0, rng, stuck)
                if not is_greedy(q2, o, a):
                    cut_trace(tw)
                hold = 0
            restart = clock >= episode_steps
        if restart:
            cut_trace(tw)
            start_vs_keeper(robot, ball, keeper, memory, skill, p, rng)
            o = memory[M_OPP]
            a = select_action(q2, o, epsilon, 0.0, rng, -1)
            hold, clock = 0, 0
    return collisions


def train_avoid(
    steps: int,
    seed: int,
    settings: LearningSettings = DEFAULT_LEARNING,
    skill: float = 1.0,
    penalty: float = DEFAULT_COORDINATION.avoid_penalty,
) -> QTable:
    """Learn ``Q2`` over the opponent substates: ``penalty`` for touching the keeper, else 0."""
    seed = check_seed(seed)
    q2 = np.zeros((OPPONENT_STATES, N_ACTIONS))
    rng = np.random.default_rng(seed)
    collisions = _avoid_loop(
        q2,
        train_params(),
        rng,
        int(steps),
        float(skill),
        float(penalty),
        settings.alpha,
        settings.gamma,
        settings.trace_decay,
        settings.epsilon,
        settings.max_hold_steps,
        settings.episode_steps,
    )
    meta = make_meta(
        AVOID_SPACE,
        q2,
        gamma=settings.gamma,
        steps=int(steps),
        seed=seed,
        task="avoid",
        reward=f"{penalty} on touching the opponent (terminal), else 0",
        keeper_skill=float(skill),
        collisions=int(collisions),
        settings=settings.as_dict(),
        state_definitions=state_fingerprint(),
    )
    return QTable(q2, meta)


# --- 2-5. the combined space, its inconsistent states and its initial Q -------------------------


@njit(cache=True)
def _inconsistency_loop(q1, p, rng, steps, skill, epsilon, max_hold, episode_steps, counts, occluded_seen):
    """Play the exploring shooting policy against the keeper and count occluded situations."""
    robot, ball, keeper = np.zeros(6), np.zeros(4), np.zeros(6)
    memory = np.zeros(5, dtype=np.int64)
    s, _ = start_vs_keeper(robot, ball, keeper, memory, skill, p, rng)
    a = select_action(q1, s, epsilon, 0.0, rng, -1)
    hold, clock = 0, 0
    for _ in range(steps):
        outcome, _ = world_step_keeper(robot, ball, keeper, a, TARGET_SIGN, skill, p)
        hold += 1
        clock += 1
        if outcome == PLAYING and clock < episode_steps:
            s_next, c_next, occ = observe_keeper(robot, ball, keeper, memory)
            if occ:
                # The shooting behaviour believes the ball unseen/lost: inconsistent.
                normal = combined_state(memory[M_BALL], memory[M_GOAL], memory[M_OPP])
                counts[normal] += 1
                occluded_seen[c_next] += 1
            if s_next != s or hold >= max_hold:
                stuck = a if s_next == s else -1
                s = s_next
                a = select_action(q1, s, epsilon, 0.0, rng, stuck)
                hold = 0
        else:
            s, _ = start_vs_keeper(robot, ball, keeper, memory, skill, p, rng)
            a = select_action(q1, s, epsilon, 0.0, rng, -1)
            hold, clock = 0, 0


def find_inconsistent_states(
    shoot: QTable, steps: int, seed: int, settings: LearningSettings = DEFAULT_LEARNING, skill: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Counts per combined state of (a) normal states met while the ball was really occluded
    (inconsistent with the shooting subtask's view) and (b) the occluded substates that resolve them."""
    seed = check_seed(seed)
    counts = np.zeros(SHOOT_AVOID_STATES, dtype=np.int64)
    occluded_seen = np.zeros(SHOOT_AVOID_STATES, dtype=np.int64)
    _inconsistency_loop(
        shoot.values,
        train_params(),
        np.random.default_rng(seed),
        int(steps),
        float(skill),
        settings.epsilon,
        settings.max_hold_steps,
        settings.episode_steps,
        counts,
        occluded_seen,
    )
    return counts, occluded_seen


def summed_q(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Equation (3): ``Q_ss((b, g, o), a) = Q1(b * 30 + g, a) + Q2(o, a)`` over the normal states.

    Returns ``(12, 30, 12, 9)``.
    """
    shoot = q1.reshape(BALL_STATES, GOAL_STATES, 1, N_ACTIONS)
    avoid = q2.reshape(1, 1, OPPONENT_STATES, N_ACTIONS)
    return shoot + avoid


def initial_q(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Equation (4): the combined table before learning on, ``(7560, 9)``.

    Normal states take the summed value; the occluded substate "ball last seen as k"
    takes the original summed value of the state where the ball is seen as k.
    """
    if q1.shape != (BALL_STATES * GOAL_STATES, N_ACTIONS) or q2.shape != (OPPONENT_STATES, N_ACTIONS):
        raise ValueError(
            f"expected Q1 {(BALL_STATES * GOAL_STATES, N_ACTIONS)} and Q2 {(OPPONENT_STATES, N_ACTIONS)}, "
            f"got {q1.shape} and {q2.shape}"
        )
    qss = summed_q(q1, q2)
    q = np.empty((BALL_EXTENDED, GOAL_STATES, OPPONENT_STATES, N_ACTIONS))
    q[:BALL_STATES] = qss
    q[OCCLUDED_BASE:] = qss[:BALL_VISIBLE]
    return q.reshape(SHOOT_AVOID_STATES, N_ACTIONS)


def is_new_substate(n_states: int = SHOOT_AVOID_STATES) -> np.ndarray:
    """True for the occluded substates (the new ones of step 1c)."""
    return np.arange(n_states) >= OCCLUDED_BASE * GOAL_STATES * OPPONENT_STATES


# --- 6. learning on -----------------------------------------------------------------------------


@njit(cache=True)
def _shoot_avoid_loop(
    q, is_new, p, rng, steps, skills, alpha, gamma, lam, eps_normal, eps_new, max_hold, episode_steps
):
    robot, ball, keeper = np.zeros(6), np.zeros(4), np.zeros(6)
    ts, ta, tw = new_trace()
    memory = np.zeros(5, dtype=np.int64)
    n_stages = skills.shape[0]
    stage_steps = max(steps // n_stages, 1)
    goals = np.zeros(n_stages, dtype=np.int64)
    episodes = np.zeros(n_stages, dtype=np.int64)
    stage = 0
    skill = skills[0]
    _, c = start_vs_keeper(robot, ball, keeper, memory, skill, p, rng)
    a = select_action(q, c, eps_new if is_new[c] else eps_normal, 0.0, rng, -1)
    hold, clock = 0, 0
    for t in range(steps):
        if t // stage_steps > stage and stage + 1 < n_stages:
            stage += 1
            skill = skills[stage]
        outcome, _ = world_step_keeper(robot, ball, keeper, a, TARGET_SIGN, skill, p)
        hold += 1
        clock += 1
        restart = False
        if outcome != PLAYING:
            q_lambda_update(
                q, ts, ta, tw, c, a, 1.0 if outcome == GOAL_SCORED else 0.0, c, True, alpha, gamma, lam
            )
            goals[stage] += outcome == GOAL_SCORED
            restart = True
        else:
            _, c_next, _ = observe_keeper(robot, ball, keeper, memory)
            if c_next != c or hold >= max_hold:
                q_lambda_update(q, ts, ta, tw, c, a, 0.0, c_next, False, alpha, gamma, lam)
                stuck = a if c_next == c else -1
                c = c_next
                a = select_action(q, c, eps_new if is_new[c] else eps_normal, 0.0, rng, stuck)
                if not is_greedy(q, c, a):
                    cut_trace(tw)
                hold = 0
            restart = clock >= episode_steps
        if restart:
            episodes[stage] += 1
            cut_trace(tw)
            _, c = start_vs_keeper(robot, ball, keeper, memory, skill, p, rng)
            a = select_action(q, c, eps_new if is_new[c] else eps_normal, 0.0, rng, -1)
            hold, clock = 0, 0
    return goals, episodes


@dataclass
class CoordinationRun:
    table: QTable
    avoid: QTable
    inconsistent: np.ndarray
    occluded_seen: np.ndarray
    stages: pd.DataFrame


def train_shoot_avoid(
    shoot: QTable,
    steps: int,
    seed: int,
    avoid_steps: int = 1_000_000,
    probe_steps: int = 500_000,
    settings: LearningSettings = DEFAULT_LEARNING,
    coordination: CoordinationSettings = DEFAULT_COORDINATION,
) -> CoordinationRun:
    """The whole of section 5.1 from a shooting table: avoid subtask, combination, learning on."""
    seed = check_seed(seed)
    seeds = np.random.SeedSequence(seed).generate_state(3)
    avoid = train_avoid(avoid_steps, int(seeds[0]), settings, penalty=coordination.avoid_penalty)
    inconsistent, occluded_seen = find_inconsistent_states(shoot, probe_steps, int(seeds[1]), settings)
    q = initial_q(shoot.values, avoid.values)
    is_new = is_new_substate()
    skills = np.array(coordination.keeper_skills, dtype=np.float64)
    goals, episodes = _shoot_avoid_loop(
        q,
        is_new,
        train_params(),
        np.random.default_rng(int(seeds[2])),
        int(steps),
        skills,
        coordination.alpha,
        settings.gamma,
        settings.trace_decay,
        coordination.epsilon_normal,
        coordination.epsilon_new,
        settings.max_hold_steps,
        settings.episode_steps,
    )
    stages = pd.DataFrame({"keeper_skill": skills, "goals": goals, "episodes": episodes})
    meta = make_meta(
        SHOOT_AVOID_SPACE,
        q,
        gamma=settings.gamma,
        steps=int(steps),
        seed=seed,
        task="shoot_avoid",
        layout="(ball_ext * 30 + goal_sub) * 12 + opp_sub; ball_ext 12..20 = occluded, last seen as 0..8",
        inconsistent_states=int((inconsistent > 0).sum()),
        occluded_substates_found=int((occluded_seen > 0).sum()),
        avoid_steps=int(avoid_steps),
        probe_steps=int(probe_steps),
        shoot_table_steps=int(shoot.meta["steps"]),
        settings=settings.as_dict(),
        coordination=coordination.as_dict(),
        stage_goals=[int(x) for x in goals],
        stage_episodes=[int(x) for x in episodes],
        state_definitions=state_fingerprint(),
    )
    return CoordinationRun(QTable(q, meta), avoid, inconsistent, occluded_seen, stages)


# --- evaluation -----------------------------------------------------------------------------------

SHOOT_ONLY, COORDINATED = 0, 1


@njit(cache=True)
def _keeper_episodes(q, kind, p, rng, n, skill, max_hold, episode_steps):
    robot, ball, keeper = np.zeros(6), np.zeros(4), np.zeros(6)
    memory = np.zeros(5, dtype=np.int64)
    scored = np.zeros(n, dtype=np.bool_)
    steps = np.zeros(n, dtype=np.int64)
    for e in range(n):
        s, c = start_vs_keeper(robot, ball, keeper, memory, skill, p, rng)
        x = s if kind == SHOOT_ONLY else c
        a = greedy_action(q, x, rng, -1)
        hold = 0
        for t in range(episode_steps):
            outcome, _ = world_step_keeper(robot, ball, keeper, a, TARGET_SIGN, skill, p)
            hold += 1
            steps[e] = t + 1
            if outcome != PLAYING:
                scored[e] = outcome == GOAL_SCORED
                break
            s, c, _ = observe_keeper(robot, ball, keeper, memory)
            x_next = s if kind == SHOOT_ONLY else c
            if x_next != x or hold >= max_hold:
                stuck = a if x_next == x else -1
                x = x_next
                a = greedy_action(q, x, rng, stuck)
                hold = 0
    return scored, steps


def evaluate_against_keeper(
    shoot: QTable,
    coordinated: QTable,
    seeds: int = 10,
    episodes: int = 200,
    skill: float = 1.0,
    settings: LearningSettings = DEFAULT_LEARNING,
) -> pd.DataFrame:
    """Success rate of both policies against the keeper: mean over ``seeds`` evaluation seeds
    of ``episodes`` episodes each, with a 95 % t-interval over the seeds."""
    if shoot.values.shape[0] != BALL_STATES * GOAL_STATES:
        raise ValueError(
            f"the shooting table must have {BALL_STATES * GOAL_STATES} states, not {shoot.n_states}"
        )
    if coordinated.values.shape[0] != SHOOT_AVOID_STATES:
        raise ValueError(
            f"the coordinated table needs {SHOOT_AVOID_STATES} states, not {coordinated.n_states}"
        )
    p = train_params()
    rows = []
    for name, table, kind in (
        ("shooting only", shoot, SHOOT_ONLY),
        ("shoot and avoid", coordinated, COORDINATED),
    ):
        rates = []
        for k in range(seeds):
            scored, _ = _keeper_episodes(
                table.values,
                kind,
                p,
                np.random.default_rng(10_000 + k),
                episodes,
                skill,
                settings.max_hold_steps,
                settings.episode_steps,
            )
            rates.append(scored.mean())
        rates = np.array(rates)
        half = t95(len(rates)) * rates.std(ddof=1) / math.sqrt(len(rates)) if len(rates) > 1 else math.nan
        rows.append(
            {
                "policy": name,
                "keeper_skill": skill,
                "seeds": seeds,
                "episodes_per_seed": episodes,
                "success": rates.mean(),
                "success_lo": rates.mean() - half,
                "success_hi": rates.mean() + half,
            }
        )
    return pd.DataFrame(rows)
