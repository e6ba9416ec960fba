"""Gymnasium environments: turn the robotic dolphin to a heading and hold it.

Importing this module registers ``tursiops/DolphinHeading-v0``::

    import gymnasium as gym
    import tursiops.gym

    env = gym.make("tursiops/DolphinHeading-v0")
    envs = gym.make_vec("tursiops/DolphinHeading-v0", num_envs=16,
                        vectorization_mode="vector_entry_point")

**The task.** The dolphin swims with its caudal fin beating (the straight gait of the
default model, started at ``initial_surge_m_s``); each episode draws a target heading
uniformly in [-180, 180) degrees from the environment's seeded generator. The agent steers
with the head and the pectoral fins; the episode is ``episode_s`` of simulated time in
steps of ``step_s`` (default 60 s in 300 steps of 0.2 s), then truncated. Nothing
terminates an episode early.

**Action** ``Box(-1, 1, (2,), float32)``:

0. head offset: the head-yaw target, ``a0`` times the joint's limit (40 deg on the
   dolphin), counter-clockwise positive;
1. pectoral-fin asymmetry: for ``a1 > 0`` the left fin swings broadside by ``a1`` times
   ``fin_max_deg`` (default 60, within the joint's limit) and the right stays level, a
   drag on the left that turns the robot left; ``a1 < 0`` mirrors it.

Both go to the joints through their servos (the URDF's velocity limits).

**Observation** ``Box((8,), float32)``: sine and cosine of the heading error (target
minus heading), yaw rate (rad/s), surge and sway (m/s, body frame), head-yaw angle, left
and right pectoral swing angles (rad).

**Reward** per step: ``-|heading error| / pi - 0.01 * |a|^2``, in [-1.02, 0].

``info`` holds ``target_rad``, ``heading_error_rad`` and ``time_s``.

**Time step.** The robot is integrated by RK4 at ``dt=0.005`` s by default, five times
the library's 1 ms: over a 60 s episode of random actions the observations differ from
those at 0.5 ms by at most 0.0054 in the sine of the heading error (0.3 deg), against
0.0013 at 1 ms. Pass ``dt=0.001`` for the library's step.

:class:`DolphinHeadingVectorEnv` steps N robots in one call on Rust threads, with
gymnasium's next-step autoreset.
"""

from __future__ import annotations

import math
from typing import Any, Dict, List, Optional, Sequence, Tuple

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _native, _threads

__all__ = ["DolphinHeadingEnv", "DolphinHeadingVectorEnv", "ENV_ID"]

#: The registered id.
ENV_ID = "tursiops/DolphinHeading-v0"

_OBSERVATION = 8

#: The environments' integration step, s (RK4): five times the library's 1 ms, which
#: the task does not need (see the module's documentation); ``dt=`` overrides it.
DEFAULT_DT_S = 0.005


def _spaces() -> Tuple[spaces.Box, spaces.Box]:
    # Bounds far beyond what the robot reaches (a run that got there would have stopped
    # with a divergence error): rates in rad/s, speeds in m/s, angles in rad.
    pi = np.pi
    low = np.array([-1, -1, -20, -10, -10, -pi, -pi, -pi], dtype=np.float32)
    observation = spaces.Box(low=low, high=-low, dtype=np.float32)
    action = spaces.Box(low=-1.0, high=1.0, shape=(2,), dtype=np.float32)
    return observation, action


def _case(
    episode_s: float,
    step_s: float,
    initial_surge_m_s: float,
    simulate_kwargs: Dict[str, Any],
) -> Dict[str, Any]:
    for name, value in (("episode_s", episode_s), ("step_s", step_s)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name} {value!r}: must be a finite positive number")
    if not (isinstance(initial_surge_m_s, (int, float)) and math.isfinite(initial_surge_m_s)):
        raise ValueError(f"initial_surge_m_s {initial_surge_m_s!r}: must be finite")
    kwargs = dict(simulate_kwargs)
    kwargs.setdefault("pattern", "straight")
    kwargs.setdefault("dt", DEFAULT_DT_S)
    kwargs.update(
        duration=float(episode_s),
        control_rate=1.0 / float(step_s),
        initial_twist=(float(initial_surge_m_s), 0.0, 0.0, 0.0, 0.0, 0.0),
    )
    return kwargs


def _target(rng: np.random.Generator, options: Optional[Dict[str, Any]]) -> float:
    unknown = sorted(set(options or {}) - {"target_deg"})
    if unknown:
        raise ValueError(f"reset options {unknown}: the only option is 'target_deg'")
    if options and "target_deg" in options:
        deg = float(options["target_deg"])
        if not math.isfinite(deg):
            raise ValueError(f"target_deg {deg!r}: must be finite")
        return math.radians(deg)
    return float(rng.uniform(-math.pi, math.pi))


