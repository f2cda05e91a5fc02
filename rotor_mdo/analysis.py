"""The analysis facade: a rotor evaluated with the BEM model, all flight conditions of a call in one run.

:class:`RotorModel` wraps :class:`rotor_mdo.BEMGroup` in a set-up ``om.Problem`` for those who want
numbers rather than an OpenMDAO model: the command line (``rotor-mdo analyse``), the comparisons with
measurements and the verification studies. Stations are the cell centres of ``num_radial`` equal
annuli between the hub and the tip (:func:`station_radii`); :meth:`RotorModel.from_measured`
interpolates a blade-geometry table linearly to them. Problems are cached per ``num_nodes``, so
repeated calls with the same number of conditions reuse the set-up model.
"""

import numpy as np
import openmdao.api as om

from rotor_mdo.bem import BEMGroup
from rotor_mdo.bem.performance_comp import OUTPUTS as PERFORMANCE_OUTPUTS
from rotor_mdo.bem.rotor_integration_comp import ROTOR_TOTALS

SECONDS_PER_MINUTE = 60.0
# The results of RotorModel.evaluate: key -> the model output it is (in that output's units).
RESULTS = {
    "thrust": "thrust",
    "torque": "torque",
    "power": "power",
    "CT": "CT",
    "CQ": "CQ",
    "CP": "CP",
    "J": "advance_ratio",
    "eta": "efficiency",
    "FM": "figure_of_merit",
}
# The unit of every rotor total and performance output, in which RotorModel reports it.
RESULT_UNITS = {name: unit for name, (unit, _) in (*ROTOR_TOTALS.items(), *PERFORMANCE_OUTPUTS.items())}


def station_radii(radius, hub_radius, num_radial):
    """Cell-centre radii (m) of ``num_radial`` equal-width annuli between ``hub_radius`` and ``radius``."""
    if not radius > hub_radius >= 0.0:
        raise ValueError(f"need radius > hub_radius >= 0, got radius={radius!r}, hub_radius={hub_radius!r}")
    if num_radial < 1:
        raise ValueError(f"num_radial must be at least 1, got {num_radial!r}")
    width = (radius - hub_radius) / num_radial
    return hub_radius + width * (np.arange(num_radial) + 0.5)


