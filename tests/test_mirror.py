"""Mirror symmetry: the env's mirror signs, the mirror-symmetric policy and its statistics."""

from __future__ import annotations

import pickle

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from tiny import tiny_config

import snake_env  # noqa: F401  (registers the ids)
from agents.config import validate_config
from agents.errors import ConfigError
from agents.mirror import MirrorPolicy, MirrorRunningMeanStd, use_mirror


def _pair(env_id: str, shape: str, **kwargs):
    envs = [gym.make(env_id, shape=shape, n_segments=6, **kwargs).unwrapped for _ in range(2)]
    shift = envs[0].controller.family.mirror()[1]
    obs = [
        env.reset(seed=0, options={"phase": 0.7 + k * shift, "joint_noise": 0.0})[0]
        for k, env in enumerate(envs)
    ]
    return envs, obs


@pytest.mark.parametrize("shape", ["serpenoid", "modes"])
def test_the_mirrored_rollout_sees_the_mirrored_observation_and_earns_the_same(shape):
    """Start B as the mirror image of A (yaw joints negated: the phase shifted) and run the
    mirrored actions: every observation is A's times the signs, every reward A's."""
    (a, b), (oa, ob) = _pair("snake_env:SnakeForward-v7", shape)
    obs_signs, action_signs = a.mirror_signs()
    assert obs_signs.shape == a.observation_space.shape
    assert action_signs.shape == a.action_space.shape
    np.testing.assert_array_equal(ob, obs_signs * oa)
    rng = np.random.default_rng(0)
    start = a.controller.family.starting_gait()
    for _ in range(30):
        # yaw-side noise only: a lifted body tumbles, and a tumble amplifies round-off
        u = start + 0.2 * rng.standard_normal(start.size) * (action_signs < 0)
        u = np.clip(u, -1, 1).astype(np.float32)
        oa, ra, *_ = a.step(u)
        ob, rb, *_ = b.step(u * action_signs)
        np.testing.assert_allclose(ob, obs_signs * oa, atol=1e-4)
        assert rb == pytest.approx(ra, abs=1e-6)
    a.close(), b.close()


@pytest.mark.parametrize("env_id", ["snake_env:SnakeGoal-v7", "snake_env:SnakePath-v7"])
def test_the_goal_and_path_tasks_mirror_their_vectors_lateral_component(env_id):
    env = gym.make(env_id, shape="serpenoid", n_segments=6, frame="body").unwrapped
    obs_signs, _ = env.mirror_signs()
    task = env.task.mirror_signs()
    np.testing.assert_array_equal(obs_signs[-task.size :], task)
    np.testing.assert_array_equal(
        task.reshape(-1, 3), np.tile([1.0, -1.0, 1.0], (task.size // 3, 1))
    )
    env.close()


def test_an_observation_without_the_gait_mirrors_as_its_own_parts():
    """``observe=["previous_action", "task"]``: the signs are those two parts' signs, the
    same as in the full observation."""
    kw = {"shape": "serpenoid", "n_segments": 6, "frame": "body"}
    full = gym.make("snake_env:SnakeGoal-v7", **kw).unwrapped
    part = gym.make("snake_env:SnakeGoal-v7", observe=["previous_action", "task"], **kw).unwrapped
    obs_signs, action_signs = part.mirror_signs()
    full_signs, full_action = full.mirror_signs()
    k = action_signs.size
    np.testing.assert_array_equal(action_signs, full_action)
    np.testing.assert_array_equal(obs_signs[:k], action_signs)
    np.testing.assert_array_equal(obs_signs[k:], full_signs[-3:])
    np.testing.assert_array_equal(obs_signs[k:], [1.0, -1.0, 1.0])
    assert obs_signs.shape == part.observation_space.shape
    full.close(), part.close()


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"env_id": "snake_env:SnakeForward-v7", "shape": "joint"}, "no declared mirror"),
        ({"env_id": "snake_env:SnakeForward-v7", "shape": "rolling"}, "no declared mirror"),
        (
            {
                "env_id": "snake_env:SnakeGoal-v7",
                "shape": "serpenoid",
                "residual": {"gait": [0.0, 0.0, 0.0, 0.5]},
            },
            "residual actions",
        ),
    ],
)
def test_an_env_without_a_declared_mirror_says_so_in_one_line(kwargs, message):
    env_id = kwargs.pop("env_id")
    env = gym.make(env_id, n_segments=6, **kwargs).unwrapped
    with pytest.raises(ValueError, match=message) as err:
        env.mirror_signs()
    assert "\n" not in str(err.value)
    env.close()


