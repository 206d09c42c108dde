"""``python -m robocup97.tournament``: see :mod:`robocup97.tournament.cli`."""

from robocup97.tournament.cli import main

raise SystemExit(main())
