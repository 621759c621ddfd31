"""A mirror-symmetric actor-critic policy, for tasks that are the same seen in a mirror.

A snake on flat ground, turning toward a goal on its left, is the mirror image of one turning
toward a goal on its right. A policy that learns one of the two turns first can settle there
(the serpenoid goal policies of issue 30 learned to circle left for every goal:
``docs/tasks.md``). :class:`MirrorPolicy` cannot: its action mean for the mirrored
observation is the mirrored action mean, and its value the same, by construction::

    mean(o) = (f(o) + a * f(o * s)) / 2        value(o) = (v(o) + v(o * s)) / 2

with ``f`` and ``v`` SB3's MLP heads, ``s`` and ``a`` the env's observation and action mirror
signs (:meth:`snake_env.env.SnakeEnv.mirror_signs`). The exploration std is one per action
dimension, as in ``MlpPolicy``, so the whole distribution is mirror-symmetric. The network
is the same size as ``MlpPolicy``'s (an ``init_model`` of one fits the other); every
forward pass costs two.

``VecNormalize`` normalizes the observations before the policy sees them, so the statistics
must be mirror-symmetric too, or the mirror of a normalized observation would not be the
normalized mirror: :class:`MirrorRunningMeanStd` updates from every batch and its mirror.

Set ``mirror: true`` in a run config (PPO or A2C, ``use_sde`` off); ``snake train`` then
builds both from the env.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.distributions import DiagGaussianDistribution, Distribution
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.running_mean_std import RunningMeanStd


class MirrorPolicy(ActorCriticPolicy):
    """``MlpPolicy`` made mirror-symmetric (module docstring).

    Args:
        *args: as :class:`~stable_baselines3.common.policies.ActorCriticPolicy`.
        obs_signs: +-1 per observation entry (the env's mirror of an observation).
        action_signs: +-1 per action entry (the env's mirror of an action).
        **kwargs: as :class:`~stable_baselines3.common.policies.ActorCriticPolicy`
            (``use_sde`` must be off).
    """

    def __init__(
        self, *args: Any, obs_signs: list[float], action_signs: list[float], **kwargs: Any
    ) -> None:
        super().__init__(*args, **kwargs)
        if not isinstance(self.action_dist, DiagGaussianDistribution):
            raise ValueError("MirrorPolicy needs a diagonal Gaussian action (a Box, use_sde off)")
        obs_shape = self.observation_space.shape
        act_shape = self.action_space.shape
        self.obs_signs = _signs("obs_signs", obs_signs, obs_shape)
        self.action_signs = _signs("action_signs", action_signs, act_shape)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            obs_signs=self.obs_signs.tolist(),
            action_signs=self.action_signs.tolist(),
        )
        return data

    def _heads(self, obs: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """The symmetrized action mean and value of a batch of (preprocessed) observations."""
        n = obs.shape[0]
        signs = th.as_tensor(self.obs_signs, dtype=obs.dtype, device=obs.device)
        both = th.cat([obs, obs * signs], dim=0)
        features = self.extract_features(both)
        if self.share_features_extractor:
            latent_pi, latent_vf = self.mlp_extractor(features)
        else:
            pi_features, vf_features = features
            latent_pi = self.mlp_extractor.forward_actor(pi_features)
            latent_vf = self.mlp_extractor.forward_critic(vf_features)
        mean, value = self.action_net(latent_pi), self.value_net(latent_vf)
        flip = th.as_tensor(self.action_signs, dtype=mean.dtype, device=mean.device)
        return 0.5 * (mean[:n] + mean[n:] * flip), 0.5 * (value[:n] + value[n:])

    def _distribution(self, mean: th.Tensor) -> Distribution:
        return self.action_dist.proba_distribution(mean, self.log_std)

    def forward(
        self, obs: th.Tensor, deterministic: bool = False
    ) -> tuple[th.Tensor, th.Tensor, th.Tensor]:
        """Actions, values and log-probabilities (as ``ActorCriticPolicy.forward``)."""
        mean, values = self._heads(obs)
        distribution = self._distribution(mean)
        actions = distribution.get_actions(deterministic=deterministic)
        log_prob = distribution.log_prob(actions)
        return actions.reshape((-1, *self.action_space.shape)), values, log_prob

    def evaluate_actions(
        self, obs: th.Tensor, actions: th.Tensor
    ) -> tuple[th.Tensor, th.Tensor, th.Tensor | None]:
        """Values, log-likelihoods and entropy (as ``ActorCriticPolicy.evaluate_actions``)."""
        mean, values = self._heads(obs)
        distribution = self._distribution(mean)
        return values, distribution.log_prob(actions), distribution.entropy()

    def get_distribution(self, obs: th.Tensor) -> Distribution:
        """The action distribution at ``obs``."""
        return self._distribution(self._heads(obs)[0])

    def predict_values(self, obs: th.Tensor) -> th.Tensor:
        """The value at ``obs``."""
        return self._heads(obs)[1]


def _signs(name: str, values: Any, shape: tuple[int, ...] | None) -> np.ndarray:
    out = np.asarray(values, dtype=np.float32).reshape(-1)
    if shape is None or out.shape != (int(np.prod(shape)),) or not np.all(np.abs(out) == 1.0):
        raise ValueError(f"{name} must be {int(np.prod(shape or ()))} values of +1 or -1")
    return out


class MirrorRunningMeanStd(RunningMeanStd):
    """Running observation statistics of the data and its mirror (module docstring).

    Every batch counts together with its mirror image, so the mean of an entry that changes
    sign is 0 and normalizing commutes with mirroring.

    Args:
        signs: +-1 per observation entry.
        epsilon: as :class:`~stable_baselines3.common.running_mean_std.RunningMeanStd`.
    """

    def __init__(self, signs: np.ndarray, epsilon: float = 1e-4) -> None:
        self.signs = np.asarray(signs, np.float64).reshape(-1)
        super().__init__(epsilon=epsilon, shape=self.signs.shape)

    def copy(self) -> MirrorRunningMeanStd:
        """A copy (of the same class)."""
        new = MirrorRunningMeanStd(self.signs)
        new.mean, new.var, new.count = self.mean.copy(), self.var.copy(), float(self.count)
        return new

    def update(self, arr: np.ndarray) -> None:
        """Update from a batch ``(n, obs)`` and its mirror."""
        arr = np.asarray(arr)
        super().update(np.concatenate([arr, arr * self.signs], axis=0))

    @classmethod
    def of(cls, rms: RunningMeanStd, signs: np.ndarray) -> MirrorRunningMeanStd:
        """The statistics ``rms`` would have had with every batch's mirror counted too."""
        new = cls(signs)
        half = 0.5 * (rms.mean - new.signs * rms.mean)  # the part of the mean that flips
        new.mean = rms.mean - half
        new.var = rms.var + half**2
        new.count = float(rms.count)
        return new


def use_mirror(venv: Any, obs_signs: np.ndarray) -> None:
    """Make ``venv``'s observation statistics mirror-symmetric, if it is a ``VecNormalize``.

    Fresh statistics become an empty :class:`MirrorRunningMeanStd`; loaded ones (an
    ``init_model``'s) the statistics of their data and its mirror.
    """
    rms = getattr(venv, "obs_rms", None)
    if isinstance(rms, RunningMeanStd) and not isinstance(rms, MirrorRunningMeanStd):
        venv.obs_rms = MirrorRunningMeanStd.of(rms, obs_signs)
