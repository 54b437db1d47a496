"""Cross-sections: rectangle and general (area, second moments, torsion constant) besides circle and annulus,
in quadrature, invariants, stiffness and drawing; bad section input and stiffening without a second-order
field stop with exit 2 and one line."""
from __future__ import annotations

import math
import re

import numpy as np
import pytest

from flexmb import cli
from flexmb.bodies import build_body
from flexmb.numerics.quadrature import section_rule
from flexmb.description.spec import BeamModes, BodyKind, BodySpec, Boundary, Geometry, Material, RotaryInertia, Section
from flexmb.shapes import section_properties

STEEL = Material(2.07e11, 7700.0)


def _body(section, rotary=RotaryInertia.LINEAR, stiff=True):
    return BodySpec(name="b", kind=BodyKind.FLEXIBLE, geometry=Geometry(1.2, section), material=STEEL,
                    shapes=BeamModes(Boundary.CLAMPED_FREE, 1, 3, ("y", "z"), rotary, stiff))


def _invariants(section, **kw):
    dyn, _ = build_body(_body(section, **kw))
    return dyn.inv


def _equal_invariants(a, b, rtol=1e-12):
    for name in ("mass", "c0", "J0", "Sbar", "h0", "H", "m_ff", "k_ff", "Gamma"):
        x, y = np.asarray(getattr(a, name), float), np.asarray(getattr(b, name), float)
        np.testing.assert_allclose(x, y, rtol=rtol, atol=rtol * max(np.abs(y).max(), 1e-300), err_msg=name)


@pytest.mark.parametrize("section", [Section("circle", 0.02), Section("annulus", 0.03, 0.02),
                                     Section("rectangle", width=0.04, height=0.01)], ids=["circle", "annulus", "rectangle"])
@pytest.mark.parametrize("rotary", [RotaryInertia.LINEAR, RotaryInertia.CONSISTENT])
def test_general_section_with_the_same_moments_has_the_same_body(section, rotary):
    """The inertia invariants need the section's moments up to second order only (their integrands are of
    degree <= 2 in y, z, with sections tilting and the second-order fields included): a general section with
    the area and second moments of a circle, annulus or rectangle gives the same invariants, stiffness and
    Γ to round-off (1e-12), though its quadrature has 4 points where theirs have 24 or 9."""
    p = section_properties(section)
    general = Section("general", area=p.area, second_moment_y=p.second_moment_y, second_moment_z=p.second_moment_z)
    _equal_invariants(_invariants(general, rotary=rotary), _invariants(section, rotary=rotary))


def test_general_section_rule_reproduces_its_moments():
    """Four points reproduce A, the zero first and product moments and I_y, I_z exactly."""
    s = Section("general", area=4e-4, second_moment_y=2e-7, second_moment_z=5e-7)
    yz, w = section_rule(s)
    assert w.sum() == pytest.approx(4e-4, rel=1e-15)
    assert abs(w @ yz[:, 0]) + abs(w @ yz[:, 1]) + abs(w @ (yz[:, 0] * yz[:, 1])) < 1e-20
    assert w @ yz[:, 1] ** 2 == pytest.approx(2e-7, rel=1e-14)
    assert w @ yz[:, 0] ** 2 == pytest.approx(5e-7, rel=1e-14)


def test_section_properties_closed_forms():
    """Rectangle w x h: A = wh, I_z = h w³/12 (bending in y), I_y = w h³/12; torsion constant by Roark's
    formula (table 10.7): a square of side a gives 0.1408 a⁴ (Saint-Venant's exact 0.14058 a⁴; the
    formula's error there is 0.18 %, tolerance 0.3 %); general: as given, J = I_y + I_z when no polar moment is given; round: J = I_p."""
    r = section_properties(Section("rectangle", width=0.04, height=0.01))
    assert (r.area, r.second_moment_z, r.second_moment_y) == pytest.approx((4e-4, 0.01 * 0.04 ** 3 / 12, 0.04 * 0.01 ** 3 / 12))
    sq = section_properties(Section("rectangle", width=0.02, height=0.02))
    assert sq.torsion_constant == pytest.approx(0.14058 * 0.02 ** 4, rel=3e-3)
    g = section_properties(Section("general", area=1e-4, second_moment_y=1e-8, second_moment_z=3e-8))
    assert g.torsion_constant == pytest.approx(4e-8) and g.polar_moment == pytest.approx(4e-8)
    g2 = section_properties(Section("general", area=1e-4, second_moment_y=1e-8, second_moment_z=3e-8, polar_moment=2e-8))
    assert g2.torsion_constant == pytest.approx(2e-8) and g2.polar_moment == pytest.approx(4e-8)
    c = section_properties(Section("circle", 0.02))
    assert c.torsion_constant == pytest.approx(math.pi * 0.02 ** 4 / 32)


