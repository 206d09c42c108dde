"""``python -m robocup97.match``: see :mod:`robocup97.match.cli`."""

from robocup97.match.cli import main

raise SystemExit(main())
