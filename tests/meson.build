# Every test says three things (a new test follows the same scheme):
#   suite:   'quick' if it takes under 5 s in a plain build (`meson test --suite quick`, the whole
#            suite in under a minute, is what to run while working), 'slow' otherwise, 'system'
#            if it needs tmux or a Slurm cluster; a test the sanitizers add nothing to (it checks
#            built files or packaging, no code path of srse's own runs that other tests do not
#            run) is also in 'plain-only', which scripts/test leaves out of the sanitizer tree.
#   depends: what it loads or runs and nothing more (its own executable is implied), so that
#            `meson test NAME` builds only that.
#   timeout: a bound for a hang, never a speed: about ten times its plain-build time on a loaded
#            2-core machine; scripts/test multiplies it by 3 under the sanitizers.
catch2_dep = declare_dependency()
if not cxx.has_header('catch2/catch.hpp')
  error('Catch2 v2 not found: install catch2')
endif
# Under the sanitizers a test's own code is built without optimisation: at -O2, ASan+UBSan make a
# Catch2 file four times as slow to compile (test_inspect.cpp: 50 s, 12 s at -O0), most of the
# sanitizer tree's build, while what the tests exercise (src/, plugins/) keeps the tree's -O2.
test_build_options = get_option('b_sanitize') != 'none' ? ['optimization=0'] : []
catch_main = static_library('catch_main', 'catch_main.cpp', override_options : test_build_options)

test_args = [
  '-DSRSE_SOURCE_DIR="@0@"'.format(meson.project_source_root()),
  '-DSRSE_BUILD_PLUGIN_DIR="@0@"'.format(plugin_build_dir),
  '-DSRSE_TEST_PLUGIN_DIR="@0@"'.format(meson.current_build_dir()),
  '-DSRSE_EXE="@0@"'.format(srse_exe.full_path()),
]

# Deliberately broken plugins for the loader's error tests (not in the plugin search path).
bad_plugins = []
foreach bad : ['no_abi', 'abi_mismatch', 'no_factory', 'throws', 'throws_int', 'null_world',
               'marker', 'throws_in_act', 'unknown_token', 'mask_out_of_range', 'mask_empty',
               'version_differs', 'counters_twice', 'pose_outside', 'time_backwards',
               'wall_inverted', 'abi_zero', 'abi1_no_version', 'abi1_untold',
               'true_state', 'render_throws']
  bad_plugins += shared_module('bad_' + bad, 'plugins/bad_plugins.cpp',
    cpp_args : ['-DBAD_' + bad.to_upper()],
    name_prefix : '', gnu_symbol_visibility : 'inlineshidden',
    link_args : world_plugin_link_args, link_depends : world_plugin_map,
    include_directories : public_inc, build_by_default : true)
endforeach
# A plugin built against the other libstdc++ string ABI: refused by its toolchain fingerprint.
bad_plugins += shared_module('bad_cxx11_abi', 'plugins/abi_mismatch.cpp',
  cpp_args : ['-D_GLIBCXX_USE_CXX11_ABI=0'],
  name_prefix : '', gnu_symbol_visibility : 'inlineshidden',
  link_args : world_plugin_link_args, link_depends : world_plugin_map,
  include_directories : public_inc, build_by_default : true)

# ABI 1's grid-maze (tests/plugins/compat/abi1) against its own headers but with the copy-on-write
# std::string: ABI 1 exports no toolchain fingerprint, so the loader reads it from the library's
# symbols and refuses it (tests/test_compat.sh).
bad_plugins += shared_module('bad_abi1_cxx11', 'plugins/compat/abi1/grid_maze.cpp', 'plugins/compat/abi1/maze_file.cpp',
  cpp_args : ['-D_GLIBCXX_USE_CXX11_ABI=0'], name_prefix : '', gnu_symbol_visibility : 'hidden',
  include_directories : include_directories('plugins/compat/abi1/old-sdk/include'), build_by_default : true)

# A plugin whose info().tokens declares one name twice, which the host refuses (test_world_open).
dup_tokens_plugin = shared_module('dup_tokens', 'plugins/dup_tokens.cpp',
  name_prefix : '', gnu_symbol_visibility : 'hidden',
  include_directories : public_inc, dependencies : [boost_fs_dep])
# A corridor with culs whose world counts errors (counters(), ABI 4), for the experiments'
# errors statistic (test_experiment, test_cli, test_check_plugin); world file tests/counting-6.world.
counting_plugin = shared_module('counting', 'plugins/counting_plugin.cpp',
  name_prefix : '', gnu_symbol_visibility : 'inlineshidden',
  link_args : world_plugin_link_args, link_depends : world_plugin_map,
  include_directories : public_inc, build_by_default : true)
