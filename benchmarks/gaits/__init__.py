"""Scripted-gait benchmarks: roll and wave frequency, terrain, the pole, path steering."""
