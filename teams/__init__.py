"""The teams shipped with robocup97, written against the public Team protocol and the team kit.

Installed as the package ``robocup97_teams``; each team is registered under its short
name as an entry point of the group ``robocup97.teams`` (robocup97's ``pyproject.toml``),
the route a user's own distribution takes too.
"""
