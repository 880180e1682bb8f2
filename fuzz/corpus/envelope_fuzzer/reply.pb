B
robot
bench_spec0‚