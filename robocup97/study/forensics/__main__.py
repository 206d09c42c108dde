"""``python -m robocup97.study.forensics``: see :func:`robocup97.study.forensics.main`."""

from robocup97.study.forensics import main

raise SystemExit(main())
