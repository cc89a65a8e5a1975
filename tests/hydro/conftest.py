"""Fixtures of the hydrodynamics tests."""

from __future__ import annotations

import pytest

from drake_launch.scenario import mass


@pytest.fixture
def rotation_frozen_by_inertia(monkeypatch):
    """A test device: the module's rotation is frozen by an inertia of 1e12 kg m², which
    no body inside its hull can have; the input check that refuses it to a user
    (`scenario.mass.check_mass_properties`) is off while the test runs."""
    monkeypatch.setattr(mass, "check_mass_properties", lambda *a, **k: None)
