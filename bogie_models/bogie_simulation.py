"""A thin simulation of the planar bogie: build, run, collect (as the single wheel's).

>>> sim = BogieSimulation(passenger_bogie(), bogie_kernels(radii, [FlatRail()]),
...                       BogieRunning(27.8))
>>> result = sim.run(0.5)                 # starts from the static equilibrium
>>> result.wheels[0].normal_force         # per-wheel contact quantities
>>> sim.set_radius(0, worn)               # the wear loop: no rebuild

The machinery of :class:`bogie_models.simulation.Simulation` is reused, not copied:
its solver settings (``simulation_settings``), its quiet context, the solver table,
the stability factor of the step check and the version record; the post-processing
functions of :mod:`bogie_models.results` (binning per wheel angle, losses of contact,
impacts, cumulative integrals, elastic energy, :class:`~bogie_models.results.EnergyBalance`).

Each run starts from the static equilibrium (:meth:`BogieSimulation.equilibrium`)
unless a :class:`BogieState` is given, checks the explicit step against the fastest
mode of Exudyn's linearisation at the equilibrium, runs ``SolveDynamic`` headless,
reads the states from the sensors, recomputes each wheel's contact with its kernel,
checks for divergence (:class:`~bogie_models.results.DivergenceError`) and returns a
:class:`BogieResult`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import exudyn as exu
import numpy as np
from exudyn.itemInterface import SensorNode

from bogie_models import simulation as _single
from bogie_models.bogie import BogieModel, BogieRunning, build_bogie, suspension_forces
from bogie_models.params import AnalysisSettings, ParameterError, SolverSettings
from bogie_models.results import (
    CONTACT_SERIES,
    AngleBinnedEnergy,
    DivergenceError,
    EnergyBalance,
    Impacts,
    bin_energy_per_angle,
    contact_loss_intervals,
    cumulative_integral,
    elastic_energy,
    find_impacts,
)
from bogie_models.vehicles import BogieParams
from contact.kernel import OUT_FN, OUT_FX, OUT_FY, OUT_PHI, OUT_VSLIP

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class BogieEnergyBalance(EnergyBalance):
    """:class:`~bogie_models.results.EnergyBalance` of the bogie.

    The guidance holds the frame, a body with suspension forces on it, so its work
    enters the work-energy balance of the bodies too (the single wheel's guided
    element applies no longitudinal force, there it does not).
    """

    @property
    def mechanical_residual(self) -> np.ndarray:
        """kinetic + potential changes + suspension dissipation - drive, contact and
        guidance work. [J]"""
        return super().mechanical_residual - self.work_guidance


@dataclass(frozen=True)
class BogieState:
    """A full state: ODE2 coordinates and rates in Exudyn's order, contact warm starts."""

    q: np.ndarray  #: displacements (travel frame) [m, rad]
    v: np.ndarray  #: rates [m/s, rad/s]
    contact_angles: tuple[float, ...]  #: material contact angle per wheel [rad]

    def displaced(self, index: int, dq: float = 0.0, dv: float = 0.0) -> BogieState:
        """This state with coordinate ``index`` moved by ``dq`` and its rate by ``dv``."""
        q, v = self.q.copy(), self.v.copy()
        q[index] += dq
        v[index] += dv
        return BogieState(q, v, self.contact_angles)

    def to_dict(self) -> dict:
        return {
            "q": self.q.tolist(),
            "v": self.v.tolist(),
            "contact_angles": list(self.contact_angles),
        }


@dataclass(frozen=True)
class BogieEquilibrium:
    """Static equilibrium of the bogie on the rails (wheels rolling at the speed)."""

    state: BogieState
    wheel_loads: np.ndarray  #: normal force of each wheel [N]
    expected_loads: np.ndarray  #: each wheel's share from statics (symmetric bogie) [N]
    residual: float  #: largest static force residual / wheel load [-]
    iterations: int  #: Newton iterations [-]


