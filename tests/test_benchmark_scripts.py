"""Every benchmark module imports (a moved name broke ``make results`` once, unnoticed)."""

import importlib
import json
import pkgutil
import re
from pathlib import Path

import pytest

import benchmarks

BENCHMARKS = Path(benchmarks.__file__).resolve().parent
#: The groups of runnable benchmarks (``python -m benchmarks.<group>.<name>``).
GROUPS = ("physics", "gaits", "learning", "geometry")
MODULES = sorted(m.name for m in pkgutil.walk_packages([str(BENCHMARKS)], "benchmarks."))


def test_the_benchmarks_are_a_package_of_groups():
    scripts = {p.parent.name for p in BENCHMARKS.glob("*/*.py") if p.parent.name != "report"}
    assert scripts == set(GROUPS)
    assert not [
        p.name for p in BENCHMARKS.glob("*.py") if p.name not in ("__init__.py", "common.py")
    ]


@pytest.mark.parametrize("name", MODULES)
def test_every_benchmarks_module_imports(name):
    module = importlib.import_module(name)  # the imports and definitions, not main()
    parts = name.split(".")
    if len(parts) == 3 and parts[1] in GROUPS:  # a benchmark: runs as a module, says how
        assert callable(getattr(module, "main", None)), name
        assert f"python -m {name}" in module.__doc__, f"{name}: no run command in its docstring"


@pytest.mark.parametrize("name", [m for m in MODULES if not m.startswith("benchmarks.report")])
def test_no_benchmark_reaches_around_the_package(name):
    """No ``sys.path`` edits, no env id of its own (:data:`benchmarks.common.ENV_ID`)."""
    text = Path(importlib.import_module(name).__file__).read_text(encoding="utf-8")
    assert "sys.path" not in text
    assert name == "benchmarks.common" or not re.search(r"[\"']snake_env:Snake", text)


def test_the_report_package_runs_as_a_command(tmp_path):
    """``make results`` ends with ``python -m benchmarks.report all``: it must run here too."""
    from benchmarks.report.__main__ import main

    out = tmp_path / "RESULTS.md"
    assert main(["write", "--out", str(out), "--figures", str(tmp_path)]) == 0
    text = out.read_text(encoding="utf-8")
    assert text.startswith("# Results") and "## 9. Runs" in text and "### SnakePath" in text


