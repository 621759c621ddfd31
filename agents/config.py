"""Training configuration: schema, embedded default, loading and validation.

A config is a YAML mapping (read with ``yaml.safe_load`` only). Every key is checked before
anything starts: an unknown key, a wrong type or an unknown algorithm raises
:class:`~agents.errors.ConfigError` with a one-line message that names the key.

Keys: ``env_id``, ``env_kwargs`` (passed to ``gym.make``, so ``max_episode_steps`` works there
too), ``eval_env_kwargs`` (what the evaluation envs set differently: the periodic evaluation,
``snake evaluate`` and a sweep's final one, e.g. a training-only termination off; same spaces),
``algo`` (one of :data:`ALGO_NAMES`), ``policy``, ``algo_kwargs`` (constructor arguments
of the algorithm, checked against its signature; ``policy_kwargs`` as plain YAML with
``activation_fn`` by name; ``"lin_<x>"`` for linear schedules; ``action_noise`` as
``{type, sigma}``), ``n_envs``, ``vec_env`` (``auto``, ``dummy`` or ``subproc``),
``total_timesteps``, ``seed``, ``eval_freq``,
``eval_episodes``, ``checkpoint_freq`` (both in total env steps; 0 disables), ``normalize``
(bool or VecNormalize options), ``device``, ``torch_threads``, ``baseline`` (the CMA-ES
search of ``snake baseline``), ``init_action`` (the policy's deterministic action at the start
of training: a list, or a ``snake baseline`` JSON whose ``tuned_action`` is used; see
:func:`agents.train.apply_init_action`), ``init_model`` (start from a trained agent instead:
a run folder, whose newest saved model and VecNormalize statistics are loaded, or a model
``.zip``; ``{seed}`` in the path becomes the config's seed, so a seed sweep continues each
seed's own run; see :func:`agents.run.resolve_init_model`), ``init_std`` (PPO, A2C: the
exploration std per action dimension at the start of training, in place of ``log_std_init``'s
one value for all; see :func:`agents.train.apply_init_std`), ``mirror`` (PPO, A2C: a policy
whose action for the mirrored observation is the mirrored action, :mod:`agents.mirror`;
default false) and ``critic_warmup`` (PPO, A2C:
for the first this many env steps only the value function learns, so a warm-started policy is
not moved by the advantages of an untrained critic; default 0).
"""

from __future__ import annotations

import copy
import inspect
import json
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents.errors import ConfigError

#: Algorithms that ``snake train`` can run (all from stable-baselines3).
ALGO_NAMES: tuple[str, ...] = ("PPO", "SAC", "TD3", "A2C", "DDPG")

#: Name used for the run folder when ``snake train`` gets no config file.
DEFAULT_CONFIG_NAME = "forward_ppo"

#: The shipped ``configs/forward_ppo.yaml``, embedded so ``snake train`` works without a file.
#: ``tests/test_configs.py`` checks that the two stay identical.
DEFAULT_CONFIG: dict[str, Any] = {
    "env_id": "snake_env:SnakeForward-v7",
    "env_kwargs": {"shape": "serpenoid", "n_segments": 8},
    "algo": "PPO",
    "policy": "MlpPolicy",
    "algo_kwargs": {
        "n_steps": 512,
        "batch_size": 128,
        "n_epochs": 10,
        "learning_rate": 0.001,
        "gamma": 0.99,
        "gae_lambda": 0.95,
        "clip_range": 0.2,
        "ent_coef": 0.0,
        "policy_kwargs": {
            "net_arch": {"pi": [64, 64], "vf": [64, 64]},
            "activation_fn": "tanh",
            "log_std_init": -2.0,
        },
    },
    "n_envs": 2,
    "vec_env": "auto",
    "total_timesteps": 49152,
    "seed": 0,
    "eval_freq": 16384,
    "eval_episodes": 3,
    "checkpoint_freq": 8192,
    "normalize": {"norm_obs": True, "norm_reward": True, "clip_obs": 10.0},
    "device": "cpu",
    "torch_threads": 1,
    "baseline": {
        "budget": 128,
        "popsize": 8,
        "sigma0": 0.5,
        "episode_steps": 200,
        "episodes_per_candidate": 2,
        "eval_episodes": 10,
        "n_workers": 2,
        "x0": "family",
    },
    # the tuned scripted gait, benchmarks/results/scripted/forward_serpenoid.json (tuned_action)
    "init_action": [-0.045606177, -0.24421293, -0.013836325, 0.8336635],
    "critic_warmup": 0,
}

