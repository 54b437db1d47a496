"""The ``fe_solid`` body (flexmb/shapes/solid.py): a 3-D finite-element solid reduced to a few coordinates in the
FFR engine. Its elements (assembly, patch test, convergence), its reduced invariants against sums over the full
model, Craig-Bampton against the full model, the seed shaft as a solid against Timoshenko's beam and the analytic
modes, its prestress (spin and centrifugal stiffening) against the beam theory and Wright et al.'s tables,
momentum and energy of a free-floating solid, its rigid limit against Pinocchio, the disk cache, and bad input."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse.linalg as sla

import flexmb
from flexmb.bodies import build_body
from flexmb.errors import ModelError
from flexmb.description.spec import FESolid, Material, Reduction, SolidMesh, SolidRegion
from flexmb.numerics.meshes import box_mesh, cylinder_mesh, node_positions
from flexmb.shapes.solid_elements import assemble, assemble_reference
from flexmb.shapes.fe_solid import SolidShapeSet

sys.path.insert(0, str(Path(__file__).resolve().parent))
from builders import check_fails_in_one_line  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
E, NU, RHO = 2.07e11, 0.3, 7700.0
STEEL = Material(E, RHO, E / (2 * (1 + NU)))


@pytest.fixture(autouse=True)
def _own_cache(tmp_path_factory, monkeypatch):
    """Every test builds into a cache of its module's own (never the user's)."""
    monkeypatch.setenv("FLEXMB_CACHE", str(tmp_path_factory.getbasetemp() / "flexmb-cache"))


def _box(size, cells, **kw) -> FESolid:
    L, w, h = size
    return FESolid(SolidMesh("box", tuple(size), tuple(cells), bounds=((0, -w / 2, -h / 2), (L, w / 2, h / 2))), **kw)


def _field(nodes, f):
    """Nodal vector (3 n_n) of the vector field f(x) (3, n) -> (3, n) (exact in the element's space for fields of
    its degree)."""
    return f(nodes).T.ravel()


def _steel_solid(name, mesh, supports, reduction, youngs="2.07e11 Pa"):
    """The YAML of a steel ``fe_solid`` body as it stands under ``bodies:`` (mesh, supports, reduction as YAML)."""
    return (f"  {name}:\n    kind: flexible\n"
            f"    material: {{youngs_modulus: {youngs}, density: 7700 kg/m^3, poisson_ratio: 0.3}}\n"
            f"    shapes:\n      fe_solid:\n        mesh: {mesh}\n        supports: {supports}\n"
            f"        reduction: {reduction}\n")


# ---------------------------------------------------------------------------- elements
@pytest.mark.parametrize("element", ["linear", "quadratic"])
def test_array_assembly_equals_scikit_fem_forms(element):
    """K and M assembled in whole-mesh arrays equal scikit-fem's own bilinear forms (linear_elasticity, ρ u·v) on a
    cylinder mesh to 1e-14 of their largest entry (the same sums in another order)."""
    m = cylinder_mesh(0.4, 0.03, 4, 2)
    K, M, _ = assemble(m, youngs_modulus=E, poisson_ratio=NU, density=RHO, element=element)
    K2, M2 = assemble_reference(m, youngs_modulus=E, poisson_ratio=NU, density=RHO, element=element)
    assert abs(K - K2).max() <= 1e-14 * abs(K2).max()
    assert abs(M - M2).max() <= 1e-14 * abs(M2).max()


def _manufactured_error(cells, element, a=1e-3):
    """L2 error of the FE solution for the exact displacement u = (0, 0, a x³) on the box [0, 1] x [−¼, ¼]²: its
    stress σ_xz = 3 μ a x² balances the body force b = (0, 0, −6 μ a x) (σ_xx = λ tr ε = 0); b is linear, so its
    consistent load is exactly M₁ b(nodes) (M₁ the mass matrix at unit density); the boundary nodes take the exact
    displacement."""
    from flexmb.shapes.solid_elements import field_values
    mu = E / (2 * (1 + NU))
    m = box_mesh((1.0, 0.5, 0.5), cells)
    K, M, ib = assemble(m, youngs_modulus=E, poisson_ratio=NU, density=1.0, element=element)
    x = node_positions(m, element)
    n = x.shape[1]
    exact = np.zeros(3 * n)
    exact[2::3] = a * x[0] ** 3
    b = np.zeros(3 * n)
    b[2::3] = -6 * mu * a * x[0]
    f = M @ b
    bnd = ib.get_dofs().all()
    free = np.setdiff1d(np.arange(3 * n), bnd)
    u = exact.copy()
    u[free] = sla.spsolve(K[free][:, free].tocsc(), f[free] - K[free][:, bnd] @ exact[bnd])
    uz = field_values(ib.interpolate(u))[2]
    xg = field_values(ib.global_coordinates())[0]
    return math.sqrt(np.sum((uz - a * xg ** 3) ** 2 * ib.dx))


@pytest.mark.parametrize("element, cells, rate", [("quadratic", [(2, 2, 2), (4, 4, 4), (8, 8, 8)], 3.0),
                                                  ("linear", [(4, 2, 2), (8, 4, 4), (16, 8, 8)], 2.0)])
def test_convergence_rate_against_an_exact_solution(element, cells, rate):
    """Convergence to a manufactured exact solution (a cubic displacement that neither element reproduces) on
    meshes halved twice: the fitted L2 rate log2(e_h / e_h/2) is p + 1 for elements of degree p — 3 for quadratic
    tetrahedra, 2 for linear ones — to 0.05 (measured 2.994 / 2.981 and 2.003 / 1.992). (Frequencies of the coarse bars
    used elsewhere converge too, but their rates are still pre-asymptotic on meshes this size: 3.0 rather than 4
    for quadratic elements, so they are not the test of the order.)"""
    e = [_manufactured_error(c, element) for c in cells]
    fitted = [math.log2(e[i] / e[i + 1]) for i in range(2)]
    assert all(abs(r - rate) < 0.05 for r in fitted), (fitted, e)


# ---------------------------------------------------------------------------- reduced body
@pytest.fixture(scope="module")
def shaft():
    """The seed shaft as a solid: cylinder 1 m x 20 mm, 20 x 2 cells, quadratic, end faces pinned, 6 modes."""
    spec = FESolid(SolidMesh("cylinder", (1.0, 0.02), (20, 2), bounds=((0, -0.01, -0.01), (1, 0.01, 0.01))),
                   supports=(SolidRegion((0, 0, 0), 0.0101, ("y", "z")), SolidRegion((1, 0, 0), 0.0101, ("y", "z")),
                             SolidRegion((0, 0, 0), 1e-4, ("x",))), modes=6)
    import os
    os.environ["FLEXMB_CACHE"] = "off"
    try:
        return SolidShapeSet(spec, None, STEEL)
    finally:
        del os.environ["FLEXMB_CACHE"]


def test_reduced_invariants_equal_sums_over_the_full_model(shaft):
    """The body's FFR invariants (from the Gauss-point rule) against the full FE model's mass matrix: with e_c the
    unit translation field and X_ac the field of component c equal to x_a (both exact in the element's space),
    mass = e_cᵀ M e_c, c0_a = e_cᵀ M X_ac, J0_ab = X_acᵀ M X_bc (summed over c), S̄_c = e_cᵀ M Φ, m_ff = Φᵀ M Φ,
    h0_ij = X_jiᵀ M Φ and H_ij = Φ_iᵀ M_s Φ_j (M_s the scalar mass, Φ_i the component-i rows) — to 1e-12 (the rule integrates degree 4 exactly: the products of
    quadratic fields)."""
    from flexmb.bodies.ffr import FFRInvariants
    s = shaft
    pts, mw, S = s.mass_rule(RHO)
    inv = FFRInvariants.from_quadrature(pts, mw, 1.0, S, s.stiffness())
    M, Phi, n = s.M, s.basis, s.n_nodes
    x = s.nodes

    def comp(c, values):
        v = np.zeros(3 * n)
        v[c::3] = values
        return v

    e = [comp(c, 1.0) for c in range(3)]
    X = [[comp(c, x[a]) for c in range(3)] for a in range(3)]
    tol = 1e-12
    assert inv.mass == pytest.approx(e[0] @ M @ e[0], rel=tol)
    assert inv.mass == pytest.approx(e[2] @ M @ e[2], rel=tol)
    c0 = np.array([e[0] @ M @ X[a][0] for a in range(3)])
    np.testing.assert_allclose(inv.c0, c0, rtol=tol, atol=tol * abs(c0).max())
    J0 = np.array([[X[a][0] @ M @ X[b][0] for b in range(3)] for a in range(3)])
    np.testing.assert_allclose(inv.J0, J0, rtol=tol, atol=tol * abs(J0).max())
    Sbar = np.array([e[c] @ M @ Phi for c in range(3)])
    np.testing.assert_allclose(inv.Sbar, Sbar, rtol=1e-10, atol=tol * abs(Sbar).max())
    np.testing.assert_allclose(inv.m_ff, Phi.T @ M @ Phi, rtol=1e-10, atol=tol * abs(inv.m_ff).max())
    h0 = np.array([[X[j][i] @ M @ Phi for j in range(3)] for i in range(3)])       # ∫ρ S_ia x_j
    np.testing.assert_allclose(inv.h0, h0, rtol=1e-10, atol=tol * abs(h0).max())
    Ms = M[0::3, 0::3]                                                     # the scalar mass (M = M_s ⊗ 1)
    H = np.array([[Phi[i::3].T @ Ms @ Phi[j::3] for j in range(3)] for i in range(3)])   # ∫ρ S_ia S_jb
    np.testing.assert_allclose(inv.H, H, rtol=1e-10, atol=tol * abs(H).max())


def test_seed_shaft_solid_against_timoshenko(shaft):
    """Pinned-pinned bending frequencies of the solid shaft against Timoshenko's simply supported beam with the
    mesh's own section (area and second moment from the invariants: the faceted section has 10 % less area
    than the circle at 2 cells across, and the same I_y = I_z to 1e-13), κ of Cowper for a circle, ν = 0.3:
    the first two pairs within 2e-3 and 5e-3 (the mesh error along x, 20 quadratic cells: at 40 cells it is
    1.0e-4 and 4.0e-4, measured), each pair degenerate to 1e-7 (the mesh is symmetric under y ↔ z; the split is
    the eigen-solver's tolerance), named y then z."""
    from flexmb.bodies.ffr import FFRInvariants
    s = shaft
    pts, mw, S = s.mass_rule(RHO)
    inv = FFRInvariants.from_quadrature(pts, mw, 1.0, S, s.stiffness())
    A, Iy, Iz = inv.mass / RHO, inv.J0[2, 2] / RHO, inv.J0[1, 1] / RHO
    assert Iy == pytest.approx(Iz, rel=1e-12)
    G, kap = E / (2 * (1 + NU)), 6 * (1 + NU) / (7 + 6 * NU)
    w = s.frequencies
    names = [(c.kind.value, c.direction) for c in s.coordinates]
    assert names[:4] == [("bending", "y"), ("bending", "z"), ("bending", "y"), ("bending", "z")]
    for n, tol in ((1, 2e-3), (2, 5e-3)):
        k = n * math.pi
        # det [[ρA ω² − κGA k², κGA k], [κGA k, ρI ω² − EI k² − κGA]] = 0, lower root
        a = RHO * A * RHO * Iy
        b = -(RHO * A * (E * Iy * k * k + kap * G * A) + RHO * Iy * kap * G * A * k * k)
        c = kap * G * A * k * k * (E * Iy * k * k + kap * G * A) - (kap * G * A * k) ** 2
        ref = math.sqrt((-b - math.sqrt(b * b - 4 * a * c)) / (2 * a))
        pair = w[2 * n - 2:2 * n]
        assert abs(pair[0] / ref - 1) < tol and abs(pair[1] / pair[0] - 1) < 1e-7, (n, pair, ref)


def test_body_points_curl_rotation_and_interface_tie():
    """S(P) at points inside elements equals the nodal interpolation of the modes (scikit-fem's probes, 1e-14);
    Ψ(P) = ½ ∇ × u equals central differences of S (1e-6 relative, the difference step); an interface point moves
    with its six tie coordinates: S at the interface equals the least-squares rigid fit of its tied nodes exactly
    (the tie is rigid: the nodes' displacements are u_P + θ_P × (x_i − P) to 1e-12)."""
    import skfem
    spec = _box((0.5, 0.04, 0.04), (8, 2, 2), supports=(SolidRegion((0, 0, 0), 0.0284),),
                method=Reduction.CRAIG_BAMPTON, modes=4,
                interfaces=(SolidRegion((0.5, 0, 0), 0.0284, ("x", "y", "z")),))
    s = SolidShapeSet(spec, None, STEEL)
    rng = np.random.default_rng(3)
    x = np.column_stack([rng.uniform(0.01, 0.49, 12), rng.uniform(-0.019, 0.019, 12), rng.uniform(-0.019, 0.019, 12)])
    S = s.evaluate(x)
    P = skfem.Basis(s.mesh, skfem.ElementVector(skfem.ElementTetP2())).probes(x.T)
    ref = np.stack([(P @ s.basis[:, f]).reshape(3, -1).T for f in range(s.n_f)], axis=2)
    assert np.abs(S - ref).max() <= 1e-14 * np.abs(ref).max()
    h = 1e-6
    Psi = s.rotations(x)

    def d(i, j):
        e = np.zeros(3)
        e[j] = h
        return (s.evaluate(x + e)[:, i] - s.evaluate(x - e)[:, i]) / (2 * h)

    fd = 0.5 * np.stack([d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1)], axis=1)
    assert np.abs(Psi - fd).max() <= 1e-6 * np.abs(Psi).max()
    assert s.n_f == 4 + 6
    tip = np.array([[0.5, 0.0, 0.0]])
    u_P, th_P = s.evaluate(tip)[0], s.rotations(tip)[0]
    nodes = node_positions(s.mesh, "quadratic")
    tied = np.flatnonzero(np.isclose(nodes[0], 0.5))
    u = s.basis.reshape(s.n_nodes, 3, -1)[tied]                       # (k, 3, n_f)
    arm = nodes[:, tied].T - tip
    rigid = u_P[None] + np.cross(th_P.T[None], arm[:, None, :]).transpose(0, 2, 1)
    assert np.abs(u - rigid).max() <= 1e-12 * np.abs(u).max()


