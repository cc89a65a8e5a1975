"""Writing results: `timeseries.csv`, `summary.json`, the resolved scenario and the paper's
figures 6–8 (`figures.py`), each file written atomically (`write.py`)."""
