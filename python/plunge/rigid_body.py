"""The external rigid body of a coupling: a cylinder with two translational degrees of freedom, integrated
on the master's side with the same constant acceleration per step that the FMU is given."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

GRAVITY = 9.81


class BodyContact(Exception):
    """The next step would bring the body within its clearance of the floor or a wall (the FMU refuses a
    cylinder through them); raised before the fluid is stepped."""


@dataclass
class RigidBody:
    """A circular cylinder per metre of span: mass (kg/m), radius (m), centre `position` (m) and
    `velocity` (m/s) as numpy arrays, in a basin `basin_width` wide whose floor is y = 0. A step that
    would end with a gap under `clearance` to the floor or a wall raises BodyContact."""

    mass: float
    radius: float
    position: np.ndarray
    velocity: np.ndarray
    basin_width: float = 1.0
    clearance: float = 0.0

    @classmethod
    def from_density(cls, density: float, radius: float, position, velocity=(0.0, 0.0), basin_width: float = 1.0,
                     clearance: float = 0.0) -> "RigidBody":
        """A cylinder of `density` (kg/m³): mass = density π r²."""
        return cls(mass=density * math.pi * radius**2, radius=radius,
                   position=np.array(position, dtype=float), velocity=np.array(velocity, dtype=float),
                   basin_width=basin_width, clearance=clearance)

    def energy(self) -> float:
        """Kinetic plus potential energy (J/m), the potential from the floor."""
        v, p = self.velocity, self.position
        return 0.5 * self.mass * float(v @ v) + self.mass * GRAVITY * p[1]

    def check_clearance(self, acceleration: np.ndarray, h: float, t: float) -> None:
        """Raises BodyContact when a step of length h at this constant acceleration would end within the
        clearance of the floor or a wall."""
        p, v, a = self.position, self.velocity, acceleration
        end = p + v * h + 0.5 * a * h * h
        gaps = {"floor": end[1] - self.radius, "left wall": end[0] - self.radius,
                "right wall": self.basin_width - end[0] - self.radius}
        wall, gap = min(gaps.items(), key=lambda kv: kv[1])
        if gap < self.clearance:
            raise BodyContact(f"{wall} contact at t = {t:.4f} s (gap would fall below {self.clearance:.4f} m); stopped")

    def advance(self, acceleration: np.ndarray, h: float) -> np.ndarray:
        """Moves the body over a step of length h at constant acceleration; returns the displacement."""
        step = self.velocity * h + 0.5 * acceleration * h * h
        self.position = self.position + step
        self.velocity = self.velocity + acceleration * h
        return step
