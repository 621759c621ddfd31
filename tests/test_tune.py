"""``snake tune``: the search space lands in the config; processes share one Optuna study."""

import subprocess
import sys

import optuna
import pytest
import yaml
from tiny import TINY

from agents.cli import main
from agents.config import apply_settings, default_config, validate_config
from agents.errors import ConfigError
from agents.run import RunDir
from agents.train import train
from agents.tune import SEARCH_SPACE, apply, base_point, sample, tune


def test_a_sampled_point_lands_in_the_algo_kwargs_and_validates():
    point = {
        "learning_rate": 5e-4,
        "n_steps": 1024,
        "batch_size": 64,
        "gamma": 0.98,
        "gae_lambda": 0.9,
        "ent_coef": 1e-4,
        "net_width": 32,
        "log_std_init": -0.5,
    }
    assert set(point) == set(SEARCH_SPACE)
    assert sample(optuna.trial.FixedTrial(point)) == point
    cfg = apply(validate_config(TINY), point)
    kw = cfg["algo_kwargs"]
    assert kw["learning_rate"] == 5e-4 and kw["n_steps"] == 1024 and kw["gamma"] == 0.98
    assert kw["policy_kwargs"]["net_arch"] == {"pi": [32, 32], "vf": [32, 32]}
    assert kw["policy_kwargs"]["log_std_init"] == -0.5
    assert cfg["env_kwargs"] == TINY["env_kwargs"]  # the rest is the base's


def test_random_points_stay_inside_the_documented_space():
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=0))
    for _ in range(20):
        point = sample(study.ask())
        for name, (kind, args) in SEARCH_SPACE.items():
            if kind == "cat":
                assert point[name] in args
            else:
                assert args[0] <= point[name] <= args[1]


def test_the_base_point_is_the_configs_own_values_brought_into_the_space():
    cfg = default_config()
    kw = cfg["algo_kwargs"]
    point = base_point(cfg)
    assert point["learning_rate"] == kw["learning_rate"] and point["n_steps"] == kw["n_steps"]
    assert point["gamma"] == kw["gamma"] and point["gae_lambda"] == kw["gae_lambda"]
    assert point["net_width"] == 64 and point["log_std_init"] == -2.0
    assert point["ent_coef"] == SEARCH_SPACE["ent_coef"][1][0]  # 0 is tried as the lowest
    # off-grid and missing values: nearest choice, clamped float, the algorithm's default
    odd = validate_config(
        {**TINY, "algo_kwargs": {"n_steps": 700, "learning_rate": "lin_0.01", "batch_size": 32}}
    )
    point = base_point(odd)
    assert point["n_steps"] == 512 and point["batch_size"] == 64
    assert point["learning_rate"] == SEARCH_SPACE["learning_rate"][1][1]
    assert point["gamma"] == 0.99 and point["net_width"] == 64 and point["log_std_init"] == 0.0
    assert sample(optuna.trial.FixedTrial(point)) == point  # a point of the space


def test_settings_set_dotted_keys_with_yaml_values():
    cfg = apply_settings(
        validate_config(TINY),
        ["env_kwargs.shape=bezier", "algo_kwargs.learning_rate=3e-4", "init_action=null"],
    )
    assert cfg["env_kwargs"]["shape"] == "bezier" and cfg["init_action"] is None
    assert cfg["algo_kwargs"]["learning_rate"] == 3e-4
    assert cfg["env_kwargs"]["n_segments"] == TINY["env_kwargs"]["n_segments"]
    for bad, message in (
        ("learning_rate", "expected KEY=VALUE"),
        ("=3", "expected KEY=VALUE"),
        ("algo_kwargs.gamma=[1", "is not YAML"),
        ("no_such_key=1", "no_such_key"),
    ):
        with pytest.raises(ConfigError, match=message):
            apply_settings(validate_config(TINY), [bad])


def test_a_bad_set_is_a_one_line_error_of_train_and_tune(tmp_path, capsys):
    base = tmp_path / "tiny.yaml"
    base.write_text(yaml.safe_dump(TINY), encoding="utf-8")
    for command in (["train", "--run-dir", str(tmp_path / "r")], ["tune", "--trials", "1"]):
        code = main([command[0], str(base), *command[1:], "--set", "algo_kwargs.gamma=[1"])
        err = capsys.readouterr().err.strip()
        assert code == 2 and "is not YAML" in err and len(err.splitlines()) == 1
    assert not (tmp_path / "r").exists()