# A disc robot in a corridor with walls in metres (geometry() and poses(), ABI 5) and a
# time_ms counter, for trajectories and simulated seconds (test_trajectory, test_experiment,
# test_check_plugin); world file tests/metric-4.world.
metric_plugin = shared_module('metric', 'plugins/metric_plugin.cpp',
  name_prefix : '', gnu_symbol_visibility : 'inlineshidden',
  link_args : world_plugin_link_args, link_depends : world_plugin_map,
  include_directories : public_inc, build_by_default : true)
# World plugins that each break one property of `srse check-plugin` (tests/test_check_plugin.sh,
# which names the property each must fail); `control` breaks nothing. Built without optimisation
# in every tree: 22 builds of one file, a sizeable share of the compile time at -O2,
# while what runs in them is trivial. (Not the bad_ plugins above: the loader reads the
# toolchain of some from their symbols, which the optimisation level changes.)
broken_plugins = []
foreach broken : ['control', 'info', 'token_names', 'end_token', 'cost', 'ignores_params',
                  'observe_unsorted', 'done_elsewhere', 'mask_unsorted', 'out_of_range_act',
                  'reset_keeps_position', 'load_skips_rng', 'load_partial', 'shared_rng',
                  'render_throws', 'render_by_size', 'counters_unreset', 'stale_poses',
                  'reset_after_many', 'choice_refused', 'choice_breaks', 'true_state_partial']
  broken_plugins += shared_module('broken_' + broken, 'plugins/broken_plugins.cpp',
    cpp_args : ['-DBROKEN_' + broken.to_upper(),
                '-DBROKEN_NAME="broken-@0@"'.format(broken.replace('_', '-'))],
    override_options : ['optimization=0'],
    name_prefix : '', gnu_symbol_visibility : 'hidden',
    include_directories : public_inc, dependencies : [boost_fs_dep],
    build_by_default : true)
endforeach

# Plugins of every earlier ABI, verbatim, built against today's headers and against their own
# (tests/plugins/compat, tests/test_compat.sh).
subdir('plugins/compat')

# name : [suite, timeout (s), what the test loads or runs besides its own executable]
worlds = world_plugins
unit_tests = {
  'rng' : ['quick', 30, []],
  'model' : ['quick', 60, worlds],
  'next_decision' : ['quick', 60, worlds],
  'dpm' : ['quick', 60, worlds],
  'loader' : ['quick', 60, worlds + bad_plugins + compat_plugins],
  'conformance' : ['slow', 300, worlds],
  'determinism' : ['quick', 60, worlds],
  'latent' : ['quick', 60, worlds],
  'experiment' : ['slow', 300, worlds + [counting_plugin, metric_plugin]],
  # every counter summarised, --per-animat's rows, routes in the table, a phase's measure =
  'measures' : ['quick', 60, worlds + [counting_plugin]],
  'checkpoint' : ['quick', 60, worlds],
  'replay' : ['quick', 60, worlds + [srse_exe]],
  'fields' : ['quick', 30, worlds],
  'params' : ['quick', 30, [srse_exe]],
  'hypothesis_store' : ['quick', 30, []],
  'management' : ['quick', 30, []],
  # perceptual aliasing: the response-conditioned chance rate and the fallback, hand-driven
  'aliasing' : ['quick', 30, []],
  'differentiation' : ['slow', 900, worlds],
  'inspect' : ['quick', 60, worlds + [srse_exe]],
  'world_file' : ['quick', 30, worlds],
  'sdk_helpers' : ['quick', 30, worlds],
  'true_state' : ['quick', 60, worlds + bad_plugins + compat_plugins + [metric_plugin]],
  'knowledge' : ['quick', 30, worlds + [srse_exe]],
  'world_open' : ['quick', 60, worlds + [dup_tokens_plugin, srse_exe]],
  'world_calls' : ['quick', 30, worlds + [metric_plugin]],
  'ir_robot_latent' : ['slow', 300, worlds],
}
# What every unit test is built and run with; a plugin's own tests (plugins/NAME/tests/meson.build,
# subdir'ed from the top-level meson.build after this file) use the same.
unit_test_kwargs = {
  'cpp_args' : test_args,
  'link_with' : catch_main,
  'dependencies' : [check_dep, run_dep, io_dep, cereal_dep, json_dep],
  'override_options' : test_build_options,
}
unit_test_inc = [public_inc, include_directories('.')]
# Shipped replays name their world file relative to the source root. A plugin's own tests are
# quick and load the in-tree plugins at most.
unit_test_run_kwargs = {
  'suite' : 'quick',
  'depends' : worlds,
  'timeout' : 60,
  'workdir' : meson.project_source_root(),
}
foreach name, how : unit_tests
  exe = executable('test_' + name, 'test_' + name + '.cpp', include_directories : unit_test_inc,
                   kwargs : unit_test_kwargs)
  test(name, exe, suite : how[0], timeout : how[1], depends : how[2],
       workdir : meson.project_source_root())