_REQUIRED = object()

#: Keys of ``algo_kwargs`` that ``snake train`` sets itself, with where they come from instead.
_MANAGED_ALGO_KWARGS = {
    "policy": "set it with the top-level key 'policy'",
    "env": "the environment comes from 'env_id' and 'env_kwargs'",
    "seed": "set it with the top-level key 'seed'",
    "device": "set it with the top-level key 'device'",
    "verbose": "use 'snake train --verbose'",
    "tensorboard_log": "TensorBoard logs always go to RUN_DIR/tb",
    "_init_setup_model": "it is internal to stable-baselines3",
}

#: Hyperparameters that may be a linear schedule written as the string ``"lin_<initial>"``.
_SCHEDULE_KWARGS = ("learning_rate", "clip_range", "clip_range_vf")

#: ``policy_kwargs.activation_fn`` names and the torch modules they stand for.
ACTIVATION_FNS = ("tanh", "relu", "elu", "leaky_relu", "gelu", "silu", "sigmoid")

_NORMALIZE_KEYS: dict[str, tuple[str, Callable[[Any], bool]]] = {
    "norm_obs": ("a boolean", lambda v: isinstance(v, bool)),
    "norm_reward": ("a boolean", lambda v: isinstance(v, bool)),
    "clip_obs": ("a number > 0", lambda v: _is_number(v) and v > 0),
    "clip_reward": ("a number > 0", lambda v: _is_number(v) and v > 0),
    "gamma": ("a number in (0, 1]", lambda v: _is_number(v) and 0 < v <= 1),
    "epsilon": ("a number > 0", lambda v: _is_number(v) and v > 0),
}

_ACTION_NOISE_TYPES = ("normal", "ornstein_uhlenbeck")


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _is_plain(value: Any) -> bool:
    """True for values YAML can write back: None, bool, number, str, lists and str-keyed dicts."""
    if value is None or isinstance(value, bool | int | float | str):
        return True
    if isinstance(value, list | tuple):
        return all(_is_plain(v) for v in value)
    if isinstance(value, Mapping):
        return all(isinstance(k, str) and _is_plain(v) for k, v in value.items())
    return False


@dataclass(frozen=True)
class _Field:
    kind: str
    check: Callable[[Any], bool]
    default: Any = _REQUIRED


_BASELINE_FIELDS: dict[str, _Field] = {
    "budget": _Field("an integer >= 2 (CMA-ES evaluations)", lambda v: _is_int(v) and v >= 2, 96),
    "popsize": _Field("an integer >= 2 or null", lambda v: v is None or (_is_int(v) and v >= 2), 8),
    "sigma0": _Field("a number > 0", lambda v: _is_number(v) and v > 0, 0.5),
    "episode_steps": _Field(
        "an integer >= 1 or null", lambda v: v is None or (_is_int(v) and v >= 1), 200
    ),
    "episodes_per_candidate": _Field("an integer >= 1", lambda v: _is_int(v) and v >= 1, 1),
    "eval_episodes": _Field("an integer >= 1", lambda v: _is_int(v) and v >= 1, 5),
    "n_workers": _Field("an integer >= 1", lambda v: _is_int(v) and v >= 1, 1),
    "x0": _Field(
        "'family', 'centre' or a list of numbers in [-1, 1]",
        lambda v: (
            v in ("family", "centre")
            or (
                isinstance(v, list | tuple)
                and len(v) > 0
                and all(_is_number(x) and -1.0 <= x <= 1.0 for x in v)
            )
        ),
        "family",
    ),
}

