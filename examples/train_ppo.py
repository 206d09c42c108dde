"""Train a shooter with Stable-Baselines3 PPO through SuperSuit, then play it in a tournament.

    python -m pip install -e ".[rl]"
    python examples/train_ppo.py                      # about 10 minutes on 2 cores
    python examples/train_ppo.py --minutes 2 --eval 50   # a quick look

1. **Train** on the ``shoot`` scenario (one attacker, the ball, an empty goal; starts
   drawn as LEM draws S1, S2 and S3; 15 s or the first goal), ``blobs`` observations
   (the colour tracker's regions, what the paper's robots saw),
   with the optional reward shaping of :mod:`robocup97.rl.shaping` (ball progress toward
   the goal, touches) and each primitive held for four frames (SuperSuit's frame skip).
   The vector env is PettingZoo's SB3 tutorial recipe, unchanged:
   ``pettingzoo_env_to_vec_env_v1`` then ``concat_vec_envs_v1`` (which pickles the env
   into its worker processes). Training stops at ``--minutes`` of wall time.
2. **Evaluate** on the plain ``shoot`` env (goal rewards only) from the same
   ``--eval`` starts (seeds 0, 1, ...) for the trained policy and for a random policy
   (a uniformly random primitive, held for the same four frames): a start is *scored*
   when the attacker puts the ball into the goal it attacks within 15 s.
3. **Play**: the policy drives the four attackers of a team (its goalie stands still:
   it learnt to shoot, not to keep) in a short tournament against shipped teams. The
   policy was trained alone on the field, so the team shows it the other robots as it
   saw them in training (benched).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from robocup97.field import ATTACKER, GOALIE, STEP_SECONDS
from robocup97.lineup import Lineup
from robocup97.rl import ShapedRewards, scenario_env
from robocup97.teams import PolicyTeam
from robocup97.world.drive import PWS_STOP

#: Frames each chosen primitive is held (SuperSuit frame_skip_v0 in training; the same in play).
HOLD = 4
#: Which observation the shooter learns from: the colour tracker's blobs (egocentric, as the
#: paper's robots saw), and the vector's three robot slots (robocup97.vision.observe.BLOBS_LABELS).
OBSERVATION = "blobs"
OTHERS = slice(3 * 13, 6 * 13)
#: Shaping weights (robocup97.rl.shaping): per metre of ball progress and of approach, per touch.
SHAPING = {"progress": 1.0, "approach": 1.0, "touch": 0.05}


def make_env(shaped: bool = True):
    """The shoot scenario as a PettingZoo ParallelEnv (agent ``home_1``), optionally shaped."""
    env = scenario_env("shoot", observation=OBSERVATION)
    return ShapedRewards(env, **SHAPING) if shaped else env


def train(minutes: float, seed: int, out: Path):
    import supersuit as ss
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.utils import set_random_seed
    from stable_baselines3.common.vec_env import VecMonitor
    from stable_baselines3.ppo import MlpPolicy

    torch.set_num_threads(1)  # two cores: one for each env worker, the learner between them
    set_random_seed(seed)  # the policy's initial weights (SuperSuit's vector env takes no seed call)

    class WallClock(BaseCallback):
        """Stops training after ``seconds`` of wall time; logs the share of episodes scored."""

        def __init__(self, seconds: float) -> None:
            super().__init__()
            self.seconds, self.start = seconds, time.perf_counter()
            self.ends: list[bool] = []

        def _on_step(self) -> bool:
            # A done step's info is the next episode's first (SuperSuit resets in place); a
            # goal shows in the reward instead: +1, where shaping adds a few tenths at most.
            for done, reward in zip(self.locals["dones"], self.locals["rewards"]):
                if done:
                    self.ends.append(reward > 0.5)
            return time.perf_counter() - self.start < self.seconds

        def _on_rollout_end(self) -> None:
            if self.ends:
                self.logger.record("rollout/goal_rate", float(np.mean(self.ends[-200:])))

    # PettingZoo's SB3 tutorial recipe (waterworld), with the frame skip wrapper in front.
    env = ss.frame_skip_v0(make_env(), HOLD)
    env.reset(seed=seed)
    env = ss.pettingzoo_env_to_vec_env_v1(env)
    env = ss.concat_vec_envs_v1(env, 8, num_cpus=2, base_class="stable_baselines3")
    env = VecMonitor(env)
    model = PPO(
        MlpPolicy, env, verbose=1, learning_rate=3e-4, n_steps=256, batch_size=256, n_epochs=10,
        gamma=0.99, ent_coef=0.003, device="cpu",
    )  # fmt: skip
    start = time.perf_counter()
    model.learn(total_timesteps=10**9, callback=WallClock(minutes * 60.0))
    seconds = time.perf_counter() - start
    env.close()
    out.mkdir(parents=True, exist_ok=True)
    model.save(out / "ppo_shoot.zip")
    print(
        f"trained {model.num_timesteps:,} decisions ({model.num_timesteps * HOLD:,} env steps) "
        f"in {seconds:.0f} s"
    )
    return model


def evaluate(choose, episodes: int) -> tuple[int, float]:
    """Starts scored out of ``episodes`` (seeds 0..episodes-1) and mean seconds to a goal."""
    env = make_env(shaped=False)
    scored, times = 0, []
    for k in range(episodes):
        obs, _ = env.reset(seed=k)
        rng = np.random.default_rng(k)
        while env.agents:
            action = choose(obs["home_1"], rng)
            for _ in range(HOLD):
                obs, rewards, terminations, _, infos = env.step({"home_1": action})
                if not env.agents:
                    break
        if terminations["home_1"] and rewards["home_1"] > 0:
            scored += 1
            times.append(infos["home_1"]["step"] * STEP_SECONDS)
    return scored, float(np.mean(times)) if times else float("nan")


def shooter_team(model, name: str = "PPO shooters") -> PolicyTeam:
    """The policy on four attackers (held for HOLD frames); the goalie stands still."""
    bench_view = make_env(shaped=False).reset(seed=0)[0]["home_1"][OTHERS]
    held: dict[str, np.ndarray] = {}

    def reset(seed: int) -> None:
        held.clear()

    def policy(observations, infos):
        step = infos[0]["step"]
        if step % HOLD == 0 or "actions" not in held:
            seen = np.stack([np.asarray(o, dtype=np.float32) for o in observations[1:]])
            seen[:, OTHERS] = bench_view  # the scene it learnt in: nobody else on the field
            held["actions"], _ = model.predict(seen, deterministic=True)
        return [PWS_STOP] + [int(a) for a in held["actions"]]

    lineup = Lineup(name, (GOALIE,) + (ATTACKER,) * 4, (OBSERVATION,) * 5)
    return PolicyTeam(lineup, policy, reset)


def tournament(team: PolicyTeam, opponents: list[str], seconds: float, replays: int):
    """Each opponent once per replay, ``seconds`` a match, through robocup97.tournament.run."""
    from robocup97.match import play_match
    from robocup97.referee import MatchRules
    from robocup97.tournament import run, summary
    from robocup97.tournament.schedule import Fixture, MatchSettings, Schedule

    fixtures = tuple(Fixture(k, "ppo", opp, stage="PPO example") for k, opp in enumerate(opponents))
    settings = MatchSettings(match_seconds=seconds)
    schedule = Schedule("PPO shooters v the 1997 teams", fixtures, settings)

    def play(task):  # the "ppo" reference is the team object trained here
        s = task.settings
        return play_match(
            team if task.home == "ppo" else task.home, task.away, seed=task.seed,
            rules=MatchRules(match_seconds=s.match_seconds, halves=s.halves), noise=s.noise,
            vision_path=s.vision,
        )  # fmt: skip

    result = run(schedule, replays=replays, seed=1, play=play)
    print(
        result.matches[["away_name", "replay", "home_goals", "away_goals", "home_status"]].to_string(
            index=False
        )
    )
    print(summary(result).to_string())
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--minutes", type=float, default=8.0, help="training wall time (default %(default)s)")
    parser.add_argument("--eval", type=int, default=200, help="evaluation starts (default %(default)s)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("results/ppo_shoot"))
    parser.add_argument("--match-seconds", type=float, default=60.0, help="tournament match length")
    parser.add_argument("--replays", type=int, default=2)
    args = parser.parse_args(argv)

    started = time.perf_counter()
    model = train(args.minutes, args.seed, args.out)
    trained = time.perf_counter() - started
    ppo, ppo_time = evaluate(lambda obs, rng: int(model.predict(obs, deterministic=True)[0]), args.eval)
    rand, rand_time = evaluate(lambda obs, rng: int(rng.integers(9)), args.eval)
    n = args.eval
    print(f"training took {trained:.0f} s (setup included)")
    print(f"PPO:    scored from {ppo}/{n} starts ({100 * ppo / n:.1f} %), mean time to goal {ppo_time:.1f} s")
    print(
        f"random: scored from {rand}/{n} starts ({100 * rand / n:.1f} %), mean time to goal {rand_time:.1f} s"
    )
    if rand:
        print(f"PPO / random: {ppo / rand:.1f}x")
    else:
        print(f"PPO / random: random scored from no start (PPO from {ppo})")
    tournament(
        shooter_team(model),
        ["spirit_of_bolivia", "usc_dreamteam", "rmit_raiders"],
        args.match_seconds,
        args.replays,
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
