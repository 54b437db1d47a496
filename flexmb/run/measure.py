"""What a run records at its output samples, beyond the state: frames, body points, force-element and
constraint forces, and the energy balance.

At each sample the full equations are solved once more (``flexmb.model.dynamics.accelerations``) for the
accelerations and multipliers, then:

- bodies and joint frames: world placements; body points: position and elastic displacement S(P) q_f;
- force elements: the force and torque on body 1 (world axes) and the points where they act; joint
  elements: their generalized force and its vector along the joint axis;
- constraints: the reaction on body 1, Σ λ_k g1_k (force, torque at point 1, world axes);
- energy: kinetic Σ ½ wᵀM̄w, strain Σ ½ qᵀk_ff q, gravity −g·(m R + A S_t), springs (the elements'
  stored energy); powers: the elements' work and dissipation, the material/external damping, and the
  drivers' power Σ_d τ_d v_d, with τ_d the generalized force the driver applies along its coordinate,
  τ = Σ_b J_bᵀ (M̄_b ẇ_b − Q̄_b)_R − Σ_m J_mᵀ W_m (bodies' inertia and forces minus the wrenches of
  elements and constraints on the markers, projected on the driven coordinates). Work and dissipation
  are integrated over the samples with the cumulative Simpson rule (fourth order in the output step),
  and balance_error = ΔE − work + dissipated. That quadrature is part of the balance error: a power
  that oscillates faster than the output step resolves leaves a band in it, estimated by
  ``quadrature_error`` (Richardson) and reported beside it.
"""
from __future__ import annotations

import numpy as np

from ..model.dynamics import accelerations, make_data
from ..results.data import ENERGY_KEYS


def measure(model, t: np.ndarray, Y: np.ndarray, *, energy: bool = True) -> dict:
    """Histories at the samples (t (n,), Y (n, n_state)); see the module docstring."""
    if lean_applies(model):
        return measure_prescribed(model, t, Y, energy=energy)
    if all(b.dyn.free_motion for b in model.bodies):
        return measure_batched(model, t, Y, energy=energy)
    return measure_general(model, t, Y, energy=energy)


def lean_applies(model) -> bool:
    """True if ``measure_prescribed`` gives this model's outputs: every reference motion prescribed, no
    force elements or constraints, every body with its full equations (FFR or rigid)."""
    return bool(model.fast_prescribed and not model.elements and not model.constraints
                and all(b.dyn.free_motion for b in model.bodies))


CHUNK = 1024
"""Samples per batch of ``measure_prescribed``'s body terms (memory n (6 + n_f)² per batch)."""


