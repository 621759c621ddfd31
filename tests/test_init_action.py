"""``init_action``: a training run starts its policy at a given gait (warm start)."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from tiny import tiny_config

import snake_env  # noqa: F401  (registers the ids)
from agents.config import (
    DEFAULT_CONFIG,
    algo_class,
    build_algo_kwargs,
    load_config,
    resolve_init_action,
    resolve_init_std,
    validate_config,
)
from agents.errors import ConfigError
from agents.train import apply_init_action, apply_init_std

ROOT = Path(__file__).resolve().parents[1]
GAIT = ROOT / "benchmarks" / "results" / "scripted" / "forward_serpenoid.json"
START = [0.5, -0.25, 0.1, 0.75]


def _model(cfg: dict):
    cfg = validate_config(cfg)
    env = gym.make(cfg["env_id"], **cfg["env_kwargs"])
    kwargs = build_algo_kwargs(cfg, 4)
    return algo_class(cfg["algo"])(cfg["policy"], env, seed=0, **kwargs), env, cfg


def test_the_default_config_starts_at_the_committed_scripted_gait():
    tuned = json.loads(GAIT.read_text())["tuned_action"]
    assert np.array_equal(
        np.float32(DEFAULT_CONFIG["init_action"]), np.asarray(tuned, dtype=np.float32)
    )


@pytest.mark.parametrize("name", ["forward_ppo.yaml", "path_ppo.yaml"])
def test_shipped_warm_starts_are_the_committed_scripted_gait(name):
    """The configs copy the gait's action; a re-tuned gait must be copied into each."""
    cfg = load_config(ROOT / "configs" / name)
    tuned = json.loads(GAIT.read_text())["tuned_action"]
    assert np.array_equal(np.float32(cfg["init_action"]), np.asarray(tuned, dtype=np.float32))


@pytest.mark.parametrize("family", ["serpenoid", "sidewinding", "rolling", "bezier", "modes"])
def test_each_tuned_config_starts_at_its_familys_committed_scripted_gait(family):
    """configs/tuned/<family>.yaml copies the scripted sweep's gait (families_tuned's start)."""
    from agents.scripted import scripted_gait

    cfg = load_config(ROOT / "configs" / "tuned" / f"{family}.yaml")
    assert cfg["env_kwargs"]["shape"] == family
    expected = np.asarray(scripted_gait(family), dtype=np.float32)
    assert np.array_equal(np.float32(cfg["init_action"]), expected)


@pytest.mark.parametrize(
    "algo, algo_kwargs",
    [
        ("PPO", {"n_steps": 64, "batch_size": 32, "policy_kwargs": {"net_arch": [16, 16]}}),
        ("SAC", {"learning_starts": 0, "policy_kwargs": {"net_arch": [16, 16]}}),
        ("TD3", {"learning_starts": 0, "policy_kwargs": {"net_arch": [16, 16]}}),
    ],
)
def test_a_new_policy_acts_at_init_action_whatever_it_observes(algo, algo_kwargs):
    cfg = tiny_config(algo=algo, algo_kwargs=algo_kwargs, normalize=False, init_action=START)
    model, env, cfg = _model(cfg)
    before = [model.predict(env.observation_space.sample(), deterministic=True)[0]]
    apply_init_action(model, resolve_init_action(cfg, env.action_space))
    for seed in range(5):
        obs, _ = env.reset(seed=seed)
        action, _ = model.predict(obs, deterministic=True)
        assert action == pytest.approx(START, abs=0.05)
    assert before[0] != pytest.approx(START, abs=0.05)
    if algo == "TD3":  # the target actor starts as the actor
        obs = model.policy.obs_to_tensor(obs)[0]
        assert model.actor_target(obs).tolist() == model.actor(obs).tolist()
    env.close()


def test_init_action_reads_a_snake_baseline_json(tmp_path):
    path = tmp_path / "gait.json"
    path.write_text(json.dumps({"tuned_action": START}))
    cfg = validate_config(tiny_config(init_action=str(path)))
    space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
    assert resolve_init_action(cfg, space).tolist() == pytest.approx(START)
    assert resolve_init_action(validate_config(tiny_config()), space) is None


