"""The one object that owns a PyBullet physics client (docs/design.md).

Every pybullet call in the package goes through ``PhysicsClient.pb`` and names
``physicsClientId=client.id``; nothing relies on PyBullet's implicit default client.
"""

from __future__ import annotations

import contextlib
import ctypes
import sys
from contextlib import AbstractContextManager

from bullet_search.backends.bullet.display import hold_gui_display
from bullet_search.backends.bullet.silence import COutputToNull, silenced_c_output
from bullet_search.errors import InputError

with silenced_c_output():  # the "pybullet build time" banner goes to C-level stderr
    import pybullet
    import pybullet_data

# Bullet's default contact breaking threshold is 0.02 m. The value is process-wide in
# PyBullet 3.2.7 (it survives disconnect/connect), so every client sets it explicitly.
CONTACT_BREAKING_THRESHOLD_M = 0.001


def release_freed_memory() -> None:
    """Hand the heap that the closed physics server freed back to the OS (glibc only).

    glibc keeps freed blocks for reuse, so without this the process's resident size after a
    bullet run still counts the server's world (~15 MiB on world2) while the plots are drawn.
    """
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None).malloc_trim(0)


class PhysicsClient:
    """Owns one physics server connection: DIRECT by default, GUI when asked.

    Use as a context manager or call ``close()``; closing twice is harmless.
    """

    def __init__(self, gui: bool = False) -> None:
        self.pb = pybullet
        self.gui = gui
        mode = pybullet.GUI if gui else pybullet.DIRECT
        # the GUI thread prints from C whenever it likes: its descriptors stay on /dev/null
        self._quiet_gui = COutputToNull() if gui else None
        # PyBullet would end the process without a reachable display: checked (and held
        # open, see display.py) around the connect
        held = hold_gui_display() if gui else contextlib.nullcontext()
        try:
            with held:
                if self._quiet_gui is not None:
                    self._quiet_gui.start()
                with silenced_c_output():
                    client_id = pybullet.connect(mode)
                if gui and client_id >= 0:  # a round trip: the window is up before letting go
                    pybullet.configureDebugVisualizer(
                        pybullet.COV_ENABLE_GUI, 0, physicsClientId=client_id
                    )
        except pybullet.error as exc:  # e.g. a second GUI window in one process
            if self._quiet_gui is not None:
                self._quiet_gui.stop()
            raise InputError(f"--gui could not open PyBullet's window: {exc}") from None
        if client_id < 0:
            if self._quiet_gui is not None:
                self._quiet_gui.stop()
            if gui:
                raise InputError("--gui could not open PyBullet's window (only one per process)")
            raise RuntimeError("PyBullet refused a DIRECT connection")
        self.id: int = client_id
        self._connected = True

    @property
    def connected(self) -> bool:
        return self._connected

    @staticmethod
    def data_path() -> str:
        """PyBullet's bundled data folder (the ground plane comes from there)."""
        return pybullet_data.getDataPath()

    def silenced(self) -> AbstractContextManager[None]:
        """Context manager that keeps C-level prints of the enclosed calls off the terminal."""
        return silenced_c_output()

    def configure_physics(self, physics_dt_s: float, solver_iterations: int = 50) -> None:
        """Gravity, fixed time step and the cheap settings measured in docs/physics.md.

        Cone friction off and a 1 mm contact breaking threshold cost nothing in driving accuracy;
        fewer solver iterations do (they make the robot drift), so they stay at Bullet's 50.
        """
        pb = self.pb
        pb.resetSimulation(physicsClientId=self.id)
        pb.setGravity(0.0, 0.0, -9.81, physicsClientId=self.id)
        pb.setPhysicsEngineParameter(
            fixedTimeStep=physics_dt_s,
            numSubSteps=0,
            numSolverIterations=solver_iterations,
            enableConeFriction=0,
            deterministicOverlappingPairs=1,
            contactBreakingThreshold=CONTACT_BREAKING_THRESHOLD_M,
            physicsClientId=self.id,
        )

    def close(self) -> None:
        """Disconnect; safe to call more than once."""
        if self._connected:
            self._connected = False
            with silenced_c_output():
                self.pb.disconnect(physicsClientId=self.id)
            if self._quiet_gui is not None:
                self._quiet_gui.stop()
            release_freed_memory()

    def __enter__(self) -> PhysicsClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