def measure_prescribed(model, t: np.ndarray, Y: np.ndarray, *, energy: bool = True) -> dict:
    """``measure_general`` for a model whose reference motions are all prescribed (``lean_applies``), with
    the same quantities from the same equations but the bodies' terms at all samples at once: per sample only
    the kinematics (drivers, Pinocchio's frames); then, per body, M̄ and Q̄ of every sample (``evaluate_batch``),
    q̈_f from the linear form (the flexible rows of the full equations, which the general path solves for),
    ẇ = [frame acceleration, q̈_f], the kinetic, strain and gravity energies, the damping power and the
    drivers' generalized forces τ = Σ_b J_bᵀ (M̄ ẇ − Q̄)_R. Equal to the general path to round-off
    (tests/test_measure.py)."""
    from ..model.dynamics import prescribed_state
    data = make_data(model)
    sk, pd = model.skeleton, data.pin
    n, nv = len(t), sk.nv
    g = model.gravity
    can_energy = bool(energy)
    need_tau = can_energy and bool(model.drivers)
    out = _empty_outputs(model, n)
    frames = {b.name: (np.empty((n, 6)), np.empty((n, 6)), np.empty((n, 6, nv)) if need_tau else None)
              for b in model.bodies}
    v_all, q_all = np.empty((n, nv)), np.empty((n, sk.nq))
    # each Pinocchio frame placed once per sample (a body's frame is often its joint's): fid -> (P, A) rows
    placed = {}
    for b in model.bodies:
        placed.setdefault(b.frame, out["bodies"][b.name])
    for name, j in model.joints.items():
        placed.setdefault(j.index.frame_id, out["joints"][name])
    body_rows = [(b.frame, *frames[b.name]) for b in model.bodies]
    frame_rows = [(fid, P, A) for fid, (P, A) in placed.items()]
    point_rows = [(model.markers[m].index.frame_id, out["points"][name][0]) for name, m in model.points.items()]
    motion, placement, jacobian = sk.frame_motion, sk.frame_placement, sk.frame_jacobian
    state = prescribed_state(model, data)
    for k in range(n):                  # stored row by row: Pinocchio's arrays die at once (no GC passes)
        q, v, a = state(float(t[k]), Y[k])
        q_all[k], v_all[k] = q, v
        sk.kinematics(pd, q, v, a)
        if need_tau:
            sk.jacobians(pd)
        for fid, V, Ad, J in body_rows:
            V[k], Ad[k] = motion(pd, fid)
            if J is not None:
                J[k] = jacobian(pd, fid)
        for fid, P, A in frame_rows:
            P[k], A[k] = placement(pd, fid)
        for fid, P in point_rows:
            P[k] = placement(pd, fid)[0]
    for b in model.bodies:
        P, A = placed[b.frame]
        if P is not out["bodies"][b.name][0]:
            out["bodies"][b.name][0][:], out["bodies"][b.name][1][:] = P, A
    for name, j in model.joints.items():
        P, A = placed[j.index.frame_id]
        if P is not out["joints"][name][0]:
            out["joints"][name][0][:], out["joints"][name][1][:] = P, A
    _, Qf_all, _, Qd_all = (x.T for x in model.split(Y.T))          # columns of every sample
    _joint_and_point_rows(model, out, q_all, v_all, Qf_all)
    if not can_energy:
        return _without_energy(out)
    E = _energy_terms(n)
    tau = np.zeros((n, nv)) if need_tau else None
    for b in model.bodies:
        V, Ad, J = frames[b.name]
        P, A = out["bodies"][b.name]
        for lo in range(0, n, CHUNK):
            s = slice(lo, min(n, lo + CHUNK))
            qf, qdf = Qf_all[s, b.qf], Qd_all[s, b.qf]
            w = np.concatenate([V[s], qdf], axis=1)
            gb = None if g is None else g @ A[s]                                  # Aᵀ g per sample
            Mb, Qb = b.dyn.evaluate_batch(qf, w, gb)
            wd = None if tau is None else np.concatenate([Ad[s], _qdd(b, V[s], Ad[s], gb, qf, qdf)], axis=1)
            _body_energy(E, tau, s, b.dyn, g, w, Mb, Qb, qf, P[s], A[s], wd, None if J is None else J[s])
    return _with_energy(model, out, t, E, tau, v_all)


