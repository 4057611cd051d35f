install_man(files('srse.1', 'srse-run.1', 'srse-experiment.1', 'srse-worlds.1', 'srse-maze.5', 'srse-model.7', 'srse-plugin.7'))
