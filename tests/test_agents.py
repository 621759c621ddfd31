"""End-to-end tests of the ``snake`` CLI (train / evaluate / baseline / report) on snake_env.

Runs are tiny (a few hundred steps, short episodes via ``max_episode_steps`` in env_kwargs,
one env, no progress bar) and live in temporary folders.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml
from tiny import tiny_config as shared_tiny_config

from agents import cli
from agents.baseline import run_baseline
from agents.config import validate_config
from agents.episodes import run_episodes, summarize
from agents.evaluate import eval_env_kwargs
from agents.run import RunDir, load_eval_history

ROOT = Path(__file__).resolve().parents[1]
ENV_ID = "snake_env:SnakeForward-v7"
N_SEGMENTS = 6
EPISODE_STEPS = 40

EVAL_KEYS = {
    "episodes",
    "mean_return",
    "std_return",
    "forward_velocity",
    "body_lengths_per_s",
    "slip_ratio",
    "cost_of_transport",
    "success_rate",
    "env_id",
    "env_kwargs",
    "mean_episode_length",
    "episode_lengths",
    "returns",
}


def tiny_config(**overrides) -> dict:
    baseline = {"budget": 8, "popsize": 4, "episode_steps": 20, "eval_episodes": 2, "n_workers": 1}
    base = {"torch_threads": 1, "baseline": baseline, **overrides}
    return shared_tiny_config(n_segments=N_SEGMENTS, episode_steps=EPISODE_STEPS, **base)


def write_config(path: Path, cfg: dict) -> Path:
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def run_cli(*args: str) -> int:
    return cli.main([str(a) for a in args])


def assert_one_line_error(capsys, code: int, command: str, fragment: str) -> None:
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1, err
    assert err.startswith(f"snake {command}: error: "), err
    assert fragment in err, err
    assert "Traceback" not in err


@pytest.fixture(scope="module")
def trained_run(tmp_path_factory) -> Path:
    base = tmp_path_factory.mktemp("trained")
    config = write_config(base / "tiny.yaml", tiny_config())
    run_dir = base / "run"
    assert run_cli("train", config, "--run-dir", run_dir, "--no-progress") == 0
    return run_dir


@pytest.fixture
def run_copy(trained_run, tmp_path) -> Path:
    dest = tmp_path / "run"
    shutil.copytree(trained_run, dest)
    return dest


def _load_ppo(path: Path):
    from stable_baselines3 import PPO

    return PPO.load(str(path), device="cpu")


# ------------------------------------------------------------------ train ----------------


def test_train_writes_the_run_folder(trained_run):
    run = RunDir(trained_run)
    for path in (run.config, run.command, run.model, run.vecnormalize, run.state):
        assert path.is_file(), path
    assert run.load_config() == validate_config(tiny_config())
    assert "train" in run.command.read_text()
    state = run.read_state()
    assert state["status"] == "completed"
    assert state["model_num_timesteps"] == state["num_timesteps"] >= 256
    assert _load_ppo(run.model).num_timesteps == state["model_num_timesteps"]
    # Checkpoints every 128 steps, each with its VecNormalize statistics.
    checkpoints = sorted(c.num_timesteps for c in run.saved_models() if c.model != run.model)
    assert checkpoints == [128, 256]
    assert all(c.vecnormalize is not None for c in run.saved_models())
    # TensorBoard: one run folder with an event file.
    tb_runs = [p for p in run.tb.iterdir() if p.is_dir()]
    assert [p.name for p in tb_runs] == ["PPO_1"]
    assert list(tb_runs[0].glob("events.out.tfevents.*"))
    # Evaluation history: EvalCallback's npz and the CSV agree.
    with np.load(run.evaluations_npz) as data:
        assert list(data["timesteps"]) == [128, 256]
        npz_means = data["results"].mean(axis=1)
    rows = run.evaluations_csv.read_text().splitlines()
    assert rows[0].startswith("timesteps,mean_return,std_return")
    assert [int(r.split(",")[0]) for r in rows[1:]] == [128, 256]
    assert [float(r.split(",")[1]) for r in rows[1:]] == pytest.approx(npz_means, rel=1e-5)
    # ... and each evaluation episode's speed and power (step means of its info values): with
    # the default weights the return is length x (forward velocity - 0.01 W^-1 x power)
    history = load_eval_history(run.evaluations_npz)
    assert set(history["metrics"]) == {"forward_velocity", "body_lengths_per_s", "power"}
    for returns, lengths, v, p in zip(history["results"], history["ep_lengths"],
                                      history["metrics"]["forward_velocity"],
                                      history["metrics"]["power"], strict=True):  # fmt: skip
        expected = [n * (vi - 0.01 * pi) for n, vi, pi in zip(lengths, v, p, strict=True)]
        assert returns == pytest.approx(expected, abs=1e-6)  # Monitor rounds returns to 1e-6
    assert rows[0].endswith("mean_forward_velocity,mean_body_lengths_per_s,mean_power")
    assert run.learning_curve.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert list((run.root / "monitor").glob("*.monitor.csv"))


def test_same_seed_gives_the_same_model(tmp_path):
    cfg = tiny_config(total_timesteps=128, eval_freq=0, checkpoint_freq=0)
    config = write_config(tmp_path / "c.yaml", cfg)
    for name in ("a", "b"):
        assert run_cli("train", config, "--run-dir", tmp_path / name, "--no-progress") == 0
    params_a = _load_ppo(tmp_path / "a" / "model.zip").policy.state_dict()
    params_b = _load_ppo(tmp_path / "b" / "model.zip").policy.state_dict()
    assert params_a.keys() == params_b.keys()
    for key in params_a:
        assert np.array_equal(params_a[key].numpy(), params_b[key].numpy()), key


def test_resume_continues_counter_optimizer_normalization_and_tensorboard(run_copy, capsys):
    import pickle

    run = RunDir(run_copy)
    before = _load_ppo(run.model)
    adam_steps_before = max(s["step"].item() for s in before.policy.optimizer.state.values())
    with run.vecnormalize.open("rb") as handle:
        count_before = pickle.load(handle).obs_rms.count
    code = run_cli("train", "--resume", run_copy, "--timesteps", "384", "--no-progress")
    assert code == 0, capsys.readouterr().err
    after = _load_ppo(run.model)
    assert after.num_timesteps == 384 > before.num_timesteps
    adam_steps_after = max(s["step"].item() for s in after.policy.optimizer.state.values())
    assert adam_steps_after > adam_steps_before  # optimizer state came from the model zip
    with run.vecnormalize.open("rb") as handle:
        assert pickle.load(handle).obs_rms.count > count_before  # stats continued, not reset
    assert [p.name for p in run.tb.iterdir()] == ["PPO_1"]  # same TensorBoard run
    with np.load(run.evaluations_npz) as data:
        assert list(data["timesteps"]) == [128, 256, 384]
        assert data["metric_body_lengths_per_s"].shape[0] == 3  # the speeds carried over too
    assert run.read_state()["status"] == "completed"
    assert len(run.command.read_text().splitlines()) == 2
    assert run.load_config()["total_timesteps"] == 384
    # Nothing left to do: a further resume without --timesteps is a clear error.
    code = run_cli("train", "--resume", run_copy, "--no-progress")
    assert_one_line_error(capsys, code, "train", "already has 384 of 384 timesteps")


def test_sigterm_saves_a_checkpoint_and_resume_continues(tmp_path):
    cfg = tiny_config(n_envs=2, total_timesteps=10**6, checkpoint_freq=128, eval_freq=256)
    config = write_config(tmp_path / "long.yaml", cfg)
    run = RunDir(tmp_path / "run")
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
    }
    proc = subprocess.Popen(
        [sys.executable, "-m", "agents", "train", str(config), "--run-dir", str(run.root)],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + 120
        while not run.checkpoint_paths(128).model.exists():
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "no checkpoint within 120 s"
            time.sleep(0.2)
        time.sleep(0.5)  # let the checkpoint file be complete
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert "SIGTERM received" in err
    assert "Traceback" not in err
    assert "--resume" in out
    state = run.read_state()
    assert state["status"] == "interrupted"
    stopped_at = state["num_timesteps"]
    assert 128 <= stopped_at < 10**6
    ckpt = run.checkpoint_paths(stopped_at)
    assert ckpt.model.is_file() and ckpt.vecnormalize.is_file()
    assert run.latest().num_timesteps == stopped_at
    assert _load_ppo(run.model).num_timesteps == stopped_at

    target = stopped_at + 256
    assert run_cli("train", "--resume", run.root, "--timesteps", target, "--no-progress") == 0
    resumed = _load_ppo(run.model)
    assert resumed.num_timesteps >= target > stopped_at
    assert [p.name for p in run.tb.iterdir()] == ["PPO_1"]
    with np.load(run.evaluations_npz) as data:
        steps = list(data["timesteps"])
    assert steps == sorted(steps) and steps[-1] > stopped_at


def _train_tiny_sac(tmp_path, checkpoint_freq: int) -> RunDir:
    """Train a 120-step SAC run (buffer 2000) in ``tmp_path / "run"``."""
    cfg = tiny_config(
        algo="SAC",
        algo_kwargs={
            "buffer_size": 2000,
            "learning_starts": 50,
            "batch_size": 32,
            "policy_kwargs": {"net_arch": [16, 16]},
        },
        total_timesteps=120,
        eval_freq=0,
        checkpoint_freq=checkpoint_freq,
        normalize=False,
    )
    config = write_config(tmp_path / "sac.yaml", cfg)
    run = RunDir(tmp_path / "run")
    assert run_cli("train", config, "--run-dir", run.root, "--no-progress") == 0
    return run


def test_off_policy_resume_keeps_the_replay_buffer(tmp_path):
    from stable_baselines3 import SAC

    run = _train_tiny_sac(tmp_path, checkpoint_freq=0)
    assert run.replay_buffer.is_file()
    assert run_cli("train", "--resume", run.root, "--timesteps", "200", "--no-progress") == 0
    model = SAC.load(str(run.model), device="cpu")
    model.load_replay_buffer(str(run.replay_buffer))
    assert model.num_timesteps == 200
    assert model.replay_buffer.size() == 200  # 120 restored + 80 new


def test_off_policy_periodic_checkpoints_keep_the_newest_replay_buffer(tmp_path):
    # a run killed without saving (SIGKILL) resumes from its last periodic checkpoint: that
    # one must carry the replay buffer too, and only the newest buffer is kept on disk
    from stable_baselines3 import SAC

    run = _train_tiny_sac(tmp_path, checkpoint_freq=40)
    buffers = sorted(p.name for p in run.checkpoints.glob("*replay_buffer*"))
    assert buffers == [run.checkpoint_paths(120).replay_buffer.name]
    # as if killed right after the last checkpoint: no final model or buffer
    run.model.unlink()
    run.replay_buffer.unlink()
    assert run.latest().model == run.checkpoint_paths(120).model
    assert run_cli("train", "--resume", run.root, "--timesteps", "200", "--no-progress") == 0
    model = SAC.load(str(run.model), device="cpu")
    model.load_replay_buffer(str(run.replay_buffer))
    assert model.num_timesteps == 200
    # 119 from the checkpoint + 80 new: SB3 calls the callbacks before it stores the step's
    # transition, so a periodic checkpoint at step n holds n - 1 of them
    assert model.replay_buffer.size() == 199


def test_train_without_config_uses_the_embedded_default(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert run_cli("train", "--timesteps", "64", "--n-envs", "1", "--no-progress") == 0
    run = RunDir(tmp_path / "runs" / "forward_ppo")
    cfg = run.load_config()
    assert cfg["env_id"] == "snake_env:SnakeForward-v7"
    assert cfg["total_timesteps"] == 64 and cfg["n_envs"] == 1
    assert run.model.is_file()


def test_resume_uses_the_newest_saved_model(tmp_path):
    run = RunDir(tmp_path)
    run.checkpoints.mkdir()
    for steps in (100, 300, 200):
        ckpt = run.checkpoint_paths(steps)
        ckpt.model.write_bytes(b"")
        ckpt.vecnormalize.write_bytes(b"")
    run.model.write_bytes(b"")
    run.write_state({"model_num_timesteps": 250})
    assert run.latest().model == run.checkpoint_paths(300).model
    assert run.latest().vecnormalize == run.checkpoint_paths(300).vecnormalize
    run.write_state({"model_num_timesteps": 300})
    assert run.latest().model == run.model  # a tie goes to the final model
    run.write_state({"model_num_timesteps": 400})
    assert run.latest().num_timesteps == 400


# --------------------------------------------------------------- evaluate ----------------


def test_evaluate_writes_json_with_the_schema(trained_run, tmp_path, capsys):
    out = tmp_path / "eval.json"
    assert run_cli("evaluate", trained_run, "--episodes", "2", "--json", out) == 0
    printed = capsys.readouterr().out
    assert "forward_velocity" in printed and "return" in printed
    assert "net_body_lengths_per_s" in printed and "travel_angle_deg" in printed
    data = json.loads(out.read_text())
    net = data["metrics"]["net_body_lengths_per_s"]
    assert net >= abs(data["body_lengths_per_s"]) - 1e-9  # travel in any direction >= along
    assert EVAL_KEYS <= set(data)
    assert data["episodes"] == 2 and len(data["returns"]) == 2
    assert data["episode_lengths"] == [EPISODE_STEPS, EPISODE_STEPS]
    assert data["env_id"] == ENV_ID
    assert data["env_kwargs"] == tiny_config()["env_kwargs"]
    assert data["success_rate"] is None  # forward task: no success notion
    for key in ("forward_velocity", "body_lengths_per_s", "cost_of_transport", "mean_return"):
        assert isinstance(data[key], float) and math.isfinite(data[key]), key
    assert data["mean_return"] == pytest.approx(np.mean(data["returns"]))
    assert data["std_return"] == pytest.approx(np.std(data["returns"]))
    # Deterministic: the same command gives the same numbers.
    again = tmp_path / "again.json"
    assert run_cli("evaluate", trained_run, "--episodes", "2", "--json", again) == 0
    assert json.loads(again.read_text())["returns"] == data["returns"]


def test_evaluate_a_checkpoint_loads_its_own_model_and_statistics(trained_run, tmp_path, capsys):
    run = RunDir(trained_run)
    ckpt = run.checkpoint_paths(128)
    assert ckpt.model.is_file() and ckpt.vecnormalize.is_file()
    out = tmp_path / "ckpt.json"
    args = ("--episodes", "1", "--seed", "3", "--json", out)
    assert run_cli("evaluate", trained_run, "--checkpoint", "128", *args) == 0
    data = json.loads(out.read_text())
    assert data["model_num_timesteps"] == 128 and data["policy"].endswith(ckpt.model.name)
    from agents.evaluate import evaluate_run

    final = evaluate_run(trained_run, episodes=1, seed=3)
    assert final["model_num_timesteps"] == 256 and final["policy"].endswith("model.zip")
    capsys.readouterr()
    code = run_cli("evaluate", trained_run, "--checkpoint", "100")
    assert_one_line_error(capsys, code, "evaluate", "no checkpoint at 100 timesteps (saved: [128")


def test_evaluate_matches_sb3_with_vecnormalize_in_eval_mode(trained_run, tmp_path):
    from stable_baselines3.common.evaluation import evaluate_policy
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    stats_before = RunDir(trained_run).vecnormalize.read_bytes()
    out = tmp_path / "eval.json"
    assert run_cli("evaluate", trained_run, "--episodes", "1", "--json", out, "--seed", "7") == 0
    ours = json.loads(out.read_text())["returns"][0]
    run = RunDir(trained_run)
    kwargs = run.load_config()["env_kwargs"]
    venv = DummyVecEnv([lambda: Monitor(gym.make(ENV_ID, **kwargs))])
    venv.seed(7)
    venv = VecNormalize.load(str(run.vecnormalize), venv)
    venv.training = False
    venv.norm_reward = False
    returns, _ = evaluate_policy(
        _load_ppo(run.model),
        venv,
        n_eval_episodes=1,
        deterministic=True,
        return_episode_rewards=True,
    )
    venv.close()
    assert ours == pytest.approx(returns[0], rel=1e-5, abs=1e-6)
    # Evaluation never updates the saved statistics.
    assert run.vecnormalize.read_bytes() == stats_before


def test_metrics_are_step_means_then_episode_means():
    records = [
        {"seed": 0, "return": 1.0, "length": 2, "is_success": True,
         "metrics": {"forward_velocity": 0.2, "slip_ratio": float("nan")}},
        {"seed": 1, "return": 3.0, "length": 4, "is_success": False,
         "metrics": {"forward_velocity": 0.4, "slip_ratio": 0.5}},
    ]  # fmt: skip
    out = summarize(records, ENV_ID, {})
    assert out["forward_velocity"] == pytest.approx(0.3)
    assert out["slip_ratio"] == pytest.approx(0.5)  # NaN episodes are ignored
    assert out["success_rate"] == pytest.approx(0.5)
    assert out["mean_episode_length"] == pytest.approx(3.0)
    assert out["mean_return"] == pytest.approx(2.0)


def test_run_episodes_averages_info_over_steps():
    env = gym.make(ENV_ID, shape="serpenoid", n_segments=N_SEGMENTS, max_episode_steps=15)
    action = np.full(env.action_space.shape, 0.3, dtype=np.float32)
    records, _ = run_episodes(env, lambda _obs: action, episodes=1, seed=5)
    env.reset(seed=5)
    velocities, total = [], 0.0
    for _ in range(15):
        _, reward, _, _, info = env.step(action)
        velocities.append(info["forward_velocity"])
        total += reward
    env.close()
    assert records[0]["length"] == 15
    assert records[0]["return"] == pytest.approx(total)
    assert records[0]["metrics"]["forward_velocity"] == pytest.approx(np.mean(velocities))


def test_evaluate_on_another_snake_length(trained_run, tmp_path):
    out = tmp_path / "eval8.json"
    assert (
        run_cli("evaluate", trained_run, "--episodes", "1", "--n-segments", "8", "--json", out) == 0
    )
    data = json.loads(out.read_text())
    assert data["env_kwargs"]["n_segments"] == 8
    assert data["env_kwargs"]["fixed_obs_segments"] == N_SEGMENTS
    assert data["trained_env_kwargs"]["n_segments"] == N_SEGMENTS
    assert math.isfinite(data["mean_return"])


def test_n_segments_is_refused_for_joint_control(tmp_path, capsys):
    cfg = validate_config(tiny_config(env_kwargs={"shape": "joint", "n_segments": N_SEGMENTS}))
    with pytest.raises(Exception, match="cannot be used with shape 'joint'"):
        eval_env_kwargs(cfg, 8, None)
    run_dir = tmp_path / "joint_run"
    run_dir.mkdir()
    write_config(run_dir / "config.yaml", cfg)
    code = run_cli("evaluate", run_dir, "--n-segments", "8")
    assert_one_line_error(capsys, code, "evaluate", "cannot be used with shape 'joint'")


def test_evaluate_writes_a_gif_of_the_first_episode(trained_run, tmp_path):
    from PIL import Image

    out = tmp_path / "episode.gif"
    assert run_cli("evaluate", trained_run, "--episodes", "1", "--video", out) == 0
    with Image.open(out) as gif:
        assert gif.n_frames == EPISODE_STEPS + 1
        assert gif.size[0] > 0 and gif.size[1] > 0


def test_evaluate_writes_an_mp4(trained_run, tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "episode.mp4"
    assert run_cli("evaluate", trained_run, "--episodes", "1", "--video", out) == 0
    head = out.read_bytes()[:12]
    assert head[4:8] == b"ftyp"


def test_evaluate_video_has_its_camera_fps_and_numbers(trained_run, tmp_path):
    from PIL import Image

    out = tmp_path / "top.gif"
    args = ["--episodes", "1", "--video", out, "--camera", "top", "--fps", "5"]
    assert run_cli("evaluate", trained_run, *args) == 0
    with Image.open(out) as gif:
        assert gif.info["duration"] == 200  # 5 frames per second
        gif.seek(EPISODE_STEPS)
        last = np.asarray(gif.convert("RGB"))
    # the overlay strip along the bottom: dark with light text
    strip = last[-12:, :200].astype(int)
    assert (strip.max(axis=-1) < 40).mean() > 0.5 and (strip.min(axis=-1) > 200).any()


def test_evaluate_video_size_and_stride_shrink_the_file_not_the_episodes(trained_run, tmp_path):
    from PIL import Image

    full, small = tmp_path / "full.json", tmp_path / "small.json"
    assert run_cli("evaluate", trained_run, "--episodes", "1", "--json", full) == 0
    args = ["--video", tmp_path / "s.gif", "--size", "120x90", "--stride", "4", "--json", small]
    assert run_cli("evaluate", trained_run, "--episodes", "1", *args) == 0
    with Image.open(tmp_path / "s.gif") as gif:
        assert gif.size == (120, 90) and gif.n_frames == len(range(0, EPISODE_STEPS + 1, 4))
        assert gif.info["duration"] == 400  # still real time: 4 control steps of 0.1 s a frame
    a, b = (json.loads(p.read_text()) for p in (full, small))
    assert a["returns"] == b["returns"]  # rendering and thinning leave the episode as it was


def test_overlay_line_carries_time_speed_and_power():
    from agents.video import overlay_line

    line = overlay_line(2.5, {"body_lengths_per_s": 0.456, "power": 8.04})
    assert "2.5 s" in line and "+0.46 BL/s" in line and "8.0 W" in line


def test_compare_puts_policies_side_by_side_on_one_seed(trained_run, tmp_path, capsys):
    from PIL import Image

    baseline = tmp_path / "baseline.json"
    config = write_config(tmp_path / "c.yaml", tiny_config())
    assert run_cli("baseline", config, "--json", baseline, "--budget", "4", "-q") == 0
    out, still, meta = tmp_path / "cmp.gif", tmp_path / "cmp.png", tmp_path / "cmp.json"
    args = ["--video", out, "--size", "160x120", "--still", still, "--json", meta, "--seed", "3"]
    assert run_cli("compare", trained_run, baseline, *args) == 0
    text = capsys.readouterr().out
    assert "PPO serpenoid" in text and "scripted serpenoid" in text
    with Image.open(out) as gif:
        assert gif.size == (2 * 160 + 4, 120 + 22)  # two titled panels and the gap
        assert gif.n_frames == EPISODE_STEPS + 1
    assert Image.open(still).size == (324, 142)
    data = json.loads(meta.read_text())
    assert [p["length"] for p in data["panels"]] == [EPISODE_STEPS, EPISODE_STEPS]
    # the scripted panel is the baseline's action on the same seed: same return as a replay
    env = gym.make(ENV_ID, **tiny_config()["env_kwargs"])
    action = np.asarray(json.loads(baseline.read_text())["tuned_action"], dtype=np.float32)
    env.reset(seed=3)
    total = sum(env.step(action)[1] for _ in range(EPISODE_STEPS))
    assert data["panels"][1]["return"] == pytest.approx(total)
    # a stride keeps every k-th frame and the playback real time
    short = tmp_path / "short.gif"
    args = ["--video", short, "--size", "64x48", "--stride", "4"]
    assert run_cli("compare", baseline, *args) == 0
    with Image.open(short) as gif:
        assert gif.n_frames == len(range(0, EPISODE_STEPS + 1, 4))
        assert gif.info["duration"] == 400  # 4 control steps of 0.1 s per frame


# --------------------------------------------------------------- baseline ----------------


def test_baseline_tunes_a_constant_action_and_reports_like_evaluate(tmp_path, capsys):
    config = write_config(tmp_path / "c.yaml", tiny_config())
    out = tmp_path / "baseline.json"
    assert run_cli("baseline", config, "--json", out, "--budget", "8", "-q") == 0
    assert "tuned parameters" in capsys.readouterr().out
    data = json.loads(out.read_text())
    assert EVAL_KEYS <= set(data)
    env = gym.make(ENV_ID, **tiny_config()["env_kwargs"])
    dim = env.action_space.shape[0]
    assert len(data["tuned_parameters"]) == dim
    assert all(-1.0 <= p <= 1.0 for p in data["tuned_parameters"])
    physical = data["tuned_physical_parameters"]  # the serpenoid family's named parameters
    assert len(physical) == dim
    assert all(isinstance(item["value"], float) for item in physical.values())
    assert data["optimizer"]["name"] == "CMA-ES"
    assert data["budget"]["max_evaluations"] == 9  # 8 of CMA-ES's and the start
    assert data["budget"]["evaluations_used"] <= 9
    assert data["budget"]["episode_steps"] == 20
    # the search's env steps: every evaluation ran its full episodes (the task never ends early)
    per_evaluation = data["budget"]["episodes_per_candidate"] * 20
    assert data["budget"]["env_steps"] == data["budget"]["evaluations_used"] * per_evaluation
    assert data["time_s"] > 0
    assert data["episodes"] == 2
    assert data["best_search_return"] == max(h["best_return"] for h in data["search_history"])
    # the start is scored once besides CMA-ES's samples: its episodes are in the env steps
    assert math.isfinite(data["optimizer"]["x0_return"])
    cma_samples = data["budget"]["generations"] * data["optimizer"]["popsize"]
    assert data["budget"]["evaluations_used"] == 1 + cma_samples
    # The reported return is that of the tuned constant action on the evaluation seeds.
    action = np.asarray(data["tuned_action"], dtype=np.float32)
    env.reset(seed=data["first_seed"])
    total = 0.0
    while True:
        _, reward, terminated, truncated, _ = env.step(action)
        total += reward
        if terminated or truncated:
            break
    env.close()
    assert data["returns"][0] == pytest.approx(total)


def test_baseline_from_a_tuned_file_reevaluates_without_searching(tmp_path, capsys):
    config = write_config(tmp_path / "c.yaml", tiny_config())
    tuned, again = tmp_path / "tuned.json", tmp_path / "again.json"
    assert run_cli("baseline", config, "--json", tuned, "--budget", "4", "-q") == 0
    assert run_cli("baseline", config, "--from", tuned, "--json", again) == 0
    a, b = json.loads(tuned.read_text()), json.loads(again.read_text())
    assert b["returns"] == a["returns"]  # the same gait on the same seeds
    assert b["tuned_action"] == a["tuned_action"] and b["search_time_s"] == 0.0
    assert b["provenance"]["commit"] and b["tuned_provenance"] == a["provenance"]
    assert b["provenance"]["cpu"] and b["provenance"]["cpu"] != "unknown"  # the machine's CPU
    # a gait tuned for another family is refused in one line
    other = write_config(
        tmp_path / "o.yaml", tiny_config(env_kwargs={"shape": "rolling", "n_segments": 3})
    )
    capsys.readouterr()
    code = run_cli("baseline", other, "--from", tuned)
    assert_one_line_error(capsys, code, "baseline", "tune it again")


def test_baseline_search_is_the_same_with_parallel_workers():
    cfg = validate_config(tiny_config())
    serial = run_baseline(cfg, budget=8, episodes=1, n_workers=1, verbose=False)
    parallel = run_baseline(cfg, budget=8, episodes=1, n_workers=2, verbose=False)
    assert parallel["tuned_parameters"] == serial["tuned_parameters"]
    assert parallel["returns"] == serial["returns"]


def test_goal_task_reports_success_rate(tmp_path):
    kwargs = {"shape": "serpenoid", "n_segments": N_SEGMENTS, "max_episode_steps": 30}
    cfg = validate_config(tiny_config(env_id="snake_env:SnakeGoal-v7", env_kwargs=kwargs))
    result = run_baseline(cfg, budget=4, episodes=2, verbose=False)
    assert result["success_rate"] in (0.0, 0.5, 1.0)
    assert isinstance(result["metrics"]["distance_to_goal"], float)
    assert all(isinstance(r["is_success"], bool) for r in result["per_episode"])


@pytest.mark.parametrize("shape", ["bezier", "modes", "joint"])
def test_baseline_refuses_frozen_shape_families(shape, tmp_path, capsys):
    kwargs = {"shape": shape, "n_segments": N_SEGMENTS}
    if shape != "joint":  # the static forms; the default travelling forms are gaits
        kwargs["shape_kwargs"] = {"travelling": False}
    config = write_config(tmp_path / "c.yaml", tiny_config(env_kwargs=kwargs))
    code = run_cli("baseline", config)
    assert_one_line_error(capsys, code, "baseline", f"no scripted baseline for shape '{shape}'")


def test_baseline_takes_set_like_train(tmp_path, capsys):
    config = write_config(tmp_path / "c.yaml", tiny_config())
    code = run_cli("baseline", config, "--set", "env_kwargs.shape=joint")  # reaches the config
    assert_one_line_error(capsys, code, "baseline", "no scripted baseline for shape 'joint'")
    code = run_cli("baseline", config, "--set", "baseline.budget=[1")
    assert_one_line_error(capsys, code, "baseline", "is not YAML")


# ----------------------------------------------------------------- report ----------------


def test_report_compares_the_policy_with_the_baseline(run_copy, capsys):
    run = RunDir(run_copy)
    assert run_cli("evaluate", run.root, "--episodes", "1", "--json", run.eval_json) == 0
    assert run_cli("baseline", run.config, "--json", run.baseline_json, "--budget", "4", "-q") == 0
    run.learning_curve.unlink()
    assert run_cli("report", run.root) == 0
    assert str(run.report) in capsys.readouterr().out
    text = run.report.read_text()
    assert "## Final metrics vs scripted baseline" in text
    assert "| forward velocity (m/s) |" in text
    assert "CMA-ES" in text
    assert "![learning curve](learning_curve.png)" in text
    assert "```yaml" in text and "env_id: snake_env:SnakeForward-v7" in text
    baseline = json.loads(run.baseline_json.read_text())
    trained = json.loads(run.eval_json.read_text())
    row = next(line for line in text.splitlines() if line.startswith("| episode return |"))
    assert f"{trained['mean_return']:.4g}" in row and f"{baseline['mean_return']:.4g}" in row
    assert run.learning_curve.read_bytes()[:4] == b"\x89PNG"
    # the plain verdict: each episode's speed over the scripted mean, against the bar
    from agents.report import verdict

    v = verdict(trained, baseline)
    fwd = trained["per_episode"][0]["metrics"]["forward_velocity"]
    assert v["ratios"] == [pytest.approx(fwd / baseline["forward_velocity"])]
    word = "BEATS" if v["every_episode_ok"] and v["mean_ok"] else "DOES NOT BEAT"
    assert f"**The trained policy {word} the scripted gait**" in text


def test_verdict_applies_both_bars():
    from agents.report import verdict

    baseline = {"forward_velocity": 0.5}

    def trained(*v):
        return {"per_episode": [{"metrics": {"forward_velocity": x}} for x in v]}

    assert verdict(trained(0.5, 0.55), baseline)["mean_ok"]
    good = verdict(trained(0.5, 0.55), baseline)
    assert good["every_episode_ok"] and good["mean_ratio"] == pytest.approx(1.05)
    low = verdict(trained(0.44, 0.7), baseline)  # mean 1.14x but one episode at 0.88x
    assert low["mean_ok"] and not low["every_episode_ok"]
    assert not verdict(trained(0.46, 0.47), baseline)["mean_ok"]
    assert verdict(trained(0.5), {"forward_velocity": 0.0}) is None


def test_report_without_eval_files_says_what_to_run(run_copy):
    assert run_cli("report", run_copy) == 0
    text = (run_copy / "report.md").read_text()
    assert "No `eval.json` or `baseline.json` yet" in text
    assert "| 256 |" in text  # the evaluation history table


# ------------------------------------------------------------ CLI errors -----------------


def test_user_errors_are_one_line_with_exit_code_2(trained_run, tmp_path, capsys):
    config = write_config(tmp_path / "c.yaml", tiny_config())
    empty = tmp_path / "empty"
    empty.mkdir()
    cases = [
        (["evaluate", tmp_path / "missing"], "evaluate", "run dir not found"),
        (["report", empty], "report", "is not a run dir"),
        (["train", "--resume", tmp_path / "missing"], "train", "run dir not found"),
        (["train", config, "--resume", trained_run], "train", "CONFIG cannot be given"),
        (["train", "--resume", trained_run, "--seed", "1"], "train", "--seed cannot be given"),
        (["train", config, "--run-dir", trained_run], "train", "already holds a run"),
        (["baseline", tmp_path / "missing.yaml"], "baseline", "config file not found"),
        (["evaluate", trained_run, "--video", tmp_path / "x.avi"], "evaluate", "unsupported"),
        (["evaluate", trained_run, "--shape", "joint"], "evaluate", "policy was trained on"),
        (
            ["evaluate", trained_run, "--fps", "0", "--video", tmp_path / "v.gif"],
            "evaluate",
            "--fps",
        ),
        (["compare", trained_run, "--video", tmp_path / "x.avi"], "compare", "unsupported"),
        (["compare", config, tmp_path / "nope", "--video", tmp_path / "c.gif"], "compare", "nope"),
    ]
    for args, command, fragment in cases:
        assert_one_line_error(capsys, run_cli(*args), command, fragment)


def test_bad_env_kwargs_are_a_config_error(tmp_path, capsys):
    cfg = tiny_config(env_kwargs={"shape": "serpenoid", "no_such_option": 1})
    config = write_config(tmp_path / "c.yaml", cfg)
    code = run_cli("train", config, "--run-dir", tmp_path / "run", "--no-progress")
    assert_one_line_error(capsys, code, "train", "rejected by snake_env:SnakeForward-v7")
    assert not (tmp_path / "run").exists()


def test_hyperparameters_rejected_by_sb3_are_a_config_error(tmp_path, capsys):
    cfg = tiny_config(algo_kwargs={"n_steps": 64, "batch_size": 1})
    config = write_config(tmp_path / "c.yaml", cfg)
    code = run_cli("train", config, "--run-dir", tmp_path / "run", "--no-progress")
    assert_one_line_error(capsys, code, "train", "PPO rejected algo_kwargs")
    assert not RunDir(tmp_path / "run").has_run()


def test_argument_errors_are_one_line(capsys):
    with pytest.raises(SystemExit) as info:
        cli.main(["evaluate", "run", "--episodes", "zero"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--episodes" in err
    assert cli.main([]) == 2  # no command: help, exit 2


@pytest.mark.parametrize(
    ("command", "options"),
    [
        ("train", ["--run-dir", "--resume", "--timesteps", "--seed", "--n-envs", "--no-progress"]),
        ("evaluate", ["--episodes", "--json", "--video", "--camera", "--fps", "--n-segments"]),
        ("compare", ["RUN_OR_CONFIG", "--video", "--seed", "--camera", "--fps", "--size"]),
        ("baseline", ["--json", "--budget", "--workers"]),
        ("report", ["RUN_DIR"]),
    ],
)
def test_help_lists_the_options(command, options, capsys):
    with pytest.raises(SystemExit) as info:
        cli.main([command, "--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    for option in options:
        assert option in out, option


@pytest.mark.parametrize("command", ["evaluate", "compare"])
def test_help_says_a_run_folder_is_code(command, capsys):
    with pytest.raises(SystemExit):
        cli.main([command, "--help"])
    out = " ".join(capsys.readouterr().out.split())  # argparse wraps the description
    assert "A run folder is code" in out and "pickles" in out
    assert "only run folders you made or trust" in out


def test_baseline_starts_at_the_familys_starting_gait_or_the_configs(tmp_path, capsys):
    kwargs = {"shape": "modes", "n_segments": N_SEGMENTS, "max_episode_steps": 20}
    cfg = validate_config(tiny_config(env_kwargs=kwargs, baseline={"episode_steps": 20}))
    assert cfg["baseline"]["x0"] == "family"
    probe = gym.make(ENV_ID, **kwargs)
    family = probe.unwrapped.controller.family
    probe.close()
    result = run_baseline(cfg, budget=2, episodes=1, n_workers=1, verbose=False)
    assert result["optimizer"]["x0"] == pytest.approx(list(family.starting_gait()))
    assert result["optimizer"]["x0_source"] == "modes starting_gait"
    cfg["baseline"]["x0"] = "centre"
    result = run_baseline(cfg, budget=2, episodes=1, n_workers=1, verbose=False)
    assert result["optimizer"]["x0"] == [0.0] * family.dim
    # a start no sample beats is kept: sigma0 1 throws the samples far from a good gait
    cfg["baseline"].update(x0=list(family.starting_gait()), sigma0=1.0)
    result = run_baseline(cfg, budget=2, episodes=1, n_workers=1, verbose=False)
    assert result["best_search_return"] == result["optimizer"]["x0_return"]
    assert result["tuned_parameters"] == pytest.approx(list(family.starting_gait()))
    # a start of the wrong size is one line before any episode runs
    bad = tiny_config(env_kwargs=kwargs, baseline={"episode_steps": 20, "x0": [0.5, 0.5]})
    config = write_config(tmp_path / "c.yaml", bad)
    code = run_cli("baseline", config)
    assert_one_line_error(capsys, code, "baseline", "baseline.x0 (config) has 2 values")
    bad["baseline"]["x0"] = [2.0] * family.dim
    config = write_config(tmp_path / "c.yaml", bad)
    code = run_cli("baseline", config)
    assert_one_line_error(capsys, code, "baseline", "baseline.x0")