def measure_batched(model, t: np.ndarray, Y: np.ndarray, *, energy: bool = True) -> dict:
    """``measure_general`` for any model whose bodies all have their full equations, in two passes over each
    chunk of ``CHUNK`` samples: per sample the kinematics, the bodies' frames and Jacobians, the force elements
    (their wrenches, records, energy and powers: ``_element_records``) and the constraints' rows; then for the
    chunk's samples at once the bodies' M̄ and Q̄ (``evaluate_batch``), the system M u̇ = f (or its KKT form with the
    constraints) assembled and solved, and from u̇ and λ the constraint reactions, the energies and the drivers'
    generalized forces. The same equations as ``accelerations`` per sample; equal to ``measure_general`` to
    round-off (tests/test_measure.py). Its work arrays are bounded by the chunk."""
    from ..model.dynamics import constraint_rows, element_forces, kinematics, marker_kin
    data = make_data(model)
    sk, pd = model.skeleton, data.pin
    n, nu, nv, m = len(t), model.nu, sk.nv, model.n_constraints
    g = model.gravity
    out = _empty_outputs(model, n)
    can_energy = bool(energy)
    need_tau = can_energy and bool(model.drivers)
    joint_axes = _joint_axes(model)
    E = _energy_terms(n)
    c_n = min(n, CHUNK)
    body_V = [np.empty((c_n, 6)) for _ in model.bodies]
    body_Ad = [np.empty((c_n, 6)) for _ in model.bodies]
    body_J = [np.empty((c_n, 6, nv)) for _ in model.bodies]
    body_B6 = [np.empty((c_n, 6, nu)) for _ in model.bodies]
    G_all, zeta_all = np.empty((c_n, m, nu)), np.empty((c_n, m))
    cparts = [(np.empty((c_n, c.rows.stop - c.rows.start, 6)), np.empty((c_n, c.rows.stop - c.rows.start, 6)),
               np.empty((c_n, 6, nv)), np.empty((c_n, 6, nv))) for c in model.constraints]
    q_all, v_all = np.empty((n, sk.nq)), np.empty((n, nv))
    f_el = np.zeros((n, nu))
    tau = np.zeros((n, nv)) if need_tau else None
    _, Qf_all, _, Qd_all = (x.T for x in model.split(Y.T))

    def body_terms(i, b, s, c):
        """(w, Mb, Qb, B, Ad, A) of body i over the samples s (c: their rows in the chunk's arrays)."""
        qf, qdf = Qf_all[s, b.qf], Qd_all[s, b.qf]
        w = np.concatenate([body_V[i][c], qdf], axis=1)
        A = out["bodies"][b.name][1][s]
        Mb, Qb = b.dyn.evaluate_batch(qf, w, None if g is None else g @ A)
        B = np.concatenate([body_B6[i][c], np.broadcast_to(data.B[i][6:], (len(w),) + data.B[i][6:].shape)], axis=1)
        return w, Mb, Qb, B, body_Ad[i][c], A

    for lo in range(0, n, CHUNK):
        s = slice(lo, min(n, lo + CHUNK))
        c = slice(0, s.stop - lo)
        for k in range(s.start, s.stop):                        # pass 1: per sample
            tk, y, kc = float(t[k]), Y[k], k - lo
            q, v, _ = kinematics(model, data, tk, y)
            q_all[k], v_all[k] = q, v
            for i, b in enumerate(model.bodies):
                body_V[i][kc], body_Ad[i][kc] = sk.frame_motion(pd, b.frame)
                P, A = out["bodies"][b.name]
                P[k], A[k] = sk.frame_placement(pd, b.frame)
                J = sk.frame_jacobian(pd, b.frame)
                body_J[i][kc] = J
                body_B6[i][kc] = J @ model.T
            for name, j in model.joints.items():
                P, A = out["joints"][name]
                P[k], A[k] = sk.frame_placement(pd, j.index.frame_id)
            mk: dict = {}
            if model.elements:
                eouts: list = []
                element_forces(model, data, tk, q, v, f_el[k], mk, eouts)
                springs, pw, pdiss = _element_records(model, k, tk, q, v, mk, eouts, out, joint_axes,
                                                      None if tau is None else tau[k], can_energy)
                E["springs"][k], E["p_work"][k], E["p_diss"][k] = springs, pw, pdiss
            if m:
                _, G, zeta, parts = constraint_rows(model, data, mk)
                G_all[kc], zeta_all[kc] = G, zeta
                for cn, (G1, G2), (G1s, G2s, J1s, J2s), rec in zip(model.constraints, parts, cparts,
                                                                   out["constraints"]):
                    G1s[kc], G2s[kc] = G1, G2
                    s1, s2 = mk[cn.m1], mk[cn.m2]
                    J1s[kc], J2s[kc] = s1.Jv, s2.Jv
                    rec["p1"][k], rec["p2"][k] = s1.p, s2.p
            for name, mi in model.points.items():
                if mi not in mk:
                    mk[mi] = marker_kin(model, data, mi, jacobian=False)
                out["points"][name][0][k] = mk[mi].p
        M = np.zeros((s.stop - lo, nu, nu))                     # pass 2: the chunk at once
        f = f_el[s].copy()
        terms = [body_terms(i, b, s, c) for i, b in enumerate(model.bodies)]
        for w, Mb, Qb, B, Ad, _ in terms:
            rb = Qb - _mv(Mb[:, :, :6], Ad)
            M += np.matmul(B.transpose(0, 2, 1), np.matmul(Mb, B))
            f += _mv(B.transpose(0, 2, 1), rb)
        if m:
            Kk = np.zeros((len(f), nu + m, nu + m))
            Kk[:, :nu, :nu] = M
            Kk[:, :nu, nu:] = -G_all[c].transpose(0, 2, 1)
            Kk[:, nu:, :nu] = G_all[c]
            sol = np.linalg.solve(Kk, np.concatenate([f, -zeta_all[c]], axis=1)[:, :, None])[:, :, 0]
            udot, lam = sol[:, :nu], sol[:, nu:]
            for cn, (G1s, G2s, J1s, J2s), rec in zip(model.constraints, cparts, out["constraints"]):
                lc = lam[:, cn.rows]
                W1, W2 = _mv(G1s[c].transpose(0, 2, 1), lc), _mv(G2s[c].transpose(0, 2, 1), lc)
                rec["force"][s], rec["torque"][s] = W1[:, :3], W1[:, 3:]
                if tau is not None:
                    tau[s] -= np.matmul(W1[:, None, :], J1s[c])[:, 0] + np.matmul(W2[:, None, :], J2s[c])[:, 0]
        else:
            udot = np.linalg.solve(M, f[:, :, None])[:, :, 0]
        if not can_energy:
            continue
        for i, (b, (w, Mb, Qb, B, Ad, A)) in enumerate(zip(model.bodies, terms)):
            wd = None if tau is None else _mv(B, udot) + np.concatenate([Ad, np.zeros((len(w), b.n_f))], axis=1)
            _body_energy(E, tau, s, b.dyn, g, w, Mb, Qb, Qf_all[s, b.qf], out["bodies"][b.name][0][s], A, wd,
                         body_J[i][c])
    _joint_and_point_rows(model, out, q_all, v_all, Qf_all)
    if not can_energy:
        return _without_energy(out)
    return _with_energy(model, out, t, E, tau, v_all)