def test_a_tuned_config_is_the_base_with_the_best_trials_settings(tmp_path, monkeypatch):
    """``agents/tune_families.py`` writes configs/tuned/ from each family's Optuna study."""
    from agents import tune_families
    from agents.config import load_config
    from agents.tune import SEARCH_SPACE

    best = {"learning_rate": 5e-4, "n_steps": 256, "batch_size": 64, "gamma": 0.98,
            "gae_lambda": 0.9, "ent_coef": 1e-5, "net_width": 32, "log_std_init": -1.5}  # fmt: skip
    assert set(best) == set(SEARCH_SPACE)
    import optuna

    from agents.tune import open_study

    dists = {
        name: optuna.distributions.CategoricalDistribution(list(args))
        if kind == "cat"
        else optuna.distributions.FloatDistribution(*args, log=kind == "log")
        for name, (kind, args) in SEARCH_SPACE.items()
    }
    base_point = {**best, "learning_rate": 3e-4}
    study = open_study(f"sqlite:///{tmp_path / 'study.db'}", "joint", seed=0)
    for value, params, state, attrs in (
        (1.0, base_point, "COMPLETE", {"base": True, "run_dir": "/elsewhere/0"}),
        (2.5, best, "COMPLETE", {}),
        (None, base_point, "PRUNED", {}),
        (0.5, {**base_point, "log_std_init": -2.5}, "COMPLETE", {"quiet": True}),
    ):
        study.add_trial(
            optuna.trial.create_trial(
                params=params, distributions=dists, value=value, user_attrs=attrs,
                state=getattr(optuna.trial.TrialState, state),
            )
        )  # fmt: skip
    speed = {"body_lengths_per_s": 0.5, "forward_velocity": 0.51, "power": 4.0, "mean_return": 2.5}
    (tmp_path / "trials" / "0001").mkdir(parents=True)
    (tmp_path / "trials" / "0001" / "eval.json").write_text(json.dumps(speed), encoding="utf-8")
    record = tune_families.write_tuned("joint", tmp_path, 32768, out_root=tmp_path)
    tuned = load_config(tmp_path / "configs" / "tuned" / "joint.yaml")  # a valid config
    base = load_config(BENCHMARKS.parent / "configs" / "forward_joint_ppo.yaml")
    kw = tuned["algo_kwargs"]
    assert kw["learning_rate"] == 5e-4 and kw["n_steps"] == 256 and kw["gamma"] == 0.98
    assert kw["policy_kwargs"]["net_arch"] == {"pi": [32, 32], "vf": [32, 32]}
    assert kw["policy_kwargs"]["log_std_init"] == -1.5
    assert kw["n_epochs"] == base["algo_kwargs"]["n_epochs"]  # the rest is the base's
    assert tuned["env_kwargs"]["shape"] == "joint" and tuned["init_action"] is None
    assert tuned["total_timesteps"] == base["total_timesteps"]
    text = (tmp_path / "configs" / "tuned" / "joint.yaml").read_text(encoding="utf-8")
    assert "Best: trial 1, 2.5; the base config scored 1," in text
    assert "the base with log_std_init -2.5 scored 0.5." in text
    assert "1 pruned" in text
    saved = json.loads((tmp_path / "benchmarks/results/tuned/joint.json").read_text("utf-8"))
    assert saved["base_score"] == 1.0 and record["best"]["value"] == 2.5
    assert saved["quiet_trial"] == 3 and saved["quiet_score"] == 0.5 and saved["trials"][3]["quiet"]
    assert saved["search_space"]["log_std_init"] == ["float", list(SEARCH_SPACE["log_std_init"][1])]
    assert all("run_dir" not in t for t in saved["trials"])  # no paths of the tuning machine
    assert saved["trials"][1]["metrics"]["body_lengths_per_s"] == 0.5  # the trial's eval.json
    assert "metrics" not in saved["trials"][0]
    assert tune_families.write_tuned("joint", tmp_path / "none", 32768, tmp_path) is None


def test_a_familys_study_starts_at_its_scripted_gait(tmp_path, monkeypatch):
    from agents import scripted, tune_families
    from agents.config import apply_settings, load_config

    gait = tmp_path / "003_shape=bezier" / "baseline.json"
    gait.parent.mkdir()
    action = [0.5, 1e-05, -0.25, 0.0, 0.3, -1.0, 0.2, 0.1, 0.0, 0.4, -2.5e-06, 0.6, 0.9]
    gait.write_text(json.dumps({"tuned_action": action}), encoding="utf-8")
    monkeypatch.setattr(scripted, "SCRIPTED", tmp_path)
    base, settings = tune_families.base_of("bezier")
    cfg = apply_settings(load_config(BENCHMARKS.parent / base), settings)
    assert cfg["init_action"] == action and cfg["env_kwargs"]["shape"] == "bezier"
    with pytest.raises(SystemExit, match="expected a scripted gait"):
        tune_families.base_of("modes")  # not collected


def test_a_familys_scripted_gait_is_its_search_with_the_higher_search_return(tmp_path, monkeypatch):
    from agents import scripted

    def write(name: str, ret: float, action: list[float]) -> None:
        (tmp_path / name).mkdir()
        record = {"tuned_action": action, "best_search_return": ret, "mean_return": -ret}
        (tmp_path / name / "baseline.json").write_text(json.dumps(record), encoding="utf-8")

    write("000_shape=modes_sigma0=0.5", 60.0, [0.1] * 6)
    write("001_shape=modes_sigma0=0.2", 90.0, [0.2] * 6)
    write("002_shape=rolling_sigma0=0.5", 50.0, [0.3, 0.4])
    monkeypatch.setattr(scripted, "SCRIPTED", tmp_path)
    # the search's own episodes choose (not the evaluation's mean_return); one search is enough
    assert scripted.scripted_gait("modes") == [0.2] * 6
    assert scripted.scripted_trial("modes").name == "001_shape=modes_sigma0=0.2"
    assert scripted.scripted_gait("rolling") == [0.3, 0.4]