_FIELDS: dict[str, _Field] = {
    "env_id": _Field("a non-empty string", lambda v: isinstance(v, str) and bool(v.strip())),
    "env_kwargs": _Field("a mapping", lambda v: isinstance(v, Mapping), {}),
    "eval_env_kwargs": _Field("a mapping", lambda v: isinstance(v, Mapping), {}),
    "algo": _Field("a string", lambda v: isinstance(v, str)),
    "policy": _Field("a string", lambda v: isinstance(v, str), "MlpPolicy"),
    "algo_kwargs": _Field("a mapping", lambda v: isinstance(v, Mapping), {}),
    "n_envs": _Field("an integer >= 1", lambda v: _is_int(v) and v >= 1, 1),
    "vec_env": _Field(
        "one of 'auto', 'dummy', 'subproc'", lambda v: v in ("auto", "dummy", "subproc"), "auto"
    ),
    "total_timesteps": _Field("an integer >= 1", lambda v: _is_int(v) and v >= 1),
    "seed": _Field("an integer >= 0 or null", lambda v: v is None or (_is_int(v) and v >= 0), 0),
    "critic_warmup": _Field("an integer >= 0 (env steps)", lambda v: _is_int(v) and v >= 0, 0),
    "eval_freq": _Field("an integer >= 0 (0 disables)", lambda v: _is_int(v) and v >= 0, 10000),
    "eval_episodes": _Field("an integer >= 1", lambda v: _is_int(v) and v >= 1, 5),
    "checkpoint_freq": _Field(
        "an integer >= 0 (0 disables)", lambda v: _is_int(v) and v >= 0, 10000
    ),
    "normalize": _Field(
        "a boolean or a mapping of VecNormalize options",
        lambda v: isinstance(v, bool | Mapping),
        False,
    ),
    "device": _Field("one of 'cpu', 'cuda', 'auto'", lambda v: v in ("cpu", "cuda", "auto"), "cpu"),
    "torch_threads": _Field(
        "an integer >= 1 or null", lambda v: v is None or (_is_int(v) and v >= 1), None
    ),
    "baseline": _Field("a mapping", lambda v: isinstance(v, Mapping), {}),
    "init_action": _Field(
        "null, a list of numbers in [-1, 1] or the path of a `snake baseline` JSON",
        lambda v: (
            v is None
            or (isinstance(v, str) and bool(v.strip()))
            or (
                isinstance(v, list)
                and bool(v)
                and all(_is_number(x) and -1.0 <= x <= 1.0 for x in v)
            )
        ),
        None,
    ),
    "init_std": _Field(
        "null or a list of numbers > 0 (one per action dimension)",
        lambda v: (
            v is None
            or (isinstance(v, list) and bool(v) and all(_is_number(x) and x > 0 for x in v))
        ),
        None,
    ),
    "mirror": _Field("a boolean", lambda v: isinstance(v, bool), False),
    "init_model": _Field(
        "null or the path of a run folder or a model .zip",
        lambda v: v is None or (isinstance(v, str) and bool(v.strip())),
        None,
    ),
}

#: Top-level keys a config may have.
CONFIG_KEYS: tuple[str, ...] = tuple(_FIELDS)


def _type_name(value: Any) -> str:
    return type(value).__name__ if value is not None else "null"


def _bad(source: str, key: str, kind: str, value: Any) -> ConfigError:
    return ConfigError(f"{source}: key '{key}' must be {kind}, got {value!r} ({_type_name(value)})")


def _check_mapping(
    source: str, prefix: str, raw: Mapping[str, Any], fields: Mapping[str, _Field]
) -> dict[str, Any]:
    """Check ``raw`` against ``fields``; return a copy with defaults filled in."""
    for key in raw:
        if key not in fields:
            allowed = ", ".join(fields)
            raise ConfigError(f"{source}: unknown key '{prefix}{key}' (allowed: {allowed})")
    out: dict[str, Any] = {}
    for key, field in fields.items():
        if key not in raw:
            if field.default is _REQUIRED:
                raise ConfigError(f"{source}: missing required key '{prefix}{key}'")
            out[key] = copy.deepcopy(field.default)
            continue
        value = raw[key]
        if not field.check(value):
            raise _bad(source, prefix + key, field.kind, value)
        out[key] = copy.deepcopy(value)
    return out


