"""Tetrahedral solid finite elements: the elasticity and mass matrices of linear and quadratic tetrahedra on a
mesh (``flexmb.numerics.meshes``: built-in boxes and cylinders, meshio files), assembled from scikit-fem's basis; the
``fe_solid`` shape set (``flexmb.shapes.fe_solid``) is built on them.

``element: linear | quadratic`` (P1 / P2 tetrahedra, the quadratic ones with straight edges). Isotropic linear
elasticity with the Lamé parameters λ = Eν/((1 + ν)(1 − 2ν)), μ = E/(2(1 + ν)); the consistent mass matrix
∫ρ NᵀN. The tests check the patch test, the rigid-body null space, the mass, convergence and the cantilever's
deflection and frequencies against beam theory.
"""
from __future__ import annotations

import numpy as np

from ..errors import ModelError
from ..numerics.meshes import _skfem, flat_elements

ELEMENTS = ("linear", "quadratic")


def field_values(f) -> np.ndarray:
    """The values of a scikit-fem field at the quadrature points (its ``value``: newer versions make the field
    itself the array and warn on ``.value``)."""
    return np.asarray(f) if isinstance(f, np.ndarray) else np.asarray(f.value)


def basis(mesh, element: str = "quadratic"):
    """scikit-fem's vector basis (3 components per node) of linear or quadratic tetrahedra on the mesh."""
    skfem = _skfem()
    if element not in ELEMENTS:
        raise ModelError(f"element: expected one of {', '.join(ELEMENTS)}, got {element!r}")
    e = skfem.ElementTetP1() if element == "linear" else skfem.ElementTetP2()
    return skfem.Basis(mesh, skfem.ElementVector(e), intorder=4 if element == "quadratic" else 2)


def assemble(mesh, *, youngs_modulus: float, poisson_ratio: float, density: float, element: str = "quadratic"):
    """(K, M, basis): the stiffness and consistent mass matrices (scipy sparse, N/m and kg per DOF pair) of
    isotropic linear elasticity on the mesh, and the vector basis (its quadrature is the mass rule's).

    Assembled here in whole-mesh array operations from scikit-fem's scalar basis (values and gradients at the
    quadrature points): with G_k = ∇N_k and D_kl = ∫∇N_k·∇N_l, A_kalb = ∫∂_a N_k ∂_b N_l,
    K_(k,a)(l,b) = λ A_kalb + μ (δ_ab D_kl + A_kbla) and M_(k,a)(l,b) = ρ δ_ab ∫N_k N_l; vector DOF 3 j + a of scalar
    DOF j (scikit-fem's own ordering). ``assemble_reference`` is scikit-fem's form assembly of the same matrices
    (a test compares them)."""
    import scipy.sparse as sp
    skfem = _skfem()
    E, nu, rho = _checked(mesh, youngs_modulus, poisson_ratio, density)
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    ib = basis(mesh, element)
    el = skfem.ElementTetP2() if element == "quadratic" else skfem.ElementTetP1()
    sb = skfem.Basis(mesh, el, quadrature=(ib.X, ib.W))
    n_k = sb.Nbfun
    G = np.stack([sb.basis[k][0].grad for k in range(n_k)])               # (n_k, 3, n_e, n_q)
    N = np.stack([field_values(sb.basis[k][0]) for k in range(n_k)])      # (n_k, n_e, n_q)
    dx = sb.dx                                                            # (n_e, n_q)
    A = np.einsum("kaeq,lbeq,eq->ekalb", G, G, dx, optimize=True)         # (n_e, n_k, 3, n_k, 3)
    D = np.einsum("ekclc->ekl", A)
    Ke = lam * A + mu * A.transpose(0, 1, 4, 3, 2)
    for a in range(3):
        Ke[:, :, a, :, a] += mu * D
    Ms = rho * np.einsum("keq,leq,eq->ekl", N, N, dx, optimize=True)      # (n_e, n_k, n_k)
    Me = np.zeros_like(Ke)
    for a in range(3):
        Me[:, :, a, :, a] = Ms
    dofs = (3 * sb.element_dofs.T[:, :, None] + np.arange(3)).reshape(len(dx), -1)   # (n_e, 3 n_k)
    rows = np.repeat(dofs, 3 * n_k, axis=1).ravel()
    cols = np.tile(dofs, (1, 3 * n_k)).ravel()
    n = 3 * sb.N
    K = sp.csr_matrix((Ke.ravel(), (rows, cols)), shape=(n, n))
    M = sp.csr_matrix((Me.ravel(), (rows, cols)), shape=(n, n))
    return K, M, ib


def _checked(mesh, youngs_modulus, poisson_ratio, density):
    nu = float(poisson_ratio)
    if not -1.0 < nu < 0.5:
        raise ModelError(f"poisson_ratio: expected a value in (-1, 0.5), got {poisson_ratio!r}")
    flat = flat_elements(mesh)
    if flat:
        raise ModelError(f"mesh: expected tetrahedra with a volume, got {flat} flat ones")
    return float(youngs_modulus), nu, float(density)


def assemble_reference(mesh, *, youngs_modulus: float, poisson_ratio: float, density: float,
                       element: str = "quadratic"):
    """(K, M): the same matrices by scikit-fem's own forms (``linear_elasticity`` and ρ u·v), slower."""
    skfem = _skfem()
    from skfem.helpers import dot
    from skfem.models.elasticity import lame_parameters, linear_elasticity
    E, nu, rho = _checked(mesh, youngs_modulus, poisson_ratio, density)
    ib = basis(mesh, element)
    K = skfem.asm(linear_elasticity(*lame_parameters(E, nu)), ib)

    @skfem.BilinearForm
    def mass(u, v, w):
        return rho * dot(u, v)

    return K, skfem.asm(mass, ib)
