"""Golden runs of the learning room: a short fixed-seed training pinned bit for bit, and the LEM
criterion's trend recomputed from the run's own snapshots.

A golden value is a hash of what a run produced, stored here. It changes when anything in
the numerics changes (the trace's cut or decay, the criterion, the training world, the
order of random draws), which must then be deliberate: regenerate with
``python -c "from tests.learning.test_golden import golden; print(golden())"``, check the
change is the one intended (docs/learning.md's figures move with it: rerun
``python -m robocup97.train figure7``) and say why in the commit.
"""

from __future__ import annotations

import hashlib

import numpy as np
import pytest

from robocup97.learning.lem import LemCriterion
from robocup97.learning.senses import start_sets
from robocup97.learning.trainer import train_shooting

#: A lax criterion so that a short run switches S1 -> S2 -> S3 (each switch changes what follows).
LAX = LemCriterion(window=20_000, span=3, tolerance=2.0, min_steps=40_000)
STEPS, SEED = 160_000, 2026

#: sha256 of the run's values (float64 bytes) and its switch steps, from :func:`golden`.
GOLDEN = "0cd43f80fa9d4d5679a01cd2d814df4cfd267b1b89c6cd7d2c65b2ebd73bfd86"


def golden() -> tuple[str, list[int]]:
    run = train_shooting(STEPS, SEED, "lem", criterion=LAX)
    digest = hashlib.sha256(run.table.values.tobytes() + repr(run.switches).encode()).hexdigest()
    return digest, run.switches


def test_a_short_fixed_seed_training_run_is_the_golden_one():
    # Catches any change to Q(lambda) (Watkins's cut at an exploratory action, the decay
    # gamma * lambda, the replacing trace), to the LEM switch, to the training world or to
    # the order of its random draws: see the module docstring before updating GOLDEN.
    digest, switches = golden()
    assert len(switches) == 2  # the run crosses both switches, so it pins the criterion too
    assert digest == GOLDEN


def test_the_criterion_looks_at_the_current_sets_trend_and_switches_below_its_tolerance():
    # From the run's own snapshots, without the trainer's code: Sigma_k is the sum over the
    # current start set's states of max_a Q; the rise is |slope| * span of the least-squares
    # line through the last `span` Sigmas; the set changes at the first window, at least
    # min_steps into it, where the rise is below tolerance * mean(Sigma). Catches a criterion
    # over the wrong states (all sets, or the next set), a rise not scaled by the span, a
    # tolerance not relative to the level, or a switch a window early or late.
    crit = LemCriterion(window=20_000, span=3, tolerance=0.6, min_steps=60_000)
    run = train_shooting(200_000, 5, "lem", criterion=crit, snapshot_every=crit.window)
    sets = start_sets()
    codes = {"S1 (goal large)": 1, "S2 (goal medium)": 2, "S3 (goal small)": 3}
    phase_start, switches = 0, []
    for w, row in enumerate(run.curve.itertuples()):
        code = codes[row.start_set]
        if w > 0 and codes[run.curve.start_set[w - 1]] != code:
            phase_start = w
        if code == 3:
            assert np.isnan(row.set_trend_rise)  # the last set is never left
            continue
        if w - phase_start + 1 < crit.span:
            assert np.isnan(row.set_trend_rise)
            continue
        sigmas = [run.snapshots[k + 1][1][sets == code].max(axis=1).sum() for k in range(w - 2, w + 1)]
        rise = abs(np.polyfit(np.arange(3), sigmas, 1)[0]) * crit.span
        assert row.set_trend_rise == pytest.approx(rise, rel=1e-9, abs=1e-12)
        steps_on_set = (w - phase_start + 1) * crit.window
        if np.mean(sigmas) > 0 and rise < crit.tolerance * np.mean(sigmas) and steps_on_set >= crit.min_steps:
            switches.append((w + 1) * crit.window)
    assert switches == run.switches and len(switches) >= 1