def algo_class(name: str) -> type:
    """Return the stable-baselines3 class for an algorithm name such as ``"PPO"``.

    Args:
        name: One of :data:`ALGO_NAMES` (case-insensitive).

    Returns:
        The algorithm class.
    """
    import stable_baselines3 as sb3

    upper = name.upper()
    if upper not in ALGO_NAMES:
        raise ConfigError(f"unknown algo '{name}' (choose from {', '.join(ALGO_NAMES)})")
    return getattr(sb3, upper)


def algo_defaults(name: str) -> dict[str, Any]:
    """The keyword defaults of the stable-baselines3 algorithm ``name`` (e.g. PPO's ``gamma``)."""
    return {k: v for k, v in _init_defaults(algo_class(name)).items() if v is not _REQUIRED}


def _init_defaults(cls: type, skip: tuple[str, ...] = ()) -> dict[str, Any]:
    """Keyword parameters of ``cls.__init__`` and their defaults (``_REQUIRED`` if none)."""
    params = inspect.signature(cls.__init__).parameters
    out: dict[str, Any] = {}
    for name, param in params.items():
        if name == "self" or name in skip:
            continue
        if param.kind in (param.VAR_POSITIONAL, param.VAR_KEYWORD):
            continue
        out[name] = _REQUIRED if param.default is param.empty else param.default
    return out


def _is_lin_schedule(value: Any) -> bool:
    if not isinstance(value, str) or not value.startswith("lin_"):
        return False
    try:
        float(value[4:])
    except ValueError:
        return False
    return True


def _check_algo_value(source: str, key: str, value: Any, default: Any) -> None:
    """Type-check one hyperparameter against the type of its stable-baselines3 default."""
    full = f"algo_kwargs.{key}"
    if not _is_plain(value):
        raise _bad(source, full, "a plain YAML value", value)
    if key in _SCHEDULE_KWARGS:
        ok = _is_number(value) or _is_lin_schedule(value) or (value is None and default is None)
        if not ok:
            raise _bad(source, full, "a number or a linear schedule 'lin_<initial>'", value)
        return
    if key == "train_freq":
        ok = (_is_int(value) and value >= 1) or (
            isinstance(value, list | tuple)
            and len(value) == 2
            and _is_int(value[0])
            and value[0] >= 1
            and value[1] in ("step", "episode")
        )
        if not ok:
            raise _bad(source, full, "an integer >= 1 or [n, 'step'|'episode']", value)
        return
    if key == "action_noise":
        _check_action_noise(source, value)
        return
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise _bad(source, full, "a boolean", value)
    elif _is_int(default):
        if not _is_int(value):
            raise _bad(source, full, "an integer", value)
    elif isinstance(default, float):
        if not _is_number(value):
            raise _bad(source, full, "a number", value)
    elif isinstance(default, str):
        if not (isinstance(value, str) or _is_number(value)):
            raise _bad(source, full, "a string or a number", value)


def _check_action_noise(source: str, value: Any) -> None:
    if value is None:
        return
    if not isinstance(value, Mapping):
        raise _bad(source, "algo_kwargs.action_noise", "a mapping {type, sigma} or null", value)
    for key in value:
        if key not in ("type", "sigma"):
            raise ConfigError(
                f"{source}: unknown key 'algo_kwargs.action_noise.{key}' (allowed: type, sigma)"
            )
    if value.get("type") not in _ACTION_NOISE_TYPES:
        raise _bad(
            source,
            "algo_kwargs.action_noise.type",
            f"one of {', '.join(_ACTION_NOISE_TYPES)}",
            value.get("type"),
        )
    sigma = value.get("sigma", 0.1)
    if not (_is_number(sigma) and sigma > 0):
        raise _bad(source, "algo_kwargs.action_noise.sigma", "a number > 0", sigma)


