srse_exe = executable('srse',
  'main.cpp', 'options.cpp', 'command_run.cpp', 'command_worlds.cpp',
  'command_experiment.cpp', 'command_files.cpp', 'command_inspect.cpp', 'run_loop.cpp',
  'command_view.cpp', 'command_check_plugin.cpp', 'command_sweep.cpp', 'command_merge.cpp',
  include_directories : [public_inc, gen_inc],
  cpp_args : [
    '-DSRSE_INSTALL_WORLD_DIR="@0@"'.format(world_install_dir),
    '-DSRSE_WORLD_DIR_FROM_BIN="@0@"'.format(world_dir_from_bin),
    '-DSRSE_SOURCE_ROOT="@0@"'.format(meson.project_source_root()),
  ],
  dependencies : [check_dep, run_dep, io_dep, viewer_dep, boost_po_dep, cereal_dep, json_dep],
  install : true)