def test_craig_bampton_converges_to_the_full_model():
    """A steel bar 0.5 m x 40 mm x 40 mm clamped at its root face, its tip face tied to an interface point:
    Craig-Bampton with 2, 4, 8 fixed-interface modes (+6 interface coordinates) gives the full tied model's first
    six frequencies from above, the errors falling monotonically (the first four within 1e-3 with 8 modes: measured
    2.5e-5 … 5.8e-4); its static
    response to interface loads equals the full model's exactly (1e-9: the constraint modes are that response)."""
    import scipy.linalg
    base = dict(supports=(SolidRegion((0, 0, 0), 0.0284),), method=Reduction.CRAIG_BAMPTON,
                interfaces=(SolidRegion((0.5, 0, 0), 0.0284),))
    errs = []
    full = None
    for m in (2, 4, 8):
        import os
        os.environ["FLEXMB_CACHE"] = "off"
        s = SolidShapeSet(_box((0.5, 0.04, 0.04), (8, 2, 2), modes=m, **base), None, STEEL)
        del os.environ["FLEXMB_CACHE"]
        if full is None:
            lam = scipy.linalg.eigh(s._Kz.toarray(), s._Mz.toarray(), eigvals_only=True, subset_by_index=(0, 5))
            full = np.sqrt(lam)
            Kz = s._Kz.toarray()
        w = np.sort(s.frequencies)[:6]
        assert (w >= full * (1 - 1e-10)).all()
        errs.append(w / full - 1)
        # static: unit interface loads (six of them) on the reduced model vs the full tied model
        n_b = 6
        F = np.zeros((Kz.shape[0], n_b))
        F[-n_b:] = np.eye(n_b)
        u_full = np.linalg.solve(Kz, F)[-n_b:]                       # the interface's own motion
        Bi = s.interface_basis[0]                                    # (6, n_f)
        u_red = Bi @ np.linalg.solve(s.stiffness(), Bi.T)
        assert np.abs(u_red - u_full).max() <= 1e-9 * np.abs(u_full).max()
    errs = np.array(errs)
    assert (errs[1] <= errs[0] + 1e-12).all() and (errs[2] <= errs[1] + 1e-12).all()
    assert errs[2][:4].max() < 1e-3, errs


