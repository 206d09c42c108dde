"""Shipped tournament schedules (TOML), installed as the data package ``robocup97_tournaments``."""
