"""``vec_env: dummy`` and ``subproc`` give the same rollouts, so a sweep trial (dummy) trains
the same model as ``snake train`` (subproc) from the same config."""

import numpy as np

from agents.envs import make_vec_env

KWARGS = {"shape": "serpenoid", "n_segments": 4, "max_episode_steps": 16}


def _rollout(kind: str) -> list[np.ndarray]:
    venv = make_vec_env("snake_env:SnakeForward-v7", KWARGS, 2, None, vec_env=kind)
    try:
        venv.seed(3)
        out = [venv.reset()]
        rng = np.random.default_rng(0)
        for _ in range(20):  # past the end of the first episodes (auto-reset)
            obs, rew, done, _ = venv.step(rng.uniform(-1, 1, (2, 4)).astype(np.float32))
            out += [obs.copy(), rew.copy(), done.copy()]
        return out
    finally:
        venv.close()


def test_dummy_and_subproc_vec_envs_give_bit_identical_rollouts():
    dummy, subproc = _rollout("dummy"), _rollout("subproc")
    assert dummy[2].dtype == subproc[2].dtype == np.float64  # rewards as the env returns them
    for a, b in zip(dummy, subproc, strict=True):
        assert np.array_equal(a, b)
