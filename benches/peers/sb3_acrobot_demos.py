"""Demonstrations of a Stable-Baselines3 DQN expert on Gymnasium's Acrobot-v1, in the crate's
dataset format, for comparing ILPO across experts (docs/notes/ilpo-reference.md).

The expert is trained with rl-baselines3-zoo's Acrobot-v1 DQN settings (100,000 steps); each
regime records whole episodes until 50,000 transitions, a share of them uniformly random
actions (the dissertation's code recorded 25%). Stable-Baselines3 and PyTorch are no dependency
of the crate; install them outside the repository:

    python3 -m venv /tmp/sb3 && /tmp/sb3/bin/pip install torch stable-baselines3 gymnasium
    /tmp/sb3/bin/python benches/peers/sb3_acrobot_demos.py --out runs/sb3-acrobot --seed 0

It writes `OUT/expert.zip`, `OUT/expert.json` (the greedy return over 50 episodes) and one
dataset directory per regime (`OUT/noisy`, `OUT/optimal`) that `pgs ilpo --demos` and
`ilpo_fidelity --demos` read.
"""

import argparse
import json
import os
from pathlib import Path

import gymnasium as gym
import numpy as np
from stable_baselines3 import DQN

ZOO_SETTINGS = dict(
    learning_rate=6.3e-4,
    batch_size=128,
    buffer_size=50_000,
    learning_starts=0,
    gamma=0.99,
    target_update_interval=250,
    train_freq=4,
    gradient_steps=-1,
    exploration_fraction=0.12,
    exploration_final_eps=0.1,
    policy_kwargs=dict(net_arch=[256, 256]),
)


def greedy_return(model, episodes, seed):
    env = gym.make("Acrobot-v1")
    returns = []
    for k in range(episodes):
        obs, _ = env.reset(seed=seed + k)
        done, total = False, 0.0
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(int(action))
            total += reward
            done = terminated or truncated
        returns.append(total)
    return float(np.mean(returns)), float(np.std(returns))


def write_atomically(path, text):
    temporary = path.with_suffix(path.suffix + ".tmp")
    temporary.write_text(text)
    os.replace(temporary, path)


def record(model, out, share, transitions, seed):
    """Whole episodes until `transitions`, each action uniformly random with probability `share`."""
    (out / "observations").mkdir(parents=True, exist_ok=True)
    (out / "actions").mkdir(parents=True, exist_ok=True)
    env = gym.make("Acrobot-v1")
    rng = np.random.default_rng(seed)
    episodes, count = [], 0
    while count < transitions:
        obs, _ = env.reset(seed=seed * 100_000 + len(episodes))
        observations, actions, total, done = [obs], [], 0.0, False
        while not done:
            if rng.random() < share:
                action = int(rng.integers(3))
            else:
                action = int(model.predict(obs, deterministic=True)[0])
            obs, reward, terminated, truncated, _ = env.step(action)
            observations.append(obs)
            actions.append(action)
            total += reward
            done = terminated or truncated
        name = f"episode_{len(episodes):05}.npy"
        np.save(out / "observations" / name, np.asarray(observations, dtype=np.float32))
        np.save(out / "actions" / name, np.asarray(actions, dtype=np.int64))
        episodes.append(
            {
                "observations": f"observations/{name}",
                "actions": f"actions/{name}",
                "transitions": len(actions),
                "episode_return": total,
            }
        )
        count += len(actions)
    manifest = {
        "format": "perceptual-goals demonstrations v1",
        "env": "acrobot",
        "observation": {"kind": "vector", "dim": 6},
        "source": {"policy": "stable-baselines3 dqn", "random_action_share": share, "seed": seed},
        "episodes": episodes,
    }
    write_atomically(out / "demos.json", json.dumps(manifest, indent=2))
    mean = np.mean([e["episode_return"] for e in episodes])
    print(f"{out}: {count} transitions in {len(episodes)} episodes, mean return {mean:.1f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--transitions", type=int, default=50_000)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    import torch

    torch.set_num_threads(args.threads)
    args.out.mkdir(parents=True, exist_ok=True)
    model = DQN("MlpPolicy", "Acrobot-v1", seed=args.seed, verbose=0, **ZOO_SETTINGS)
    model.learn(total_timesteps=args.steps)
    model.save(args.out / "expert.zip")
    mean, std = greedy_return(model, 50, 10_000)
    write_atomically(
        args.out / "expert.json",
        json.dumps({"greedy_return": mean, "std": std, "episodes": 50, "seed": args.seed}),
    )
    print(f"expert: greedy return {mean:.1f} ± {std:.1f} over 50 episodes")
    for regime, share in (("noisy", 0.25), ("optimal", 0.0)):
        record(model, args.out / regime, share, args.transitions, args.seed + 1)


if __name__ == "__main__":
    main()
