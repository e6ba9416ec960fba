"""Steps per second of tursiops/DolphinHeading-v0: N single environments stepped in a
Python loop against one vector environment of N robots stepped on Rust threads.

    python examples/python/vector_throughput.py [--envs 16] [--rounds 40] [--block 30]

The single environments are stepped two ways: bare (``DolphinHeadingEnv`` objects in a
``for`` loop, reset when their episode ends) and as gymnasium does it (``gym.make``
environments, with their wrappers, in a ``SyncVectorEnv``). The three take turns in
short blocks of ``--block`` steps of every robot, ``--rounds`` times, with the same random
actions; the rates reported are medians over the rounds, and each ratio is the median of
the rounds' ratios, so that a machine whose speed drifts (a shared VM) compares blocks
run moments apart.
"""

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

from tursiops.gym import ENV_ID, DolphinHeadingEnv, DolphinHeadingVectorEnv


def timed(step, actions):
    start = time.perf_counter()
    for a in actions:
        step(a)
    return actions.shape[0] * actions.shape[1] / (time.perf_counter() - start)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--envs", type=int, default=16)
    p.add_argument("--rounds", type=int, default=40)
    p.add_argument("--block", type=int, default=30, help="steps of every robot per block")
    p.add_argument("--threads", type=int, default=None, help="vector env threads (default: cores)")
    a = p.parse_args()
    n = a.envs
    rng = np.random.default_rng(0)

    bare = [DolphinHeadingEnv() for _ in range(n)]
    for i, e in enumerate(bare):
        e.reset(seed=i)

    def bare_step(actions):
        for e, ai in zip(bare, actions):
            _, _, terminated, truncated, _ = e.step(ai)
            if terminated or truncated:
                e.reset()

    sync = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="sync")
    sync.reset(seed=0)
    vector = DolphinHeadingVectorEnv(num_envs=n, threads=a.threads)
    vector.reset(seed=0)

    rates = {"bare": [], "sync": [], "vector": []}
    for _ in range(a.rounds):
        actions = rng.uniform(-1, 1, size=(a.block, n, 2)).astype(np.float32)
        rates["bare"].append(timed(bare_step, actions))
        rates["sync"].append(timed(sync.step, actions))
        rates["vector"].append(timed(vector.step, actions))
    sync.close()
    med = {k: statistics.median(v) for k, v in rates.items()}
    vs_bare = statistics.median(v / b for v, b in zip(rates["vector"], rates["bare"]))
    vs_sync = statistics.median(v / s for v, s in zip(rates["vector"], rates["sync"]))
    print(f"{n} bare single envs in a Python loop:  {med['bare']:8.0f} steps/s")
    print(f"{n} gym.make envs in a SyncVectorEnv:   {med['sync']:8.0f} steps/s")
    print(f"one tursiops vector env of {n}:          {med['vector']:8.0f} steps/s")
    print(f"ratio: {vs_bare:.2f}x the bare loop, {vs_sync:.2f}x SyncVectorEnv "
          f"(medians of {a.rounds} rounds)")


if __name__ == "__main__":
    main()
