"""The teams shipped with robocup97, written against the public Team protocol (installed as ``robocup97_teams``)."""
