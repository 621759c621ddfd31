"""Physics benchmarks: timestep convergence, the friction's variants, speed, throughput."""
