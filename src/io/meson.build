io_lib = static_library('srse_io', 'atomic_file.cpp', 'results.cpp',
  include_directories : public_inc)
io_dep = declare_dependency(link_with : io_lib, include_directories : public_inc,
                            dependencies : run_dep)
