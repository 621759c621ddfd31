"""Learning benchmarks: learned policies' travel, exploration noise, the sweep's overhead."""
