# The generic conformance suite of a world plugin: `srse check-plugin` and the conformance test.
check_lib = static_library('srse_check', 'conformance.cpp',
  include_directories : public_inc, dependencies : [run_dep, thread_dep])
check_dep = declare_dependency(link_with : check_lib, include_directories : public_inc,
                               dependencies : [run_dep, thread_dep])