def _check_net_arch(source: str, value: Any) -> None:
    def int_list(v: Any) -> bool:
        return isinstance(v, list) and all(_is_int(x) and x >= 1 for x in v)

    if int_list(value):
        return
    if isinstance(value, Mapping) and value and all(k in ("pi", "vf", "qf") for k in value):
        if all(int_list(v) for v in value.values()):
            return
    raise _bad(
        source,
        "algo_kwargs.policy_kwargs.net_arch",
        "a list of layer sizes or a mapping with keys pi/vf/qf of lists",
        value,
    )


def _check_policy_kwargs(source: str, value: Any, cls: type, policy: str) -> None:
    if not isinstance(value, Mapping):
        raise _bad(source, "algo_kwargs.policy_kwargs", "a mapping", value)
    policy_cls = cls.policy_aliases[policy]
    allowed = _init_defaults(policy_cls, skip=("observation_space", "action_space", "lr_schedule"))
    for key, item in value.items():
        full = f"algo_kwargs.policy_kwargs.{key}"
        if key not in allowed:
            raise ConfigError(
                f"{source}: unknown key '{full}' for {cls.__name__} {policy} "
                f"(allowed: {', '.join(allowed)})"
            )
        if key == "net_arch":
            _check_net_arch(source, item)
        elif key == "activation_fn":
            if item not in ACTIVATION_FNS:
                raise _bad(source, full, f"one of {', '.join(ACTIVATION_FNS)}", item)
        elif not _is_plain(item) or (isinstance(item, str) and key.endswith("_class")):
            raise _bad(source, full, "a plain YAML value (classes cannot be configured)", item)
        else:
            _check_algo_value(source, f"policy_kwargs.{key}", item, allowed[key])


def _check_algo_kwargs(source: str, algo_kwargs: Mapping[str, Any], cls: type, policy: str) -> None:
    allowed = _init_defaults(cls)
    for key, value in algo_kwargs.items():
        if not isinstance(key, str):
            raise ConfigError(f"{source}: algo_kwargs keys must be strings, got {key!r}")
        if key in _MANAGED_ALGO_KWARGS:
            raise ConfigError(
                f"{source}: key 'algo_kwargs.{key}' is not allowed: {_MANAGED_ALGO_KWARGS[key]}"
            )
        if key not in allowed:
            names = ", ".join(k for k in allowed if k not in _MANAGED_ALGO_KWARGS)
            raise ConfigError(
                f"{source}: unknown key 'algo_kwargs.{key}' for {cls.__name__} (allowed: {names})"
            )
        if key == "policy_kwargs":
            if value is not None:
                _check_policy_kwargs(source, value, cls, policy)
            continue
        _check_algo_value(source, key, value, allowed[key])