def test_every_study_starts_with_the_base_and_the_quieter_base(tmp_path):
    import optuna

    from agents import tune_families

    setup = tune_families._setup("joint", 32768)
    tune_families.queue_fixed_trials("joint", tmp_path, setup)
    tune_families.queue_fixed_trials("joint", tmp_path, setup)  # a resumed run: not again
    study = optuna.load_study(study_name="joint", storage=f"sqlite:///{tmp_path / 'study.db'}")
    trials = study.get_trials(deepcopy=False)
    assert [sorted(t.user_attrs) for t in trials] == [["base"], ["quiet"]]
    assert all(t.state.name == "WAITING" for t in trials)
    base, quiet = (t.system_attrs["fixed_params"] for t in trials)
    assert base["log_std_init"] == -1.0  # forward_joint_ppo.yaml's
    assert quiet == {**base, "log_std_init": -1.0 - tune_families.QUIETER}


def test_a_constant_gaits_net_travel_bounds_its_speed_along_the_heading():
    """``gait_runs`` (rolling_frequency, sidewinding_frequency): the COM's net travel in any
    direction is at least its travel along the heading, and the angle says how far off it went."""
    from benchmarks.gaits.rolling_frequency import gait_runs

    cell = gait_runs("sidewinding", [0.3, 0.3, 1.2, -2.5, -2.0], [10000], {"frequency": (-3, 3)})
    assert set(cell) >= {"body_lengths_per_s", "travel_body_lengths_per_s", "travel_angle_deg"}
    assert cell["travel_body_lengths_per_s"] >= abs(cell["body_lengths_per_s"]) - 1e-9
    assert 0.0 <= cell["travel_angle_deg"] <= 180.0
    assert cell["body_lengths_per_s"] == cell["body_lengths_per_s_min"]  # one seed
    with pytest.raises(ValueError, match="frequency"):  # 2.5 Hz is outside the family's own range
        gait_runs("sidewinding", [0.3, 0.3, 1.2, -2.5, -2.5], [10000], {})


def test_friction_timestep_variants_hold_inside_their_block_only():
    """``friction_timestep``'s variants run through the robot's public friction hook, and the
    env's own friction is back after each block (also after an error)."""
    from benchmarks.physics.friction_timestep import VARIANTS, variant
    from snake_env.robot import SnakeRobot

    for name in VARIANTS:
        with variant(name) as kwargs:
            hook = SnakeRobot.friction_hook
            assert (hook is None) == (name in ("default", "pybullet friction")), name
            assert kwargs == ({"friction": "pybullet"} if name == "pybullet friction" else {})
        assert SnakeRobot.friction_hook is None
    with variant("smoothing 0.03"):
        assert SnakeRobot.friction_hook.keywords == {"eps": 0.03}
    with pytest.raises(RuntimeError), variant("measured joint rates"):
        raise RuntimeError
    assert SnakeRobot.friction_hook is None


def test_physics_convergence_runs_every_familys_committed_gait():
    """``scripted_gaits``: each family's committed scripted gait, by its parameter names, and
    ``gait_action`` maps it back to the committed normalised action."""
    import gymnasium as gym
    import numpy as np

    from benchmarks.common import ENV_ID, FAMILIES, gait_action, scripted_gait, scripted_gaits

    gaits = scripted_gaits()
    assert tuple(gaits) == FAMILIES
    env = gym.make(ENV_ID, shape="rolling")
    try:
        assert list(gaits["rolling"]) == [p.name for p in env.unwrapped.controller.family.params]
        action = gait_action(env, gaits["rolling"])
        np.testing.assert_allclose(action, scripted_gait("rolling"), atol=1e-6)
    finally:
        env.close()


