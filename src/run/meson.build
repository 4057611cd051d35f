run_lib = static_library('srse_run',
  'plugin_loader.cpp', 'world_compat.cpp', 'animat.cpp', 'experiment.cpp', 'sweep.cpp', 'run_config.cpp', 'phase.cpp', 'protocol.cpp', 'knowledge.cpp',
  include_directories : public_inc,
  cpp_args : [
    '-DSRSE_BUILD_PLUGIN_DIR="@0@"'.format(plugin_build_dir),
    '-DSRSE_INSTALL_PLUGIN_DIR="@0@"'.format(plugin_install_dir),
    '-DSRSE_BUILD_ROOT="@0@"'.format(meson.project_build_root()),
  ],
  dependencies : [boost_fs_dep, dl_dep, thread_dep],
  link_with : core_lib)
run_dep = declare_dependency(link_with : [run_lib, core_lib], include_directories : public_inc,
                             dependencies : [boost_fs_dep, dl_dep, thread_dep])
