"""Running a launch: the simulator set-up, sampling, divergence checks (`run.py`), and the
results with their derived quantities (`results.py`)."""