@pytest.mark.parametrize(
    "value, message",
    [
        ([0.1, 0.2], "has 2 values but the action space"),
        ("missing.json", "cannot read"),
        ("nokey.json", "has no 'tuned_action' list"),
    ],
)
def test_a_bad_init_action_is_a_one_line_error_before_training(tmp_path, value, message):
    (tmp_path / "nokey.json").write_text(json.dumps({"returns": [1.0]}))
    if isinstance(value, str):
        value = str(tmp_path / value)
    cfg = validate_config(tiny_config(init_action=value))
    space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
    with pytest.raises(ConfigError, match=message) as err:
        resolve_init_action(cfg, space)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("value", [[1.5, 0.0, 0.0, 0.0], [], "", {"a": 1}, ["x"]])
def test_the_config_check_rejects_init_actions_outside_the_box_or_of_wrong_type(value):
    with pytest.raises(ConfigError, match="init_action"):
        validate_config(tiny_config(init_action=value))


def test_snake_train_init_action_flag_sets_or_clears_the_start(tmp_path, capsys):
    import yaml

    from agents.cli import main

    gait = tmp_path / "gait.json"
    gait.write_text(json.dumps({"tuned_action": START}))
    config = tmp_path / "c.yaml"
    config.write_text(yaml.safe_dump(tiny_config(init_action=[0.0, 0.0, 0.0, 0.5])))
    common = ["train", str(config), "--timesteps", "64", "--no-progress", "--overwrite"]
    for flag, expected in ((str(gait), str(gait)), ("none", None)):
        run = tmp_path / "run"
        assert main([*common, "--run-dir", str(run), "--init-action", flag]) == 0
        saved = yaml.safe_load((run / "config.yaml").read_text())
        assert saved["init_action"] == expected
    # a gait of the wrong size is one line before training; --resume keeps its saved start
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"tuned_action": [0.1, 0.2]}))
    capsys.readouterr()
    assert main([*common, "--run-dir", str(tmp_path / "b"), "--init-action", str(bad)]) != 0
    err = capsys.readouterr().err.strip()
    assert "init_action" in err and "\n" not in err
    assert main(["train", "--resume", str(tmp_path / "run"), "--init-action", "none"]) != 0
    assert "--init-action cannot be given" in capsys.readouterr().err


def test_critic_warmup_trains_only_the_value_function_first(tmp_path):
    import torch

    from agents.evaluate import load_model
    from agents.run import RunDir
    from agents.train import train

    def params(cfg, steps, warmup):
        cfg = validate_config(tiny_config(init_action=START, critic_warmup=warmup,
                                          total_timesteps=steps))  # fmt: skip
        run = tmp_path / f"s{steps}w{warmup}"
        assert train(cfg, run, ["test"], progress=False) == 0
        p = load_model(RunDir(run), cfg).policy
        actor = [*p.mlp_extractor.policy_net.parameters(), *p.action_net.parameters(), p.log_std]
        critic = [*p.mlp_extractor.value_net.parameters(), *p.value_net.parameters()]
        return [a.detach() for a in actor], [c.detach() for c in critic]

    short, long, plain = params(None, 128, 256), params(None, 256, 256), params(None, 256, 0)

    def same(a, b):
        return all(torch.equal(x, y) for x, y in zip(a, b, strict=True))

    # the same initial weights (same seed): while warming up the actor stays as it started
    assert same(short[0], long[0]) and not same(short[1], long[1])  # the critic learned on
    assert not same(long[0], plain[0])  # without the warm-up the actor moves
    with pytest.raises(ConfigError, match="critic_warmup"):
        validate_config(tiny_config(algo="SAC", algo_kwargs={}, critic_warmup=64))


def test_init_model_starts_a_new_run_from_a_trained_agent(tmp_path):
    """``init_model``: a new run (its own config, e.g. another reward) starts with the weights and
    the VecNormalize statistics of a trained one; ``{seed}`` picks the seed's own run."""
    import pickle

    import torch

    from agents.evaluate import load_model
    from agents.run import RunDir, resolve_init_model
    from agents.train import train

    first = validate_config(tiny_config(total_timesteps=128))
    assert train(first, tmp_path / "src_3", ["test"], progress=False) == 0
    trained = load_model(RunDir(tmp_path / "src_3"), first).policy.state_dict()
    cfg = validate_config(
        tiny_config(
            total_timesteps=64,
            init_model=str(tmp_path / "src_{seed}"),
            algo_kwargs={**first["algo_kwargs"], "learning_rate": 0.0},
        )
    )
    source = resolve_init_model(cfg)
    assert source.model == tmp_path / "src_3" / "model.zip" and source.vecnormalize is not None
    assert train(cfg, tmp_path / "next", ["test"], progress=False) == 0
    # learning rate 0: the weights are the trained run's, unchanged by the new run's updates
    started = load_model(RunDir(tmp_path / "next"), cfg).policy.state_dict()
    assert all(torch.equal(trained[k], started[k]) for k in trained)
    with open(tmp_path / "src_3" / "vecnormalize.pkl", "rb") as f:
        before = pickle.load(f).obs_rms.count
    with open(tmp_path / "next" / "vecnormalize.pkl", "rb") as f:
        assert pickle.load(f).obs_rms.count > before  # continued, not restarted
    state = json.loads((tmp_path / "next" / "state.json").read_text())
    assert state["init_model"] == str(source.model)


