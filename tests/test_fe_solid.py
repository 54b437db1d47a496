"""Tetrahedral solid elements (flexmb/shapes/fe_solid.py, the foundation of the coming fe_solid shape set):
the patch test, the rigid-body null space, the mass, and a solid cantilever against Timoshenko's beam with ν."""
from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from flexmb.errors import ModelError
from flexmb.numerics.meshes import box_mesh, cylinder_mesh, flat_elements, mesh_volume
from flexmb.shapes.solid_elements import assemble

E, NU, RHO = 2.1e11, 0.3, 7800.0


def _field(ib, f):
    """DOF vector of the vector field f(x) (3, n) -> (3, n) at the basis' DOF locations (exact for fields the
    element reproduces: linear ones for P1, quadratic for P2)."""
    u = ib.zeros()
    for comp in range(3):
        dofs = np.concatenate([ib.nodal_dofs[comp]] + ([ib.edge_dofs[comp]] if ib.edge_dofs.size else []))
        u[dofs] = f(ib.doflocs[:, dofs])[comp]
    return u


@pytest.mark.parametrize("element", ["linear", "quadratic"])
def test_patch_test_and_rigid_body_null_space(element):
    """A linear displacement field (constant strain) is in equilibrium inside the mesh: K u vanishes at every DOF
    off the boundary (1e-10 of |K||u|); the six rigid motions (3 translations, 3 infinitesimal rotations) are in
    the null space of K everywhere (1e-10)."""
    m = box_mesh((1.0, 0.2, 0.3), (4, 2, 2))
    K, M, ib = assemble(m, youngs_modulus=E, poisson_ratio=NU, density=RHO, element=element)
    B = np.array([[1e-3, 2e-4, -3e-4], [5e-4, -2e-3, 1e-4], [-1e-4, 3e-4, 7e-4]])
    u = _field(ib, lambda x: B @ x + np.array([[1e-3], [2e-3], [-1e-3]]))
    r = K @ u
    boundary = ib.get_dofs().all()
    inner = np.setdiff1d(np.arange(len(u)), boundary)
    assert inner.size
    scale = abs(K).max() * np.abs(u).max()
    assert np.abs(r[inner]).max() <= 1e-10 * scale
    rigid = [lambda x, e=e: np.outer(e, np.ones(x.shape[1])) for e in np.eye(3)]
    rigid += [lambda x, e=e: np.cross(e, x, axis=0) for e in np.eye(3)]
    for f in rigid:
        v = _field(ib, f)
        assert np.abs(K @ v).max() <= 1e-10 * abs(K).max() * np.abs(v).max()


def test_mass_of_box_and_cylinder():
    """Mass of a constant unit translation: ρV exactly for the box; for the cylinder ρ times the faceted mesh's
    volume, which approaches πd²L/4 from below as the section is refined (2.6 %, 0.65 %, 0.16 %: the chordal
    error falls as h²)."""
    m = box_mesh((1.0, 0.1, 0.05), (3, 2, 1))
    _, M, ib = assemble(m, youngs_modulus=E, poisson_ratio=NU, density=RHO, element="quadratic")
    ex = _field(ib, lambda x: np.vstack([np.ones(x.shape[1]), 0 * x[0], 0 * x[0]]))
    assert ex @ M @ ex == pytest.approx(RHO * 0.005, rel=1e-12)
    gaps = []
    for n in (2, 4, 8):
        c = cylinder_mesh(0.5, 0.02, 2, n)
        assert flat_elements(c) == 0
        _, Mc, ibc = assemble(c, youngs_modulus=E, poisson_ratio=NU, density=RHO, element="linear")
        e = _field(ibc, lambda x: np.vstack([np.ones(x.shape[1]), 0 * x[0], 0 * x[0]]))
        assert e @ Mc @ e == pytest.approx(RHO * mesh_volume(c), rel=1e-12)
        gaps.append(1 - mesh_volume(c) / (math.pi * 0.01 ** 2 * 0.5))
    assert all(g > 0 for g in gaps) and gaps[0] / gaps[1] > 3.5 and gaps[1] / gaps[2] > 3.5, gaps


