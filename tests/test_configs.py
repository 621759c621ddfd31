"""Tests of the training configs: schema validation, shipped files, the rl_zoo3 file."""

from __future__ import annotations

import copy
import os
import re
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from agents import cli
from agents.config import (
    ALGO_NAMES,
    CONFIG_KEYS,
    DEFAULT_CONFIG,
    build_algo_kwargs,
    default_config,
    dump_config,
    load_config,
    validate_config,
    vecnormalize_kwargs,
)
from agents.errors import ConfigError

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"
SHIPPED = sorted(CONFIGS.glob("*.yaml")) + sorted(CONFIGS.glob("tuned/*.yaml"))


def _minimal() -> dict:
    return {"env_id": "snake_env:SnakeForward-v7", "algo": "PPO", "total_timesteps": 100}


def test_all_required_configs_are_shipped():
    names = {p.name for p in SHIPPED}
    assert {"forward_ppo.yaml", "forward_sac.yaml", "forward_joint_ppo.yaml", "goal_ppo.yaml"} <= (
        names
    )


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_config_validates(path):
    cfg = load_config(path)
    assert cfg["algo"] in ALGO_NAMES
    assert cfg["env_id"].startswith("snake_env:")
    assert set(cfg) == set(CONFIG_KEYS)
    # Every top-level key is written explicitly in the shipped files (nothing hidden), but for
    # eval_env_kwargs where a config evaluates on its training env (the default, {}),
    # init_model where it starts from no trained agent, init_std where log_std_init sets
    # the exploration (both default null) and mirror where the policy is MlpPolicy (false).
    raw = yaml.safe_load(path.read_text())
    optional = {"baseline"} | ({"eval_env_kwargs"} if not cfg["eval_env_kwargs"] else set())
    optional |= {"init_model"} if cfg["init_model"] is None else set()
    optional |= {"init_std"} if cfg["init_std"] is None else set()
    optional |= {"mirror"} if not cfg["mirror"] else set()
    assert set(raw) - optional == set(CONFIG_KEYS) - optional


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_config_builds_its_env(path):
    import snake_env

    cfg = load_config(path)
    assert cfg["env_id"].split(":", 1)[1] in snake_env.ENV_IDS
    assert cfg["env_kwargs"]["shape"] in snake_env.SHAPES
    env = gym.make(cfg["env_id"], **cfg["env_kwargs"])
    try:
        assert isinstance(env.action_space, gym.spaces.Box)
        assert env.action_space.dtype == np.float32
        if cfg["env_kwargs"]["shape"] == "joint":
            assert env.action_space.shape == (2 * (cfg["env_kwargs"]["n_segments"] - 1),)
        obs, _ = env.reset(seed=0)
        assert env.observation_space.contains(obs)
    finally:
        env.close()


def test_embedded_default_equals_forward_ppo_yaml():
    assert load_config(CONFIGS / "forward_ppo.yaml") == default_config()
    # The raw embedded dict is the file's content, not just equal after filling defaults.
    assert yaml.safe_load((CONFIGS / "forward_ppo.yaml").read_text()) == DEFAULT_CONFIG


def test_defaults_are_filled_and_algo_is_normalized():
    cfg = validate_config({**_minimal(), "algo": "ppo"})
    assert cfg["algo"] == "PPO"
    assert cfg["n_envs"] == 1
    assert cfg["policy"] == "MlpPolicy"
    assert cfg["normalize"] is False
    assert cfg["baseline"]["budget"] >= 2
    assert set(cfg) == set(CONFIG_KEYS)