def validate_config(raw: Any, source: str = "config") -> dict[str, Any]:
    """Validate a config mapping and return it resolved (defaults filled in, algo upper-case).

    Args:
        raw: The parsed YAML document.
        source: Where it came from, used as the prefix of error messages.

    Returns:
        A new, fully resolved config dict made of plain YAML types.

    Raises:
        ConfigError: If anything is wrong; the message names the offending key.
    """
    if not isinstance(raw, Mapping):
        raise ConfigError(
            f"{source}: the top level must be a mapping of keys, got {_type_name(raw)}"
        )
    for key in raw:
        if not isinstance(key, str):
            raise ConfigError(f"{source}: keys must be strings, got {key!r}")
    cfg = _check_mapping(source, "", raw, _FIELDS)

    for name in ("env_kwargs", "eval_env_kwargs"):
        for key in cfg[name]:
            if not isinstance(key, str):
                raise ConfigError(f"{source}: {name} keys must be strings, got {key!r}")
        if not _is_plain(cfg[name]):
            raise _bad(source, name, "a mapping of plain YAML values", cfg[name])
        cfg[name] = dict(cfg[name])

    if cfg["algo"].upper() not in ALGO_NAMES:
        raise ConfigError(
            f"{source}: key 'algo' names an unknown algorithm {cfg['algo']!r} "
            f"(choose from {', '.join(ALGO_NAMES)})"
        )
    cfg["algo"] = cfg["algo"].upper()
    cls = algo_class(cfg["algo"])
    if cfg["policy"] not in cls.policy_aliases:
        raise _bad(source, "policy", f"one of {', '.join(cls.policy_aliases)}", cfg["policy"])
    _check_algo_kwargs(source, cfg["algo_kwargs"], cls, cfg["policy"])
    cfg["algo_kwargs"] = _plain(cfg["algo_kwargs"])
    if cfg["init_model"] is not None and cfg["init_action"] is not None:
        raise ConfigError(
            f"{source}: 'init_model' and 'init_action' both say where the policy starts; "
            "set one of them to null"
        )
    if cfg["init_model"] is not None and cfg["init_std"] is not None:
        raise ConfigError(
            f"{source}: 'init_model' brings its own exploration std; set 'init_std' to null"
        )
    if cfg["init_std"] is not None and (
        cfg["algo"] not in ("PPO", "A2C") or cfg["algo_kwargs"].get("use_sde")
    ):
        raise ConfigError(
            f"{source}: key 'init_std' needs PPO or A2C with a diagonal Gaussian policy "
            "(use_sde off), whose log_std it sets"
        )
    if cfg["mirror"] and (
        cfg["algo"] not in ("PPO", "A2C")
        or cfg["policy"] != "MlpPolicy"
        or cfg["algo_kwargs"].get("use_sde")
    ):
        raise ConfigError(
            f"{source}: key 'mirror' needs PPO or A2C with MlpPolicy and a diagonal Gaussian "
            "(use_sde off), which it makes mirror-symmetric"
        )
    if cfg["critic_warmup"] and cfg["algo"] not in ("PPO", "A2C"):
        raise ConfigError(
            f"{source}: key 'critic_warmup' needs an actor-critic algorithm (PPO, A2C), "
            f"not {cfg['algo']}"
        )

    normalize = cfg["normalize"]
    if isinstance(normalize, Mapping):
        for key, value in normalize.items():
            if key not in _NORMALIZE_KEYS:
                allowed = ", ".join(_NORMALIZE_KEYS)
                raise ConfigError(
                    f"{source}: unknown key 'normalize.{key}' "
                    f"(allowed: {allowed}, or use true/false)"
                )
            kind, check = _NORMALIZE_KEYS[key]
            if not check(value):
                raise _bad(source, f"normalize.{key}", kind, value)
        cfg["normalize"] = dict(normalize)

    cfg["baseline"] = _check_mapping(source, "baseline.", cfg["baseline"], _BASELINE_FIELDS)
    return cfg


def _plain(value: Any) -> Any:
    """Deep-convert mappings to dicts and tuples to lists so the config dumps as plain YAML."""
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value


