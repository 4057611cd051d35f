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

# Rewrites srse-model(7)'s PARAMETERS entries from the parameter table (src/core/params.hpp):
# `ninja -C build update-man-parameters`; tests/test_params.cpp fails while they differ.
update_man_parameters = executable('update-man-parameters', 'update_man_parameters.cpp',
  include_directories : public_inc, dependencies : [core_dep])
run_target('update-man-parameters', command : [update_man_parameters,
  meson.project_source_root() / 'man' / 'srse-model.7'])
