"""``docs/RESULTS.md`` from the sweep results: one module per report section.

``make results`` runs the experiment suite as sweep files (``configs/sweeps/scripted.yaml``,
``families.yaml``, ``goal.yaml``) with ``snake sweep``, then this package:

``python -m benchmarks.report collect --storage runs/sweeps``
    copies each sweep's results and the small files of every finished trial (config,
    evaluations, transfer, the policy itself) to ``benchmarks/results/sweeps/<name>/``, the
    committed record the report reads (checkpoints, TensorBoard and monitor logs stay behind);
``python -m benchmarks.report write``
    writes ``docs/RESULTS.md`` and its figures from those files and the benchmark JSONs.

Nothing here runs an episode, computes a metric or reads a run folder by hand: evaluations
come from ``snake evaluate``/``snake baseline`` (``agents``), the result rows from
``agents.sweep``, the metric definitions from ``snake_env.metrics``.
"""