def load_config(path: str | Path) -> dict[str, Any]:
    """Read a YAML config file with ``yaml.safe_load`` and validate it.

    Args:
        path: The YAML file.

    Returns:
        The resolved config (see :func:`validate_config`).

    Raises:
        ConfigError: If the file is missing, is not valid YAML, or fails validation.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"config file not found: {path}") from None
    except OSError as exc:
        raise ConfigError(f"cannot read config file {path}: {exc.strerror or exc}") from None
    try:
        raw = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(f"{path}: invalid YAML{where}: {problem}") from None
    return validate_config(raw, source=str(path))


def set_dotted(cfg: dict[str, Any], key: str, value: Any, source: str) -> None:
    """Set ``cfg[a][b]... = value`` for ``key = "a.b..."``, creating missing mappings.

    Raises:
        ConfigError: When a part of the path holds something other than a mapping.
    """
    parts = key.split(".")
    if not all(parts):
        raise ConfigError(f"{source}: {key!r} is not a config key (empty part)")
    node = cfg
    for i, part in enumerate(parts[:-1]):
        child = node.setdefault(part, {})
        if not isinstance(child, dict):
            where = ".".join(parts[: i + 1])
            raise ConfigError(f"{source}: {key!r}: {where!r} is not a mapping")
        node = child
    node[parts[-1]] = copy.deepcopy(value)


class _SettingLoader(yaml.SafeLoader):
    """YAML for ``--set`` values that reads ``3e-4`` and ``1e-05`` (no dot) as floats.

    YAML 1.1 reads them as strings, and Python prints small floats so; this holds inside lists.
    """


_SettingLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)[eE][+-]?\d+$"),
    list("+-0123456789."),
)


def parse_setting(text: str) -> tuple[str, Any]:
    """Split a command line's ``KEY=VALUE`` into a dotted config key and a YAML value.

    ``algo_kwargs.learning_rate=3e-4`` gives ``("algo_kwargs.learning_rate", 0.0003)``,
    ``init_action=null`` gives ``("init_action", None)``, ``env_kwargs.shape=bezier`` a string;
    ``3e-4`` is a float (YAML 1.1 would read it as a string).

    Raises:
        ConfigError: The text has no ``=``, an empty key, or a value that is not YAML.
    """
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ConfigError(f"--set {text!r}: expected KEY=VALUE (a dotted config key)")
    try:
        value = yaml.load(raw, Loader=_SettingLoader) if raw.strip() else None
    except yaml.YAMLError:
        raise ConfigError(f"--set {key}: the value {raw!r} is not YAML") from None
    return key, value


def apply_settings(cfg: Mapping[str, Any], settings: list[str] | tuple[str, ...]) -> dict[str, Any]:
    """The config ``cfg`` with each ``KEY=VALUE`` of ``settings`` set (in order), validated.

    Raises:
        ConfigError: A setting is malformed or the resulting config is not valid.
    """
    out = copy.deepcopy(dict(cfg))
    for text in settings:
        key, value = parse_setting(text)
        set_dotted(out, key, value, "--set")
    return validate_config(out, source="--set")


def evaluation_env_kwargs(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The kwargs of a config's evaluation envs: ``env_kwargs`` with ``eval_env_kwargs`` on top."""
    return {**cfg["env_kwargs"], **(cfg.get("eval_env_kwargs") or {})}


def dump_config(cfg: Mapping[str, Any]) -> str:
    """Return the config as YAML text (keys in schema order)."""
    return yaml.safe_dump(_plain(dict(cfg)), sort_keys=False, default_flow_style=False)


def default_config() -> dict[str, Any]:
    """Return a validated copy of the embedded default config (:data:`DEFAULT_CONFIG`)."""
    return validate_config(copy.deepcopy(DEFAULT_CONFIG), source="embedded default config")


def effective_gamma(cfg: Mapping[str, Any]) -> float:
    """The discount used by the algorithm: ``algo_kwargs.gamma`` or the class default."""
    if "gamma" in cfg["algo_kwargs"]:
        return float(cfg["algo_kwargs"]["gamma"])
    return float(_init_defaults(algo_class(cfg["algo"]))["gamma"])


def vecnormalize_kwargs(cfg: Mapping[str, Any]) -> dict[str, Any] | None:
    """Keyword arguments for ``VecNormalize`` or ``None`` when normalization is off."""
    normalize = cfg["normalize"]
    if normalize is False:
        return None
    kwargs: dict[str, Any] = {} if normalize is True else dict(normalize)
    kwargs.setdefault("gamma", effective_gamma(cfg))
    return kwargs


def _activation(name: str) -> type:
    import torch.nn as nn

    return {
        "tanh": nn.Tanh,
        "relu": nn.ReLU,
        "elu": nn.ELU,
        "leaky_relu": nn.LeakyReLU,
        "gelu": nn.GELU,
        "silu": nn.SiLU,
        "sigmoid": nn.Sigmoid,
    }[name]