def test_dump_then_load_round_trips(tmp_path):
    for path in SHIPPED:
        cfg = load_config(path)
        out = tmp_path / path.name
        out.write_text(dump_config(cfg))
        assert load_config(out) == cfg


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"foo": 1}, "unknown key 'foo'"),
        ({"n_envs": "two"}, "key 'n_envs' must be an integer >= 1"),
        ({"n_envs": True}, "key 'n_envs'"),
        ({"n_envs": 0}, "key 'n_envs'"),
        ({"total_timesteps": 1.5}, "key 'total_timesteps'"),
        ({"seed": -1}, "key 'seed'"),
        ({"env_kwargs": [1, 2]}, "key 'env_kwargs' must be a mapping"),
        ({"algo": "DQNX"}, "key 'algo' names an unknown algorithm 'DQNX'"),
        ({"algo": 3}, "key 'algo' must be a string"),
        ({"policy": "Transformer"}, "key 'policy'"),
        ({"normalize": "yes"}, "key 'normalize'"),
        ({"normalize": {"norm_obss": True}}, "unknown key 'normalize.norm_obss'"),
        ({"normalize": {"clip_obs": -1}}, "key 'normalize.clip_obs'"),
        ({"device": "tpu"}, "key 'device'"),
        ({"eval_freq": -5}, "key 'eval_freq'"),
        ({"baseline": {"budjet": 3}}, "unknown key 'baseline.budjet'"),
        ({"baseline": {"budget": 1}}, "key 'baseline.budget'"),
        ({"baseline": {"sigma0": 0}}, "key 'baseline.sigma0'"),
        ({"algo_kwargs": {"n_stepz": 64}}, "unknown key 'algo_kwargs.n_stepz' for PPO"),
        ({"algo_kwargs": {"n_steps": "64"}}, "key 'algo_kwargs.n_steps' must be an integer"),
        ({"algo_kwargs": {"gamma": "high"}}, "key 'algo_kwargs.gamma' must be a number"),
        ({"algo_kwargs": {"normalize_advantage": 1}}, "'algo_kwargs.normalize_advantage'"),
        ({"algo_kwargs": {"learning_rate": "fast"}}, "key 'algo_kwargs.learning_rate'"),
        ({"algo_kwargs": {"seed": 3}}, "'algo_kwargs.seed' is not allowed"),
        ({"algo_kwargs": {"tensorboard_log": "x"}}, "'algo_kwargs.tensorboard_log' is not"),
        (
            {"algo_kwargs": {"policy_kwargs": {"net_arc": [64]}}},
            "unknown key 'algo_kwargs.policy_kwargs.net_arc'",
        ),
        (
            {"algo_kwargs": {"policy_kwargs": {"net_arch": [64, "x"]}}},
            "key 'algo_kwargs.policy_kwargs.net_arch'",
        ),
        (
            {"algo_kwargs": {"policy_kwargs": {"activation_fn": "swish2"}}},
            "key 'algo_kwargs.policy_kwargs.activation_fn'",
        ),
        (
            {"algo_kwargs": {"policy_kwargs": {"optimizer_class": "Adam"}}},
            "key 'algo_kwargs.policy_kwargs.optimizer_class'",
        ),
    ],
)
def test_invalid_config_names_the_key(change, expected):
    raw = {**_minimal(), **change}
    with pytest.raises(ConfigError) as info:
        validate_config(raw, source="cfg.yaml")
    message = str(info.value)
    assert expected in message
    assert message.startswith("cfg.yaml: ")
    assert "\n" not in message


@pytest.mark.parametrize("key", ["env_id", "algo", "total_timesteps"])
def test_missing_required_key(key):
    raw = _minimal()
    del raw[key]
    with pytest.raises(ConfigError, match=f"missing required key '{key}'"):
        validate_config(raw)


def test_off_policy_kwargs_are_checked_against_their_algorithm():
    sac = validate_config(
        {
            **_minimal(),
            "algo": "SAC",
            "algo_kwargs": {"train_freq": [1, "episode"], "ent_coef": "auto_0.1", "tau": 0.01},
        }
    )
    assert sac["algo_kwargs"]["train_freq"] == [1, "episode"]
    with pytest.raises(ConfigError, match=re.escape("'algo_kwargs.n_epochs' for SAC")):
        validate_config({**_minimal(), "algo": "SAC", "algo_kwargs": {"n_epochs": 8}})
    with pytest.raises(ConfigError, match=re.escape("algo_kwargs.train_freq")):
        validate_config({**_minimal(), "algo": "TD3", "algo_kwargs": {"train_freq": [1, "x"]}})
    with pytest.raises(ConfigError, match=re.escape("algo_kwargs.action_noise.type")):
        validate_config(
            {**_minimal(), "algo": "TD3", "algo_kwargs": {"action_noise": {"type": "pink"}}}
        )


