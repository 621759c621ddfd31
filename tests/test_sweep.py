"""``snake sweep``: sweep files are checked before anything runs; trials run on local Ray."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from tiny import TINY

from agents.cli import main
from agents.errors import ConfigError
from agents.sweep import load_sweep, run_trial, set_dotted, trial_name, trial_rows


def write_sweep(tmp_path: Path, **fields) -> Path:
    base = tmp_path / "tiny.yaml"
    base.write_text(yaml.safe_dump(TINY), encoding="utf-8")
    sweep = {"name": "tiny", "base": str(base), "grid": {"seed": [0, 1]}, "episodes": 2}
    sweep.update(fields)
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(sweep, sort_keys=False), encoding="utf-8")
    return path


def test_a_grid_becomes_one_validated_config_per_point(tmp_path):
    path = write_sweep(
        tmp_path,
        grid={"seed": [0, 1], "env_kwargs.shape": ["serpenoid", "rolling"]},
        overrides={"total_timesteps": 512, "algo_kwargs.learning_rate": 0.002},
    )
    sweep = load_sweep(path)
    assert [t.name for t in sweep.trials] == [
        "000_seed=0_shape=serpenoid",
        "001_seed=0_shape=rolling",
        "002_seed=1_shape=serpenoid",
        "003_seed=1_shape=rolling",
    ]
    cfg = sweep.trials[3].config
    assert cfg["seed"] == 1 and cfg["env_kwargs"]["shape"] == "rolling"
    assert cfg["env_kwargs"]["n_segments"] == 4  # from the base
    assert cfg["total_timesteps"] == 512 and cfg["algo_kwargs"]["learning_rate"] == 0.002
    # a trial is one process on one CPU
    assert cfg["vec_env"] == "dummy" and cfg["torch_threads"] == 1
    assert sweep.trials[0].config["env_kwargs"]["shape"] == "serpenoid"  # no shared state


def test_a_case_axis_sets_several_keys_together(tmp_path):
    # each family starts at its own gait: a case sets the shape and the init_action together
    gait = tmp_path / "gait.json"
    gait.write_text(json.dumps({"tuned_action": [0.1, 0.2, 0.3, 0.4, 0.5]}), encoding="utf-8")
    cases = [
        {"env_kwargs.shape": "serpenoid", "init_action": [0.0, 0.0, 0.0, 0.5]},
        {"env_kwargs.shape": "sidewinding", "init_action": str(gait)},
    ]
    sweep = load_sweep(write_sweep(tmp_path, grid={"seed": [0, 1], "family": cases}))
    assert [t.name for t in sweep.trials] == [
        "000_seed=0_family=serpenoid",
        "001_seed=0_family=sidewinding",
        "002_seed=1_family=serpenoid",
        "003_seed=1_family=sidewinding",
    ]
    side = sweep.trials[3]
    assert side.values == {"seed": 1, "env_kwargs.shape": "sidewinding", "init_action": str(gait)}
    assert side.config["env_kwargs"]["shape"] == "sidewinding" and side.config["seed"] == 1
    # a gait file is read once, here: the trial's config holds the action (float32 values)
    assert side.config["init_action"] == pytest.approx([0.1, 0.2, 0.3, 0.4, 0.5])
    assert sweep.trials[0].config["init_action"] == [0.0, 0.0, 0.0, 0.5]
    # rows carry every key a case set, and the manifest the cases as written
    rows = trial_rows(sweep, tmp_path / "storage")
    assert rows[1]["env_kwargs.shape"] == "sidewinding" and rows[1]["init_action"] == str(gait)
    assert sweep.grid["family"] == cases


def test_a_case_may_name_its_own_base_config(tmp_path):
    # each family from its tuned config: the case's base, then its keys and the overrides
    tuned = tmp_path / "tuned.yaml"
    tuned_cfg = {**TINY, "algo_kwargs": {**TINY["algo_kwargs"], "learning_rate": 0.0007}}
    tuned.write_text(yaml.safe_dump(tuned_cfg), encoding="utf-8")
    cases = [
        {"env_kwargs.shape": "serpenoid"},
        {"env_kwargs.shape": "rolling", "base": str(tuned)},
    ]
    sweep = load_sweep(
        write_sweep(tmp_path, grid={"family": cases}, overrides={"total_timesteps": 512})
    )
    plain, own = (t.config for t in sweep.trials)
    assert [t.name for t in sweep.trials] == ["000_family=serpenoid", "001_family=rolling"]
    assert own["algo_kwargs"]["learning_rate"] == 0.0007 and own["total_timesteps"] == 512
    assert own["env_kwargs"]["shape"] == "rolling"
    assert "learning_rate" not in plain["algo_kwargs"] and plain["total_timesteps"] == 512
    assert sweep.trials[1].values["base"] == str(tuned)  # the row says which config it was
    missing = write_sweep(tmp_path, grid={"family": [{"base": str(tmp_path / "no.yaml")}]})
    with pytest.raises(ConfigError, match="config file not found"):
        load_sweep(missing)
    with pytest.raises(ConfigError, match="'base' is the sweep's own key"):
        load_sweep(write_sweep(tmp_path, overrides={"base": str(tuned)}))


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"colour": "red"}, "unknown key 'colour'"),
        ({"name": "a/b"}, "'name' must be a folder name"),
        ({"grid": {"seed": []}}, "grid key 'seed' must have a non-empty list"),
        ({"grid": {"seed": [0]}, "overrides": {"seed": 1}}, "both in 'grid' and in 'overrides'"),
        ({"grid": {"seed": [0, -1]}}, "trial 001_seed=-1: key 'seed' must be"),
        ({"grid": {"total_timesteps.x": [1]}}, "'total_timesteps' is not a mapping"),
        ({"run": "play"}, "'run' must be one of train, baseline"),
        ({"transfer": {"n_segments": [1]}}, "'transfer' must be {n_segments: [list"),
        ({"transfer": [5, 12]}, "'transfer' must be {n_segments: [list"),
        ({"transfer": 5}, "'transfer' must be {n_segments: [list"),
        ({"transfer": {"n_segments": [5], "seeds": 2}}, "'transfer' must be {n_segments: [list"),
        ({"run": "baseline", "transfer": {"n_segments": [5]}}, "run 'baseline' has none"),
        (
            {"run": "baseline", "grid": {"env_kwargs.shape": ["serpenoid", "joint"]}},
            "trial 001_shape=joint: no scripted baseline for shape 'joint'",
        ),
        ({"grid": {"env_kwargs.shape": ["nope"]}}, "trial 000_shape=nope"),
        ({"grid": {"algo_kwargs.n_stepz": [8]}}, "n_stepz"),
        ({"episodes": 0}, "'episodes' must be an integer >= 1"),
        ({"eval_seed": -1}, "'eval_seed' must be an integer >= 0"),
        ({"eval_seed": True}, "'eval_seed' must be an integer >= 0"),
        ({"run": "baseline", "eval_seed": 10000}, "'eval_seed' seeds trained policies"),
        ({"grid": {"start": [{"seed": 0}, 5]}}, "grid key 'start' mixes mappings (cases)"),
        ({"grid": {"start": [{}]}}, "every case must map config keys to values"),
        ({"grid": {"seed": [0], "start": [{"seed": 1}]}}, "'seed' is set by grid keys"),
        (
            {"grid": {"start": [{"seed": 1}]}, "overrides": {"seed": 2}},
            "'seed' is both in 'grid' and in 'overrides'",
        ),
        (  # a serpenoid warm start does not fit sidewinding's five parameters
            {
                "grid": {"env_kwargs.shape": ["serpenoid", "sidewinding"]},
                "overrides": {"init_action": [0.0, 0.0, 0.0, 0.5]},
            },
            "trial 001_shape=sidewinding: init_action has 4 values",
        ),
    ],
)
def test_a_bad_sweep_file_is_one_line_error_before_anything_runs(tmp_path, fields, message):
    path = write_sweep(tmp_path, **fields)
    with pytest.raises(ConfigError) as err:
        load_sweep(path)
    assert message in str(err.value)
    assert "\n" not in str(err.value)
    assert not (tmp_path / "runs").exists()


def test_sweep_cli_reports_a_bad_file_in_one_line_and_check_lists_trials(tmp_path, capsys):
    bad = write_sweep(tmp_path, grid={"seed": "zero"})
    assert main(["sweep", str(bad), "--storage", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("snake sweep: error:") and len(err.splitlines()) == 1
    good = write_sweep(tmp_path)
    assert main(["sweep", str(good), "--check", "--storage", str(tmp_path / "out")]) == 0
    out = capsys.readouterr().out
    assert "2 trial(s)" in out and "000_seed=0" in out and "001_seed=1" in out
    assert not (tmp_path / "out").exists()


def test_dotted_keys_and_trial_names():
    cfg = {"a": {"b": 1}, "c": 2}
    set_dotted(cfg, "a.d.e", [1], "here")
    assert cfg == {"a": {"b": 1, "d": {"e": [1]}}, "c": 2}
    with pytest.raises(ConfigError, match="'c' is not a mapping"):
        set_dotted(cfg, "c.x", 1, "here")
    assert trial_name(7, {"algo_kwargs.learning_rate": 0.001, "env_kwargs.shape": "a b"}) == (
        "007_learning_rate=0.001_shape=a-b"
    )


def _sweep_cmd(path: Path, storage: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "agents", "sweep", str(path), "--storage", str(storage), *extra]


@pytest.mark.slow
def test_a_two_trial_sweep_runs_on_local_ray(tmp_path):
    path = write_sweep(tmp_path)
    storage = tmp_path / "out"
    done = subprocess.run(
        _sweep_cmd(path, storage, "--max-concurrent", "2"), capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr[-2000:]
    rows = json.loads((storage / "tiny" / "results.json").read_text())["trials"]
    assert [r["trial"] for r in rows] == ["000_seed=0", "001_seed=1"]
    for r in rows:
        assert r["status"] == "completed" and r["timesteps"] == 256
        run = Path(r["run_dir"])
        ev = json.loads((run / "eval.json").read_text())
        assert ev["episodes"] == 2 and r["mean_return"] == pytest.approx(ev["mean_return"])
        assert (run / "evaluations.csv").is_file()  # the evaluation curve Tune was sent
    csv_lines = (storage / "tiny" / "results.csv").read_text().splitlines()
    assert csv_lines[0].startswith("trial,seed,status,mean_return") and len(csv_lines) == 3


@pytest.mark.slow
def test_a_killed_sweep_resumes_without_redoing_finished_trials(tmp_path):
    path = write_sweep(tmp_path, overrides={"total_timesteps": 1024})
    storage = tmp_path / "out"
    trials = storage / "tiny" / "trials"
    proc = subprocess.Popen(
        _sweep_cmd(path, storage, "--max-concurrent", "1"),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    first, second = trials / "000_seed=0", trials / "001_seed=1"

    def ready() -> bool:  # the first trial done, the second one part-way with a checkpoint
        return (first / "eval.json").is_file() and any((second / "checkpoints").glob("*.zip"))

    deadline = time.monotonic() + 300
    while not ready() and time.monotonic() < deadline:
        time.sleep(0.2)
    assert ready(), "the sweep did not get to its second trial"
    os.killpg(proc.pid, signal.SIGKILL)  # the whole sweep, Ray's workers included
    proc.wait()
    stamp = (first / "model.zip").stat().st_mtime_ns
    assert json.loads((second / "state.json").read_text())["status"] != "completed"
    done = subprocess.run(_sweep_cmd(path, storage, "--resume"), capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    assert (first / "model.zip").stat().st_mtime_ns == stamp  # not trained again
    state = json.loads((second / "state.json").read_text())
    assert state["resumed_from"].startswith("checkpoints/")  # from its newest checkpoint
    rows = json.loads((storage / "tiny" / "results.json").read_text())["trials"]
    assert [r["status"] for r in rows] == ["completed", "completed"]
    assert rows[1]["timesteps"] == 1024


@pytest.mark.parametrize(
    "path",
    sorted((Path(__file__).resolve().parents[1] / "configs" / "sweeps").glob("*.yaml")),
    ids=lambda p: p.name,
)
def test_shipped_sweep_files_are_valid(path, monkeypatch):
    monkeypatch.chdir(Path(__file__).resolve().parents[1])  # bases are relative to the repo
    sweep = load_sweep(path)  # every config validated, every env built once
    assert sweep.trials and sweep.name == path.stem


def test_a_trial_evaluates_its_policy_on_other_lengths(tmp_path):
    """``transfer``: transfer.json has the final evaluation again on every listed length."""
    path = write_sweep(
        tmp_path,
        grid={"env_kwargs.shape": ["serpenoid", "joint"]},
        transfer={"n_segments": [3, 5]},
    )
    sweep = load_sweep(path)
    storage = tmp_path / "out"
    for t in sweep.trials:
        run_trial(t.config, str(sweep.run_dir(storage, t)), 2, transfer=sweep.transfer)
    serp, joint = (sweep.run_dir(storage, t) for t in sweep.trials)
    data = json.loads((serp / "transfer.json").read_text())
    assert data["segments"] == [3, 5] and sorted(data["by_segments"]) == ["3", "5"]
    for m in (3, 5):
        ev = data["by_segments"][str(m)]
        assert ev["env_kwargs"]["n_segments"] == m and ev["episodes"] == 2
    argv = ["evaluate", str(serp), "--episodes", "2", "--n-segments", "5"]
    assert main([*argv, "--json", str(tmp_path / "e5.json")]) == 0  # what a user would type
    e5 = json.loads((tmp_path / "e5.json").read_text())
    assert e5["mean_return"] == data["by_segments"]["5"]["mean_return"]
    jdata = json.loads((joint / "transfer.json").read_text())
    assert "action space changes with the length" in jdata["not_transferable"]
    assert not jdata["by_segments"]
    rows = trial_rows(sweep, storage)
    assert set(rows[0]["transfer_body_lengths_per_s"]) == {"3", "5"}
    assert "not_transferable" in rows[1]["transfer_body_lengths_per_s"]


def test_eval_seed_puts_every_trial_on_the_same_evaluation_episodes(tmp_path):
    """``eval_seed``: the final evaluation (and transfer) start there, whatever the seed."""
    sweep = load_sweep(write_sweep(tmp_path, eval_seed=42, transfer={"n_segments": [3]}))
    assert sweep.eval_seed == 42
    t, storage = sweep.trials[0], tmp_path / "out"
    run_trial(t.config, str(sweep.run_dir(storage, t)), 2, transfer=(3,), eval_seed=42)
    run = sweep.run_dir(storage, t)
    assert json.loads((run / "eval.json").read_text())["first_seed"] == 42
    moved = json.loads((run / "transfer.json").read_text())["by_segments"]["3"]
    assert moved["first_seed"] == 42
    assert load_sweep(write_sweep(tmp_path)).eval_seed is None  # default: seed + 10000


def test_a_baseline_sweep_tunes_a_scripted_gait_per_trial(tmp_path):
    """``run: baseline``: each trial is a CMA-ES search; results.csv rows come from it."""
    base = tmp_path / "tiny.yaml"
    cfg = {**TINY, "baseline": {"budget": 4, "popsize": 2, "episode_steps": 16,
                                "episodes_per_candidate": 1, "eval_episodes": 1}}  # fmt: skip
    base.write_text(yaml.safe_dump(cfg), encoding="utf-8")
    path = tmp_path / "scripted.yaml"
    path.write_text(yaml.safe_dump({"name": "s", "base": str(base), "run": "baseline",
                                    "grid": {"env_kwargs.shape": ["serpenoid", "rolling"]},
                                    "episodes": 2}), encoding="utf-8")  # fmt: skip
    sweep = load_sweep(path)
    storage = tmp_path / "out"
    t = sweep.trials[0]
    final = run_trial(t.config, str(sweep.run_dir(storage, t)), 2, run_kind="baseline")
    result = json.loads((sweep.run_dir(storage, t) / "baseline.json").read_text())
    assert result["episodes"] == 2 and result["budget"]["evaluations_used"] <= 5
    assert final["mean_return"] == result["mean_return"]
    rows = trial_rows(sweep, storage)
    assert [r["status"] for r in rows] == ["completed", "pending"]
    assert rows[0]["forward_velocity"] == result["forward_velocity"]
    assert rows[0]["wall_time_s"] == result["search_time_s"]
    stamp = (sweep.run_dir(storage, t) / "baseline.json").stat().st_mtime_ns
    run_trial(t.config, str(sweep.run_dir(storage, t)), 2, run_kind="baseline")
    assert (sweep.run_dir(storage, t) / "baseline.json").stat().st_mtime_ns == stamp  # no rerun
