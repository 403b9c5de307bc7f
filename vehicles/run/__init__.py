"""Running worlds without a window: the runner, traces and the command line."""
