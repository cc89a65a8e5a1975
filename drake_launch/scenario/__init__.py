"""Scenarios: the typed schema (`schema.py`) and loading with overrides (`load.py`)."""

from drake_launch.scenario.load import dump_scenario, load_scenario, scenario_from_data
from drake_launch.scenario.schema import Scenario

__all__ = ["Scenario", "dump_scenario", "load_scenario", "scenario_from_data"]