def test_build_algo_kwargs_converts_plain_yaml_to_sb3_objects():
    import torch.nn as nn
    from stable_baselines3.common.noise import NormalActionNoise

    cfg = validate_config(
        {
            **_minimal(),
            "algo": "TD3",
            "algo_kwargs": {
                "learning_rate": "lin_0.001",
                "train_freq": [2, "step"],
                "action_noise": {"type": "normal", "sigma": 0.2},
                "policy_kwargs": {"net_arch": [32, 32], "activation_fn": "relu"},
            },
        }
    )
    kwargs = build_algo_kwargs(cfg, action_dim=3)
    assert kwargs["learning_rate"](1.0) == pytest.approx(0.001)
    assert kwargs["learning_rate"](0.0) == pytest.approx(0.0)
    assert kwargs["train_freq"] == (2, "step")
    assert isinstance(kwargs["action_noise"], NormalActionNoise)
    assert kwargs["action_noise"]().shape == (3,)
    assert kwargs["policy_kwargs"] == {"net_arch": [32, 32], "activation_fn": nn.ReLU}
    # The config itself stays plain YAML.
    assert cfg["algo_kwargs"]["policy_kwargs"]["activation_fn"] == "relu"


def test_vecnormalize_kwargs_uses_the_algorithm_gamma():
    assert vecnormalize_kwargs(validate_config(_minimal())) is None
    on = validate_config({**_minimal(), "normalize": True, "algo_kwargs": {"gamma": 0.95}})
    assert vecnormalize_kwargs(on) == {"gamma": 0.95}
    custom = validate_config({**_minimal(), "normalize": {"norm_reward": False}})
    assert vecnormalize_kwargs(custom) == {"norm_reward": False, "gamma": 0.99}


def test_yaml_is_read_with_safe_load_only(tmp_path):
    marker = tmp_path / "pwned"
    path = tmp_path / "evil.yaml"
    path.write_text(f'env_id: !!python/object/apply:os.system ["touch {marker}"]\n')
    with pytest.raises(ConfigError, match="invalid YAML"):
        load_config(path)
    assert not marker.exists()


