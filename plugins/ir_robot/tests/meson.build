# ir-robot's own tests (test_ir_robot.cpp): the kinematic limits at every tick, walls, sensors,
# noise, tokens and parameters. The conformance suite: tests/test_conformance.cpp with
# conformance.params; its latent learning: tests/test_ir_robot_latent.cpp.
test('ir_robot', executable('test_ir_robot', 'test_ir_robot.cpp', '../ir_robot.cpp',
  include_directories : unit_test_inc + [include_directories('..')], kwargs : unit_test_kwargs),
  kwargs : unit_test_run_kwargs)
