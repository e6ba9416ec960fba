"""Steps per second of tursiops/DolphinHeading-v0: N single environments stepped in a
Python loop against one vector environment of N robots stepped on Rust threads.

    python examples/python/vector_throughput.py [--envs 16] [--steps 300] [--repeats 3]

Each measurement steps every robot through ``--steps`` steps (one 60 s episode at the
default 0.2 s) with the same random actions. The single environments are stepped two
ways: bare (``DolphinHeadingEnv`` objects in a ``for`` loop) and as gymnasium does it
(``gym.make`` environments, with their wrappers, in a ``SyncVectorEnv``). The three are
interleaved ``--repeats`` times and the best of each is reported.
"""

import argparse
import time

import gymnasium as gym
import numpy as np

from tursiops.gym import ENV_ID, DolphinHeadingEnv, DolphinHeadingVectorEnv


def singles(n, actions):
    envs = [DolphinHeadingEnv() for _ in range(n)]
    for i, e in enumerate(envs):
        e.reset(seed=i)
    start = time.perf_counter()
    for a in actions:
        for e, ai in zip(envs, a):
            e.step(ai)
    return actions.shape[0] * n / (time.perf_counter() - start)


def sync(n, actions):
    env = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="sync")
    env.reset(seed=0)
    start = time.perf_counter()
    for a in actions:
        env.step(a)
    rate = actions.shape[0] * n / (time.perf_counter() - start)
    env.close()
    return rate


def vector(n, actions, threads):
    env = DolphinHeadingVectorEnv(num_envs=n, threads=threads)
    env.reset(seed=0)
    start = time.perf_counter()
    for a in actions:
        env.step(a)
    return actions.shape[0] * n / (time.perf_counter() - start)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--envs", type=int, default=16)
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--threads", type=int, default=None, help="vector env threads (default: cores)")
    a = p.parse_args()
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, size=(a.steps, a.envs, 2)).astype(np.float32)
    s, y, v = [], [], []
    for _ in range(a.repeats):
        s.append(singles(a.envs, actions))
        y.append(sync(a.envs, actions))
        v.append(vector(a.envs, actions, a.threads))
    best_s, best_y, best_v = max(s), max(y), max(v)
    print(f"{a.envs} bare single envs in a Python loop:  {best_s:8.0f} steps/s")
    print(f"{a.envs} gym.make envs in a SyncVectorEnv:   {best_y:8.0f} steps/s")
    print(f"one tursiops vector env of {a.envs}:          {best_v:8.0f} steps/s")
    print(f"ratio: {best_v / best_s:.2f}x the bare loop, {best_v / best_y:.2f}x SyncVectorEnv")


if __name__ == "__main__":
    main()