def test_benchmark_meta_is_the_projects_provenance():
    """``run_meta`` is :func:`agents.episodes.provenance` (one git description) and then the
    benchmark's own fields."""
    from agents.episodes import provenance
    from benchmarks.common import ENV_ID, run_meta

    meta, made = run_meta(env_id=ENV_ID, seeds=[0]), provenance()
    assert {"commit", "date", "cpu", "python", "machine"} <= set(meta)
    assert meta["commit"] == made["commit"] and meta["cpu"] == made["cpu"]
    assert list(meta)[-2:] == ["env_id", "seeds"] and meta["env_id"] == "snake_env:SnakeForward-v7"


def test_convergence_holds_a_turning_gait_to_its_turning_rate():
    from benchmarks.physics.convergence import compare

    ref = {"speed": 0.3, "net": 0.15, "angle": 10.0, "power": 7.0, "turn": 10.0, "rise": 0.0}
    close = {**ref, "net": 0.10, "angle": 60.0, "turn": 10.4}  # net and direction off: not held
    result = compare(close, ref)
    assert result["turning"] and set(result["ok"]) == {"speed", "power", "turn"}
    assert result["within"]
    assert not compare({**close, "turn": 10.6}, ref)["within"]  # 6 % faster turning
    # a slow turn: 8 % is 0.15 deg/s, 3 deg over the 20-s episode (within the 5 deg a straight
    # gait's direction is held to); 0.4 deg/s is not
    slow_turn = {**ref, "turn": 1.8}
    assert compare({**slow_turn, "net": 0.1, "turn": 1.65}, slow_turn)["within"]
    assert not compare({**slow_turn, "net": 0.1, "turn": 1.4}, slow_turn)["within"]
    straight = {**ref, "net": 0.29}
    off = compare({**straight, "angle": 16.0}, straight)  # 6 deg off its direction
    assert not off["turning"] and off["ok"] == {
        "speed": True,
        "power": True,
        "net": True,
        "angle": False,
    }
    helix = compare({**ref, "speed": 0.5, "rise": 0.004}, ref, ("power", "rise"))
    assert helix["within"] and set(helix["ok"]) == {"power", "rise"}


def test_convergence_learned_cases_are_each_familys_fastest_committed_policy():
    from benchmarks.common import RESULTS
    from benchmarks.physics.convergence import LEARNED
    from benchmarks.report.data import load

    by_family = load("families_tuned").by_family()
    for family, folder in LEARNED.items():
        assert (RESULTS / folder / "model.zip").is_file(), family
        if family not in by_family:  # not finished on this sweep yet: an earlier committed one
            assert folder.startswith("policies/"), family
            continue
        fastest = max(by_family[family], key=lambda t: t.eval["metrics"]["net_body_lengths_per_s"])
        assert folder == f"sweeps/families_tuned/trials/{fastest.name}", family


def test_convergence_references_are_8x_each_familys_own_rate_and_the_ladder_reads_tables(
    tmp_path, capsys
):
    import json

    from benchmarks.physics.convergence import (
        cases,
        load_reference,
        print_ladder,
        reference_setting,
    )

    all_cases = cases()
    rates = {name: reference_setting(c)["physics_hz"] for name, c in all_cases.items()}
    assert rates["rolling/bend1.75"] == 8 * 1920 and rates["sidewinding/learned"] == 8 * 240
    assert rates["serpenoid/scripted"] == rates["helix/pole"] == 8 * 240
    ref = load_reference()  # the committed reference: every case, each at its own setting
    assert {name: ref[name]["setting"] for name in all_cases} == {
        name: reference_setting(c) for name, c in all_cases.items()
    }
    # the ladder re-compares written tables against the reference, rate by rate
    base = {k: ref["serpenoid/scripted"][k] for k in ("speed", "net", "angle", "power", "turn")}
    rows = [{"case": "serpenoid/scripted", "default": {**base, "rise": 0.0}}]
    slow = [{"case": "serpenoid/scripted", "default": {**base, "rise": 0.0, "speed": 0.0}}]
    for hz, r in ((240, slow), (480, rows)):
        (tmp_path / f"{hz}.json").write_text(
            json.dumps({"meta": {"setting": {"physics_hz": hz}}, "rows": r})
        )
    ladder = print_ladder([tmp_path / "240.json", tmp_path / "480.json"], ref)
    assert ladder["serpenoid/scripted"][480.0]["within"]
    assert ladder["serpenoid/scripted"][240.0]["metric"] == "speed"
    assert not ladder["serpenoid/scripted"][240.0]["within"]
    assert "| serpenoid/scripted | speed -100.0 % ✗ |" in capsys.readouterr().out