def test_a_mirror_phase_shift_other_than_0_or_pi_is_refused(monkeypatch):
    env = gym.make("snake_env:SnakeForward-v7", shape="serpenoid", n_segments=6).unwrapped
    family = env.controller.family
    monkeypatch.setattr(family, "mirror", lambda: (("turn",), 1.0))
    with pytest.raises(ValueError, match="phase shift must be 0 or pi"):
        env.mirror_signs()
    env.close()


def test_a_mirror_on_a_parameter_with_an_unsymmetric_range_is_refused(monkeypatch):
    env = gym.make("snake_env:SnakeForward-v7", shape="serpenoid", n_segments=6).unwrapped
    monkeypatch.setattr(env.controller.family, "mirror", lambda: (("amplitude",), np.pi))
    with pytest.raises(ValueError, match="'amplitude''s range is not symmetric about 0"):
        env.mirror_signs()
    env.close()


def _policy(obs_dim: int = 7) -> tuple[MirrorPolicy, np.ndarray, np.ndarray]:
    obs_space = gym.spaces.Box(-5.0, 5.0, (obs_dim,), np.float32)
    act_space = gym.spaces.Box(-1.0, 1.0, (3,), np.float32)
    obs_signs = np.array([1, -1, 1, -1, -1, 1, 1][:obs_dim], np.float32)
    action_signs = np.array([1, -1, 1], np.float32)
    policy = MirrorPolicy(
        obs_space,
        act_space,
        lambda _: 1e-3,
        net_arch=[16, 16],
        obs_signs=obs_signs.tolist(),
        action_signs=action_signs.tolist(),
    )
    with th.no_grad():  # SB3 starts the action layer near 0; make the test see a real network
        policy.action_net.weight.normal_()
    return policy, obs_signs, action_signs


def test_the_policy_acts_the_mirror_for_the_mirrored_observation():
    policy, obs_signs, action_signs = _policy()
    obs = th.randn(64, 7)
    mirrored = obs * th.as_tensor(obs_signs)
    mean = policy.get_distribution(obs).distribution.mean
    mean_m = policy.get_distribution(mirrored).distribution.mean
    th.testing.assert_close(mean_m, mean * th.as_tensor(action_signs))
    th.testing.assert_close(policy.predict_values(mirrored), policy.predict_values(obs))
    actions = th.randn(64, 3)
    values, logp, entropy = policy.evaluate_actions(obs, actions)
    values_m, logp_m, entropy_m = policy.evaluate_actions(
        mirrored, actions * th.as_tensor(action_signs)
    )
    th.testing.assert_close(logp_m, logp)
    th.testing.assert_close(values_m, values)
    th.testing.assert_close(entropy_m, entropy)
    # not trivially symmetric: the mean depends on the observation and the flipped entry is not 0
    assert mean[:, 1].abs().max() > 0.05 and mean.std(dim=0).min() > 0.01
    # forward agrees with the distribution it samples from
    actions, values_f, _ = policy(obs, deterministic=True)
    th.testing.assert_close(actions, mean)
    th.testing.assert_close(values_f, values)


def test_bad_mirror_signs_are_a_one_line_error():
    with pytest.raises(ValueError, match="obs_signs must be 7 values of \\+1 or -1"):
        MirrorPolicy(
            gym.spaces.Box(-1.0, 1.0, (7,), np.float32),
            gym.spaces.Box(-1.0, 1.0, (3,), np.float32),
            lambda _: 1e-3,
            obs_signs=[1.0] * 6,
            action_signs=[1.0] * 3,
        )