def resolve_init_action(cfg: Mapping[str, Any], action_space: Any) -> np.ndarray | None:
    """The action ``cfg["init_action"]`` asks the policy to start at, checked against the env.

    Args:
        cfg: A resolved config.
        action_space: The env's (Box) action space.

    Returns:
        The action as float32, or ``None`` when the config has no ``init_action``.

    Raises:
        ConfigError: If the file cannot be read, holds no ``tuned_action``, or the action does
            not fit the action space.
    """
    spec = cfg.get("init_action")
    if spec is None:
        return None
    source = "init_action"
    if isinstance(spec, str):
        path = Path(spec).expanduser()
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise ConfigError(f"init_action: cannot read {path}: {exc}") from None
        spec = data.get("tuned_action") if isinstance(data, dict) else None
        if not isinstance(spec, list):
            raise ConfigError(f"init_action: {path} has no 'tuned_action' list")
        source = f"init_action ({path})"
    action = _per_action_dimension(
        spec, source, cfg, action_space, "init_action: null for the algorithm's own start"
    )
    low, high = action_space.low, action_space.high
    if not (np.all(action >= low) and np.all(action <= high)):
        raise ConfigError(f"{source} {action.tolist()} is outside the action space [{low}, {high}]")
    return action


def resolve_init_std(cfg: Mapping[str, Any], action_space: Any) -> np.ndarray | None:
    """The exploration std ``cfg["init_std"]`` asks the policy to start with.

    Checked against the env's action space: one value per action dimension.

    Returns:
        The std per action dimension (float32), or ``None`` when the config has no ``init_std``.

    Raises:
        ConfigError: If it does not have one value per action dimension.
    """
    spec = cfg.get("init_std")
    if spec is None:
        return None
    return _per_action_dimension(
        spec, "init_std", cfg, action_space, "init_std: null for log_std_init's one value"
    )


def _per_action_dimension(
    values: Any, source: str, cfg: Mapping[str, Any], action_space: Any, or_null: str
) -> np.ndarray:
    """``values`` as float32, checked to hold one value per dimension of ``action_space``.

    Raises:
        ConfigError: naming ``source`` and the env, and what to give instead (``or_null``).
    """
    out = np.asarray(values, dtype=np.float32)
    shape = tuple(action_space.shape)
    if out.shape != shape:
        raise ConfigError(
            f"{source} has {out.size} values but the action space of {cfg['env_id']} "
            f"{cfg['env_kwargs']} has shape {shape} (give {int(np.prod(shape))} values, or "
            f"{or_null})"
        )
    return out


def build_algo_kwargs(cfg: Mapping[str, Any], action_dim: int) -> dict[str, Any]:
    """Turn the plain-YAML ``algo_kwargs`` into keyword arguments for the SB3 constructor.

    Converts ``"lin_<x>"`` schedules, ``train_freq`` lists, ``action_noise`` mappings and
    ``policy_kwargs.activation_fn`` names into the objects stable-baselines3 expects.

    Args:
        cfg: A resolved config.
        action_dim: Size of the (Box) action space, needed for action noise.

    Returns:
        A new dict of constructor keyword arguments.
    """
    from stable_baselines3.common.utils import LinearSchedule

    out: dict[str, Any] = copy.deepcopy(dict(cfg["algo_kwargs"]))
    for key in _SCHEDULE_KWARGS:
        if _is_lin_schedule(out.get(key)):
            out[key] = LinearSchedule(float(out[key][4:]), 0.0, 1.0)
    if isinstance(out.get("train_freq"), list):
        out["train_freq"] = tuple(out["train_freq"])
    noise = out.get("action_noise")
    if isinstance(noise, Mapping):
        from stable_baselines3.common.noise import NormalActionNoise, OrnsteinUhlenbeckActionNoise

        sigma = float(noise.get("sigma", 0.1)) * np.ones(action_dim)
        noise_cls = NormalActionNoise if noise["type"] == "normal" else OrnsteinUhlenbeckActionNoise
        out["action_noise"] = noise_cls(mean=np.zeros(action_dim), sigma=sigma)
    policy_kwargs = out.get("policy_kwargs")
    if isinstance(policy_kwargs, Mapping) and "activation_fn" in policy_kwargs:
        policy_kwargs = dict(policy_kwargs)
        policy_kwargs["activation_fn"] = _activation(policy_kwargs["activation_fn"])
        out["policy_kwargs"] = policy_kwargs
    return out
