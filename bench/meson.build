# Google Benchmark programs. Registered with benchmark(), so `meson test --benchmark` runs them
# and plain `meson test` does not: they take minutes and their figures are machine-dependent.
# Every program finds the shipped worlds through SRSE_SOURCE_DIR.
bench_args = ['-DSRSE_SOURCE_DIR="@0@"'.format(meson.project_source_root())]
bench_exe = executable('srse-bench', 'bench_srse.cpp',
  dependencies : [run_dep, benchmark_dep],
  include_directories : public_inc,
  cpp_args : bench_args)
benchmark('srse', bench_exe, depends : world_plugins, timeout : 1800)
# The ir-robot world (srse-robot(7)): ticks and agent steps per second, and the wall time of the
# full robot latent-learning experiment.
bench_robot_exe = executable('srse-bench-robot', 'bench_robot.cpp',
  dependencies : [run_dep, benchmark_dep],
  include_directories : public_inc,
  cpp_args : bench_args)
benchmark('robot', bench_robot_exe, depends : world_plugins, timeout : 1800)
# Hypothesis management (paper §2.3): ns per step with differentiation off and on on latent-33 and
# the two aliased worlds, and the cost of --max-hypotheses.
bench_management_exe = executable('srse-bench-management', 'bench_management.cpp',
  dependencies : [run_dep, benchmark_dep],
  include_directories : public_inc,
  cpp_args : bench_args)
benchmark('management', bench_management_exe, depends : world_plugins, timeout : 1800)
# The viewer's back step on a long run (issue 21, item 15): ms per `b` after `g 55000` on the
# aliased T-maze, the screen drawn after each press.
bench_view_exe = executable('srse-bench-view', 'bench_view.cpp',
  dependencies : [viewer_dep, benchmark_dep],
  include_directories : public_inc,
  cpp_args : bench_args)
benchmark('view', bench_view_exe, depends : world_plugins, timeout : 1800)
# The soak (bench/soak.cpp): 10^7 steps on a generated 256×256 maze (seconds in a release build), or with
# --aliased on an aliased world with differentiation and a cap. Built here but registered nowhere: run
# build-release/bench/srse-soak by hand.
soak_exe = executable('srse-soak', 'soak.cpp',
  dependencies : [run_dep],
  include_directories : public_inc,
  cpp_args : bench_args)
# ACS2's knowledge measure (run/knowledge.hpp): ns per step with and without it on latent-33 and the
# aliased T-maze, and the cost of one measure.
bench_knowledge_exe = executable('srse-bench-knowledge', 'bench_knowledge.cpp',
  dependencies : [run_dep, benchmark_dep],
  include_directories : public_inc,
  cpp_args : bench_args)
benchmark('knowledge', bench_knowledge_exe, depends : world_plugins, timeout : 1800)
# The mazes of the anticipatory classifier literature (worlds/woods1.maze ...): exploring steps until
# knowledge reaches 100%, and steps to the goal after learning against the optimum. A report that
# prints two tables (doc/reproduction.md quotes them).
literature_exe = executable('srse-literature', 'literature.cpp',
  dependencies : [run_dep],
  include_directories : public_inc,
  cpp_args : bench_args)
benchmark('literature', literature_exe, depends : world_plugins, timeout : 1800)
# srse-step-count (bench/step_count.cpp): only the steps of srse-bench's exploring SRS/E and
# Q-learning harnesses, for an instruction count under callgrind (issue 25). Registered nowhere.
step_count_exe = executable('srse-step-count', 'step_count.cpp',
  dependencies : [run_dep],
  include_directories : public_inc,
  cpp_args : bench_args)