def _error(obs: np.ndarray) -> float:
    return float(math.atan2(obs[0], obs[1]))


class DolphinHeadingEnv(gymnasium.Env):
    """Turn to a random heading and hold it (see the module's documentation).

    Args:
        episode_s: simulated time of an episode, s.
        step_s: one step (the control interval), s.
        fin_max_deg: the pectoral swing at full fin action, deg.
        initial_surge_m_s: the forward speed each episode starts at.
        **simulate_kwargs: further :func:`tursiops.simulate` options: ``model``,
            ``robot``, ``integrator``, ``dt``, the gait's (``caudal_freq`` ...).
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        episode_s: float = 60.0,
        step_s: float = 0.2,
        fin_max_deg: float = 60.0,
        initial_surge_m_s: float = 0.25,
        **simulate_kwargs: Any,
    ) -> None:
        super().__init__()
        self.observation_space, self.action_space = _spaces()
        case = _case(episode_s, step_s, initial_surge_m_s, simulate_kwargs)
        self._tasks = _native.HeadingTasks(1, 1, math.radians(fin_max_deg), **case)
        self._target = 0.0

    def _obs(self, flat: Sequence[float]) -> np.ndarray:
        return np.asarray(flat, dtype=np.float32)

    def _info(self, obs: np.ndarray) -> Dict[str, float]:
        return {
            "target_rad": self._target,
            "heading_error_rad": _error(obs),
            "time_s": float(self._tasks.times_s[0]),
        }

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, float]]:
        super().reset(seed=seed)
        self._target = _target(self.np_random, options)
        obs = self._obs(self._tasks.reset([0], [self._target]))
        return obs, self._info(obs)

    def step(self, action: Any) -> Tuple[np.ndarray, float, bool, bool, Dict[str, float]]:
        a = np.asarray(action, dtype=np.float64).reshape(2)
        flat, rewards, ended = self._tasks.step(a.tolist())
        obs = self._obs(flat)
        return obs, float(rewards[0]), False, bool(ended[0]), self._info(obs)


class DolphinHeadingVectorEnv(VectorEnv):
    """``num_envs`` dolphins stepped in one call on ``threads`` Rust threads (default one
    per core), with next-step autoreset: the step after an episode ends resets that
    robot (reward 0, the action ignored). Takes :class:`DolphinHeadingEnv`'s arguments.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int = 16,
        episode_s: float = 60.0,
        step_s: float = 0.2,
        fin_max_deg: float = 60.0,
        initial_surge_m_s: float = 0.25,
        threads: Optional[int] = None,
        **simulate_kwargs: Any,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs {num_envs!r}: must be a whole number of at least 1")
        self.num_envs = num_envs
        self.single_observation_space, self.single_action_space = _spaces()
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        case = _case(episode_s, step_s, initial_surge_m_s, simulate_kwargs)
        self._tasks = _native.HeadingTasks(
            num_envs, _threads(threads, num_envs), math.radians(fin_max_deg), **case
        )
        self._targets = np.zeros(num_envs)
        self._autoreset = np.zeros(num_envs, dtype=bool)

    def _obs(self, flat: Sequence[float]) -> np.ndarray:
        return np.asarray(flat, dtype=np.float32).reshape(self.num_envs, _OBSERVATION)

    def _info(self, obs: np.ndarray) -> Dict[str, np.ndarray]:
        return {
            "target_rad": self._targets.copy(),
            "heading_error_rad": np.arctan2(obs[:, 0], obs[:, 1]).astype(np.float64),
            "time_s": np.asarray(self._tasks.times_s),
        }

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, np.ndarray]]:
        super().reset(seed=seed)
        for i in range(self.num_envs):
            self._targets[i] = _target(self.np_random, options)
        self._autoreset[:] = False
        obs = self._obs(self._tasks.reset(list(range(self.num_envs)), self._targets.tolist()))
        return obs, self._info(obs)

    def step(
        self, actions: Any
    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, np.ndarray]]:
        a = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, 2)
        reset = np.flatnonzero(self._autoreset)
        for i in reset:
            self._targets[i] = _target(self.np_random, None)
        if reset.size:
            self._tasks.reset(reset.tolist(), self._targets[reset].tolist())
        # The robots just reset stay at their start this step (next-step autoreset).
        flat, rewards, ended = self._tasks.step(a.ravel().tolist(), self._autoreset.tolist())
        obs = self._obs(flat)
        rewards = np.asarray(rewards, dtype=np.float64)
        truncated = np.asarray(ended, dtype=bool)
        terminated = np.zeros(self.num_envs, dtype=bool)
        self._autoreset = terminated | truncated
        return obs, rewards, terminated, truncated, self._info(obs)


gymnasium.register(
    id=ENV_ID,
    entry_point="tursiops.gym:DolphinHeadingEnv",
    vector_entry_point="tursiops.gym:DolphinHeadingVectorEnv",
)
