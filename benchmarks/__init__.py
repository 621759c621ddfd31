"""The project's benchmarks, grouped by what they measure; each runs as a module.

- :mod:`benchmarks.physics`: timestep convergence, the friction's variants, how speed is
  measured, env throughput and overhead;
- :mod:`benchmarks.gaits`: scripted gaits -- rolling and sidewinding frequency, terrain, the
  pole, path steering;
- :mod:`benchmarks.learning`: learned policies and training -- net travel, exploration noise,
  sweep overhead;
- :mod:`benchmarks.geometry`: the discretizer's timing;
- :mod:`benchmarks.report`: ``docs/RESULTS.md`` from the committed results.

``python -m benchmarks.<group>.<name>`` runs one and writes its JSON under
``benchmarks/results/`` (each module's docstring gives its command). What they share -- the env
ids, the shape families, the committed scripted gaits, the run metadata -- is in
:mod:`benchmarks.common`.
"""
