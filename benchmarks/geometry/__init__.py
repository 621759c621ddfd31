"""Geometry benchmarks: the discretizer's timing (Andersson 2008, Fig. 3)."""