endforeach

# The viewer's drawn path against the agent's choice: the one unit test that draws screens.
viewer_path_exe = executable('test_viewer_path', 'test_viewer_path.cpp',
  override_options : test_build_options,
  cpp_args : test_args, include_directories : public_inc, link_with : catch_main,
  dependencies : [viewer_dep, run_dep, io_dep, cereal_dep])
test('viewer-path', viewer_path_exe, suite : 'quick', depends : world_plugins, timeout : 60,
     workdir : meson.project_source_root())

# The viewer's Session below the screen: a long run's memory, stepping back through the cache of
# recent states, discarding the future, and that viewing leaves the run as it is.
view_session_exe = executable('test_view_session', 'test_view_session.cpp',
  override_options : test_build_options,
  cpp_args : test_args, include_directories : public_inc, link_with : catch_main,
  dependencies : [viewer_dep, run_dep, io_dep, cereal_dep])
test('view-session', view_session_exe, suite : 'quick', depends : world_plugins, timeout : 60,
     workdir : meson.project_source_root())

test('cli', find_program('bash'), args : [files('test_cli.sh'), srse_exe.full_path(),
                                          meson.project_source_root(), meson.current_build_dir()],
     suite : 'slow', depends : [srse_exe, counting_plugin, metric_plugin] + world_plugins, timeout : 120)

# srse check-plugin on every in-tree plugin (passes) and on each broken plugin (fails its property).
test('check-plugin', find_program('bash'),
     args : [files('test_check_plugin.sh'), srse_exe.full_path(), meson.project_source_root(),
             meson.project_build_root()],
     suite : 'slow', depends : [srse_exe, counting_plugin, metric_plugin] + world_plugins + bad_plugins + broken_plugins,
     timeout : 200)

# srse run --trajectory: the CSV of poses, its plot, and its refusals (tests/test_trajectory.sh).
test('trajectory', find_program('bash'), args : [files('test_trajectory.sh'), srse_exe.full_path(),
                                                 meson.project_source_root(), meson.current_build_dir()],
     suite : 'quick', depends : [srse_exe, metric_plugin] + world_plugins, timeout : 60)

# A checkpoint or replay re-framed with one header field changed (checksums recomputed).
rewrite_header = executable('rewrite_header', 'tools/rewrite_header.cpp',
  include_directories : [public_inc, gen_inc], dependencies : [io_dep, cereal_dep])

# The hardening items, one test each (tests/test_hardening.sh ITEM).
foreach item : ['1', '2', '3', '4', '5', '6', '7', '8', '9', '10', '11']
  test('hardening-' + item, find_program('bash'),
       args : [files('test_hardening.sh'), item, srse_exe.full_path(), meson.project_source_root(),
               meson.project_build_root()],
       suite : 'quick', depends : [srse_exe, rewrite_header] + world_plugins + bad_plugins, timeout : 60)
endforeach

# The third round of hardening (tests/test_hardening3.sh ITEM): items 1-11, item 5 once per
# subcommand, and the property tests of every script srse writes (gnuplot, Slurm).
hardening3_items = ['1', '2', '3', '4', '6', '7', '8', '9', '10', '11', 'gnuplot', 'slurm']
foreach sub : ['run', 'worlds', 'experiment', 'resume', 'replay', 'inspect', 'view', 'check-plugin',
               'sweep', 'merge']
  hardening3_items += '5-' + sub
endforeach
foreach item : hardening3_items
  test('hardening3-' + item, find_program('bash'),
       args : [files('test_hardening3.sh'), item, srse_exe.full_path(), meson.project_source_root(),
               meson.project_build_root()],
       suite : item == 'gnuplot' ? 'slow' : 'quick',
       depends : [srse_exe, rewrite_header, metric_plugin] + world_plugins, timeout : item == 'gnuplot' ? 120 : 60)
endforeach

# About 20 s in a plain build, a minute and a half under ASan on a loaded machine: the bound is
# for a hung viewer, not a speed (every tmux check waits for a state).
test('view', find_program('bash'), args : [files('test_view.sh'), srse_exe.full_path(),
                                           meson.project_source_root()],
     suite : 'system', depends : [srse_exe] + world_plugins, timeout : 300, is_parallel : false)

