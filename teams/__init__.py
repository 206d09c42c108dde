"""The teams shipped with robocup97, written against the public Team protocol.

Installed as the package ``robocup97_teams``; short names are in :mod:`robocup97_teams.registry`.
"""