def test_general_section_bending_stiffness_follows_its_two_moments():
    """k_ff of y bending scales with I_z and of z bending with I_y (first modes: E I ∫φ''² = E I β⁴ L/4
    for a clamped-free mode normalised to a tip value of 1; β L = 1.8751)."""
    s = Section("general", area=4e-4, second_moment_y=2e-7, second_moment_z=8e-7)
    dyn, shapes = build_body(_body(s))
    names = shapes.names
    k = np.diag(dyn.inv.k_ff)
    beta = 1.8751040687119611 / 1.2
    ref = STEEL.youngs_modulus * beta ** 4 * 1.2 / 4
    assert k[names.index("y.1")] == pytest.approx(8e-7 * ref, rel=1e-9)
    assert k[names.index("z.1")] == pytest.approx(2e-7 * ref, rel=1e-9)


def test_general_section_is_drawn_as_its_box():
    """The animation draws a general section as the rectangle of its radii of gyration, w = √(12 I_z/A),
    h = √(12 I_y/A) (the stiffness proportions; the area is not A in general)."""
    from flexmb.results.surface import body_mesh
    s = Section("general", area=4e-4, second_moment_y=2e-7, second_moment_z=8e-7)
    m = body_mesh(_body(s))
    ext = m.vertices.max(0) - m.vertices.min(0)
    assert ext == pytest.approx([1.2, math.sqrt(12 * 8e-7 / 4e-4), math.sqrt(12 * 2e-7 / 4e-4)], rel=1e-12)


BASE = """\
name: sec
bodies:
  beam:
    kind: flexible
    geometry: {length: 1 m, section: SECTION}
    material: {youngs_modulus: 7e10 Pa, density: 2700 kg/m^3}
    shapes: {beam_modes: {boundary: clamped-free, bending: BENDING, axial: 1, geometric_stiffening: true}}
FORMULATION
joints:
  hub: {type: revolute, axis: z, parent: world, child: beam}
drivers:
  hub: {speed: 10 rad/s}
solver: {t_end: 0.01 s, output_step: 1e-3 s}
"""


@pytest.mark.parametrize("section,bending,key,message", [
    ("{general: {area: -4e-4 m^2, second_moment: 2e-7 m^4}}", 2, "section.general.area",
     "expected a positive area"),
    ("{general: {area: 4e-4 m^2}}", 2, "section.general",
     "expected second_moment (an axisymmetric section) or both second_moment_y and second_moment_z, got none"),
    ("{general: {area: 4e-4 m^2, second_moment_y: 2e-7 m^4}}", 2, "section.general",
     "got second_moment_y without second_moment_z"),
    ("{general: {second_moment: 2e-7 m^4}}", 2, "section.general", "area"),
    ("{general: {area: 4e-4 m^2, second_moment: 2e-7 m}}", 2, "section.general.second_moment", "m^4"),
    ("{general: {area: 4e-4 m^2, second_moment: 2e-7 m^4, polar_moment: 0 m^4}}", 2,
     "section.general.polar_moment", "expected a positive"),
    ("{rectangle: {width: 40 mm, height: -4 mm}}", 2, "section.rectangle.height", "expected a positive"),
    ("{general: {area: 4e-4 m^2, second_moment: 2e-7 m^4}}", 0, "shapes.beam_modes.geometric_stiffening",
     "no second-order field to stiffen"),
    ("{general: {area: 4e-4 m^2, second_moment: 2e-7 m^4}}", -2, "formulation",
     "the classical formulation (eq. 5) has no geometric stiffening"),
], ids=["negative-area", "no-moments", "half-pair", "no-area", "wrong-unit", "zero-polar", "negative-height",
        "stiffening-without-bending", "classical"])
def test_bad_sections_and_stiffening_exit_2_with_one_line(tmp_path, capsys, section, bending, key, message):
    p = tmp_path / "sec.yaml"
    classical = bending < 0                       # a negative count here: the same body, formulation: classical
    p.write_text(BASE.replace("SECTION", section).replace("BENDING", str(abs(bending)))
                 .replace("FORMULATION", "    formulation: classical" if classical else ""))
    code = cli.main(["check", str(p)])
    err = capsys.readouterr().err.strip()
    assert code == 2
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert re.search(rf"{re.escape(str(p))}:\d+:\d+: bodies\.beam\.(geometry\.)?{re.escape(key)}", lines[0]), lines[0]
    assert message in lines[0] and "Traceback" not in err