@dataclass(frozen=True)
class WheelContactResult:
    """Contact quantities of one wheel over a run (SI, track frame)."""

    index: int  #: position in the wheel order
    wheelset: int  #: 0 front, 1 rear
    side: str  #: "left" or "right"
    contact: dict  #: kernel outputs per name of :data:`~bogie_models.results.CONTACT_SERIES`
    theta: np.ndarray  #: wheel rotation [rad]
    omega: np.ndarray  #: its rate [rad/s]
    contact_loss: np.ndarray  #: intervals without contact (k, 2) [s]
    impacts: Impacts
    energy_per_angle: AngleBinnedEnergy
    threshold: float  #: normal force at or below which contact is lost [N]

    @property
    def normal_force(self) -> np.ndarray:
        """Normal contact force. [N]"""
        return self.contact["normal_force"]

    @property
    def in_contact(self) -> np.ndarray:
        """True where the wheel touches its rail. [-]"""
        return self.contact["normal_force"] > self.threshold

    @property
    def contact_loss_fraction(self) -> float:
        """Fraction of the stored samples without contact. [-]"""
        return float(np.mean(~self.in_contact))

    @property
    def revolutions(self) -> float:
        """Wheel revolutions over the record, |theta_end - theta_start| / 2 pi. [-]"""
        return float(abs(self.theta[-1] - self.theta[0]) / TWO_PI)

    def energy_per_revolution(self) -> tuple[float, float]:
        """(frictional, percussive) energy per wheel revolution. [J]

        .. math:: e = E / n_{rev},\\quad n_{rev} = |\\Delta\\theta| / 2\\pi
        """
        n = self.revolutions
        if n <= 0.0:
            return math.nan, math.nan
        return (
            float(self.energy_per_angle.frictional.sum()) / n,
            float(self.energy_per_angle.percussive.sum()) / n,
        )

    def summary(self) -> dict:
        fn = self.normal_force
        ef, ep = self.energy_per_revolution()
        return {
            "wheel": self.index,
            "wheelset": self.wheelset,
            "side": self.side,
            "normal_force_max_N": float(fn.max()),
            "normal_force_min_N": float(fn.min()),
            "normal_force_mean_N": float(fn.mean()),
            "penetration_max_m": float(self.contact["penetration"].max()),
            "contact_loss_fraction": self.contact_loss_fraction,
            "impacts": self.impacts.count,
            "revolutions": self.revolutions,
            "frictional_energy_J": float(self.energy_per_angle.frictional.sum()),
            "percussive_energy_J": float(self.energy_per_angle.percussive.sum()),
            "frictional_energy_per_rev_J": ef,
            "percussive_energy_per_rev_J": ep,
        }


def _rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(a))))


@dataclass(frozen=True)
class BogieResult:
    """Everything a bogie run produced (SI, track frame; model scale, see notes).

    With one rail line the model is half a bogie: the total energies and the guidance
    force are those of one side, the per-wheel and acceleration results are physical.
    """

    t: np.ndarray  #: times [s]
    frame_q: np.ndarray  #: frame x (track), y, pitch (n, 3) [m, m, rad]
    frame_v: np.ndarray  #: their rates [m/s, m/s, rad/s]
    frame_a: np.ndarray  #: accelerations from the forces (n, 3) [m/s^2, m/s^2, rad/s^2]
    car_q: np.ndarray | None  #: car-body share x (track), y (n, 2) [m]
    car_v: np.ndarray | None  #: rates [m/s]
    car_a: np.ndarray | None  #: accelerations from the forces (n, 2) [m/s^2]
    wheelset_q: np.ndarray  #: wheelset centres x (track), y, theta (n_ws, n, 3)
    wheelset_v: np.ndarray  #: rates (n_ws, n, 3)
    wheels: tuple[WheelContactResult, ...]
    guidance_force: np.ndarray | None  #: force holding the frame at V (guided) [N]
    drive_torques: tuple[float, ...]  #: torques applied in the model, per wheelset [N m]
    energy: EnergyBalance
    parameters: dict
    versions: dict
    wall_time: float  #: solve wall time [s]
    steps: int  #: solver steps [-]
    info: dict = field(default_factory=dict)

    def frame_vertical_acceleration(self, at: float = 0.0) -> np.ndarray:
        """Vertical acceleration of the frame point at ``at`` [m] ahead of its centre. [m/s^2]

        .. math:: a_y(x) = \\ddot y_f + x\\,\\ddot\\theta_f \\quad (\\text{small pitch})
        """
        return self.frame_a[:, 1] + at * self.frame_a[:, 2]

    def summary(self) -> dict:
        """Scalar numbers of the run (JSON-ready)."""
        fa = self.frame_a[:, 1]
        out = {
            "duration_s": float(self.t[-1] - self.t[0]),
            "samples": int(self.t.size),
            "steps": self.steps,
            "wall_time_s": self.wall_time,
            "frame_acc_rms_m_per_s2": _rms(fa - fa.mean()),
            "frame_acc_max_m_per_s2": float(np.max(np.abs(fa))),
            "frame_pitch_acc_rms_rad_per_s2": _rms(self.frame_a[:, 2]),
            "car_body_acc_rms_m_per_s2": None,
            "car_body_acc_max_m_per_s2": None,
            "guidance_force_mean_N": (
                None if self.guidance_force is None else float(self.guidance_force.mean())
            ),
            "energy_balance": self.energy.summary(),
            "wheels": [w.summary() for w in self.wheels],
            "versions": self.versions,
        }
        if self.car_a is not None:
            ca = self.car_a[:, 1]
            out["car_body_acc_rms_m_per_s2"] = _rms(ca - ca.mean())
            out["car_body_acc_max_m_per_s2"] = float(np.max(np.abs(ca)))
        return out