def _energy_terms(n: int) -> dict:
    """The energies and powers at n samples, zero (``energy_balance`` takes them)."""
    return {key: np.zeros(n) for key in ("kinetic", "strain", "gravity", "springs", "p_work", "p_diss")}


def _body_energy(E, tau, s, dyn, g, w, Mb, Qb, qf, P, A, wd, J) -> None:
    """One body's share, at the samples s, of the kinetic, strain and gravity energies and the damping power
    (into E), and of the drivers' generalized forces τ += Jᵀ (M̄ ẇ − Q̄)_R (if ``tau``; ẇ = wd, J (n, 6, nv))."""
    E["kinetic"][s] += 0.5 * (w * _mv(Mb, w)).sum(axis=1)
    if dyn.n_f:
        E["strain"][s] += 0.5 * ((qf @ dyn.inv.k_ff) * qf).sum(axis=1)
        E["p_diss"][s] -= dyn.damping_power_batch(qf, w)
    if g is not None:
        E["gravity"][s] -= dyn.inv.mass * (P @ g) + ((g @ A) * _moments(dyn, qf)).sum(axis=1)
    if tau is not None:
        tau[s] += np.matmul((_mv(Mb, wd) - Qb)[:, None, :6], J)[:, 0]


def _joint_and_point_rows(model, out, q_all, v_all, Qf_all) -> None:
    """The joints' q, v and the body points' elastic displacements S(P) q_f at every sample."""
    for name, j in model.joints.items():
        ji = j.index
        out["joint_qv"][name][0][:] = q_all[:, ji.idx_q:ji.idx_q + ji.nq]
        out["joint_qv"][name][1][:] = v_all[:, ji.idx_v:ji.idx_v + ji.nv]
    for name, mi in model.points.items():
        mrk = model.markers[mi]
        out["points"][name][1][:] = 0.0 if mrk.S is None else Qf_all[:, model.bodies[mrk.body].qf] @ mrk.S.T


def _without_energy(out) -> dict:
    out["energy"] = None
    out["energy_note"] = "not computed"
    return out


def _with_energy(model, out, t, E, tau, v_all) -> dict:
    """The drivers' power and forces from τ (if computed) and the energy balance of the samples."""
    if tau is not None:
        iv = np.array([i for _, _, i in model.drivers], int)
        E["p_work"] += (tau[:, iv] * v_all[:, iv]).sum(axis=1)
        for d, _, i in model.drivers:
            out["driver_force"][d.joint][:] = tau[:, i]
    out["energy"] = energy_balance(t, E)
    out["energy_quadrature_error"] = quadrature_error(t, E["p_work"] - E["p_diss"])
    return out