# ---------------------------------------------------------------------------- prestress (spin, centrifugal)
def test_spinning_solid_shaft_whirls_as_the_analytic_modes():
    """The seed shaft as a solid (shaft_base_solid.yaml's model) spinning at 0, 10000 and 25000 rpm, inertial
    frame: its whirl frequencies relative to their value at rest equal those of the analytic modes with
    consistent rotary inertia (shaft_base.yaml, the same physics to the section's shape) to 3e-4 — the gyroscopic
    split and no spurious spin softening. The softening is the linear field's own: the section's points move
    along the tangent of their turn; the geometric stiffness of the centrifugal prestress (Γ from the static
    stress of the inertial body force) cancels it; without Γ the mean whirl would fall 1.3 % at 25000 rpm."""
    speeds = np.array([0.0, 10000.0, 25000.0]) * math.pi / 30
    solid = flexmb.modes(flexmb.load(REPO / "scenarios" / "shaft_base_solid.yaml"), speeds=speeds, frame="inertial")
    beam = flexmb.modes(flexmb.load(REPO / "scenarios" / "shaft_base.yaml",
                                    {"bodies.shaft.shapes.beam_modes.rotary_inertia": "consistent"}),
                        speeds=speeds, frame="inertial")
    a, b = np.asarray(solid.frequencies)[:, :4], np.asarray(beam.frequencies)[:, :4]
    assert np.abs(a / a[0] - b / b[0]).max() < 3e-4
    assert a[2, 1] - a[2, 0] == pytest.approx(b[2, 1] - b[2, 0], rel=0.05)      # the gyroscopic split