def test_tune_refuses_what_it_cannot_search(tmp_path, capsys):
    sac = validate_config({**TINY, "algo": "SAC", "algo_kwargs": {}})
    with pytest.raises(ConfigError, match="searches PPO's hyperparameters"):
        tune(sac, tmp_path / "t", trials=1)
    base = tmp_path / "tiny.yaml"
    base.write_text(yaml.safe_dump(TINY), encoding="utf-8")
    code = main(["tune", str(base), "--trials", "1", "--storage", "nosuch://x"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and err.startswith("snake tune: error: --storage nosuch://x")
    assert len(err.splitlines()) == 1


def test_an_eval_hook_returning_false_stops_training_there(tmp_path):
    # the pruner's way to stop a trial: the hook sees every evaluation
    seen = []

    def hook(timesteps, returns):
        seen.append((timesteps, len(returns)))
        return False

    cfg = validate_config({**TINY, "total_timesteps": 1024})
    assert train(cfg, tmp_path / "run", ["test"], progress=False, on_eval=hook) == 0
    state = RunDir(tmp_path / "run").read_state()
    assert seen == [(128, 1)]
    assert state["num_timesteps"] < 1024 and state["stopped_by"] == "on_eval"


def test_two_processes_share_one_sqlite_study(tmp_path):
    base = tmp_path / "tiny.yaml"
    base.write_text(yaml.safe_dump({**TINY, "eval_freq": 0}), encoding="utf-8")
    url = f"sqlite:///{tmp_path / 'shared.db'}"
    cmd = [sys.executable, "-m", "agents", "tune", str(base), "--trials", "1"]
    cmd += ["--timesteps", "64", "--storage", url, "--study-name", "shared"]
    procs = [
        subprocess.Popen([*cmd, "--run-dir", str(tmp_path / f"p{i}")], stderr=subprocess.PIPE)
        for i in range(2)
    ]
    for p in procs:
        assert p.wait(timeout=600) == 0, p.stderr.read().decode()[-2000:]
    study = optuna.load_study(study_name="shared", storage=url)
    trials = study.trials
    assert len(trials) == 2 and all(t.state.name == "COMPLETE" for t in trials)
    assert len({t.user_attrs["host"] for t in trials}) == 2  # one trial from each process
    assert sorted(t.number for t in trials) == [0, 1]
    # the study's first trial is the base config itself, run by one of the processes
    (first,) = [t for t in trials if t.user_attrs.get("base")]
    assert first.number == 0
    tiny = validate_config({**TINY, "eval_freq": 0, "total_timesteps": 64})
    assert first.params == pytest.approx(base_point(tiny))
    for i in range(2):  # each process wrote the best of the study so far as a config
        best = yaml.safe_load((tmp_path / f"p{i}" / "best.yaml").read_text())
        assert validate_config(best)["algo"] == "PPO"


def test_a_process_joining_later_with_the_same_seed_draws_other_points(tmp_path):
    # a resumed tuning run passes the same --seed: its random trials must not repeat the first
    from agents.tune import open_study

    url = f"sqlite:///{tmp_path / 'resume.db'}"
    first = open_study(url, "resume", seed=0)
    drawn = [sample(first.ask()) for _ in range(2)]
    again = open_study(url, "resume", seed=0)
    assert sample(again.ask()) not in drawn
    fresh = open_study(f"sqlite:///{tmp_path / 'fresh.db'}", "fresh", seed=0)
    assert sample(fresh.ask()) == drawn[0]  # a new study with the seed is reproducible


def test_processes_starting_together_on_a_fresh_database_all_join_one_study(tmp_path):
    # the race CI hit: the loser of the table creation got IntegrityError on alembic_version
    url = f"sqlite:///{tmp_path / 'fresh.db'}"
    code = (
        "import sys; from agents.tune import open_study; "
        "s = open_study(sys.argv[1], 'race', seed=0); print(s.study_name)"
    )
    procs = [
        subprocess.Popen([sys.executable, "-c", code, url], stdout=subprocess.PIPE)
        for _ in range(4)
    ]
    outs = [p.communicate(timeout=120)[0].decode().strip() for p in procs]
    assert [p.returncode for p in procs] == [0] * 4 and outs == ["race"] * 4
    assert [s.study_name for s in optuna.get_all_study_summaries(url)] == ["race"]


def test_a_study_drawn_from_another_space_reports_it_and_is_not_joined(tmp_path, monkeypatch):
    # the record of an old study must give the space its trials came from, not today's
    import agents.tune as tune_module
    from agents.errors import SnakeCLIError
    from agents.tune import open_study, study_summary

    url = f"sqlite:///{tmp_path / 'old.db'}"
    old = dict(SEARCH_SPACE, log_std_init=("float", (-2.0, 0.0)))
    monkeypatch.setattr(tune_module, "SEARCH_SPACE", old)
    study = open_study(url, "old", seed=0)
    trial = study.ask()
    sample(trial)  # draws every parameter from the old space
    study.tell(trial, 1.0)
    monkeypatch.setattr(tune_module, "SEARCH_SPACE", SEARCH_SPACE)
    assert study_summary(study)["search_space"]["log_std_init"] == ["float", [-2.0, 0.0]]
    with pytest.raises(SnakeCLIError, match=r"another space \(log_std_init differ"):
        tune(validate_config(dict(TINY)), tmp_path / "run", trials=1, storage=url, study_name="old")