def _cantilever(cells, element, L=1.0, b=0.05, P=1000.0):
    import skfem
    m = box_mesh((L, b, b), cells)
    K, M, ib = assemble(m, youngs_modulus=E, poisson_ratio=NU, density=RHO, element=element)
    held = ib.get_dofs(lambda x: np.isclose(x[0], 0.0)).all()
    free = np.setdiff1d(np.arange(K.shape[0]), held)
    end = ib.boundary(facets=m.facets_satisfying(lambda x: np.isclose(x[0], L)))

    @skfem.LinearForm
    def traction(v, w):
        return (P / (b * b)) * v[1]

    f = skfem.asm(traction, end)
    u = np.zeros(K.shape[0])
    Kf = K[free][:, free].tocsc()
    u[free] = sla.spsolve(Kf, f[free])
    tip = u[ib.get_dofs(lambda x: np.isclose(x[0], L)).all("u^2")].mean()
    w2 = sla.eigsh(Kf, k=2, M=M[free][:, free].tocsc(), sigma=0, which="LM")[0]
    return tip, float(np.sqrt(w2.min()))


def test_solid_cantilever_against_timoshenko():
    """A steel cantilever 1 m x 50 mm x 50 mm, its root face clamped, 1 kN spread over its end face, quadratic
    tetrahedra: the mean tip deflection approaches Timoshenko's PL³/(3EI) + PL/(κGA) (κ = 10(1+ν)/(12+11ν),
    Cowper) from below as the mesh is refined (−2.2 % with 10 x 1 x 1 bricks, −0.86 % with 20 x 2 x 2; the
    clamped face also stops the root's Poisson contraction, a local stiffening of order h/L that the beam
    theories leave out); the first frequency is within 0.5 % of Euler-Bernoulli's 1.8751² √(EI/ρA)/L² (the
    shear and rotary-inertia corrections are 0.1 % at L/h = 20) and falls towards it as the mesh is refined.
    Linear tetrahedra lock in bending (−33 % with 40 x 4 x 4): the quadratic ones are the default."""
    A, I = 0.05 ** 2, 0.05 ** 4 / 12
    G, kap = E / (2 * (1 + NU)), 10 * (1 + NU) / (12 + 11 * NU)
    d_ref = 1000.0 / (3 * E * I) + 1000.0 / (kap * G * A)
    f_eb = 1.8751 ** 2 * math.sqrt(E * I / (RHO * A))
    (d1, f1), (d2, f2) = _cantilever((10, 1, 1), "quadratic"), _cantilever((20, 2, 2), "quadratic")
    e1, e2 = d1 / d_ref - 1, d2 / d_ref - 1
    assert -0.03 < e1 < e2 < 0 and e2 > -0.01, (e1, e2)
    assert f2 < f1 and abs(f2 / f_eb - 1) < 0.005, (f1, f2, f_eb)
    dl, _ = _cantilever((40, 4, 4), "linear")
    assert dl / d_ref - 1 < -0.2                  # locking, stated


def test_bad_solid_inputs():
    with pytest.raises(ModelError, match=r"poisson_ratio: expected a value in \(-1, 0.5\)"):
        assemble(box_mesh((1, 0.1, 0.1), (2, 1, 1)), youngs_modulus=E, poisson_ratio=0.5, density=RHO)
    with pytest.raises(ModelError, match="expected positive sizes"):
        box_mesh((1, 0.0, 0.1), (2, 1, 1))
    m = box_mesh((1, 0.1, 0.1), (1, 1, 1))
    m.p[:, :] = m.p * np.array([[1.0], [1.0], [0.0]])        # squash flat
    assert flat_elements(m) == m.t.shape[1]
    with pytest.raises(ModelError, match="flat ones"):
        assemble(m, youngs_modulus=E, poisson_ratio=NU, density=RHO)