WRIGHT_FLAP_1 = {0: 3.5160, 2: 4.1373, 4: 5.5850, 6: 7.3604, 8: 9.2568, 10: 11.2023, 12: 13.1702}
"""Wright, Smith, Thresher & Wang (J. Appl. Mech. 49, 1982) / Hodges & Rutkowski (AIAA J. 19, 1981): first flapwise
frequency of a uniform cantilever rotating about its root, frequency and speed in units of √(EI/(ρAL⁴))."""


def test_rotating_solid_blade_against_wright(tmp_path):
    """A solid steel bar 1 m x 20 mm x 20 mm (40 x 2 x 2 bricks, quadratic, 12 modes), clamped at its root face,
    turning about z: the centrifugal stiffening of its first flapwise mode, ω² − ω0², against the table's at
    nondimensional speeds 2 … 12, to 3e-3 (measured 1.0e-3 … 2.2e-3: the mesh, 12 modes as Ritz basis, and the
    solid's own 3-D root; the table is Euler-Bernoulli). The frequency at rest is within 0.3 % of the table's."""
    p = tmp_path / "blade.yaml"
    blade = _steel_solid("blade", "{box: {size: [1 m, 0.02 m, 0.02 m], cells: [40, 2, 2]}}",
                         "[{at: [0, 0, 0], radius: 14.2 mm}]", "{method: modes, modes: 12}")
    p.write_text("""
name: solid_blade
bodies:
""" + blade + """joints:
  hub: {type: revolute, axis: z, parent: world, child: blade}
drivers:
  hub: {speed: 1 rad/s}
solver: {t_end: 1 s, output_step: 0.01 s}
""")
    unit = math.sqrt(E * 0.02 ** 4 / 12 / (RHO * 4e-4))
    lam = np.array(sorted(WRIGHT_FLAP_1), float)
    camp = flexmb.modes(flexmb.load(p), speeds=lam * unit)
    flap = np.array([[f for f, pl in zip(camp.frequencies[i], camp.planes[i]) if pl == "out-of-plane"][0]
                     for i in range(len(lam))]) / unit
    ref = np.array([WRIGHT_FLAP_1[int(x)] for x in lam])
    assert abs(flap[0] / ref[0] - 1) < 3e-3
    ratio = (flap[1:] ** 2 - flap[0] ** 2) / (ref[1:] ** 2 - ref[0] ** 2) - 1
    assert np.abs(ratio).max() < 3e-3, ratio


