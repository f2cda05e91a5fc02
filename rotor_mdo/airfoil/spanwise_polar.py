"""SpanwisePolar: blade sections that vary along the span, as one Polar for the BEM stations.

A blade is described per radial station by an airfoil family, or two with a blend weight b in
[0, 1] (APC's PE0 files: "AIRFOIL1 at r1 (transition start), AIRFOIL2 at r2 (transition end)";
CCBlade users give one airfoil per station), and a thickness ratio t. The section coefficients are

    Cl = (1 - b) Cl_A(alpha, Re, t) + b Cl_B(alpha, Re, t),   Cd likewise,

with each family's :class:`~rotor_mdo.airfoil.thickness_family.ThicknessFamily` over (alpha, Re, t).
Blending Cd itself (not ln Cd) keeps it a weighted mean of two positive drags, the linear
interpolation CCBlade users and APC's own blending of coordinates imply at first order.

The polar's station arrays follow the BEM's layout: :meth:`SpanwisePolar.evaluate` takes alpha and
Re of the station shape (num_nodes, num_radial[, num_azimuthal]) and applies station i's section
along axis 1. :meth:`SpanwisePolar.with_thickness` gives the same sections at other thickness
ratios (the BEM components' ``thickness`` input), :meth:`SpanwisePolar.restricted` the polar of a
flat subset of the stations (the bracketed search's active stations). Its evaluation also carries
dCl/dt and dCd/dt (:class:`SectionEvaluation`), from which the BEM components form the partials in
thickness.

The families' surfaces share their knots (the library's members all do), so one cell lookup and
Horner's scheme evaluate the surfaces of all families at once (one table of their outputs side by
side, built from each family's own once per set of families), and each family's
:meth:`~rotor_mdo.airfoil.thickness_family.ThicknessFamily.combine` makes its coefficients of
them. :meth:`SpanwisePolar.compiled_tables` gives the same as
:class:`~rotor_mdo.airfoil.polar.SectionTables` for the compiled station kernels, where the
thickness ratio of every station selects the few surfaces its t basis combines.
"""

import copy
import weakref
from typing import NamedTuple

import numpy as np

from rotor_mdo.airfoil.polar import Polar, PolarEvaluation, SectionTables
from rotor_mdo.airfoil.rmts_polar import CellPolynomials
from rotor_mdo.airfoil.thickness_family import (
    NUM_OUTPUTS,
    REYNOLDS_BLEND_WIDTH,
    as_real_or_complex,
    evaluate_surfaces,
    surface_points,
)

# The fields of a section evaluation that the drag factor multiplies: Cd and its partials.
DRAG_FIELDS = ("cd", "dcd_dalpha", "dcd_dre", "dcd_dt")


SectionEvaluation = NamedTuple(
    "SectionEvaluation",
    [*PolarEvaluation.__annotations__.items(), ("dcl_dt", np.ndarray), ("dcd_dt", np.ndarray)],
)
SectionEvaluation.__doc__ = """:class:`~rotor_mdo.airfoil.polar.PolarEvaluation`'s fields (same order), then
the partials in thickness ratio of Cl and Cd (per unit t)."""