def _mv(A, x):
    """A[k] @ x[k] for every k: (n, i, j), (n, j) -> (n, i)."""
    return np.matmul(A, x[:, :, None])[:, :, 0]


def _moments(dyn, Q):
    """``dyn.moment`` (S_t*) of every row of Q (n, n_f) -> (n, 3)."""
    St = dyn.inv.c0 + Q @ dyn.inv.Sbar.T
    if dyn.has_second_order:
        St = St + 0.5 * _mv((Q @ dyn._Ge.T).reshape(len(Q), 3, -1), Q)
    return St


def _qdd(b, V, Ad, gb, Q, Qd):
    """q̈_f (n, n_f) of body b from its linear form at every sample (the coefficients of ``coefficients``)."""
    if not b.n_f:
        return np.zeros((len(V), 0))
    c = b.dyn.coefficients_batch(V, Ad, gb)
    nf = b.n_f
    y1 = np.concatenate([np.ones((len(V), 1)), Q, Qd], axis=1)
    Zy = (y1 @ b.dyn.Zm.reshape(16 * nf, 1 + 2 * nf).T).reshape(len(V), 16, nf)   # Z_m,k [1, q, q̇] per k
    return (c[:, :, None] * Zy).sum(axis=1)


def _empty_outputs(model, n):
    return {"bodies": {b.name: (np.empty((n, 3)), np.empty((n, 3, 3))) for b in model.bodies},
            "joints": {name: (np.empty((n, 3)), np.empty((n, 3, 3))) for name in model.joints},
            "joint_qv": {name: (np.empty((n, j.index.nq)), np.empty((n, j.index.nv)))
                         for name, j in model.joints.items()},
            "points": {name: (np.empty((n, 3)), np.empty((n, 3))) for name in model.points},
            "forces": [dict(force=np.zeros((n, 3)), torque=np.zeros((n, 3)),
                            p1=np.zeros((n, 3)) if e.markers else None,
                            p2=np.zeros((n, 3)) if len(e.markers) > 1 else None,
                            joint=np.zeros(n) if e.joint_u is not None else None) for e in model.elements],
            "driver_force": {d.joint: np.full(n, np.nan) for d, _, _ in model.drivers},
            "constraints": [dict(force=np.zeros((n, 3)), torque=np.zeros((n, 3)), p1=np.zeros((n, 3)),
                                 p2=np.zeros((n, 3))) for _ in model.constraints]}


