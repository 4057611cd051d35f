io_lib = static_library('srse_io', 'atomic_file.cpp', 'cleanup.cpp', 'results.cpp', 'frame.cpp', 'checkpoint.cpp',
  'replay.cpp', 'scripts.cpp',
  include_directories : [public_inc, gen_inc], dependencies : [cereal_dep, boost_fs_dep])
io_dep = declare_dependency(link_with : io_lib, include_directories : public_inc,
                            dependencies : run_dep)
