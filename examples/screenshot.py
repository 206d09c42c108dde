"""Draw the README's picture: Trackies v USC Dreamteam after a few seconds of play.

``python examples/screenshot.py docs/match.png`` (top-down view with every robot's
camera frame, after the robocup97 link noise, in the strip below).
"""

from __future__ import annotations

import sys

import cv2

import robocup97
from robocup97.teams import load_team


def main(path: str = "docs/match.png", seconds: float = 12.0, seed: int = 3) -> None:
    home, away = load_team("trackies"), load_team("usc_dreamteam")
    env = robocup97.parallel_env(
        home=home.lineup(), away=away.lineup(), noise="robocup97", render_mode="rgb_array", info_mode="rich"
    )
    observations, infos = env.reset(seed=seed)
    home.reset(seed)
    away.reset(seed + 1)
    for _ in range(round(seconds * 30)):
        actions = {}
        for side, team in (("home", home), ("away", away)):
            agents = [f"{side}_{k}" for k in range(5)]
            chosen = team.act([observations[a] for a in agents], [infos[a] for a in agents])
            actions.update(zip(agents, chosen))
        observations, _, _, _, infos = env.step(actions)
    cv2.imwrite(path, cv2.cvtColor(env.render(), cv2.COLOR_RGB2BGR))
    print(f"wrote {path}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
