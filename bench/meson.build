# Google Benchmark programs. Registered with benchmark(), so `meson test --benchmark` runs them
# and plain `meson test` does not: they take minutes and their figures are machine-dependent.
bench_exe = executable('srse-bench', 'bench_srse.cpp',
  dependencies : [run_dep, benchmark_dep],
  include_directories : public_inc,
  cpp_args : ['-DSRSE_SOURCE_DIR="@0@"'.format(meson.project_source_root())])
benchmark('srse', bench_exe, depends : world_plugins, timeout : 1800)

# The soak (bench/soak.cpp): 10^7 steps on a generated 256×256 maze, minutes long. Built here
# but registered nowhere: run build-release/bench/srse-soak by hand.
soak_exe = executable('srse-soak', 'soak.cpp',
  dependencies : [run_dep],
  include_directories : public_inc)
