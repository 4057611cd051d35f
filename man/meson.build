install_man(files('srse.1', 'srse-run.1', 'srse-experiment.1', 'srse-worlds.1', 'srse-resume.1', 'srse-replay.1',
  'srse-inspect.1', 'srse-maze.5', 'srse-protocol.5', 'srse-tmaze.5', 'srse-files.5', 'srse-view.1', 'srse-check-plugin.1', 'srse-sweep.1', 'srse-merge.1', 'srse-model.7', 'srse-plugin.7',
  'srse-robot.7'))