def transition_weight(span_fraction, start, end):
    """Blend weight b from 0 at ``start`` to 1 at ``end`` (span fractions, start < end): the C1
    smoothstep 3 s^2 - 2 s^3 of s = (x - start) / (end - start), clipped to [0, 1]."""
    if not end > start:
        raise ValueError(f"transition end {end!r} must lie beyond its start {start!r}")
    s = np.clip((np.asarray(span_fraction, dtype=float) - start) / (end - start), 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


class SpanwisePolar(Polar):
    """The sections of a blade at its radial stations; see the module docstring.

    Parameters
    ----------
    families : dict of str to ThicknessFamily
        The airfoil families the sections use, by name.
    primary, secondary : sequence of str, length num_radial
        Family A and family B of every station (equal where the section is not blended).
    blend : array_like, shape (num_radial,)
        Weight b of family B at every station (unitless, in [0, 1]).
    thickness : array_like, shape (num_radial,)
        Thickness ratio of every station (unitless); the default of the BEM's ``thickness`` input.
    name : str
        Name in messages.
    drag_factor : float
        Factor on every section's Cd (and its partials), unitless, positive; 1 leaves the families'
        drag as it is (a calibrated value: :data:`rotor_mdo.validation.apc_pe0.SECTION_DRAG_FACTOR`).
    """

    has_sections = True

    def __init__(
        self, families, primary, secondary, blend, thickness, name="spanwise sections", drag_factor=1.0
    ):
        if not (np.isfinite(drag_factor) and drag_factor > 0):
            raise ValueError(f"{name}: drag_factor must be positive and finite, got {drag_factor!r}")
        self.drag_factor = float(drag_factor)
        blend = np.asarray(blend, dtype=float)
        num_radial = blend.size
        if blend.ndim != 1 or len(primary) != num_radial or len(secondary) != num_radial:
            raise ValueError(f"{name}: primary, secondary and blend need one entry per station")
        if not (np.all(np.isfinite(blend)) and blend.min() >= 0.0 and blend.max() <= 1.0):
            raise ValueError(f"{name}: blend weights must lie in [0, 1], got {blend}")
        unknown = sorted((set(primary) | set(secondary)) - set(families))
        if unknown:
            raise ValueError(f"{name}: no family {unknown}; given {sorted(families)}")
        used = sorted(set(primary) | set(secondary))
        self.name = name
        self.families = {family: families[family] for family in used}
        self.primary, self.secondary = list(primary), list(secondary)
        self.blend = blend
        self.num_radial = num_radial
        weights = np.zeros((len(used), num_radial))
        for i, (a, b) in enumerate(zip(primary, secondary, strict=True)):
            weights[used.index(a), i] += 1.0 - blend[i]
            weights[used.index(b), i] += blend[i]
        self._weights = weights  # (families, num_radial)
        # The radial station of every point a restricted polar evaluates; None: the station shape.
        self._radial_index = None
        self._family_list = list(self.families.values())
        self._groups = surface_groups(self._family_list)
        self._set_thickness(thickness)
        members = list(self.families.values())
        self.re_range = (min(f.re_range[0] for f in members), max(f.re_range[1] for f in members))
        self.alpha_range = (max(f.alpha_range[0] for f in members), min(f.alpha_range[1] for f in members))

    @classmethod
    def from_transition(
        cls, families, span_fraction, inner, outer, start, end, thickness, name=None, drag_factor=1.0
    ):
        """Family ``inner`` inboard of span fraction ``start``, ``outer`` outboard of ``end``, blended
        between them by :func:`transition_weight` (the PE0 description); ``span_fraction`` of the
        stations ((r - R_hub) / (R - R_hub), as BEMGroup places them)."""
        blend = transition_weight(span_fraction, start, end)
        count = blend.size
        name = name or f"{inner} to {outer}"
        return cls(families, [inner] * count, [outer] * count, blend, thickness, name, drag_factor)

    def _checked_thickness(self, thickness):
        """``thickness`` as floats, or complex where its imaginary parts (a complex step) are not
        all zero; checked (on the real parts)."""
        thickness = as_real_or_complex(thickness)
        if np.iscomplexobj(thickness) and not np.any(thickness.imag):
            thickness = thickness.real.copy()
        expected = self._weights.shape[1:]
        if thickness.shape != expected or not np.all(np.isfinite(thickness)) or np.real(thickness).min() <= 0:
            raise ValueError(
                f"{self.name}: thickness must be {expected} finite positive ratios, got {thickness}"
            )
        return thickness

    def _set_thickness(self, thickness):
        """The thickness ratios and, per family, its t-basis weights at them and their d/dt, each
        (num_radial, surfaces): fixed for this polar, so computed once."""
        self.thickness = self._checked_thickness(thickness)
        self._basis = [family.thickness_basis(self.thickness) for family in self.families.values()]
        self._tables = None

    def with_thickness(self, thickness):
        """These sections at thickness ratios ``thickness`` (num_radial,) (a new polar); complex
        ``thickness`` (complex step) gives complex coefficients and partials (:meth:`evaluate`)."""
        if self._radial_index is not None:
            raise ValueError(f"{self.name}: a restricted polar has no radial thickness to replace")
        bound = copy.copy(self)
        bound._set_thickness(thickness)
        return bound

    def restricted(self, shape, index):
        """The polar of the stations ``index`` of the flattened station shape ``shape``: it evaluates
        flat arrays holding those stations, in that order."""
        if self._radial_index is not None:
            raise ValueError(f"{self.name}: already restricted")
        bound = copy.copy(self)
        bound._radial_index = self._radial_stations(shape)[index]
        bound._tables = None
        return bound

    def _radial_stations(self, shape):
        """The radial station of every point of the flattened station ``shape`` (its axis 1)."""
        if len(shape) < 2 or shape[1] != self.num_radial:
            raise ValueError(
                f"{self.name}: station arrays must have num_radial = {self.num_radial} along axis 1, "
                f"got shape {shape}"
            )
        radial = np.arange(self.num_radial).reshape(1, self.num_radial, *([1] * (len(shape) - 2)))
        return np.broadcast_to(radial, shape).ravel()

    def evaluate(self, alpha, Re):
        """Cl, Cd and their partials (:class:`SectionEvaluation`) at the stations: ``alpha`` (rad) and
        ``Re`` of the station shape (or flat, for a :meth:`restricted` polar).

        Complex-step safe: complex ``alpha``, ``Re`` or thickness ratios (:meth:`with_thickness`)
        give complex results whose imaginary parts carry the step to first order, every branch (the
        wrap of alpha, the knot cell, which end of the Re data, the t basis beyond the members)
        taken on the real parts; the real parts are those of the real evaluation.

        Raises
        ------
        ValueError
            For non-finite alpha or Re, Re <= 0, or arrays that do not hold the stations.
        """
        alpha, Re = np.broadcast_arrays(as_real_or_complex(alpha), as_real_or_complex(Re))
        if not (np.isfinite(alpha).all() and np.isfinite(Re).all() and (np.real(Re) > 0).all()):
            raise ValueError(f"{self.name}: alpha and Re must be finite and Re positive")
        radial = self._radial_stations(alpha.shape) if self._radial_index is None else self._radial_index
        if radial.size != alpha.size:
            raise ValueError(f"{self.name}: {alpha.size} points for {radial.size} restricted stations")
        dtype = np.result_type(alpha, Re, self.thickness)
        total = {name: np.zeros(alpha.size, dtype) for name in SectionEvaluation._fields}
        for cells, limits, members in self._groups:
            points = surface_points(alpha.ravel(), Re.ravel(), limits)
            surfaces = evaluate_surfaces(cells, points)
            for k, columns in members:
                weight = self._weights[k, radial]
                if not np.any(weight):
                    continue
                basis, slope = (b[radial] for b in self._basis[k])
                own = tuple(None if s is None else s[:, columns] for s in surfaces)
                part = self._family_list[k].combine(points, own, basis, slope)
                for name, value in part._asdict().items():
                    total[name] += weight * value
        for name in DRAG_FIELDS:
            total[name] *= self.drag_factor
        return SectionEvaluation(**{name: value.reshape(alpha.shape) for name, value in total.items()})

    def compiled_tables(self):
        """These sections as :class:`~rotor_mdo.airfoil.polar.SectionTables` for the compiled station
        kernels (built once per thickness), or None where the families do not share one uniform
        table of surfaces, for a :meth:`restricted` polar (the kernels take whole station arrays), or
        where a subclass changes :meth:`evaluate` (the kernels would not see its change), or at
        complex thickness ratios (a complex step; the kernels are real)."""
        if type(self).evaluate is not SpanwisePolar.evaluate or np.iscomplexobj(self.thickness):
            return None
        if self._tables is None and self._radial_index is None and len(self._groups) == 1:
            group, families = self._groups[0], self._family_list
            self._tables = section_tables(group, families, self._weights, self._basis, self.drag_factor)
        return None if self._radial_index is not None else self._tables


def section_tables(group, families, weights, bases, drag_factor):
    """The :class:`~rotor_mdo.airfoil.polar.SectionTables` of one group of ``families`` sharing their
    surface table (:func:`surface_groups`), their blend ``weights`` (families, num_radial) and
    t-basis weights and slopes ``bases`` (per family, each (num_radial, surfaces)); None where the
    table's knots are not uniform."""
    cells, limits, members = group
    uniform = cells.uniform_tables()
    if uniform is None:
        return None
    num_families, num_radial = weights.shape
    # Every station's t basis has at most a few non-zero weights, on consecutive surfaces (a
    # B-spline's support): the kernels combine those only.
    spans = []
    for basis, slope in bases:
        used = (basis != 0) | (slope != 0)
        first = np.where(used.any(axis=1), used.argmax(axis=1), 0)
        last = np.where(used.any(axis=1), basis.shape[1] - 1 - used[:, ::-1].argmax(axis=1), 0)
        spans.append((first, last))
    width = max(int((last - first).max()) + 1 for first, last in spans)
    first_column = np.zeros((num_radial, num_families), dtype=np.int64)
    surface_count = np.array([min(width, basis.shape[1]) for basis, _ in bases], dtype=np.int64)
    window = np.zeros((2, num_radial, num_families, width))
    for k, columns in members:
        basis, slope = bases[k]
        count = basis.shape[1]
        first = np.minimum(spans[k][0], max(count - width, 0))
        for r in range(num_radial):
            stop = min(first[r] + width, count)
            window[0, r, k, : stop - first[r]] = basis[r, first[r] : stop]
            window[1, r, k, : stop - first[r]] = slope[r, first[r] : stop]
        first_column[:, k] = columns.start * NUM_OUTPUTS + first * NUM_OUTPUTS
    slopes = [family.reynolds_slopes for family in families]
    return SectionTables(
        *uniform,
        np.array(limits, dtype=float),
        np.ascontiguousarray(weights.T),
        first_column,
        window[0],
        window[1],
        surface_count,
        np.array([low for low, _ in slopes]),
        np.array([high for _, high in slopes]),
        float(REYNOLDS_BLEND_WIDTH),
        drag_factor,
        1,
    )


# The surface groups of the sets of families already seen, by their first family (weakly, so that
# a table goes with its families) and the others: the same for every SpanwisePolar of them.
_GROUPS = weakref.WeakKeyDictionary()


def surface_groups(families):
    """[(cells, log10 Re limits, [(family index, slice of its surfaces)])] of ``families``
    (ThicknessFamily): one group of all of them with one table of their surfaces side by side
    where their surfaces share knots, order and Re range, else one group per family with its own
    table. Built once per set of families."""
    first, others = families[0], tuple(weakref.ref(f) for f in families[1:])
    known = _GROUPS.setdefault(first, {})
    if others not in known:
        stacked = None
        if all(np.array_equal(f.log_re_limits, first.log_re_limits) for f in families):
            stacked = CellPolynomials.stacked([f.cells for f in families])
        if stacked is None:
            groups = [
                (f.cells, tuple(f.log_re_limits), [(k, slice(0, f.num_surfaces))])
                for k, f in enumerate(families)
            ]
        else:
            stops = np.cumsum([f.num_surfaces for f in families])
            members = [
                (k, slice(int(stop - f.num_surfaces), int(stop)))
                for k, (f, stop) in enumerate(zip(families, stops, strict=True))
            ]
            groups = [(stacked, tuple(first.log_re_limits), members)]
        known[others] = groups
    return known[others]


def has_sections(polar):
    """Whether ``polar`` describes sections that vary along the span (a thickness ratio input): a
    SpanwisePolar or a wrapper of one."""
    return polar.has_sections


def add_thickness_input(component, polar):
    """Declare the input ``thickness`` (num_radial,) of ``component``: the sections' thickness
    ratios, default those of ``polar``'s description."""
    component.add_input(
        "thickness",
        val=polar.thickness,
        shape=(polar.num_radial,),
        units="unitless",
        desc="maximum thickness over chord of the section at every radial station",
    )
