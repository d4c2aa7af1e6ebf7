"""A free cylinder as an FMU of its own, built by pythonfmu in tests/python/test_libcosim_body.py: the body
of a co-simulation whose master (libcosim) couples it with plunge by connections only.

(m + m_a) a = F + m_a a_prev + m g with F and m_a (plunge's force_mean and added_mass) from the last
communication point, the position and velocity advanced with a held over the step. Its position starts
at 0.855 m (the start value) and takes y0 when initialization ends, as a model whose state is set from
its parameters then: a master that transfers the connected values before that point tells plunge 0.855,
then 0.33 before the first step."""
from pythonfmu import Fmi2Causality, Fmi2Variability, Fmi2Slave, Real


class RigidBody(Fmi2Slave):
    author = "plunge tests"
    description = "A free cylinder of mass m under gravity and a fluid force"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.mass = 4.7517
        self.y0 = 0.33
        self.vy0 = -1.0
        self.x = 0.5
        self.y = 0.855  # the start value; the position set from y0 when initialization ends
        self.vx = 0.0
        self.vy = self.vy0
        self.ax = 0.0
        self.ay = -9.81
        self.force_x = 0.0
        self.force_y = 0.0
        self.added_mass = 0.0
        self.register_variable(Real("mass", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("y0", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("vy0", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        for name in ("x", "y", "vx", "vy", "ax", "ay"):
            self.register_variable(Real(name, causality=Fmi2Causality.output))
        for name in ("force_x", "force_y", "added_mass"):
            self.register_variable(Real(name, causality=Fmi2Causality.input))

    def exit_initialization_mode(self):
        self.y, self.vy = self.y0, self.vy0

    def do_step(self, current_time, step_size):
        m, ma, h = self.mass, max(self.added_mass, 0.0), step_size
        ax = (self.force_x + ma * self.ax) / (m + ma)
        ay = (self.force_y + ma * self.ay - m * 9.81) / (m + ma)
        self.x += self.vx * h + 0.5 * ax * h * h
        self.y += self.vy * h + 0.5 * ay * h * h
        self.vx += ax * h
        self.vy += ay * h
        self.ax, self.ay = ax, ay
        return True