def test_frequency_limit_is_the_speed_limit_over_the_peak_joint_slope():
    # rolling's joints turn by the arc's bend per segment once per roll: twice the bend, half
    # the frequency the joints can follow (small bends: the discretizer's chord fit is linear)
    import numpy as np

    from benchmarks.gaits.frequency_limits import controller, follow_limit

    ctrl = controller("rolling")
    small, large = (follow_limit(ctrl, np.array([b, 1.0])) for b in (0.5, 1.0))
    assert small["f_follow_hz"] / large["f_follow_hz"] == pytest.approx(2.0, rel=0.1)
    assert small["f_follow_hz"] * 2 * np.pi * small["peak_dq_dphase"] == pytest.approx(2.209)
    # the gait's own frequency does not enter: the limit is a property of the shape
    assert follow_limit(ctrl, np.array([0.5, -1.5]))["f_follow_hz"] == pytest.approx(
        small["f_follow_hz"]
    )


def test_a_tight_rolling_coil_asks_for_a_jump_a_loose_one_does_not():
    # issue 31: the helix's roll is smooth for a loose coil, but a tight one's targets jump at a
    # few roll angles (peak |dq/dphase| far above its median), with the joints' points unmoved
    import numpy as np

    from benchmarks.gaits.frequency_limits import HELIX_RISE, controller, helix_scan
    from snake_env.discretization import discretize

    tight, loose = helix_scan((0.11, 0.25))
    assert tight["peak_dq_dphase"] > 20 * tight["dq_dphase_median"]
    assert loose["peak_dq_dphase"] < 6 * loose["dq_dphase_median"]
    assert tight["f_follow_hz"] < 0.01 < loose["f_follow_hz"]
    ctrl = controller("helix", 12)
    curve = ctrl.family.curve(np.array([0.118, HELIX_RISE, 0.3]), 0.0)
    a, b = (discretize(curve, ctrl.link_lengths, theta_x0=r) for r in (0.1, 0.15))
    np.testing.assert_array_equal(a.points, b.points)
    assert np.abs(a.joint_angles - b.joint_angles).max() > 1.5  # the tail's targets flip


def test_the_goal_seeker_and_the_path_follower_steer_toward_their_targets():
    # the yardsticks' law: a target to the left of the body axis turns the serpenoid left
    # (a negative turn parameter), and the goal seeker reaches a goal 0.6 m away, 3 deg off
    # the body axis at reset (seed 10003)
    import gymnasium as gym
    import numpy as np

    from benchmarks.common import env_id, forward_gait
    from benchmarks.gaits.goal_seeking import seeking_policy
    from benchmarks.gaits.path_steering import bearing_policy
    from snake_env.metrics import rollout

    env = gym.make(env_id("Goal"), goal_distance=(0.6, 0.6))
    try:
        env.reset(seed=10003)
        base = env.unwrapped
        axis = base._state.head[:2] - base._state.com[:2]
        left = base._state.com[:2] + np.array([-axis[1], axis[0]])
        turn = bearing_policy(env, forward_gait(), 2.0, lambda b: left)(None)[2]
        assert turn == pytest.approx(-1.0)  # 90 deg to the left, clipped
        record = rollout(env, seeking_policy(env, forward_gait(), 2.0), 10003)
        assert record["is_success"] and record["length"] < 200
    finally:
        env.close()