class BogieSimulation:
    """Build the bogie once; run it (repeatedly) and collect results.

    Parameters
    ----------
    params : BogieParams
        The bogie, its car-body share and layout.
    kernels : sequence of contact.kernel.ContactKernel
        One per wheel (:func:`bogie_models.bogie.bogie_kernels`).
    running : BogieRunning, ConstantSpeed or FreeRunning
        Speed, guidance, torques.
    solver : SolverSettings, optional
        Default :meth:`SolverSettings.default` (RK44, h = 1e-4 s).
    analysis : AnalysisSettings, optional
        Angle bins and divergence bounds.
    """

    def __init__(
        self,
        params: BogieParams,
        kernels,
        running,
        solver: SolverSettings | None = None,
        analysis: AnalysisSettings | None = None,
    ):
        self.params = params
        self.running = BogieRunning.from_mode(running)
        self.solver = solver or SolverSettings.default()
        self.analysis = analysis or AnalysisSettings()
        self._sc = exu.SystemContainer()
        self.mbs = self._sc.AddSystem()
        self.model: BogieModel = build_bogie(self.mbs, params, kernels, self.running)
        self.kernels = tuple(w.kernel for w in self.model.wheels)
        self._sensors = self._add_sensors()
        with _single.quiet():
            self.mbs.Assemble()
        self.index = {name: self.mbs.GetNodeODE2Index(n) for name, n in self.model.nodes.items()}
        self.n_coordinates = int(self.mbs.systemData.ODE2Size())
        self._equilibrium: BogieEquilibrium | None = None

    # -- model ---------------------------------------------------------------------------
    def set_radius(self, wheel: int, radius) -> None:
        """Swap the radius function of wheel ``wheel`` for the next run (no rebuild)."""
        self.model.wheels[wheel].contact.set_radius(radius)
        self._equilibrium = None

    def _add_sensors(self) -> dict:
        out = exu.OutputVariableType
        sensors = {}
        for name, node in self.model.nodes.items():
            for kind, var in (("q", out.Coordinates), ("v", out.Coordinates_t)):
                sensors[f"{name}_{kind}"] = self.mbs.AddSensor(
                    SensorNode(
                        nodeNumber=node,
                        storeInternal=True,
                        writeToFile=False,
                        outputVariableType=var,
                    )
                )
        return sensors

    def coordinate(self, name: str, k: int = 0) -> int:
        """Global ODE2 index of coordinate ``k`` of node ``name`` (``"frame"``,
        ``"wheelset0"``, ``"wheelset0_right"``, ``"car_body"``)."""
        return self.index[name] + k

    def _wheel_rotation_index(self, slot) -> int:
        if slot.rotation_node == self.model.wheelsets[slot.wheelset].body.node:
            return self.coordinate(f"wheelset{slot.wheelset}", 2)
        return self.coordinate(f"wheelset{slot.wheelset}_right", 0)

    # -- states from the ODE2 vector -----------------------------------------------------------
    def _split(self, Q: np.ndarray, V: np.ndarray) -> dict:
        """Per-body arrays (n, .) from coordinate histories (n, nq) (travel frame)."""
        f = self.coordinate("frame")
        st = {"frame_q": Q[:, f : f + 3], "frame_v": V[:, f : f + 3]}
        wq, wv, rq, rv = [], [], [], []
        for i, ws in enumerate(self.model.wheelsets):
            j = self.coordinate(f"wheelset{i}")
            wq.append(Q[:, j : j + 3])
            wv.append(V[:, j : j + 3])
            if ws.right is not None:
                r = self.coordinate(f"wheelset{i}_right")
                rq.append(Q[:, r])
                rv.append(V[:, r])
        st["wheelset_q"], st["wheelset_v"] = wq, wv
        st["right_q"], st["right_v"] = (rq, rv) if rq else (None, None)
        if self.model.car_body is not None:
            c = self.coordinate("car_body")
            st["car_q"], st["car_v"] = Q[:, c : c + 2], V[:, c : c + 2]
        else:
            st["car_q"] = st["car_v"] = None
        return st

    def _rest_state(self, slot, q: np.ndarray) -> np.ndarray:
        """Kernel state of a wheel at the coordinates ``q`` at rest (t = 0, no motion)."""
        x = self._kernel_states(slot, np.zeros(1), q[None, :], np.zeros((1, q.size)))[0]
        x[3:] = 0.0  # kernel_states adds the travel speed
        return x

    def _kernel_states(self, slot, t, Q, V) -> np.ndarray:
        j = self.coordinate(f"wheelset{slot.wheelset}")
        r = self._wheel_rotation_index(slot)
        q3 = np.column_stack([Q[:, j], Q[:, j + 1], Q[:, r]])
        v3 = np.column_stack([V[:, j], V[:, j + 1], V[:, r]])
        return slot.contact.element.kernel_states(t, q3, v3)

    # -- equilibrium ----------------------------------------------------------------------------
    def _static_unknowns(self) -> list[int]:
        idx = [self.coordinate("frame", 1), self.coordinate("frame", 2)]
        for i in range(len(self.model.wheelsets)):
            idx += [self.coordinate(f"wheelset{i}", 0), self.coordinate(f"wheelset{i}", 1)]
        if self.model.car_body is not None:
            idx += [self.coordinate("car_body", 0), self.coordinate("car_body", 1)]
        return idx

    def _static_forces(self, q: np.ndarray) -> np.ndarray:
        """Generalised static forces (gravity, loads, springs, contacts at rest) on q."""
        m = self.model
        Q = q[None, :]
        V = np.zeros_like(Q)
        st = self._split(Q, V)
        sf = suspension_forces(m, st)
        g = self.params.gravity
        masses = m.masses
        f = np.zeros(self.n_coordinates)
        fi = self.coordinate("frame")
        f[fi : fi + 3] += sf.on_frame[0]
        f[fi + 1] -= masses["frame"] * g
        if m.car_load is not None:
            f[fi + 1] -= masses["car_body"] * g
        for i in range(len(m.wheelsets)):
            j = self.coordinate(f"wheelset{i}")
            f[j : j + 2] += sf.on_wheelsets[i, 0]
            f[j + 1] -= masses["wheelset"] * g
        if m.car_body is not None:
            c = self.coordinate("car_body")
            f[c : c + 2] += sf.on_car_body[0]
            f[c + 1] -= masses["car_body"] * g
        for slot in m.wheels:
            out = slot.kernel.evaluate(self._rest_state(slot, q))
            j = self.coordinate(f"wheelset{slot.wheelset}")
            f[j] += out[OUT_FX]
            f[j + 1] += out[OUT_FY]
        return f

    def _initial_angles(self, q: np.ndarray) -> None:
        """Rotations as rolled from the track origin, theta = -x / R (module bogie)."""
        for i, ws in enumerate(self.model.wheelsets):
            theta = -(self.running.x0 + ws.x_ref) / self.model.R
            q[self.coordinate(f"wheelset{i}", 2)] = theta
            if ws.right is not None:
                q[self.coordinate(f"wheelset{i}_right")] = theta

    def _guess(self) -> np.ndarray:
        """Statically determinate estimate: wheel heights from the loads, springs deflected."""
        from scipy.optimize import brentq

        m, p = self.model, self.params
        q = np.zeros(self.n_coordinates)
        self._initial_angles(q)
        s = m.scale
        S = s * p.primary_load  # per wheelset in the model
        load = S + m.masses["wheelset"] * p.gravity
        ys = []
        for i in range(len(m.wheelsets)):
            slots = [w for w in m.wheels if w.wheelset == i]
            j = self.coordinate(f"wheelset{i}", 1)

            def excess(y, slots=slots, j=j):
                qq = q.copy()
                qq[j] = y
                total = 0.0
                for w in slots:
                    total += w.kernel.evaluate(self._rest_state(w, qq))[OUT_FY]
                return total - load

            hi = 0.05 * m.R
            while excess(hi) >= 0.0:  # pragma: no cover - absurd radius functions only
                hi += 0.05 * m.R
            lo = hi - 1e-5
            while excess(lo) <= 0.0:
                lo -= 2.0 * (hi - lo)
                if hi - lo > m.R:
                    raise ParameterError("equilibrium: no wheelset height carries the load")
            ys.append(brentq(excess, lo, hi, xtol=1e-15, rtol=1e-15, maxiter=200))
            q[j] = ys[-1]
        ky = m.primary_stiffness[1]
        box = [y - S / ky for y in ys]  # axle-box point heights (displacements)
        a = p.frame.half_wheelbase
        q[self.coordinate("frame", 1)] = 0.5 * (box[0] + box[1])
        q[self.coordinate("frame", 2)] = (box[0] - box[1]) / (2.0 * a)
        if m.car_body is not None:
            ks = m.secondary.params.stiffness
            q[self.coordinate("car_body", 1)] = (
                q[self.coordinate("frame", 1)] - m.masses["car_body"] * p.gravity / ks
            )
        return q

    def _rolling_omegas(self, q: np.ndarray) -> np.ndarray:
        """Rates of rotation with zero slip at each contact (averaged on a shared axle)."""
        v = np.zeros(self.n_coordinates)
        V = self.running.speed
        if V == 0.0:
            return v
        per_coord: dict[int, list[float]] = {}
        for slot in self.model.wheels:
            r = self._wheel_rotation_index(slot)
            x = self._rest_state(slot, q)
            R0 = float(slot.kernel.R0)
            w1, w2 = -V / R0, -1.01 * V / R0
            x[3] = V
            x[5] = w1
            s1 = slot.kernel.evaluate(x)[OUT_VSLIP]
            x[5] = w2
            s2 = slot.kernel.evaluate(x)[OUT_VSLIP]
            w = w1 if s1 == s2 else w1 - s1 * (w2 - w1) / (s2 - s1)
            per_coord.setdefault(r, []).append(float(w))
        for r, ws in per_coord.items():
            v[r] = float(np.mean(ws))
        return v

    def equilibrium(self) -> BogieEquilibrium:
        """Static equilibrium at t = 0 (wheel angles as rolled from the track origin).

        Newton iteration on the static forces of the frame (bounce, pitch), the wheelsets
        (x, y) and the car body (x, y), with the contact kernel at rest and the exact
        (rotated) axle-box geometry, from the statically determinate estimate; the frame's
        x is 0 (the travel frame).  The rotations roll without slip at the speed.
        """
        if self._equilibrium is not None:
            return self._equilibrium
        p = self.params
        unknown = self._static_unknowns()
        q = self._guess()
        scale = p.wheel_load
        step = 1e-9
        it = 0
        r = self._static_forces(q)[unknown] / scale
        while np.max(np.abs(r)) > 1e-12 and it < 30:
            jac = np.empty((len(unknown), len(unknown)))
            for c, k in enumerate(unknown):
                qp, qm = q.copy(), q.copy()
                qp[k] += step
                qm[k] -= step
                jac[:, c] = (
                    self._static_forces(qp)[unknown] - self._static_forces(qm)[unknown]
                ) / (2.0 * step * scale)
            dq = np.linalg.solve(jac, -r)
            lam = 1.0
            while True:
                trial = q.copy()
                trial[unknown] += lam * dq
                rt = self._static_forces(trial)[unknown] / scale
                if np.max(np.abs(rt)) < np.max(np.abs(r)) or lam < 1e-3:
                    break
                lam *= 0.5
            q, r = trial, rt
            it += 1
        residual = float(np.max(np.abs(r)))
        if residual > 1e-9:
            raise ParameterError(f"equilibrium: Newton did not converge (residual {residual:.3g})")
        loads, angles = [], []
        for slot in self.model.wheels:
            out = slot.kernel.evaluate(self._rest_state(slot, q))
            loads.append(out[OUT_FN])
            angles.append(float(out[OUT_PHI]))
        v = self._rolling_omegas(q)
        expected = np.full(len(self.model.wheels), p.wheel_load)
        self._equilibrium = BogieEquilibrium(
            BogieState(q, v, tuple(angles)), np.array(loads), expected, residual, it
        )
        return self._equilibrium

    # -- linearisation ----------------------------------------------------------------------------
    def _set_initial(self, state: BogieState) -> None:
        q, v = state.q.copy(), state.v.copy()
        if self.running.guided:
            f = self.coordinate("frame")
            q[f] = v[f] = 0.0
        sd = self.mbs.systemData
        sd.SetODE2Coordinates(q.tolist(), configuration=exu.ConfigurationType.Initial)
        sd.SetODE2Coordinates_t(v.tolist(), configuration=exu.ConfigurationType.Initial)
        for slot, phi in zip(self.model.wheels, state.contact_angles, strict=True):
            slot.contact.element.set_warm_angle(phi, q[self._wheel_rotation_index(slot)])

    def constrained_coordinates(self, rotations: bool = False) -> list[int]:
        """Coordinates held by the guidance (frame x if guided) and, optionally, all wheel
        rotations (zero-stiffness coordinates of the undamped linearisation)."""
        out = [self.coordinate("frame", 0)] if self.running.guided else []
        if rotations:
            for i, ws in enumerate(self.model.wheelsets):
                out.append(self.coordinate(f"wheelset{i}", 2))
                if ws.right is not None:
                    out.append(self.coordinate(f"wheelset{i}_right"))
        return sorted(out)

    def linearized(self, state: BogieState | None = None) -> tuple[np.ndarray, ...]:
        """Exudyn's linearisation (M, K, D) at a state (default: the equilibrium).

        ``mbs.ComputeLinearizedSystem``: mass matrix, and the Jacobians of the ODE2
        right-hand side with respect to the coordinates and their rates (numerical for
        the contact user functions), all coordinates (constraints not projected).
        """
        self._set_initial(state or self.equilibrium().state)
        with _single.quiet():
            M, K, D = self.mbs.ComputeLinearizedSystem()
        return np.asarray(M), np.asarray(K), np.asarray(D)

    def eigenfrequencies(
        self, state: BogieState | None = None, constrain_rotations: bool = True
    ) -> np.ndarray:
        """Undamped eigenfrequencies at the equilibrium from Exudyn. [Hz]

        ``mbs.ComputeODE2Eigenvalues`` with the guided frame x and (default) the wheel
        rotations, which have no stiffness but a torsional axle's, as constrained
        coordinates; sorted ascending (zero modes as 0).
        """
        self._set_initial(state or self.equilibrium().state)
        with _single.quiet():
            lam, _ = self.mbs.ComputeODE2Eigenvalues(
                constrainedCoordinates=self.constrained_coordinates(constrain_rotations),
                ignoreAlgebraicEquations=True,
                useAbsoluteValues=False,
            )
        lam = np.asarray(lam, dtype=float)
        return np.sqrt(np.maximum(lam, 0.0)) / TWO_PI

    def fastest_mode(self, state: BogieState | None = None) -> float:
        """Largest |eigenvalue| of the first-order linearised system. [1/s]

        From :meth:`linearized` without the guided coordinate:
        ``A = [[0, I], [-M^-1 K, -M^-1 D]]``.
        """
        M, K, D = self.linearized(state)
        keep = np.setdiff1d(np.arange(M.shape[0]), self.constrained_coordinates())
        M, K, D = (X[np.ix_(keep, keep)] for X in (M, K, D))
        n = keep.size
        A = np.block(
            [[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]]
        )
        return float(np.max(np.abs(np.linalg.eigvals(A))))

    def _check_step(self, solver: SolverSettings, state: BogieState) -> None:
        if solver.method != "RK44":
            return
        _single.check_explicit_step(solver.step, self.fastest_mode(state), "this bogie")

    # -- running -------------------------------------------------------------------------
    def run(
        self,
        duration: float,
        initial: BogieState | None = None,
        solver: SolverSettings | None = None,
    ) -> BogieResult:
        """Simulate ``duration`` seconds and return the result.

        Raises
        ------
        DivergenceError
            If the solve failed, produced non-finite states, or penetration or energy
            beyond the bounds of :class:`AnalysisSettings`.
        """
        if not (math.isfinite(duration) and duration > 0.0):
            raise ParameterError(f"run: duration must be finite and > 0, got {duration!r}")
        solver = solver or self.solver
        eq = self.equilibrium()
        initial = initial or eq.state
        self._check_step(solver, eq.state)
        self._set_initial(initial)
        raw, wall, steps = _single.solve(self.mbs, duration, solver, self._sensors)
        info = {
            "solver": solver.to_dict(),
            "equilibrium": {
                "wheel_loads_N": eq.wheel_loads.tolist(),
                "expected_loads_N": eq.expected_loads.tolist(),
                "residual": eq.residual,
            },
        }
        return self._collect(raw, duration, wall, steps, info)

    # -- collecting ----------------------------------------------------------------------
    def _histories(self, raw: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        t = raw["frame_q"][:, 0]
        Q = np.zeros((t.size, self.n_coordinates))
        V = np.zeros_like(Q)
        for name in self.model.nodes:
            i = self.index[name]
            q = raw[f"{name}_q"][:, 1:]
            Q[:, i : i + q.shape[1]] = q
            V[:, i : i + q.shape[1]] = raw[f"{name}_v"][:, 1:]
        return t, Q, V

    def _collect(self, raw, duration, wall, steps, info) -> BogieResult:
        t, Q, V = self._histories(raw)
        if not (np.all(np.isfinite(Q)) and np.all(np.isfinite(V))):
            bad = np.flatnonzero(~np.all(np.isfinite(np.hstack([Q, V])), axis=1))[0]
            raise DivergenceError(f"run: non-finite state at t = {t[bad]:.6g} s (diverged solve)")
        if t[-1] < duration * (1.0 - 1e-9) - 1e-12:
            raise DivergenceError(f"run: the solve stopped at t = {t[-1]:.6g} s < {duration:.6g} s")
        outs = []
        for slot in self.model.wheels:
            out = slot.kernel.evaluate_many(self._kernel_states(slot, t, Q, V))
            if not np.all(np.isfinite(out)):
                raise DivergenceError(
                    f"run: non-finite contact quantities of wheel {slot.index} (diverged solve)"
                )
            pen = out[:, CONTACT_SERIES.index("penetration")]
            if pen.max() > self.analysis.max_penetration:
                k = int(np.argmax(pen))
                raise DivergenceError(
                    f"run: penetration {pen.max():.3g} m of wheel {slot.index} at t = {t[k]:.6g} s "
                    f"exceeds max_penetration = {self.analysis.max_penetration:.3g} m "
                    f"(diverged solve)"
                )
            outs.append(out)
        st = self._split(Q, V)
        sf = suspension_forces(self.model, st)
        energy, guidance = self._energy(t, Q, V, st, sf, outs)
        # floor of the scale: the static loads times the typical approach (a steady run
        # has no energy changes to compare with), as for the single wheel
        ipen = CONTACT_SERIES.index("penetration")
        floor = sum(self.params.wheel_load * max(float(np.median(o[:, ipen])), 1e-6) for o in outs)
        err = energy.mechanical_relative_error(floor)
        if not math.isfinite(err) or err > self.analysis.energy_tolerance:
            raise DivergenceError(
                f"run: the work-energy balance of the bodies is off by {err:.3g} of its largest "
                f"term (bound energy_tolerance = {self.analysis.energy_tolerance:.3g}): the "
                f"solve diverged or does not resolve the impacts; reduce the step or use DOPRI5"
            )
        keep = t >= t[0] + self.analysis.discard_transient - 1e-12
        if not keep.all():  # the energies of the kept window, from its start
            tk, Qk, Vk = t[keep], Q[keep], V[keep]
            stk = self._split(Qk, Vk)
            sfk = suspension_forces(self.model, stk)
            energy, _ = self._energy(tk, Qk, Vk, stk, sfk, [o[keep] for o in outs])
        return self._result(t, Q, V, st, sf, outs, guidance, energy, wall, steps, info, keep)

    def _track(self, q: np.ndarray, t: np.ndarray, x_ref: float, y_ref: float) -> np.ndarray:
        out = q.copy()
        out[:, 0] += self.model.travel.position(t) + x_ref
        out[:, 1] += y_ref
        return out

    def _track_v(self, v: np.ndarray) -> np.ndarray:
        out = v.copy()
        out[:, 0] += self.model.travel.speed
        return out

    def _energy(self, t, Q, V, st, sf, outs):
        m, p = self.model, self.params
        g = p.gravity
        ms = m.masses
        V0 = m.travel.speed
        fv = st["frame_v"]
        J_f = m.scale * p.frame.pitch_inertia
        kin = 0.5 * ms["frame"] * ((V0 + fv[:, 0]) ** 2 + fv[:, 1] ** 2) + 0.5 * J_f * fv[:, 2] ** 2
        pot = ms["frame"] * g * st["frame_q"][:, 1] + sf.potential
        if m.car_load is not None:
            pot = pot + ms["car_body"] * g * st["frame_q"][:, 1]
        w_drive = np.zeros_like(t)
        for i, ws in enumerate(m.wheelsets):
            wq, wv = st["wheelset_q"][i], st["wheelset_v"][i]
            kin = kin + 0.5 * ms["wheelset"] * ((V0 + wv[:, 0]) ** 2 + wv[:, 1] ** 2)
            kin = kin + 0.5 * ws.body.inertia * wv[:, 2] ** 2
            if ws.right is not None:
                kin = kin + 0.5 * ws.right.inertia * st["right_v"][i] ** 2
            pot = pot + ms["wheelset"] * g * wq[:, 1]
            w_drive = w_drive + cumulative_integral(t, -ws.drive_torque * wv[:, 2])
        if m.car_body is not None:
            cq, cv = st["car_q"], st["car_v"]
            kin = kin + 0.5 * ms["car_body"] * ((V0 + cv[:, 0]) ** 2 + cv[:, 1] ** 2)
            pot = pot + ms["car_body"] * g * cq[:, 1]
        el = np.zeros_like(t)
        pf = np.zeros_like(t)
        pp = np.zeros_like(t)
        pc = np.zeros_like(t)
        pabs = np.zeros_like(t)
        for slot, out in zip(m.wheels, outs, strict=True):
            # power of the contact forces applied to the bodies (track frame)
            r = self._wheel_rotation_index(slot)
            wv = st["wheelset_v"][slot.wheelset]
            px = out[:, OUT_FX] * (V0 + wv[:, 0])
            py = out[:, OUT_FY] * wv[:, 1]
            pz = out[:, CONTACT_SERIES.index("mz")] * V[:, r]
            pc = pc + px + py + pz
            pabs = pabs + np.abs(px) + np.abs(py) + np.abs(pz)
            laws = slot.kernel.laws
            el = el + elastic_energy(
                out[:, CONTACT_SERIES.index("penetration")], laws.stiffness, laws.exponent
            )
            pf = pf + out[:, CONTACT_SERIES.index("frictional_power")]
            pp = pp + out[:, CONTACT_SERIES.index("percussive_power")]
        guidance = None
        w_guid = np.zeros_like(t)
        if self.running.guided:
            guidance = -sf.on_frame[:, 0]  # the frame does not accelerate in x
            w_guid = cumulative_integral(t, guidance * V0)
        energy = BogieEnergyBalance(
            kinetic=kin,
            potential=pot,
            contact_elastic=el,
            dissipated_frictional=cumulative_integral(t, pf),
            dissipated_percussive=cumulative_integral(t, pp),
            dissipated_suspension=cumulative_integral(t, sf.damper_power),
            work_drive=w_drive,
            work_guidance=w_guid,
            work_contact=cumulative_integral(t, pc),
            contact_throughput=cumulative_integral(t, pabs),
        )
        return energy, guidance

    def _accelerations(self, st, sf):
        m, p = self.model, self.params
        g = p.gravity
        ms = m.masses
        fa = sf.on_frame.copy()
        fa[:, 1] -= ms["frame"] * g
        if m.car_load is not None:
            fa[:, 1] -= ms["car_body"] * g
        fa[:, 0] /= ms["frame"]
        fa[:, 1] /= ms["frame"]
        fa[:, 2] /= m.scale * p.frame.pitch_inertia
        if self.running.guided:
            fa[:, 0] = 0.0  # held by the guidance
        ca = None
        if m.car_body is not None:
            ca = sf.on_car_body.copy()
            ca[:, 1] -= ms["car_body"] * g
            ca /= ms["car_body"]
        return fa, ca

    def _result(self, t, Q, V, st, sf, outs, guidance, energy, wall, steps, info, keep):
        m = self.model
        a = self.analysis
        fa, ca = self._accelerations(st, sf)
        R = m.R
        h = self.params.frame.cg_height
        frame_q = self._track(st["frame_q"], t, 0.0, R + h)
        frame_v = self._track_v(st["frame_v"])
        car_q = car_v = None
        if m.car_body is not None:
            car_q = self._track(st["car_q"], t, *m.car_body.reference)
            car_v = self._track_v(st["car_v"])
        wq = np.stack(
            [self._track(st["wheelset_q"][i], t, ws.x_ref, R) for i, ws in enumerate(m.wheelsets)]
        )
        wv = np.stack([self._track_v(st["wheelset_v"][i]) for i in range(len(m.wheelsets))])
        wheels = []
        edges = np.linspace(0.0, TWO_PI, a.angle_bins + 1)
        tk = t[keep]
        for slot, out in zip(m.wheels, outs, strict=True):
            c = {name: out[keep, i].copy() for i, name in enumerate(CONTACT_SERIES)}
            r = self._wheel_rotation_index(slot)
            inside = c["normal_force"] > a.contact_threshold
            phi = c["contact_angle"]
            wheels.append(
                WheelContactResult(
                    index=slot.index,
                    wheelset=slot.wheelset,
                    side=slot.side,
                    contact=c,
                    theta=Q[keep, r].copy(),
                    omega=V[keep, r].copy(),
                    contact_loss=contact_loss_intervals(tk, inside),
                    impacts=find_impacts(
                        tk, inside, c["normal_force"], c["gap"], c["penetration_rate"]
                    ),
                    energy_per_angle=AngleBinnedEnergy(
                        edges,
                        bin_energy_per_angle(tk, phi, c["frictional_power"], a.angle_bins),
                        bin_energy_per_angle(tk, phi, c["percussive_power"], a.angle_bins),
                    ),
                    threshold=a.contact_threshold,
                )
            )
        return BogieResult(
            t=tk,
            frame_q=frame_q[keep],
            frame_v=frame_v[keep],
            frame_a=fa[keep],
            car_q=None if car_q is None else car_q[keep],
            car_v=None if car_v is None else car_v[keep],
            car_a=None if ca is None else ca[keep],
            wheelset_q=wq[:, keep],
            wheelset_v=wv[:, keep],
            wheels=tuple(wheels),
            guidance_force=None if guidance is None else guidance[keep],
            drive_torques=tuple(ws.drive_torque for ws in m.wheelsets),
            energy=energy,
            parameters=self.parameters(SolverSettings(**info["solver"])),
            versions=_single.versions(),
            wall_time=wall,
            steps=steps,
            info=info,
        )

    def parameters(self, solver: SolverSettings | None = None) -> dict:
        """All parameters of a run (JSON-ready); ``solver``: the one used (default: own)."""
        wheels = []
        for slot in self.model.wheels:
            laws = slot.kernel.laws
            wheels.append(
                {
                    "wheel": slot.index,
                    "wheelset": slot.wheelset,
                    "side": slot.side,
                    "R0_m": float(slot.kernel.R0),
                    "laws": laws.to_dict() if hasattr(laws, "to_dict") else repr(laws),
                }
            )
        return {
            "bogie": self.params.to_dict(),
            "running": self.running.to_dict(),
            "solver": (solver or self.solver).to_dict(),
            "analysis": self.analysis.to_dict(),
            "model_scale": self.model.scale,
            "wheels": wheels,
        }

    def with_solver(self, solver: SolverSettings) -> BogieSimulation:
        """Same model data with another default solver (a new Exudyn system)."""
        return BogieSimulation(self.params, self.kernels, self.running, solver, self.analysis)


__all__ = [
    "BogieEnergyBalance",
    "BogieEquilibrium",
    "BogieResult",
    "BogieSimulation",
    "BogieState",
    "WheelContactResult",
]