def test_the_statistics_count_every_batch_with_its_mirror():
    signs = np.array([1.0, -1.0, 1.0, -1.0])
    rms = MirrorRunningMeanStd(signs)
    rng = np.random.default_rng(0)
    data = rng.normal([1.0, 2.0, -3.0, 0.5], [1.0, 0.5, 2.0, 0.1], (500, 4))
    rms.update(data)
    both = np.concatenate([data, data * signs])
    np.testing.assert_allclose(rms.mean, both.mean(axis=0), atol=1e-6)
    np.testing.assert_allclose(rms.var, both.var(axis=0), rtol=1e-4)
    assert rms.mean[1] == pytest.approx(0.0, abs=1e-12) and rms.mean[0] == pytest.approx(
        1.0, abs=0.1
    )

    def norm(x):
        return (x - rms.mean) / np.sqrt(rms.var + 1e-8)

    np.testing.assert_allclose(norm(data * signs), norm(data) * signs, atol=1e-9)
    # loaded plain statistics become those of their data and its mirror
    from stable_baselines3.common.running_mean_std import RunningMeanStd

    plain = RunningMeanStd(shape=(4,))
    plain.update(data)
    mixed = MirrorRunningMeanStd.of(plain, signs)
    np.testing.assert_allclose(mixed.mean, rms.mean, atol=1e-6)
    np.testing.assert_allclose(mixed.var, rms.var, rtol=1e-3)
    assert isinstance(pickle.loads(pickle.dumps(rms.copy())), MirrorRunningMeanStd)


def test_mirror_true_trains_a_symmetric_policy_that_loads_back(tmp_path):
    from agents.evaluate import load_model
    from agents.run import RunDir
    from agents.train import train

    cfg = validate_config(tiny_config(mirror=True))
    assert train(cfg, tmp_path / "run", ["test"], progress=False) == 0
    model = load_model(RunDir(tmp_path / "run"), cfg)
    assert isinstance(model.policy, MirrorPolicy)
    with open(tmp_path / "run" / "vecnormalize.pkl", "rb") as fh:
        stats = pickle.load(fh).obs_rms
    assert isinstance(stats, MirrorRunningMeanStd)
    flipped = model.policy.obs_signs < 0
    assert np.all(stats.mean[flipped] == 0.0) and stats.count > 256
    obs = th.randn(8, model.policy.obs_signs.size)
    mean = model.policy.get_distribution(obs).distribution.mean
    mean_m = model.policy.get_distribution(
        obs * th.as_tensor(model.policy.obs_signs)
    ).distribution.mean
    th.testing.assert_close(mean_m, mean * th.as_tensor(model.policy.action_signs))
    from agents.report import write_report

    assert "| policy symmetry | mirror-symmetric" in write_report(tmp_path / "run").read_text()


@pytest.mark.parametrize(
    "change, message",
    [
        ({"algo": "SAC", "algo_kwargs": {}}, "needs PPO or A2C"),
        ({"algo_kwargs": {"use_sde": True}}, "use_sde off"),
        ({"mirror": "yes"}, "key 'mirror' must be a boolean"),
    ],
)
def test_a_bad_mirror_config_is_a_one_line_error(change, message):
    cfg = tiny_config(**{"mirror": True, **change})
    with pytest.raises(ConfigError, match=message) as err:
        validate_config(cfg)
    assert "\n" not in str(err.value)


def test_mirror_on_a_family_without_one_is_refused_before_training(tmp_path):
    from agents.train import train

    cfg = validate_config(tiny_config(mirror=True, env_kwargs={"shape": "joint", "n_segments": 4}))
    with pytest.raises(ConfigError, match=r"mirror: .*no declared mirror symmetry") as err:
        train(cfg, tmp_path / "run", ["test"], progress=False)
    assert "\n" not in str(err.value)
    assert not (tmp_path / "run" / "model.zip").exists()


def test_use_mirror_leaves_an_env_without_statistics_alone():
    class Plain:
        pass

    env = Plain()
    use_mirror(env, np.ones(3))
    assert not hasattr(env, "obs_rms")