def test_each_yardstick_family_has_its_gait_and_steering_entry():
    import gymnasium as gym
    import numpy as np

    from benchmarks.common import env_id, forward_gait, gait_action, scripted_gaits
    from benchmarks.gaits.path_steering import YARDSTICK_FAMILIES, family_gait

    for family in YARDSTICK_FAMILIES:
        env = gym.make(env_id("Path"), shape=family)
        try:
            gait, source, index = family_gait(env, family)
            names = [p.name for p in env.unwrapped.controller.family.params]
            assert names[index] == {"serpenoid": "turn", "modes": "yaw0"}[family]
            expected = (
                forward_gait()
                if family == "serpenoid"
                else gait_action(env, scripted_gaits((family,))[family])
            )
            assert np.asarray(gait).tolist() == pytest.approx(np.asarray(expected).tolist())
            assert source
        finally:
            env.close()


def test_the_steering_show_runs_a_policy_and_its_yardstick_on_the_same_path(tmp_path):
    import yaml
    from PIL import Image
    from tiny import tiny_config

    from agents import cli
    from benchmarks.common import RESULTS
    from benchmarks.gaits.steering_show import show

    cfg = tiny_config(env_id="snake_env:SnakePath-v7", total_timesteps=128, eval_freq=0)
    cfg["env_kwargs"]["frame"] = "body"
    run, config = tmp_path / "run", tmp_path / "path.yaml"
    config.write_text(yaml.safe_dump(cfg))
    assert cli.main(["train", str(config), "--run-dir", str(run), "--no-progress"]) == 0
    data = show("path", run, seed=10001, fig_dir=tmp_path / "fig")
    best = json.loads((RESULTS / "path_steering.json").read_text())["best"]
    assert data["yardstick_gain"] == float(best)  # the committed yardstick's tuned gain
    for name in ("steering_path.png", "steering_path.gif", "steering_path.json"):
        assert (tmp_path / "fig" / name).stat().st_size > 0
    steps = [e["steps"] for e in data["episodes"].values()]
    assert all(0 < n <= 32 for n in steps)
    gif = Image.open(tmp_path / "fig" / "steering_path.gif")
    assert gif.n_frames == (max(steps) + 1 + 1) // 2  # every 2nd frame of the longer episode
    assert gif.size[0] > 2 * 320  # the two panels side by side


def test_the_steering_show_sets_another_family_beside_its_own_yardstick(tmp_path):
    import yaml
    from tiny import tiny_config

    from agents import cli
    from benchmarks.common import RESULTS
    from benchmarks.gaits.steering_show import show

    cfg = tiny_config(env_id="snake_env:SnakeGoal-v7", total_timesteps=128, eval_freq=0)
    cfg["env_kwargs"].update(shape="modes", shape_kwargs={"n_pitch": 0}, frame="body")
    cfg["init_action"] = None
    run, config = tmp_path / "run", tmp_path / "goal.yaml"
    config.write_text(yaml.safe_dump(cfg))
    assert cli.main(["train", str(config), "--run-dir", str(run), "--no-progress"]) == 0
    data = show("goal", run, seed=10001, fig_dir=tmp_path / "fig")
    # the committed modes yardstick's tuned gain, on the modes' own files
    best = json.loads((RESULTS / "goal_seeking_modes.json").read_text())["best"]
    assert data["family"] == "modes" and data["yardstick_gain"] == float(best)
    for name in ("steering_goal_modes.png", "steering_goal_modes.gif", "steering_goal_modes.json"):
        assert (tmp_path / "fig" / name).stat().st_size > 0
    assert all(0 < e["steps"] for e in data["episodes"].values())


def test_the_serpenoid_steered_uphill_climbs_the_slope_and_the_constant_gait_does_not():
    from benchmarks.gaits.slope_climb import FAMILIES, run

    config, turn = FAMILIES["serpenoid"]
    seeds = range(10003, 10004)  # slope_climb.json: +0.061 steered, -0.193 constant
    steered = run(config, turn, {}, 1.0, seeds)["uphill_velocity"]
    constant = run(config, turn, {}, 0.0, seeds)["uphill_velocity"]
    assert steered > 0.03 and constant < 0.0