# ---------------------------------------------------------------------------- free body, rigid limit
def _free_solid(tmp_path, youngs="2.07e11 Pa", elastic=True):
    p = tmp_path / "free_solid.yaml"
    elastic_line = "  bar: {q_f: {mode.1: 1 mm}, q_f_dot: {mode.2: 0.3 m/s}}\n" if elastic else ""
    bar = _steel_solid("bar", "{box: {size: [0.4 m, 0.04 m, 0.02 m], cells: [4, 2, 1]}}",
                       "[{at: [0, 0, 0], radius: 0.0224}]", "{method: modes, modes: 4}", youngs)
    p.write_text(f"""
name: free_solid
bodies:
{bar}joints:
  float: {{type: free, parent: world, child: bar}}
initial:
{elastic_line}  float:
    velocity: {{linear: [0.1 m/s, 0.5 m/s, 0], angular: [3 rad/s, 20 rad/s, 40 rad/s]}}
solver: {{t_end: 0.02 s, output_step: 1e-4 s, rtol: 1e-10}}
""")
    return flexmb.load(p)


def test_free_floating_solid_conserves_momentum_and_energy(tmp_path):
    """A free solid bar (frame attached at its root face: cantilever modes), tumbling at 45 rad/s with elastic
    motion, no gravity, integrated by DOP853 on the engine's right-hand side for 0.02 s: linear and angular
    momentum (world, from the body invariants) constant to 1e-9 of their size, energy to 1e-9 of the kinetic
    energy (the tolerance of the integration, rtol 1e-10, with room)."""
    from scipy.integrate import solve_ivp

    from builders import Sim
    sim = Sim(_free_solid(tmp_path))
    y0 = sim.initial_state()
    sol = solve_ivp(sim.rhs, (0, 0.02), y0, method="DOP853", rtol=1e-11, atol=1e-13, dense_output=False)
    assert sol.success
    p0, h0 = sim.momentum(0.0, y0)
    p1, h1 = sim.momentum(sol.t[-1], sol.y[:, -1])
    assert np.abs(p1 - p0).max() <= 1e-9 * np.linalg.norm(p0)
    assert np.abs(h1 - h0).max() <= 1e-9 * np.linalg.norm(h0)
    e0, e1 = sim.energy(0.0, y0), sim.energy(sol.t[-1], sol.y[:, -1])
    assert abs(e1 - e0) <= 1e-9 * abs(e0)


def test_rigid_limit_matches_pinocchio(tmp_path):
    """The solid bar's rigid-body block of the FFR mass matrix equals Pinocchio's spatial inertia of the box
    (m = ρ L w h about its centre of mass at (L/2, 0, 0), I = m/12 diag(w² + h², L² + h², L² + w²)) to 1e-12; and
    the steel bar and the bar made 16 times stiffer, tumbling freely at 45 rad/s for 0.02 s from their undeformed
    shape, keep the angular velocity history of the rigid box (a rigid body of that inertia, the free flyer
    Pinocchio integrates) to 3e-5 of |ω| (measured 1.47e-5) and 3.7e-6: the difference is the angular momentum
    the elastic vibration set off by the spin carries, its velocity ~ deflection × ω₁ ~ E^(-1/2), so 16 times
    stiffer is 4 times closer (3 to 5.5 asserted; measured 4.0). (The stiffer bar's explicit steps try stages
    beyond the second-order field's range; the integrator rejects them and goes on.)"""
    import pinocchio as pin
    L, w, h = 0.4, 0.04, 0.02
    m = RHO * L * w * h
    I = m / 12 * np.diag([w * w + h * h, L * L + h * h, L * L + w * w])
    rigid = tmp_path / "rigid.yaml"
    rigid.write_text(f"""
name: rigid_box
bodies:
  bar: {{kind: rigid, mass: {m} kg, com: [0.2 m, 0, 0], inertia: {np.diag(I).tolist()}}}
joints:
  float: {{type: free, parent: world, child: bar}}
initial:
  float:
    velocity: {{linear: [0.1 m/s, 0.5 m/s, 0], angular: [3 rad/s, 20 rad/s, 40 rad/s]}}
solver: {{t_end: 0.02 s, output_step: 1e-4 s, rtol: 1e-10}}
""")
    ref = np.asarray(flexmb.simulate(flexmb.load(rigid)).joints["float"].v)[:, 3:]
    errs = []
    for factor in (1.0, 16.0):
        sc = _free_solid(tmp_path, youngs=f"{2.07e11 * factor} Pa", elastic=False)
        if factor == 1.0:
            dyn, _ = build_body(sc.bodies["bar"])
            Mb = dyn.mass_matrix(np.zeros(dyn.n_f))[:6, :6]
            np.testing.assert_allclose(Mb, pin.Inertia(m, np.array([L / 2, 0, 0]), I).matrix(), rtol=1e-12,
                                       atol=1e-12 * m)
        wf = np.asarray(flexmb.simulate(sc).joints["float"].v)[:, 3:]
        errs.append(np.abs(wf - ref).max() / np.abs(ref).max())
    assert errs[0] < 3e-5 and 3.0 < errs[0] / errs[1] < 5.5, errs