def measure_general(model, t: np.ndarray, Y: np.ndarray, *, energy: bool = True) -> dict:
    """Histories at the samples, one full solve of the equations per sample (any model)."""
    data = make_data(model)
    sk = model.skeleton
    n = len(t)
    out = _empty_outputs(model, n)
    can_energy = energy and all(b.dyn.free_motion for b in model.bodies)
    damped = [np.empty((n, 6 + b.n_f)) if can_energy and b.n_f and (b.dyn.beta or b.dyn.gamma) else None
              for b in model.bodies]
    E = _energy_terms(n)
    g = model.gravity
    drv_v = np.array([iv for _, _, iv in model.drivers], int)
    joint_axes = _joint_axes(model)
    for k in range(n):
        y = Y[k]
        udot, lam = accelerations(model, data, float(t[k]), y, keep=True)
        K = data.keep
        _, q_f, _, _ = model.split(y)
        for b, kb in zip(model.bodies, K.bodies):
            if kb is None:
                p, A = sk.frame_placement(data.pin, b.frame)
            else:
                p, A = kb[6], kb[7]
            out["bodies"][b.name][0][k], out["bodies"][b.name][1][k] = p, A
        for name, j in model.joints.items():
            p, A = sk.frame_placement(data.pin, j.index.frame_id)
            out["joints"][name][0][k], out["joints"][name][1][k] = p, A
            ji = j.index
            out["joint_qv"][name][0][k] = K.q[ji.idx_q:ji.idx_q + ji.nq]
            out["joint_qv"][name][1][k] = K.v[ji.idx_v:ji.idx_v + ji.nv]
        for name, m in model.points.items():
            mk = K.markers[m]
            mrk = model.markers[m]
            out["points"][name][0][k] = mk.p
            out["points"][name][1][k] = mrk.S @ q_f[model.bodies[mrk.body].qf] if mrk.S is not None else 0.0
        # wrenches on markers (elements and constraints), for the outputs and the drivers' power
        tau = np.zeros(model.skeleton.nv) if can_energy and len(drv_v) else None
        springs, p_work, p_diss = _element_records(model, k, float(t[k]), K.q, K.v, K.markers, K.elements, out,
                                                   joint_axes, tau, can_energy)
        for c, rec, (G1, G2) in zip(model.constraints, out["constraints"], K.constraint_parts):
            lc = lam[c.rows]
            W1, W2 = G1.T @ lc, G2.T @ lc
            rec["force"][k], rec["torque"][k] = W1[:3], W1[3:]
            s1, s2 = K.markers[c.m1], K.markers[c.m2]
            rec["p1"][k], rec["p2"][k] = s1.p, s2.p
            if tau is not None:
                tau -= s1.Jv.T @ W1 + s2.Jv.T @ W2
        if can_energy:
            kin = strain = grav = 0.0
            for b, kb in zip(model.bodies, K.bodies):
                w, Mb, Qb, B, c, Jl, p, A = kb
                kin += 0.5 * w @ Mb @ w
                qf = q_f[b.qf]
                if b.n_f:
                    strain += b.dyn.strain_energy(qf)
                    if damped[b.index] is not None:
                        damped[b.index][k] = w          # its damping power: after the loop, all samples at once
                if g is not None:
                    grav -= g @ (b.dyn.inv.mass * p + A @ b.dyn.moment(qf))
                if tau is not None:
                    wd = B @ udot + c
                    r = Mb @ wd - Qb
                    tau += Jl.T @ r[:6]
            if tau is not None:
                p_work += float(tau[drv_v] @ K.v[drv_v])
                for (d, _, iv) in model.drivers:
                    out["driver_force"][d.joint][k] = tau[iv]
            E["kinetic"][k], E["strain"][k], E["gravity"][k], E["springs"][k] = kin, strain, grav, springs
            E["p_work"][k], E["p_diss"][k] = p_work, p_diss
    if can_energy:
        for b, W in zip(model.bodies, damped):
            if W is not None:
                E["p_diss"] -= b.dyn.damping_power_batch(Y[:, model.nq_u + b.qf.start:model.nq_u + b.qf.stop], W)
        out["energy"] = energy_balance(t, E)
        out["energy_quadrature_error"] = quadrature_error(t, E["p_work"] - E["p_diss"])
    else:
        out["energy"] = None
        out["energy_note"] = ("no energy balance: the classical formulation has no kinetic energy of its "
                              "reference motion in this engine" if energy else "not computed")
    return out


def _joint_axes(model) -> dict:
    return {name: np.asarray(j.spec.axis, float) for name, j in model.joints.items()
            if j.spec.axis is not None and j.u is not None and j.spec.type.scalar}


def _element_records(model, k, t_k, q, v, markers, eouts, out, joint_axes, tau, can_energy):
    """Sample k of the force elements' outputs (force, torque and points on body 1, a joint element's force
    along its axis), their share of the drivers' generalized forces (subtracted from ``tau`` if given) and,
    with ``can_energy``, (springs' energy, work power, dissipated power); ``eouts`` per element (wrenches,
    joint force) and ``markers`` (index -> MarkerKin) from the sample's evaluation."""
    p_work = p_diss = springs = 0.0
    for e, rec, (W, jf) in zip(model.elements, out["forces"], eouts):
        X = [markers[m] for m in e.markers]
        if X:
            rec["force"][k], rec["torque"][k] = W[0]
            rec["p1"][k] = X[0].p
            if len(X) > 1:
                rec["p2"][k] = X[1].p
        if e.joint_u is not None:
            rec["joint"][k] = jf
            j = model.joints[e.obj.joint]
            Aj = out["joints"][e.obj.joint][1][k]
            ax = Aj @ joint_axes.get(e.obj.joint, np.zeros(3))
            if j.spec.type.value == "revolute":
                rec["torque"][k] = jf * ax
            else:
                rec["force"][k] = jf * ax
        if tau is not None:
            for (F, T), x in zip(W, X):
                tau -= x.Jv[:3].T @ F + x.Jv[3:].T @ T
        if can_energy:
            states = [x.state() for x in X]
            springs += e.obj.potential(states)
            jq = jv_ = 0.0
            if e.joint_u is not None:
                jq = q[model.joints[e.obj.joint].index.idx_q]
                jv_ = v[e.joint_v]
            pw, pd = e.obj.powers(t_k, states, jq, jv_)
            p_work += pw
            p_diss += pd
    return springs, p_work, p_diss


