"""The study tools: what the simulator does, measured against the paper and explained.

* :mod:`robocup97.study.calibrate`: fit the tunable knobs to the paper's Table 1
  (``python -m robocup97.study.calibrate``);
* :mod:`robocup97.study.fidelity`: how well the calibrated release replays Table 1
  (``python -m robocup97.study.fidelity``);
* :mod:`robocup97.study.forensics`: why goals happen, from logged matches
  (``python -m robocup97.study.forensics``);
* :mod:`robocup97.study.attackers`: the learned attackers' goals in full matches (the
  selection score of ``python -m robocup97.train ship`` and the ``bench attackers`` figure).

They stand above everything they measure (tournaments, matches, teams); nothing below
imports them.
"""