def test_load_config_file_errors(tmp_path):
    with pytest.raises(ConfigError, match="config file not found"):
        load_config(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("env_id: [unclosed\n")
    with pytest.raises(ConfigError, match=r"invalid YAML \(line"):
        load_config(bad)
    scalar = tmp_path / "scalar.yaml"
    scalar.write_text("42\n")
    with pytest.raises(ConfigError, match="top level must be a mapping"):
        load_config(scalar)


def test_cli_reports_a_bad_config_in_one_line_with_exit_2(tmp_path, capsys):
    path = tmp_path / "typo.yaml"
    cfg = copy.deepcopy(DEFAULT_CONFIG)
    cfg["algo_kwargs"]["n_stepz"] = 64
    path.write_text(yaml.safe_dump(cfg))
    code = cli.main(["train", str(path), "--run-dir", str(tmp_path / "run"), "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1
    assert "algo_kwargs.n_stepz" in err
    assert "Traceback" not in err
    assert not (tmp_path / "run").exists()


_VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-5, 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
    st.lists(st.integers(-3, 300), max_size=3),
    st.dictionaries(st.text(max_size=6), st.integers(), max_size=2),
)


@settings(max_examples=150, deadline=None)
@given(key=st.sampled_from([*CONFIG_KEYS, "bogus"]), value=_VALUES)
def test_validation_accepts_or_names_the_key(key, value):
    raw = {**_minimal(), key: value}
    try:
        cfg = validate_config(raw)
    except ConfigError as exc:
        assert key in str(exc) or (key == "algo" and "algorithm" in str(exc))
        assert "\n" not in str(exc)
    else:
        assert set(cfg) == set(CONFIG_KEYS)
        assert validate_config(yaml.safe_load(dump_config(cfg))) == cfg


# ---------------------------------------------------------------- rl_zoo3 ----------------

ZOO_FILE = CONFIGS / "rl_zoo3" / "ppo.yml"
_ZOO_ONLY_KEYS = {"env_kwargs", "normalize", "n_envs", "n_timesteps", "policy"}


def test_rl_zoo3_file_is_keyed_by_env_id_and_uses_ppo_hyperparameters():
    from stable_baselines3 import PPO

    import snake_env

    data = yaml.safe_load(ZOO_FILE.read_text())
    assert (
        set(data)
        == set(snake_env.ENV_IDS)
        == {"SnakeForward-v7", "SnakeGoal-v7", "SnakePath-v7", "SnakePole-v7", "SnakeSlope-v7"}
    )
    ppo_keys = set(PPO.__init__.__code__.co_varnames)
    for env_id, hyper in data.items():
        assert set(hyper) - _ZOO_ONLY_KEYS <= ppo_keys, env_id
        assert hyper["policy"] == "MlpPolicy"
        assert hyper["env_kwargs"]["shape"] in snake_env.SHAPES
    # The zoo entry mirrors the snake config of the same task.
    forward = load_config(CONFIGS / "forward_ppo.yaml")
    zoo = data["SnakeForward-v7"]
    assert zoo["env_kwargs"] == forward["env_kwargs"]
    assert zoo["n_envs"] == forward["n_envs"]
    assert int(zoo["n_timesteps"]) == forward["total_timesteps"]
    keys = (
        "n_steps",
        "batch_size",
        "n_epochs",
        "learning_rate",
        "gamma",
        "gae_lambda",
        "clip_range",
    )
    for key in keys:
        assert zoo[key] == forward["algo_kwargs"][key], key
    assert zoo["normalize"] == forward["normalize"]
    policy_kwargs = dict(forward["algo_kwargs"]["policy_kwargs"])
    assert policy_kwargs.pop("activation_fn") == "tanh"  # PPO's default, which the zoo keeps
    assert zoo["policy_kwargs"] == policy_kwargs


@pytest.mark.slow
def test_rl_zoo3_trains_with_the_shipped_file(tmp_path):
    pytest.importorskip("rl_zoo3", reason="rl_zoo3 is the optional 'zoo' extra")
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
    }
    cmd = [
        sys.executable, "-m", "rl_zoo3.train", "--algo", "ppo", "--env", "SnakeForward-v7",
        "--gym-packages", "snake_env", "--conf-file", str(ZOO_FILE), "-n", "256",
        "-f", str(tmp_path), "--eval-freq", "-1", "--seed", "0", "--vec-env", "dummy",
    ]  # fmt: skip
    proc = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    models = list(tmp_path.glob("ppo/SnakeForward-v7_*/SnakeForward-v7.zip"))
    assert len(models) == 1
    from stable_baselines3 import PPO

    model = PPO.load(models[0], device="cpu")
    assert model.num_timesteps >= 256
    # normalize: true in the file, so the zoo saved VecNormalize statistics next to the model.
    assert (models[0].parent / "SnakeForward-v7" / "vecnormalize.pkl").is_file()


def test_eval_env_kwargs_set_what_the_evaluation_envs_do_differently():
    """The periodic and final evaluations build the training env with these on top."""
    from agents.evaluate import eval_env_kwargs
    from agents.train import _make_eval_env

    raw = {
        **copy.deepcopy(DEFAULT_CONFIG),
        "env_id": "snake_env:SnakePath-v7",
        "env_kwargs": {"shape": "serpenoid", "n_segments": 4, "end_off_corridor": True},
        "eval_env_kwargs": {"end_off_corridor": False},
    }
    cfg = validate_config(raw)
    assert eval_env_kwargs(cfg, None, None) == {
        "shape": "serpenoid",
        "n_segments": 4,
        "end_off_corridor": False,
    }
    env = _make_eval_env(cfg, seed=0)
    try:
        assert env.get_attr("task")[0].end_off_corridor is False
    finally:
        env.close()
    assert validate_config(copy.deepcopy(DEFAULT_CONFIG))["eval_env_kwargs"] == {}
    with pytest.raises(ConfigError, match="eval_env_kwargs"):
        validate_config({**copy.deepcopy(DEFAULT_CONFIG), "eval_env_kwargs": [1, 2]})
