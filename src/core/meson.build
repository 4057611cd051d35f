core_lib = static_library('srse_core',
  'params.cpp', 'sign_table.cpp', 'hypothesis.cpp', 'goal_list.cpp', 'dynamic_policy_map.cpp', 'dpm_regression.cpp',
  'agent.cpp', 'agent_restore.cpp', 'management.cpp', 'hypothesis_manager.cpp', 'fallback.cpp',
  'trace.cpp',
  include_directories : public_inc)
core_dep = declare_dependency(link_with : core_lib, include_directories : public_inc)