# The plugin SDK: only the ABI symbols exported (nm on the built plugins: plain-only, no srse
# code runs), the toolchain fingerprint checked, and the out-of-tree example (examples/corridor-world) built from a staged install with pkg-config
# alone and run by the installed srse (tests/test_sdk.sh).
sdk_tests = {'symbols' : [['quick', 'plain-only'], 60], 'toolchain' : ['quick', 60], 'example' : ['slow', 200]}
foreach what, how : sdk_tests
  test('sdk-' + what, find_program('bash'),
       args : [files('test_sdk.sh'), what, srse_exe.full_path(), meson.project_source_root(),
               meson.project_build_root()],
       suite : how[0], depends : [srse_exe] + world_plugins + bad_plugins, timeout : how[1])
endforeach
subdir('fuzz')

# srse sweep and srse merge: grid order, sharded + merged = unsharded bytes, merge's refusals,
# bad specs (tests/test_sweep.sh).
test('sweep', find_program('bash'),
     args : [files('test_sweep.sh'), srse_exe.full_path(), meson.project_source_root()],
     suite : 'slow', depends : [srse_exe] + world_plugins, timeout : 120)
# A sweep on a real single-node Slurm cluster, merged and compared with the local run
# (tests/test_slurm.sh; installs Debian's Slurm and munge if missing, and fails without them).
test('slurm-sweep', find_program('bash'),
     args : [files('test_slurm.sh'), srse_exe.full_path(), meson.project_source_root()],
     suite : 'system', depends : [srse_exe] + world_plugins, timeout : 300)
# run/sweep: grid order, the shards' partition, shard files' refusals, merge for every N.
sweep_grid_exe = executable('test_sweep_grid', 'test_sweep.cpp',
  override_options : test_build_options,
  cpp_args : test_args, include_directories : public_inc, link_with : catch_main,
  dependencies : [io_dep])
test('sweep-grid', sweep_grid_exe, suite : 'quick', timeout : 30)

# Plugins of every earlier ABI, built against today's headers and their own: listed, checked and
# run by today's srse (tests/test_compat.sh, srse-plugin(7) COMPATIBILITY).
test('compat', find_program('bash'),
     args : [files('test_compat.sh'), srse_exe.full_path(), meson.project_source_root(), meson.project_build_root()],
     suite : 'slow', depends : [srse_exe] + compat_plugins + bad_plugins, timeout : 120)

# The measurements on the command line: --per-animat, the counters of run, replay and inspect.
test('measures-cli', find_program('bash'), args : [files('test_measures.sh'), srse_exe.full_path(),
                                                   meson.project_source_root(), meson.current_build_dir()],
     depends : [srse_exe, counting_plugin] + world_plugins, suite : 'quick', timeout : 60)

# Protocol files (srse-protocol(5)): the shipped experiments' designs, phases, refusals.
test_protocol_exe = executable('test_protocol', 'test_protocol.cpp', include_directories : unit_test_inc,
  kwargs : unit_test_kwargs)
test('protocol', test_protocol_exe, kwargs : unit_test_run_kwargs)
test('protocol-cli', find_program('bash'), args : [files('test_protocol.sh'), srse_exe.full_path(),
                                                   meson.project_source_root()],
     depends : [srse_exe] + world_plugins, suite : 'quick', timeout : 60)
# srse run --protocol: the experiment's animat, a checkpoint in a phase resumed in it, refusals.
test('run-protocol', find_program('bash'), args : [files('test_run_protocol.sh'), srse_exe.full_path(),
                                                   meson.project_source_root()],
     depends : [srse_exe] + world_plugins, suite : 'quick', timeout : 60)

# The numbers and lists the documents quote that the code defines (tests/test_docs.sh), and
# doc/reproduction.md's tables against what srse gives now (scripts/reproduce --check, minutes of
# experiments with the plain build's srse; it fails naming the stale tables, with a diff).
test('docs', find_program('bash'), args : [files('test_docs.sh'), srse_exe.full_path(), meson.project_source_root()],
     suite : ['quick', 'plain-only'], depends : [srse_exe], timeout : 30)
test('reproduce-check', find_program('python3'),
     args : [files('../scripts/reproduce'), '--srse', srse_exe.full_path(), '--jobs', '2',
             '--check', meson.project_source_root() / 'doc' / 'reproduction.md'],
     suite : ['slow', 'plain-only'], depends : [srse_exe] + world_plugins, timeout : 1800)
