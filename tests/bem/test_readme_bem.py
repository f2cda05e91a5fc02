"""The README's BEM example runs and gives the figures it states; its table covers every promoted
variable of BEMGroup, with the units the group declares."""

import inspect
import re

import numpy as np
import openmdao.api as om
from openmdao.utils.units import convert_units, is_compatible

from rotor_mdo import BEMGroup
from rotor_mdo.airfoil import analytic_polar
from rotor_mdo.airfoil.spanwise_polar import SpanwisePolar
from rotor_mdo.airfoil.thickness_family import load_thickness_family
from tests.helpers import REPO_ROOT


def bem_section():
    text = (REPO_ROOT / "README.md").read_text()
    return text.split("## BEM analysis", 1)[1].split("\n## ", 1)[0]


def test_readme_bem_example(capsys):
    code = re.search(r"```python\n(.*?)```", bem_section(), re.S).group(1)
    namespace = {}
    exec(compile(code, "README.md (BEM example)", "exec"), namespace)
    problem = namespace["problem"]
    thrust = problem.get_val("thrust")
    assert 1220.0 < thrust[0] < 1320.0 and 445.0 < thrust[1] < 545.0  # "about 1270 N, 495 N"
    assert 0.82 < problem.get_val("figure_of_merit")[0] < 0.88  # "about 0.85"
    assert 0.76 < problem.get_val("efficiency")[1] < 0.82  # "0.79"
    printed = capsys.readouterr().out
    assert "thrust: hover" in printed and "kW" in printed


def same_units(declared, documented):
    """Whether a declared unit is the documented one (OpenMDAO may store a simplified spelling:
    N*m/m is kept as N)."""
    return declared == documented or (
        declared not in (None, "unitless")
        and documented != "unitless"
        and is_compatible(declared, documented)
        and convert_units(1.0, documented, declared) == 1.0
    )


# The example group's sizes, all different so that a shape names its axes.
NUM_NODES, NUM_RADIAL, NUM_AZIMUTHAL, NUM_CONTROL_POINTS = 2, 5, 3, 4
SHAPES = {
    "scalar": (1,),
    "(num_nodes,)": (NUM_NODES,),
    "(num_radial,)": (NUM_RADIAL,),
    "(1, num_control_points)": (1, NUM_CONTROL_POINTS),
    "station shape": (NUM_NODES, NUM_RADIAL, NUM_AZIMUTHAL),
}


def group_variables(only=None, **options):
    """[(promoted name, units, shape)] of the inputs and outputs of a set-up BEMGroup(**options)
    (only the names in ``only``, if given)."""
    problem = om.Problem(reports=False)
    problem.model.add_subsystem(
        "rotor", BEMGroup(num_nodes=NUM_NODES, num_radial=NUM_RADIAL, **options), promotes=["*"]
    )
    problem.setup()
    problem.final_setup()
    model = problem.model
    variables = model.list_inputs(prom_name=True, units=True, shape=True, out_stream=None)
    variables += model.list_outputs(prom_name=True, units=True, shape=True, out_stream=None)
    return [
        (meta["prom_name"], meta["units"], tuple(meta["shape"]))
        for _, meta in variables
        if only is None or meta["prom_name"] in only
    ]


def promoted_variables(with_shapes=False):
    """{promoted name: declared units} (and {promoted name: shapes}) of BEMGroup over both
    formulations, both atmospheres and with and without B-splines (azimuthal stations, so that Vy
    and Vz are there); with spanwise sections (the thickness input) and rotational augmentation
    (the modular chain's Cl_2d)."""
    family = load_thickness_family("NACA_4412")
    sections = SpanwisePolar(
        {"NACA_4412": family},
        ["NACA_4412"] * NUM_RADIAL,
        ["NACA_4412"] * NUM_RADIAL,
        np.zeros(NUM_RADIAL),
        np.full(NUM_RADIAL, 0.12),
    )
    variables = []
    for fused in (False, True):
        for atmosphere in ("isa", "given"):
            for control_points in (None, NUM_CONTROL_POINTS):
                variables += group_variables(
                    num_azimuthal=NUM_AZIMUTHAL,
                    airfoil=analytic_polar(),
                    num_control_points=control_points,
                    atmosphere=atmosphere,
                    fused=fused,
                )
        variables += group_variables(only=("thickness",), airfoil=sections, fused=fused)
    variables += group_variables(
        only=("Cl_2d",), num_azimuthal=NUM_AZIMUTHAL, airfoil=analytic_polar(), rotational_augmentation=True
    )
    declared, shapes = {}, {}
    for name, units, shape in variables:
        declared.setdefault(name, set()).add(units)
        shapes.setdefault(name, set()).add(shape)
    return (declared, shapes) if with_shapes else declared


def assert_documented(declared, documented, where):
    for name, units in declared.items():
        assert name in documented, f"{name} is not in {where}"
        same = [u for u in units if same_units(u, documented[name])]
        assert same, f"{name}: {where} says {documented[name]}, declared {units}"


def test_readme_table_lists_every_promoted_variable_with_its_units():
    rows = re.findall(r"^\| (`.+?`) \| (.+?) \|", bem_section(), re.M)
    documented = {}
    for names, units in rows:
        name_list = re.findall(r"`(\w+)`", names)
        unit_list = [u.strip() for u in units.split(",")]
        for k, name in enumerate(name_list):
            documented[name] = unit_list[min(k, len(unit_list) - 1)]
    declared = promoted_variables()
    assert_documented(declared, documented, "the README table")
    assert {"thrust", "torque", "power", "efficiency", "figure_of_merit", "chord_cp", "Vy", "phi"} <= set(
        declared
    )


def test_bem_group_docstring_lists_every_promoted_variable_with_shape_and_units():
    # Entries of the Inputs and Outputs sections: "names : shape, units".
    doc = inspect.getdoc(BEMGroup)
    sections = doc.split("Inputs\n------\n", 1)[1].split("Outputs\n-------\n")
    documented, shapes = {}, {}
    for section in sections:
        for line in section.splitlines():
            if " : " in line and not line.startswith(" "):
                names, rest = line.split(" : ")
                shape, units = rest.rsplit(", ", 1)
                for name in names.split(", "):
                    documented[name], shapes[name] = units, shape
    declared, declared_shapes = promoted_variables(with_shapes=True)
    assert_documented(declared, documented, "BEMGroup's docstring")
    # Every entry is a variable of the group, with the shape it has.
    assert set(documented) == set(declared)
    for name, shape in shapes.items():
        expected = {SHAPES[shape]}
        if name in ("chord", "twist"):  # the B-spline's outputs are (1, num_radial), as documented
            expected.add((1, NUM_RADIAL))
            assert "(1, num_radial)" in doc
        assert declared_shapes[name] == expected, (name, shape, declared_shapes[name])
