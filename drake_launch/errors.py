"""Exceptions that carry a user-facing message; the CLI prints them without a traceback."""


class DrakeLaunchError(Exception):
    """Base class of the errors the CLI reports as a user-facing message."""


class ScenarioError(DrakeLaunchError):
    """A scenario file or override is invalid.

    The message names the file, the key (dotted path) and what is allowed.
    """

    def __init__(self, source: str, key: str, problem: str):
        self.source = source
        self.key = key
        self.problem = problem
        where = f"{source}: " if source else ""
        super().__init__(f"{where}key '{key}': {problem}")


class MeshError(DrakeLaunchError):
    """A hull mesh is unusable (not watertight, inverted, degenerate, unreadable)."""


class SimulationDiverged(DrakeLaunchError):
    """The simulation stopped because the state became unphysical."""

    def __init__(self, time: float, body: str, cause: str):
        self.time = time
        self.body = body
        self.cause = cause
        super().__init__(f"simulation diverged at t = {time:.4f} s, body '{body}': {cause}")