def test_link_pinned_at_a_solid_interface_conserves_energy(tmp_path):
    """A rigid link on a revolute joint at the tip interface of a clamped solid bar (Craig-Bampton, the tip face
    tied to the joint's point), released at 90° under gravity, no damping, 0.05 s by DOP853: the joint on the
    solid's body point moves with the tied face (the link's swing deflects the tip by 73 µm), and the energy balance
    closes to 1e-9 of the largest energy exchanged (measured 2e-13: the integration at rtol 1e-9 keeps the energy
    far better than its tolerance here, the output quadrature of the zero work is exact)."""
    p = tmp_path / "link.yaml"
    bar = _steel_solid("bar", "{box: {size: [0.4 m, 0.02 m, 0.02 m], cells: [8, 1, 1]}}",
                       "[{at: [0, 0, 0], radius: 14.2 mm}]",
                       "{method: craig_bampton, modes: 2, interfaces: [{at: [0.4 m, 0, 0], radius: 14.2 mm}]}")
    p.write_text("""
name: solid_link
bodies:
""" + bar + """  link:
    kind: rigid
    geometry: {length: 0.2 m, section: {circle: {diameter: 10 mm}}}
    material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3}
joints:
  root: {type: fixed, parent: world, child: bar}
  pin: {type: revolute, axis: y, parent: bar, at: [0.4 m, 0, 0], child: link}
gravity: [0, 0, -9.81 m/s^2]
outputs: {points: {tip: {body: bar, at: [0.4 m, 0, 0]}}}
solver: {t_end: 0.05 s, output_step: 1e-4 s, rtol: 1e-9}
""")
    res = flexmb.simulate(flexmb.load(p))
    e = res.energy_summary()
    assert abs(e["balance_error_max"]) <= 1e-9 * max(abs(e["gravity"]), abs(e["kinetic"])), e
    assert np.abs(res.points["tip"].displacement).max() > 5e-5          # the swing deflects the bar


# ---------------------------------------------------------------------------- cache, files
def test_reduced_body_is_cached_by_its_inputs(tmp_path, monkeypatch):
    """A second build of the same body loads it from the cache (same basis, invariants' rule and Γ bit for bit);
    another Poisson ratio is another key (built again)."""
    monkeypatch.setenv("FLEXMB_CACHE", str(tmp_path))
    spec = _box((0.3, 0.02, 0.02), (4, 1, 1), supports=(SolidRegion((0, 0, 0), 0.0142),), modes=3)
    a = SolidShapeSet(spec, None, STEEL)
    b = SolidShapeSet(spec, None, STEEL)
    assert not a.from_cache and b.from_cache
    assert np.array_equal(a.basis, b.basis) and np.array_equal(a.mass_rule(RHO)[2], b.mass_rule(RHO)[2])
    assert np.array_equal(a.second_order_work(a._rule[0], None, _gf(a)), b.second_order_work(b._rule[0], None, _gf(b)))
    c = SolidShapeSet(spec, None, Material(E, RHO, E / (2 * 1.25)))
    assert not c.from_cache and len(list(tmp_path.rglob("*.npz"))) == 2


def test_mesh_counts_known_before_the_build_and_the_memory_estimate(tmp_path):
    """The description's element and vertex counts (what the memory estimate uses before anything is built)
    equal the built meshes' for boxes and cylinders; the estimate of the 61 000-DOF shaft's set-up is 1.59 GB,
    against 1.49 GB of peak memory measured for its build (benchmarks/README.md), so within 10 % of it."""
    from flexmb.run.budget import memory_estimate
    from flexmb.numerics.meshes import build_mesh
    for name in ("solid_cantilever.yaml", "shaft_base_solid.yaml"):
        sc = flexmb.load(REPO / "scenarios" / name)
        spec = next(b for b in sc.bodies.values() if b.shapes is not None).shapes
        m = build_mesh(spec.mesh)
        assert (spec.mesh.elements, spec.mesh.vertices) == (m.t.shape[1], m.p.shape[1])
    key = "bodies.shaft.shapes.fe_solid.mesh.cylinder."
    sc = flexmb.load(REPO / "scenarios" / "shaft_base_solid.yaml", {key + "cells_along": "60", key + "cells_across": "6"})
    assert memory_estimate(sc).setup / 2 ** 30 == pytest.approx(1.49, rel=0.1)


def test_a_run_says_whether_the_solid_was_built_or_loaded(tmp_path, monkeypatch, capsys):
    """`flexmb run` prints, per solid body, its finite-element size, its coordinates and whether it was built (and
    cached) or loaded from the cache; summary.json carries the same (``bodies_built``)."""
    import json

    from flexmb import cli
    monkeypatch.setenv("FLEXMB_CACHE", str(tmp_path / "cache"))
    scen = str(REPO / "scenarios" / "solid_cantilever.yaml")
    said = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        assert cli.main(["run", scen, "--out", str(out), "--no-plots", "--no-animation"]) == 0
        said.append(capsys.readouterr().out)
        info = json.loads((out / "summary.json").read_text())["bodies_built"]["bar"]
        assert info["dofs"] == 1575 and info["coordinates"] == 6 and info["from_cache"] is bool(k)
    assert "body 'bar': 1575 finite-element degrees of freedom reduced to 6 coordinates, built in" in said[0]
    assert "loaded from the cache in" in said[1]


def _gf(s):
    from flexmb.bodies.ffr import gamma_fields
    return gamma_fields(s._rule[0])