@pytest.mark.parametrize(
    "overrides, message",
    [
        ({"init_model": "missing_run"}, "neither a run folder nor a model .zip"),
        ({"init_model": "empty"}, "holds no saved model"),
        ({"init_model": "r_{seed}", "seed": None}, "uses {seed} but the config's seed is null"),
    ],
)
def test_a_bad_init_model_is_a_one_line_error(tmp_path, overrides, message):
    from agents.run import resolve_init_model

    (tmp_path / "empty").mkdir()
    overrides = {**overrides, "init_model": str(tmp_path / overrides["init_model"])}
    cfg = validate_config(tiny_config(**overrides))
    with pytest.raises(ConfigError, match=message) as err:
        resolve_init_model(cfg)
    assert "\n" not in str(err.value)
    with pytest.raises(ConfigError, match="'init_model' and 'init_action'"):
        validate_config(tiny_config(init_model="a_run", init_action=START))


def test_init_model_of_another_architecture_is_refused_before_training(tmp_path):
    from agents.train import train

    first = validate_config(tiny_config(total_timesteps=64))
    assert train(first, tmp_path / "src", ["test"], progress=False) == 0
    wide = {**first["algo_kwargs"], "policy_kwargs": {"net_arch": [32, 32]}}
    cfg = validate_config(
        tiny_config(total_timesteps=64, init_model=str(tmp_path / "src"), algo_kwargs=wide)
    )
    with pytest.raises(ConfigError, match="does not fit PPO") as err:
        train(cfg, tmp_path / "next", ["test"], progress=False)
    assert "\n" not in str(err.value)


def test_init_action_none_on_the_command_line_makes_way_for_a_set_init_model(tmp_path):
    import yaml

    from agents import cli
    from agents.train import train

    first = validate_config(tiny_config(total_timesteps=64))
    assert train(first, tmp_path / "src", ["test"], progress=False) == 0
    config = tmp_path / "start.yaml"
    config.write_text(yaml.safe_dump(tiny_config(total_timesteps=64, init_action=START)))
    args = ["train", str(config), "--run-dir", str(tmp_path / "next"), "--no-progress"]
    args += ["--init-action", "none", "--set", f"init_model={tmp_path / 'src'}"]
    assert cli.main(args) == 0
    state = json.loads((tmp_path / "next" / "state.json").read_text())
    assert state["init_model"] == str(tmp_path / "src" / "model.zip")


def test_init_std_sets_the_exploration_std_per_action_dimension():
    std = [0.1, 0.1, 0.5, 0.1]
    cfg = tiny_config(algo_kwargs={"n_steps": 64, "batch_size": 32}, normalize=False, init_std=std)
    model, env, cfg = _model(cfg)
    apply_init_std(model, resolve_init_std(cfg, env.action_space))
    obs = model.policy.obs_to_tensor(env.observation_space.sample())[0]
    got = model.policy.get_distribution(obs).distribution.stddev[0].tolist()
    assert got == pytest.approx(std, rel=1e-5)
    samples = np.array([model.predict(obs.numpy(), deterministic=False)[0] for _ in range(400)])
    spread = samples.reshape(400, -1).std(axis=0)
    assert spread[2] > 3 * spread[0]  # the wide dimension explores wider
    env.close()


@pytest.mark.parametrize(
    "change, message",
    [
        ({"init_std": [0.1, 0.2]}, "init_std has 2 values but the action space"),
        ({"init_std": [0.1, 0.0, 0.1, 0.1]}, "init_std.*numbers > 0"),
        ({"init_std": [0.1] * 4, "algo": "SAC", "algo_kwargs": {}}, "needs PPO or A2C"),
        ({"init_std": [0.1] * 4, "algo_kwargs": {"use_sde": True}}, "use_sde off"),
    ],
)
def test_a_bad_init_std_is_a_one_line_error_before_training(change, message):
    space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
    with pytest.raises(ConfigError, match=message) as err:
        resolve_init_std(validate_config(tiny_config(**change)), space)
    assert "\n" not in str(err.value)
