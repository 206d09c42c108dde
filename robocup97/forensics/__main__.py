"""``python -m robocup97.forensics``: see :func:`robocup97.forensics.main`."""

from robocup97.forensics import main

raise SystemExit(main())