def test_mesh_file_equals_the_built_in_mesh(tmp_path):
    """The box written to a gmsh file by meshio and read back as ``mesh: {file: ...}`` (relative to the scenario)
    gives the same frequencies as the built-in box (1e-10: the same elements, renumbered)."""
    import meshio
    m = box_mesh((0.3, 0.02, 0.02), (4, 1, 1))
    meshio.write(tmp_path / "bar.msh", meshio.Mesh(m.p.T, [("tetra", m.t.T)]), file_format="gmsh22", binary=False)
    text = """
name: bar
bodies:
""" + _steel_solid("bar", "MESH", "[{at: [0, 0, 0], radius: 14.2 mm}]", "{method: modes, modes: 3}") + """joints:
  root: {type: fixed, parent: world, child: bar}
solver: {t_end: 0.01 s, output_step: 1e-3 s}
"""
    (tmp_path / "file.yaml").write_text(text.replace("MESH", "{file: bar.msh}"))
    (tmp_path / "box.yaml").write_text(text.replace("MESH", "{box: {size: [0.3 m, 0.02 m, 0.02 m], cells: [4, 1, 1]}}"))
    from flexmb.shapes import shape_set
    f = shape_set(flexmb.load(tmp_path / "file.yaml").bodies["bar"]).frequencies
    g = shape_set(flexmb.load(tmp_path / "box.yaml").bodies["bar"]).frequencies
    np.testing.assert_allclose(f, g, rtol=1e-10)


# ---------------------------------------------------------------------------- scenarios
def test_solid_cantilever_scenario_settles_on_its_static_deflection():
    """solid_cantilever.yaml: propagated exactly, the damped bar settles after 0.2 s on the static deflection of
    its 6 modes under its weight (1e-6), which is the full FE model's to 2e-4 (the modes' truncation) and within
    3 % of the beam theory's q L⁴/(8EI) + q L²/(2κGA) (the coarse 2 x 2 section and the clamped face's Poisson
    restraint: stiffer)."""
    res = flexmb.simulate(flexmb.load(REPO / "scenarios" / "solid_cantilever.yaml"))
    assert res.extra["method"] == "exact"
    tip = res.points["tip"].displacement[-1][2]
    L, b = 0.5, 0.02
    q = RHO * 9.81 * b * b
    I, G, kap = b ** 4 / 12, E / (2 * (1 + NU)), 10 * (1 + NU) / (12 + 11 * NU)
    beam = q * L ** 4 / (8 * E * I) + q * L ** 2 / (2 * kap * G * b * b)
    assert -tip == pytest.approx(8.3671e-5, rel=2e-4)
    assert 0.97 < -tip / beam < 1.0


def test_shaft_base_solid_runs_exactly_and_follows_the_beam():
    """shaft_base_solid.yaml: exact propagation; the largest y.1 response over 0.5 s within 2 % of the analytic
    model's (shaft_base.yaml; the solid's first frequency is 1.3 % lower: the faceted section and shear)."""
    res = flexmb.simulate(flexmb.load(REPO / "scenarios" / "shaft_base_solid.yaml"))
    assert res.extra["method"] == "exact"
    solid = np.abs(np.asarray(res.bodies["shaft"].q_f)[:, 0]).max()
    beam = flexmb.simulate(flexmb.load(REPO / "scenarios" / "shaft_base.yaml"))
    i = list(beam.bodies["shaft"].names).index("y.1")
    ref = np.abs(np.asarray(beam.bodies["shaft"].q_f)[:, i]).max()
    assert solid == pytest.approx(ref, rel=0.02)


def test_rotor_on_bracket_claims():
    """rotor_on_bracket.yaml's header: at rest the whirl pairs split into y and z modes, 79.6 / 86.6, 249.7 /
    274.2, 665.5 / 716.5 rad/s, with the bracket's own mode at 599.7 rad/s between them (to 0.05 rad/s, the
    digits printed); at 4000 rpm that mode alone does not whirl (the rotor's are backward or forward); the time
    run propagates
    exactly in the non-rotating frame (the bracket's coordinates left unturned)."""
    sc = flexmb.load(REPO / "scenarios" / "rotor_on_bracket.yaml")
    camp = flexmb.modes(sc, speeds=[0.0, 4000 * math.pi / 30], frame="inertial")
    f0 = np.asarray(camp.frequencies[0][:7])
    np.testing.assert_allclose(f0, [79.6, 86.6, 249.7, 274.2, 599.7, 665.5, 716.5], atol=0.05)
    whirl, f1 = list(camp.whirl[1][:7]), np.asarray(camp.frequencies[1][:7])
    still = [k for k, w in enumerate(whirl) if w not in ("backward", "forward")]
    assert len(still) == 1 and abs(f1[still[0]] - 599.7) < 0.05, (whirl, f1)
    res = flexmb.simulate(sc)
    assert res.extra["method"] == "exact"


# ---------------------------------------------------------------------------- bad input
SOLID = """\
name: bad
bodies:
  bar:
    kind: flexible
    material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3, poisson_ratio: 0.3}
    shapes:
      fe_solid:
        mesh: {box: {size: [0.3 m, 0.02 m, 0.02 m], cells: [4, 1, 1]}}
        element: quadratic
        supports: [{at: [0, 0, 0], radius: 14.2 mm}]
        reduction: {method: modes, modes: 3}
joints:
  root: {type: fixed, parent: world, child: bar}
solver: {t_end: 0.01 s, output_step: 1e-3 s}
"""


