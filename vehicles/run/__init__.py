"""Running worlds: the run service every caller steps, summaries, traces, the command line."""
