"""``benchmarks.report``: tiny sweeps are collected into a committed copy and written up."""

import json
from pathlib import Path

import pytest
import yaml
from tiny import TINY, tiny_config

from agents.evaluate import evaluate_run
from agents.sweep import load_sweep, run_trial
from benchmarks.report import writer
from benchmarks.report.common import X, fmt
from benchmarks.report.data import collect, load
from benchmarks.report.gifs import make_gifs
from benchmarks.report.learning import first_reached


def _sweep_file(tmp: Path, name: str, base: dict, **fields) -> Path:
    (tmp / f"{name}_base.yaml").write_text(yaml.safe_dump(base), encoding="utf-8")
    sweep = {"name": name, "base": str(tmp / f"{name}_base.yaml"), "episodes": 2, **fields}
    path = tmp / f"{name}.yaml"
    path.write_text(yaml.safe_dump(sweep, sort_keys=False), encoding="utf-8")
    return path


def _tuned_base(tmp: Path) -> Path:
    """A tuned config of the tiny sweeps: other PPO settings, a warm start."""
    path = tmp / "tuned_serpenoid.yaml"
    kwargs = {**TINY["algo_kwargs"], "learning_rate": 0.0007}
    cfg = {**TINY, "algo_kwargs": kwargs, "init_action": [0.0, 0.0, 0.0, 0.4]}
    path.write_text(yaml.safe_dump(cfg), encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def committed(tmp_path_factory):
    """Three tiny sweeps run trial by trial (no Ray), then collected: (storage, dest, files)."""
    tmp = tmp_path_factory.mktemp("report")
    baseline = {"budget": 4, "popsize": 2, "episode_steps": 16, "episodes_per_candidate": 1,
                "eval_episodes": 1}  # fmt: skip
    goal = tiny_config(env_id="snake_env:SnakeGoal-v7")
    path = tiny_config(env_id="snake_env:SnakePath-v7")
    files = {
        "families": _sweep_file(
            tmp, "families", TINY, grid={"seed": [0], "env_kwargs.shape": ["serpenoid", "joint"]},
            transfer={"n_segments": [3]},
        ),
        "families_warm": _sweep_file(
            tmp, "families_warm", TINY, transfer={"n_segments": [3]},
            grid={"seed": [0], "family": [
                {"env_kwargs.shape": "serpenoid", "init_action": [0.0, 0.0, 0.0, 0.5]},
                {"env_kwargs.shape": "joint", "init_action": None},
            ]},
        ),
        "families_tuned": _sweep_file(
            tmp, "families_tuned", TINY, transfer={"n_segments": [3]},
            grid={"seed": [0], "family": [
                {"env_kwargs.shape": "serpenoid", "base": str(_tuned_base(tmp))},
                {"env_kwargs.shape": "joint", "init_action": None},
            ]},
        ),
        "scripted": _sweep_file(
            tmp, "scripted", {**TINY, "baseline": baseline}, run="baseline",
            grid={"env_kwargs.shape": ["serpenoid", "rolling"]},
        ),
        "goal": _sweep_file(tmp, "goal", goal, grid={"seed": [0, 1]}),
        "default_seeds": _sweep_file(tmp, "default_seeds", TINY, grid={"seed": [0, 1]}),
        "path": _sweep_file(tmp, "path", path, grid={"seed": [0]}),
        "terrain": _sweep_file(
            tmp, "terrain", TINY, grid={"env_kwargs.terrain": ["rough"],
                                        "family": [{"env_kwargs.shape": "serpenoid"}]},
        ),
    }  # fmt: skip
    storage = tmp / "storage"
    for name, path in files.items():
        sweep = load_sweep(path)
        # the last scripted and goal trials stay unrun: the report must say so
        full = ("families", "families_warm", "families_tuned", "path", "terrain", "default_seeds")
        todo = sweep.trials if name in full else sweep.trials[:1]
        for t in todo:
            run_trial(t.config, str(sweep.run_dir(storage, t)), sweep.episodes,
                      run_kind=sweep.run, transfer=sweep.transfer)  # fmt: skip
    dest = tmp / "committed"
    # a sweep named in the report but without its file yet is skipped, not an error
    written = collect(storage, dest, files={**files, "absent": tmp / "absent.yaml"})
    assert [p.parent.name for p in written] == [
        "families", "families_warm", "families_tuned", "scripted", "goal", "default_seeds",
        "path", "terrain",
    ]  # fmt: skip
    return storage, dest, files


def test_collect_keeps_the_policy_and_results_but_not_checkpoints(committed):
    storage, dest, _ = committed
    fam = load("families", dest)
    assert [t.name for t in fam.done()] == ["000_seed=0_shape=serpenoid", "001_seed=0_shape=joint"]
    t = fam.done()[0]
    assert t.folder.parent == dest / "families" / "trials"
    assert (t.folder / "model.zip").is_file() and not (t.folder / "checkpoints").exists()
    assert t.eval == json.loads(
        (storage / "families" / "trials" / t.name / "eval.json").read_text()
    )
    # the committed copy is a complete run folder: snake evaluate gives the same numbers
    again = evaluate_run(t.folder, episodes=2)
    assert again["mean_return"] == t.eval["mean_return"]
    scripted = load("scripted", dest)
    assert [x.row["status"] for x in scripted.trials] == ["completed", "pending"]
    assert scripted.trials[1].folder is None


def test_the_report_shows_every_finished_trial_and_lists_the_rest(committed, tmp_path):
    _, dest, _ = committed
    text = writer.build(dest, tmp_path / "figs")
    fam, scr, goal = (load(n, dest) for n in ("families_tuned", "scripted", "goal"))
    serp, joint = fam.done()
    # the report is built on the tuned sweep; SB3's start follows as section 3c
    assert "## 3. Learning: every action space from each family's scripted gait" in text
    sb3 = load("families", dest).done()[0]
    part_3c = text.split("### 3c. The same action spaces from SB3's start")[1].split("## 4.")[0]
    assert f"| {sb3.name} | {fmt(sb3.eval['mean_return'])} |" in part_3c
    assert serp.config["init_action"] == [0.0, 0.0, 0.0, 0.4] and sb3.config["init_action"] is None
    # section 3: the per-seed row carries the trial's own evaluation
    row = next(line for line in text.splitlines() if line.startswith(f"| {serp.name} | "))
    assert f"| {fmt(serp.eval['body_lengths_per_s'])} |" in row
    assert f"| {fmt(serp.eval['mean_return'])} |" in row
    # section 4: the scripted gait of serpenoid against the learned policy
    gait = scr.done()[0].baseline
    ratio = serp.eval["body_lengths_per_s"] / gait["body_lengths_per_s"]
    line = next(
        x
        for x in text.splitlines()
        if x.startswith("| serpenoid | " + fmt(gait["body_lengths_per_s"]))
    )
    assert f"{fmt(ratio, 2)}\u00d7" in line
    # section 5: transfer to 3 segments; joint space cannot
    three = serp.transfer["by_segments"]["3"]["body_lengths_per_s"]
    assert any(x.startswith(f"| {serp.name} |") and fmt(three) in x
               for x in text.split("## 5.")[1].splitlines())  # fmt: skip
    assert "Not transferable: joint (baseline action)" in text
    assert joint.transfer["not_transferable"]
    # sections 6 and 9: the finished goal trial, and the unrun trials by name
    assert goal.done()[0].name in text.split("## 6.")[1].split("## 7.")[0]
    assert "scripted/001_shape=rolling" in text and "goal/001_seed=1" in text
    # the budget a seed needed: the first periodic evaluation at the bar (speeds are recorded)
    assert len(serp.history["metrics"]["body_lengths_per_s"]) == len(serp.history["timesteps"])
    assert first_reached(serp, bar=-1.0) == serp.history["timesteps"][0]
    assert first_reached(serp, bar=1e9) is None
    assert (tmp_path / "figs" / "results_learning_curves.png").is_file()
    assert (tmp_path / "figs" / "results_transfer.png").is_file()
    # section 8: the policy learned on rough ground, beside the scripted terrain table
    rough = load("terrain", dest).done()[0].eval["forward_velocity"]
    sec8 = text.split("## 8.")[1].split("## 9.")[0].splitlines()
    line = next(x for x in sec8 if x.startswith("| serpenoid | ") and "1 seed" in x)
    assert f"{fmt(rough)} (1 seed)" in line
    # section 8: the path policy's row, with the path task's own metrics
    trial = load("path", dest).done()[0]
    row = next(x for x in sec8 if x.startswith(f"| {trial.name} | "))
    assert f"| {fmt(trial.eval['metrics']['lateral_error'])} |" in row
    assert f"| {fmt(trial.eval['success_rate'], 2)} |" in row
    assert "`snake_env:SnakeForward-v7`" in text and "`snake_env:SnakeGoal-v7`" in text


def test_the_tuned_sweep_leads_and_the_others_follow_as_comparisons(committed, tmp_path):
    _, dest, _ = committed
    text = writer.build(dest, tmp_path / "figs")
    tuned = load("families_tuned", dest).done()[0]
    assert tuned.config["algo_kwargs"]["learning_rate"] == 0.0007  # its own base config
    main = text.split("## 3. Learning: every action space")[1].split("### 3b.")[0]
    assert main.startswith(
        " from each family's scripted gait where it has one, some with their own base config"
    )
    assert f"| {tuned.name} | {fmt(tuned.eval['mean_return'])} |" in main
    warm = load("families_warm", dest).done()[0]
    part_3b = text.split("### 3b. The same action spaces from each family's scripted gait")[1]
    assert part_3b.startswith(" where it has one, one config for every action space")
    assert f"| {warm.name} | {fmt(warm.eval['mean_return'])} |" in part_3b.split("### 3c.")[0]
    assert (tmp_path / "figs" / "results_learning_curves_families_warm.png").is_file()
    sb3 = load("families", dest).done()[0]
    part_3c = text.split("### 3c. The same action spaces from SB3's start")[1].split("## 4.")[0]
    assert f"| {sb3.name} | {fmt(sb3.eval['mean_return'])} |" in part_3c
    assert make_gifs(dest, tmp_path)["serpenoid"]["trial"] == tuned.name


def test_section_0_is_the_default_seeds_sweep_against_the_scripted_gait(committed, tmp_path):
    from benchmarks.report.default_seeds import from_sweep, section

    _, dest, _ = committed
    gait_file = load("scripted", dest).done()[0].folder / "baseline.json"
    data = from_sweep(dest, gait_file)
    gait = json.loads(gait_file.read_text())
    trials = load("default_seeds", dest).done()
    assert [r["seed"] for r in data["runs"]] == [0, 1]
    for run, t in zip(data["runs"], trials, strict=True):
        per = [e["metrics"]["forward_velocity"] for e in t.eval["per_episode"]]
        assert run["per_episode"] == per and run["forward_velocity"] == t.eval["forward_velocity"]
        assert run["mean_ratio"] == pytest.approx(
            t.eval["forward_velocity"] / gait["forward_velocity"]
        )
    assert data["scripted"]["forward_velocity"] == gait["forward_velocity"]
    # without the sweep, the section reads the seed file it is given
    lines = section(tmp_path / "absent.json", source=tmp_path)
    assert any("is not there" in x for x in lines)
    assert from_sweep(tmp_path, gait_file) is None


def test_one_gif_per_family_shows_its_fastest_seed(committed, tmp_path):
    from PIL import Image

    _, dest, _ = committed
    index = make_gifs(dest, tmp_path)
    fam = load("families_tuned", dest)  # the sweep the report is built on
    assert set(index) == {"serpenoid", "joint"}
    for family, trials in fam.by_family().items():
        best = max(trials, key=lambda t: t.eval["body_lengths_per_s"])
        assert index[family]["trial"] == best.name
        with Image.open(tmp_path / f"learned_{family}.gif") as gif:
            assert gif.size == (240, 180) and gif.n_frames == index[family]["frames"]
    text = writer.build(dest, tmp_path)
    assert "![serpenoid](figures/learned_serpenoid.gif)" in text


def test_a_terrain_policy_is_set_beside_its_starting_gait_on_its_episodes(
    committed, tmp_path, monkeypatch
):
    """Section 8: with ``terrain_scripted.json``, each terrain trial's row gives the policy and
    the gait it started from on the same episodes, and their ratio."""
    from benchmarks.report import tasks

    _, dest, _ = committed
    trial = load("terrain", dest).done()[0]
    gait = {"forward_velocity": 0.004, "metrics": {},
            "per_episode": [{"metrics": {"forward_velocity": 0.01}}]}  # fmt: skip
    meta = {"env_id": "snake_env:SnakeForward-v7", "date": "2026-12-17", "commit": "abc"}
    (tmp_path / "terrain_scripted.json").write_text(
        json.dumps({"meta": meta, "trials": {trial.name: gait}}), encoding="utf-8"
    )
    monkeypatch.setattr(tasks, "RESULTS", tmp_path)
    lines = tasks._terrain_learned([load("terrain", dest), None])
    row = next(x for x in lines if x.startswith(f"| terrain | {trial.name} | "))
    ratio = trial.eval["forward_velocity"] / 0.004
    assert f"| {ratio:.2f}\u00d7 |" in row and f"| {fmt(0.004)} (0.010) |" in row
    # a gait that does not go forward gives no ratio (a ratio of two negatives reads as a gain)
    gait["forward_velocity"] = -0.02
    (tmp_path / "terrain_scripted.json").write_text(
        json.dumps({"meta": meta, "trials": {trial.name: gait}}), encoding="utf-8"
    )
    row = next(x for x in tasks._terrain_learned([load("terrain", dest)]) if trial.name in x)
    assert "| n/a |" in row


def test_learned_net_travel_reruns_a_committed_trial_on_its_episodes(committed):
    """``benchmarks/learning/learned_net_travel.py``: the re-run gives the committed speed along the
    heading, and each episode's net travel in any direction is at least its travel along it."""
    from benchmarks.learning.learned_net_travel import _trial

    _, dest, _ = committed
    t = load("families_tuned", dest).done()[0]
    r = _trial(t, 2)
    assert (
        r["body_lengths_per_s"] == r["committed_body_lengths_per_s"] == t.eval["body_lengths_per_s"]
    )
    along = [e["metrics"]["body_lengths_per_s"] for e in t.eval["per_episode"]]
    assert r["net_body_lengths_per_s"] >= sum(abs(a) for a in along) / len(along) - 1e-9
    assert len(r["travel_angle_deg"]) == 2
    assert all(-180.0 < a <= 180.0 for a in r["travel_angle_deg"])


def test_the_per_seed_table_says_how_far_a_rerun_reproduced_it(committed):
    """Section 3: with a re-run of the sweep's policies, the text counts the rows it gives to the
    last digit and names the largest difference; without one it claims nothing."""
    from benchmarks.report.learning import _reproduced

    _, dest, _ = committed
    fam = load("families_tuned", dest)
    a, b = fam.done()[:2]
    meta = {"sweep": fam.name, "date": "2026-12-17T20:00:00", "commit": "abc"}
    trials = {
        a.name: {"body_lengths_per_s": a.result["body_lengths_per_s"]},
        b.name: {"body_lengths_per_s": b.result["body_lengths_per_s"] + 0.25},
    }
    (text,) = _reproduced(fam, {"meta": meta, "trials": trials})
    assert "1 of 2 policies give their row to the last digit" in text
    assert f"differ by up to {fmt(0.25)} BL/s ({b.name})" in text
    (plain,) = _reproduced(fam, None)
    assert "Re-run" not in plain and "last digit" not in plain


def test_the_slope_section_sets_each_learned_climb_beside_the_scripted_one(tmp_path, monkeypatch):
    from benchmarks.report import tasks
    from benchmarks.report.data import SweepResult, TrialResult

    def row(v, episodes):
        return {"uphill_velocity": v, "uphill_body_lengths_per_s": v, "per_episode": episodes}

    fixed = {
        "backward_friction_0.3": row(0.06, [0.05]),
        "backward_friction_none": row(-0.1, [-0.2]),
    }
    meta = {"env_id": "snake_env:SnakeSlope-v7", "seeds": [10000, 10001], "commit": "abc"}
    gains = {"0.0": row(-0.02, [-0.03, -0.01]), "3.0": row(0.04, [0.03, 0.05])}
    serpenoid = {"meta": meta, "gains": gains, "best": "3.0", "fixed_heading": fixed}
    (tmp_path / "slope_climb.json").write_text(json.dumps({"families": {"serpenoid": serpenoid}}))
    monkeypatch.setattr(tasks, "RESULTS", tmp_path)
    lines = tasks._slope(None)
    scripted = next(x for x in lines if x.startswith("| ") and "(-0.030)" in x)
    assert scripted.endswith(
        "| -0.020 (-0.030) | +0.040 (+0.030) | +0.060 (+0.050) | -0.100 (-0.200) |"
    )
    assert "2 seeds from 10000" in "\n".join(lines) and "has not been collected" in lines[-2]
    per_episode = [{"metrics": {"forward_velocity": v}} for v in (0.05, 0.07)]
    result = {"forward_velocity": 0.06, "body_lengths_per_s": 0.059, "power": 6.0}
    trial = TrialResult({"trial": "000_seed=0", "status": "completed"}, None,
                        eval={**result, "per_episode": per_episode})  # fmt: skip
    sweep = {"base": "configs/slope_ppo_serpenoid.yaml", "grid": {"seed": [0]}, "episodes": 2}
    sweep["eval_seed"] = 10000
    lines = tasks._slope(SweepResult("slope_v6_serpenoid", sweep, {}, [trial]))
    assert (
        "| 000_seed=0 | +0.060 (+0.050) | 0.059 | -0.020 | +0.040 | 1.50\u00d7 | 6.000 |" in lines
    )
    sweep["episodes"] = 5  # other episodes than the scripted climb's: no ratio
    lines = tasks._slope(SweepResult("slope_v6_serpenoid", sweep, {}, [trial]))
    assert "| 000_seed=0 | +0.060 (+0.050) | 0.059 | n/a | n/a | n/a | 6.000 |" in lines


def test_a_family_s_pure_rl_rows_are_scored_against_its_own_yardsticks():
    from benchmarks.report import tasks
    from benchmarks.report.data import SweepResult, TrialResult

    def sweep(name: str, result: dict) -> SweepResult:
        trial = TrialResult({"trial": "000_seed=0", "status": "completed"}, None,
                            eval=result, state={"num_timesteps": 64})  # fmt: skip
        spec = {"base": f"configs/{name}.yaml", "grid": {"seed": [0]}, "episodes": 20}
        return SweepResult(name, {**spec, "eval_seed": 10000}, {}, [trial])

    goal = sweep("goal_v6_modes", {"success_rate": 1.0, "power": 9.0, "per_episode": [],
                                   "metrics": {"completion_time": 1.5}})  # fmt: skip
    lines = tasks._goal_v6(None, {}, None, {"modes": (goal, None)})
    text = "\n".join(lines)
    assert "pure PPO (the curvature modes' gait" in text
    assert "stage two" not in text
    two = tasks._goal_v6(None, {}, None, {"modes": (goal, goal)})
    assert any("pure PPO, stage two (each seed's curvature modes' policy" in x for x in two)
    assert "| 000_seed=0 | 64 | 1.00 | 1.50 | n/a | 9.000 |" in lines
    assert any(x.startswith("- 000_seed=0: meets both") for x in lines)
    path = sweep("path_v6_modes", {"success_rate": 0.5, "power": 7.0, "metrics": {
        "lateral_error": 0.5, "lateral_error_max": 1.0, "completion_time": 9.0}})  # fmt: skip
    lines = tasks._path(None, None, None, {}, {"modes": (path, None)})
    assert "| 000_seed=0 | 64 | 0.50 | 0.500 | 1.000 | 9.00 | 7.000 |" in lines
    verdict = next(x for x in lines if x.startswith("- 000_seed=0:"))
    assert "misses success, lateral error" in verdict


def test_item_4_judges_each_family_on_its_measure_against_its_gait(tmp_path):
    from benchmarks.learning.families_vs_scripted import BARS, measure
    from benchmarks.report.scripted import item4_lines

    evaluation = {"body_lengths_per_s": 0.2, "metrics": {"net_body_lengths_per_s": 0.4}}
    assert measure(evaluation, BARS["sidewinding"][0]) == 0.4  # net travel, any direction
    assert measure(evaluation, BARS["bezier"][0]) == 0.2  # along the heading

    def row(family, seed, policy, scripted):
        kind, bar = BARS[family]
        ratio = policy / scripted
        meets = policy >= bar and ratio >= 1
        return {"family": family, "seed": seed, "measure": kind, "bar": bar, "policy": policy,
                "scripted": scripted, "ratio": ratio, "meets": meets}  # fmt: skip

    rows = {f"m{s}": row("modes", s, 0.9 if s else 0.6, 0.7) for s in range(5)}
    rows |= {f"w{s}": row("sidewinding", s, 0.35, 0.4) for s in range(3)}
    data = {
        "meta": {"env_id": "snake_env:SnakeForward-v7", "seeds_needed": 4},
        "trials": rows,
        "families": {
            "modes": {"seeds": 5, "meet": 4, "met": True},
            "sidewinding": {"seeds": 3, "meet": 0, "met": False},
        },
    }
    path = tmp_path / "families_vs_scripted.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    table = {
        line.split("|")[1].strip(): line for line in item4_lines(path) if line.startswith("| ")
    }
    assert table["curvature modes"].endswith("| 4 of 5 | **met** |")
    assert f"s0 0.600 / 0.700, 0.86{X}" in table["curvature modes"]
    assert table["sidewinding"].endswith("| 0 of 3 | **not met** |")  # 2 seeds left cannot make 4
    assert table["rolling"].endswith("| open |")