@pytest.mark.parametrize("old, new, key, message", [
    ("mesh: {box: {size: [0.3 m, 0.02 m, 0.02 m], cells: [4, 1, 1]}}", "mesh: {file: missing.msh}",
     "bodies.bar.shapes.fe_solid.mesh.file", "expected a readable mesh file"),
    ("mesh: {box: {size: [0.3 m, 0.02 m, 0.02 m], cells: [4, 1, 1]}}", "mesh: {file: garbage.msh}",
     "bodies.bar.shapes.fe_solid.mesh.file", "cannot read the mesh file"),
    ("mesh: {box: {size: [0.3 m, 0.02 m, 0.02 m], cells: [4, 1, 1]}}", "mesh: {file: surface.vtu}",
     "bodies.bar.shapes.fe_solid.mesh.file", "has no tetrahedra (found: triangle)"),
    ("mesh: {box: {size: [0.3 m, 0.02 m, 0.02 m], cells: [4, 1, 1]}}", "mesh: {file: folded.vtu}",
     "bodies.bar.shapes.fe_solid.mesh", "inverted"),
    ("supports: [{at: [0, 0, 0], radius: 14.2 mm}]", "supports: [{at: [0, 5 mm, 0], radius: 1 mm}]",
     "bodies.bar.shapes.fe_solid.supports.0.radius",
     "expected a radius that catches a node of the mesh"),
    ("reduction: {method: modes, modes: 3}",
     "reduction: {method: craig_bampton, modes: 3, interfaces: [{at: [0.3 m, 5 mm, 0], radius: 1 mm}]}",
     "bodies.bar.shapes.fe_solid.reduction.interfaces.0.radius", "expected a radius that catches a node"),
    ("reduction: {method: modes, modes: 3}",
     "reduction: {method: craig_bampton, modes: 3, interfaces: [{at: [0.3 m, 0.01 m, 0.01 m], radius: 1 mm}]}",
     "bodies.bar.shapes.fe_solid.reduction.interfaces.0.radius", "not in one line"),
    ("reduction: {method: modes, modes: 3}", "reduction: {method: craig_bampton, modes: 3}",
     "bodies.bar.shapes.fe_solid.reduction.interfaces", "Craig-Bampton"),
    ("reduction: {method: modes, modes: 3}",
     "reduction: {method: craig_bampton, modes: 3, interfaces: [{at: [0, 0, 0], radius: 14.2 mm}]}",
     "bodies.bar.shapes.fe_solid.reduction.interfaces.0", "that supports[0] holds"),
    ("poisson_ratio: 0.3", "poisson_ratio: 0.5", "bodies.bar.material.poisson_ratio", "expected a Poisson ratio in (-1, 0.5)"),
    (", poisson_ratio: 0.3", "", "bodies.bar.material", "needs its Poisson ratio"),
    ("cells: [4, 1, 1]", "cells: [4, 0, 1]", "bodies.bar.shapes.fe_solid.mesh.box.cells", "positive integers"),
    ("joints:", "forces:\n  f: {type: force, body: bar, at: [0.5 m, 0, 0], force: [0, 1 N, 0]}\njoints:",
     "forces.f.at", "expected a point of the solid body 'bar' (inside its mesh"),
    ("cells: [4, 1, 1]", "cells: [1000, 100, 100]", "bodies.bar.shapes.fe_solid.mesh",
     "expected a mesh this machine can build: 60000000 quadratic tetrahedra need about"),
    ("    shapes:\n", "    geometry: {length: 1 m, section: {circle: {diameter: 1 cm}}}\n    shapes:\n",
     "bodies.bar.geometry", "not allowed with shapes.fe_solid"),
    ("supports: [{at: [0, 0, 0], radius: 14.2 mm}]", "geometric_stiffening: true",
     "bodies.bar.shapes.fe_solid.geometric_stiffening", "expected supports that hold the body"),
    ("    shapes:\n", "    point_masses: [{mass: 1 kg, position: [0.3 m, 0, 0]}]\n    shapes:\n",
     "bodies.bar.point_masses", "not built for shapes.fe_solid"),
    ("element: quadratic", "element: cubic", "bodies.bar.shapes.fe_solid.element", "linear, quadratic"),
])
def test_bad_solid_input_fails_in_one_line(tmp_path, capsys, old, new, key, message):
    """Each bad input: `flexmb check` exits 2 with one line naming file:line:col, the key path, what was expected
    and what was found; no traceback."""
    import meshio
    (tmp_path / "garbage.msh").write_text("this is not a mesh\n")
    meshio.write(tmp_path / "surface.vtu", meshio.Mesh(np.eye(3), [("triangle", np.array([[0, 1, 2]]))]))
    m = box_mesh((0.3, 0.02, 0.02), (2, 1, 1))
    p = m.p.copy()
    inner = int(np.argmin(np.abs(p[0] - 0.15) + np.abs(p[1]) + np.abs(p[2])))
    far = int(np.argmax(p[0]))
    p[:, inner] = p[:, far] + np.array([0.05, 0, 0])      # a node pulled out through the end: elements fold over
    meshio.write(tmp_path / "folded.vtu", meshio.Mesh(p.T, [("tetra", m.t.T)]))
    text = SOLID.replace(old, new)
    assert text != SOLID
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    check_fails_in_one_line(capsys, f, key, message)