def cumulative(t: np.ndarray, p: np.ndarray) -> np.ndarray:
    """∫ p dt from t[0] at every sample: the cumulative Simpson rule (trapezoid for 2 samples)."""
    out = np.zeros(len(t))
    if len(t) < 2:
        return out
    if len(t) == 2:
        out[1] = 0.5 * (t[1] - t[0]) * (p[0] + p[1])
        return out
    from scipy.integrate import cumulative_simpson
    out[1:] = cumulative_simpson(p, x=t)
    return out


def quadrature_error(t: np.ndarray, p: np.ndarray) -> float:
    """Estimate of the largest error of ``cumulative(t, p)`` over the samples, by Richardson's rule: the
    rule on every other sample (step 2h) errs 2⁴ = 16 times more, so |S_h − S_2h| / 15 at the common
    samples estimates S_h's error (0 below 5 samples)."""
    if len(t) < 5:
        return 0.0
    fine = cumulative(t, p)[::2]
    coarse = cumulative(t[::2], p[::2])
    return float(np.max(np.abs(fine - coarse)) / 15.0)


def energy_balance(t: np.ndarray, E: dict) -> dict:
    """The ENERGY_KEYS histories (J) from the energies and powers at the samples."""
    work = cumulative(t, E["p_work"])
    diss = cumulative(t, E["p_diss"])
    stored = E["kinetic"] + E["strain"] + E["gravity"] + E["springs"]
    out = {"kinetic": E["kinetic"], "strain": E["strain"], "gravity": E["gravity"], "springs": E["springs"],
           "work": work, "dissipated": diss, "balance_error": stored - stored[0] - work + diss}
    assert tuple(out) == ENERGY_KEYS
    return out


def body_velocities(model, data, t: float, y: np.ndarray) -> dict:
    """Per body: (A, R, w = [v̄, ω̄, q̇_f], q_f) at (t, y)."""
    from ..model.dynamics import kinematics
    kinematics(model, data, t, y, jacobians=False)
    sk = model.skeleton
    _, q_f, _, qd_f = model.split(y)
    out = {}
    for b in model.bodies:
        V, _ = sk.frame_motion(data.pin, b.frame)
        R, A = sk.frame_placement(data.pin, b.frame)
        out[b.name] = (A, R, np.concatenate([V, qd_f[b.qf]]), q_f[b.qf].copy())
    return out


def total_energy(model, data, t: float, y: np.ndarray) -> float:
    """Kinetic + strain + gravity potential (J) of the bodies (force elements' energy excluded)."""
    E = 0.0
    states = body_velocities(model, data, t, y)
    for b in model.bodies:
        A, R, w, qf = states[b.name]
        E += b.dyn.kinetic_energy(qf, w) + b.dyn.strain_energy(qf)
        if model.gravity is not None:
            E -= model.gravity @ (b.dyn.inv.mass * R + A @ b.dyn.moment(qf))
    return float(E)


def momentum(model, data, t: float, y: np.ndarray):
    """Linear momentum (3,) and angular momentum about the world origin (3,), world axes."""
    p = np.zeros(3)
    h = np.zeros(3)
    for name, (A, R, w, qf) in body_velocities(model, data, t, y).items():
        pb, hb = model.body(name).dyn.momentum_body(qf, w)
        pw = A @ pb
        p += pw
        h += np.cross(R, pw) + A @ hb
    return p, h