class RotorModel:
    """BEM model of one rotor geometry at any number of flight conditions.

    Parameters
    ----------
    radius, hub_radius : float
        Tip and hub radius (m).
    chord, twist : array_like, shape (num_radial,)
        Chord (m) and blade angle (rad) at the stations :func:`station_radii` gives.
    num_blades : int
        Number of blades.
    airfoil : Polar or str
        Section polar, or a name for :func:`rotor_mdo.airfoil.load_polar`.
    tip_loss, hub_loss : bool
        Prandtl tip and hub loss factors on or off.
    num_azimuthal : int
        Azimuthal stations (1 for axial inflow; more for in-plane inflow, eq. 62).
    on_failure : {"raise", "report"}
        ``"report"``: a flight condition whose analysis fails gives NaN results and its ``status``
        (BEMGroup's option, with the fused formulation) instead of an AnalysisError for all.
    rotational_augmentation : bool
        The rotating blade's section lift (BEMGroup's option of that name) instead of the polar's.
    """

    def __init__(
        self,
        radius,
        hub_radius,
        chord,
        twist,
        num_blades,
        airfoil,
        tip_loss=True,
        hub_loss=False,
        num_azimuthal=1,
        on_failure="raise",
        rotational_augmentation=False,
    ):
        chord = np.asarray(chord, dtype=float)
        self.radius = float(radius)
        self.num_radial = chord.size
        self.num_blades = int(num_blades)
        self.airfoil = airfoil
        self.tip_loss = bool(tip_loss)
        self.hub_loss = bool(hub_loss)
        self.num_azimuthal = int(num_azimuthal)
        self.on_failure = on_failure
        self.rotational_augmentation = bool(rotational_augmentation)
        self._problems = {}
        self.set_blade(hub_radius, chord, twist)

    @classmethod
    def from_measured(cls, geometry, radius, hub_ratio, num_radial, extrapolate=False, **options):
        """Model of a measured :class:`BladeGeometry`, interpolated linearly to ``num_radial`` stations.

        Parameters
        ----------
        geometry : BladeGeometry
            Chord over tip radius and blade angle (rad) at stations r/R, as
            :func:`rotor_mdo.validation.read_uiuc_geometry` reads them from a file.
        radius : float
            Tip radius (m).
        hub_ratio : float
            Hub radius over tip radius (unitless), in [0, 1).
        num_radial : int
            Number of BEM stations.
        extrapolate : bool
            Hold the end values beyond the table everywhere, instead of only between the hub and
            the tip (:meth:`BladeGeometry.interpolate`, which raises a ValueError outside them).
        **options
            ``num_blades``, ``airfoil`` and the other :class:`RotorModel` arguments.
        """
        if not 0.0 <= hub_ratio < 1.0:
            raise ValueError(f"hub_ratio must lie in [0, 1), got {hub_ratio!r}")
        stations = station_radii(radius, hub_ratio * radius, num_radial)
        r_over_radius = stations / radius
        if extrapolate:
            chord_ratio = np.interp(r_over_radius, geometry.r_over_radius, geometry.chord_over_radius)
            twist = np.interp(r_over_radius, geometry.r_over_radius, geometry.beta)
        else:
            chord_ratio, twist = geometry.interpolate(r_over_radius)
        return cls(radius, hub_ratio * radius, chord_ratio * radius, twist, **options)

    @property
    def diameter(self):
        """Rotor diameter (m)."""
        return 2.0 * self.radius

    @property
    def stations(self):
        """Station radii (m)."""
        return station_radii(self.radius, self.hub_radius, self.num_radial)

    def set_blade(self, hub_radius, chord, twist):
        """Change the hub radius (m), chord (m) and blade angle (rad); cached problems follow."""
        chord = np.asarray(chord, dtype=float)
        twist = np.broadcast_to(np.asarray(twist, dtype=float), chord.shape).copy()
        if chord.shape != (self.num_radial,):
            raise ValueError(f"chord must have shape ({self.num_radial},), got {chord.shape}")
        if not self.radius > hub_radius >= 0.0:
            raise ValueError(f"need radius > hub_radius >= 0, got {self.radius!r} and {hub_radius!r}")
        self.hub_radius = float(hub_radius)
        self.chord = chord
        self.twist = twist
        for problem in self._problems.values():
            self._set_geometry(problem)

    def _set_geometry(self, problem):
        problem.set_val("rotor_radius", self.radius, units="m")
        problem.set_val("hub_radius", self.hub_radius, units="m")
        problem.set_val("chord", self.chord, units="m")
        problem.set_val("twist", self.twist, units="rad")

    def problem(self, num_nodes):
        """The set-up problem for ``num_nodes`` flight conditions (built once per count)."""
        if num_nodes not in self._problems:
            problem = om.Problem(reports=False)
            problem.model.add_subsystem(
                "rotor",
                BEMGroup(
                    num_nodes=num_nodes,
                    num_radial=self.num_radial,
                    num_azimuthal=self.num_azimuthal,
                    num_blades=self.num_blades,
                    airfoil=self.airfoil,
                    tip_loss=self.tip_loss,
                    hub_loss=self.hub_loss,
                    rotational_augmentation=self.rotational_augmentation,
                    **({"fused": True, "on_failure": "report"} if self.on_failure == "report" else {}),
                ),
                promotes=["*"],
            )
            problem.setup()
            self._set_geometry(problem)
            self._problems[num_nodes] = problem
        return self._problems[num_nodes]

    def evaluate(self, rpm, axial_velocity, altitude=0.0, in_plane_velocity=(0.0, 0.0)):
        """Run the model at the flight conditions given as arrays (broadcast together).

        Parameters
        ----------
        rpm : array_like
            Rotational speed (rev/min) per condition.
        axial_velocity : array_like
            Axial inflow Vx (m/s) per condition (0 for hover).
        altitude : float or array_like
            Standard-atmosphere altitude (m) per condition.
        in_plane_velocity : (array_like, array_like)
            In-plane free-stream components (Vy, Vz) (m/s) of eq. (62); need ``num_azimuthal > 1``
            when non-zero.

        Returns
        -------
        dict of ndarray
            ``thrust`` (N), ``torque`` (N m), ``power`` (W), and the coefficients ``CT``, ``CQ``, ``CP``,
            ``J``, ``eta`` (propeller convention) and ``FM``; with ``on_failure="report"`` also
            ``status`` (int, 0 solved; the codes of BEMGroup), the results NaN where it is not 0.
        """
        vy, vz = in_plane_velocity
        arrays = np.broadcast_arrays(
            *(np.asarray(value, dtype=float) for value in (rpm, axial_velocity, altitude, vy, vz))
        )
        rpm, axial_velocity, altitude, vy, vz = (array.ravel() for array in arrays)
        if self.num_azimuthal == 1 and (np.any(vy != 0.0) or np.any(vz != 0.0)):
            raise ValueError("in-plane velocities need a model with num_azimuthal > 1")
        problem = self.problem(rpm.size)
        problem.set_val("rpm", rpm, units="rpm")
        problem.set_val("Vx", axial_velocity, units="m/s")
        problem.set_val("altitude", altitude, units="m")
        if self.num_azimuthal > 1:
            problem.set_val("Vy", vy, units="m/s")
            problem.set_val("Vz", vz, units="m/s")
        problem.run_model()
        results = self._results(problem)
        if self.on_failure == "report":
            results["status"] = np.array(problem.get_val("status"))
        return results

    def evaluate_advance_ratios(self, rpm, advance_ratio, altitude=0.0):
        """Run the model at advance ratios J = Vx / (n D) for the given ``rpm`` (one run)."""
        rpm, advance_ratio = np.broadcast_arrays(np.asarray(rpm, float), np.asarray(advance_ratio, float))
        velocity = advance_ratio * rpm / SECONDS_PER_MINUTE * self.diameter
        return self.evaluate(rpm, velocity, altitude)

    @staticmethod
    def _results(problem):
        return {key: problem.get_val(name, units=RESULT_UNITS[name]).copy() for key, name in RESULTS.items()}
