"""Validation of ``bodies.<name>``: flexible beams and rigid bodies -> ``BodySpec``."""
from __future__ import annotations

import numpy as np

from ..description.units import Kind, show_text, show_value
from .check import ABSENT, MAX_COUNT, Checker
from ..description.spec import FE_DIRECTIONS, BeamFE, BeamModes, BeamSegment, BeamTheory, BodyKind, BodySpec, Boundary, Damping, FESolid, Formulation, Geometry, Material, NodeSupport, PointMass, Reduction, RigidDisk, RigidInertia, RotaryInertia, Section, SOLID_DIRECTIONS, SolidMesh, SolidRegion

BODY_KEYS = ("model", "kind", "geometry", "material", "shapes", "mass", "com", "inertia",
             "formulation", "damping", "point_masses")
FLEXIBLE_ONLY = ("formulation", "damping", "point_masses")
BEAM_MODES_KEYS = ("boundary", "axial", "bending", "bending_directions", "rotary_inertia", "geometric_stiffening")
SECTION_KINDS = ("circle", "annulus", "rectangle", "general")
GENERAL_KEYS = ("area", "second_moment", "second_moment_y", "second_moment_z", "polar_moment")
BEAM_FE_KEYS = ("theory", "segments", "disks", "reduction", "supports", "shear_coefficient")
FE_SOLID_KEYS = ("mesh", "element", "supports", "reduction", "geometric_stiffening")
SHAPE_KINDS = ("beam_modes", "beam_fe", "fe_solid")
OWN_GEOMETRY = {"beam_fe": "its segments give the length and the sections", "fe_solid": "its mesh is the body"}


class BodyChecks(Checker):
    """Checks of one body's keys (after its model file has been merged in)."""

    def body(self, name, raw) -> BodySpec | None:
        p = ("bodies", name)
        m = self.mapping(p, raw, BODY_KEYS, ("kind",))
        if m is None:
            return None
        kind = self.choice(p + ("kind",), m.get("kind", ABSENT), [k.value for k in BodyKind])
        src = self.source(p)
        if kind == "flexible":
            for k in ("mass", "com", "inertia"):
                if k in m:
                    self.err(p + (k,), "not allowed for a flexible body (its inertia follows "
                                       "from geometry and material)", key=True)
            own = [k for k in OWN_GEOMETRY if isinstance(m.get("shapes"), dict) and k in m["shapes"]]
            fe = bool(own)
            for k in ("material", "shapes") if fe else ("geometry", "material", "shapes"):
                if k not in m:
                    self.missing(p, k)
            if fe and "geometry" in m:
                self.err(p + ("geometry",), f"not allowed with shapes.{own[0]} ({OWN_GEOMETRY[own[0]]})", key=True)
            geometry = self.geometry(p + ("geometry",), m["geometry"]) if "geometry" in m and not fe else None
            material = self.material(p + ("material",), m["material"]) if "material" in m else None
            shapes = self.shapes(p + ("shapes",), m["shapes"]) if "shapes" in m else None
            if isinstance(shapes, BeamFE):
                geometry = shapes.geometry()
            formulation = self.choice(p + ("formulation",), m.get("formulation", ABSENT),
                                      [f.value for f in Formulation], default="multibody")
            damping = self.damping(p + ("damping",), m["damping"]) if "damping" in m else None
            masses = self.point_masses(p + ("point_masses",), m.get("point_masses", ABSENT))
            if formulation is None or masses is None or ("damping" in m and damping is None):
                return None
            if formulation == "classical" and isinstance(shapes, (BeamFE, FESolid)):
                self.err(p + ("formulation",), "the classical formulation (eq. 5) is built on analytic beam "
                         f"modes; expected formulation: multibody with shapes.{shapes.type_name}, got classical")
                return None
            if isinstance(shapes, FESolid) and masses:
                self.err(p + ("point_masses",), "not built for shapes.fe_solid (its prestress has no share of them): "
                         "expected the mass in the mesh, or a rigid body on an interface", key=True)
                return None
            if isinstance(shapes, FESolid) and material is not None and not material.shear_modulus > 0:
                self.err(p + ("material",), "a solid's elasticity needs its Poisson ratio: expected poisson_ratio "
                         "(or shear_modulus), got neither", key=True)
                return None
            if formulation == "classical" and shapes is not None and shapes.geometric_stiffening:
                self.err(p + ("formulation",), "the classical formulation (eq. 5) has no geometric stiffening; "
                         "expected formulation: multibody with shapes.beam_modes.geometric_stiffening: true, got "
                         "classical")
                return None
            return BodySpec(name, BodyKind.FLEXIBLE, geometry, material, shapes,
                            formulation=Formulation(formulation), damping=damping, point_masses=masses,
                            source=src)
        if kind == "rigid":
            for k in FLEXIBLE_ONLY:
                if k in m:
                    self.err(p + (k,), "only for a flexible body", key=True)
            if "shapes" in m:
                self.err(p + ("shapes",), "not allowed for a rigid body (it has no elastic "
                                          "coordinates)", key=True)
            by_geometry = "geometry" in m or "material" in m
            by_mass = any(k in m for k in ("mass", "com", "inertia"))
            if by_geometry and by_mass:
                self.err(p, "a rigid body takes either geometry and material, or mass, com and "
                            "inertia, not both")
                return None
            if by_geometry:
                for k in ("geometry", "material"):
                    if k not in m:
                        self.missing(p, k)
                geometry = self.geometry(p + ("geometry",), m["geometry"]) if "geometry" in m else None
                material = self.material(p + ("material",), m["material"]) if "material" in m else None
                return BodySpec(name, BodyKind.RIGID, geometry, material, source=src)
            for k in ("mass", "inertia"):
                if k not in m:
                    self.missing(p, k)
            inertia = self.rigid_inertia(p, m)
            return None if inertia is None else BodySpec(name, BodyKind.RIGID, inertia=inertia, source=src)
        return None

    def geometry(self, p, raw) -> Geometry | None:
        m = self.mapping(p, raw, ("length", "section"), ("length", "section"))
        if m is None:
            return None
        length = self.qty(p + ("length",), m.get("length", ABSENT), Kind.LENGTH,
                          check="positive")
        section = self.section(p + ("section",), m["section"]) if "section" in m else None
        if length is None or section is None:
            return None
        return Geometry(length, section)

    def section(self, p, raw) -> Section | None:
        m = self.mapping(p, raw, SECTION_KINDS + ("offset",))
        if m is None:
            return None
        offset = self.vector(p + ("offset",), m.get("offset", ABSENT), Kind.LENGTH, n=2,
                             default=np.zeros(2))
        if offset is None:
            return None
        offset = (float(offset[0]), float(offset[1]))
        if not self.exactly_one(p, [k for k in m if k != "offset"], SECTION_KINDS):
            return None
        if "circle" in m:
            q = p + ("circle",)
            c = self.mapping(q, m["circle"], ("diameter",), ("diameter",))
            if c is None:
                return None
            d = self.qty(q + ("diameter",), c.get("diameter", ABSENT), Kind.LENGTH,
                         check="positive")
            return None if d is None else Section("circle", d, 0.0, offset)
        if "annulus" in m:
            q = p + ("annulus",)
            a = self.mapping(q, m["annulus"], ("outer_diameter", "inner_diameter"),
                             ("outer_diameter", "inner_diameter"))
            if a is None:
                return None
            do = self.qty(q + ("outer_diameter",), a.get("outer_diameter", ABSENT),
                          Kind.LENGTH, check="positive")
            di = self.qty(q + ("inner_diameter",), a.get("inner_diameter", ABSENT),
                          Kind.LENGTH, check="nonnegative")
            if do is None or di is None:
                return None
            if not di < do:
                self.err(q + ("inner_diameter",), f"expected an inner diameter smaller than "
                         f"the outer diameter ({show_value(a['outer_diameter'])}), got "
                         f"{show_value(a['inner_diameter'])}")
                return None
            return Section("annulus", do, di, offset)
        if "rectangle" in m:
            q = p + ("rectangle",)
            r = self.mapping(q, m["rectangle"], ("width", "height"), ("width", "height"))
            if r is None:
                return None
            w = self.qty(q + ("width",), r.get("width", ABSENT), Kind.LENGTH, check="positive")
            h = self.qty(q + ("height",), r.get("height", ABSENT), Kind.LENGTH, check="positive")
            return None if w is None or h is None else Section("rectangle", offset=offset, width=w, height=h)
        if "general" in m:
            return self.general_section(p + ("general",), m["general"], offset)
        return None

    def general_section(self, q, raw, offset) -> Section | None:
        """``general: {area, second_moment | second_moment_y + second_moment_z, polar_moment}``."""
        g = self.mapping(q, raw, GENERAL_KEYS, ("area",))
        if g is None:
            return None
        area = self.qty(q + ("area",), g.get("area", ABSENT), Kind.AREA, check="positive")
        one = "second_moment" in g
        pair = [k for k in ("second_moment_y", "second_moment_z") if k in g]
        if one and pair:
            self.err(q, f"expected either second_moment or second_moment_y and _z, got both ({pair[0]})")
            return None
        if not one and len(pair) != 2:
            lacking = [k for k in ("second_moment_y", "second_moment_z") if k not in g]
            self.err(q, "expected second_moment (an axisymmetric section) or both second_moment_y and "
                        f"second_moment_z, got {'none' if not pair else pair[0] + ' without ' + lacking[0]}")
            return None
        moments = {}
        for k in (("second_moment",) if one else ("second_moment_y", "second_moment_z")):
            moments[k] = self.qty(q + (k,), g.get(k), Kind.SECOND_MOMENT, check="positive")
        polar = self.qty(q + ("polar_moment",), g.get("polar_moment", ABSENT), Kind.SECOND_MOMENT,
                         check="positive", default=0.0)
        if area is None or polar is None or None in moments.values():
            return None
        iy = moments.get("second_moment_y", moments.get("second_moment"))
        iz = moments.get("second_moment_z", moments.get("second_moment"))
        return Section("general", offset=offset, area=area, second_moment_y=iy, second_moment_z=iz,
                       polar_moment=polar)

    def material(self, p, raw) -> Material | None:
        m = self.mapping(p, raw, ("youngs_modulus", "density", "shear_modulus", "poisson_ratio"),
                         ("youngs_modulus", "density"))
        if m is None:
            return None
        e = self.qty(p + ("youngs_modulus",), m.get("youngs_modulus", ABSENT), Kind.PRESSURE,
                     check="positive")
        rho = self.qty(p + ("density",), m.get("density", ABSENT), Kind.DENSITY,
                       check="positive")
        g = self.qty(p + ("shear_modulus",), m.get("shear_modulus", ABSENT), Kind.PRESSURE, check="positive",
                     default=0.0)
        nu = self.qty(p + ("poisson_ratio",), m.get("poisson_ratio", ABSENT), Kind.DIMENSIONLESS, default=None)
        if "shear_modulus" in m and "poisson_ratio" in m:
            self.err(p, "expected shear_modulus or poisson_ratio (each gives the other), got both")
            return None
        if nu is not None:
            if not -1.0 < nu < 0.5:
                self.err(p + ("poisson_ratio",), f"expected a Poisson ratio in (-1, 0.5), got {show_value(m['poisson_ratio'])}")
                return None
            g = None if e is None else e / (2.0 * (1.0 + nu))
        if e is None or rho is None or g is None:
            return None
        return Material(e, rho, g)

    def shapes(self, p, raw) -> BeamModes | BeamFE | FESolid | None:
        m = self.mapping(p, raw, SHAPE_KINDS)
        if m is None:
            return None
        if not self.exactly_one(p, m, SHAPE_KINDS):
            return None
        if "beam_fe" in m:
            return self.beam_fe(p + ("beam_fe",), m["beam_fe"])
        if "fe_solid" in m:
            return self.fe_solid(p + ("fe_solid",), m["fe_solid"])
        q = p + ("beam_modes",)
        b = self.mapping(q, m["beam_modes"], BEAM_MODES_KEYS, ("boundary",))
        if b is None:
            return None
        boundary = self.choice(q + ("boundary",), b.get("boundary", ABSENT),
                               [x.value for x in Boundary])
        axial = self.integer(q + ("axial",), b.get("axial", ABSENT), default=0)
        bending = self.integer(q + ("bending",), b.get("bending", ABSENT), default=0)
        dirs = self.bending_directions(q + ("bending_directions",),
                                       b.get("bending_directions", ABSENT), bending)
        rotary = self.choice(q + ("rotary_inertia",), b.get("rotary_inertia", ABSENT),
                             [x.value for x in RotaryInertia], default="none")
        stiff = self.boolean(q + ("geometric_stiffening",), b.get("geometric_stiffening", ABSENT),
                             default=False)
        if None in (boundary, axial, bending, dirs, rotary, stiff):
            return None
        if axial + bending == 0:
            self.err(q, f"expected at least one elastic coordinate (axial or bending > 0), "
                        f"got axial: {axial}, bending: {bending}")
            return None
        if stiff and bending == 0:
            self.err(q + ("geometric_stiffening",), "this shape set has no second-order field to stiffen "
                     "(the axial shortening comes from bending modes): expected bending > 0, got bending: 0")
            return None
        return BeamModes(Boundary(boundary), axial, bending, dirs, RotaryInertia(rotary), stiff)

    def beam_fe(self, q, raw) -> BeamFE | None:
        b = self.mapping(q, raw, BEAM_FE_KEYS, ("segments", "reduction"))
        if b is None:
            return None
        theory = self.choice(q + ("theory",), b.get("theory", ABSENT), [t.value for t in BeamTheory],
                             default="timoshenko")
        kappa = self.qty(q + ("shear_coefficient",), b.get("shear_coefficient", ABSENT), Kind.DIMENSIONLESS,
                         check="positive", default=0.0)
        segments = self.segments(q + ("segments",), b.get("segments", ABSENT))
        if segments is None or theory is None or kappa is None:
            return None
        if theory == "euler_bernoulli" and "shear_coefficient" in b:
            self.err(q + ("shear_coefficient",), "only for theory: timoshenko (an Euler-Bernoulli beam has no shear "
                     "deformation)", key=True)
            return None
        proto = BeamFE(BeamTheory(theory), segments)
        nodes, L = proto.nodes(), proto.length
        disks = self.disks(q + ("disks",), b.get("disks", ABSENT), L)
        supports = self.node_supports(q + ("supports",), b.get("supports", ABSENT), nodes)
        red = self.reduction(q + ("reduction",), b.get("reduction", ABSENT), nodes) if "reduction" in b else None
        if disks is None or supports is None or red is None:
            return None
        if theory == "timoshenko" and not kappa and any(s.section.kind == "general" for s in segments):
            self.err(q + ("shear_coefficient",), "a general section has no shear coefficient of its own: expected "
                     "shear_coefficient (or theory: euler_bernoulli), got none", key=True)
            return None
        spec = BeamFE(BeamTheory(theory), segments, disks=disks, supports=supports, shear_coefficient=kappa, **red)
        if not any(spec.family_counts().values()):
            self.err(q + ("reduction",), "expected at least one coordinate (modes, axial or torsion > 0), got none")
            return None
        return spec

    # ------------------------------------------------------------------ fe_solid
    def fe_solid(self, q, raw) -> FESolid | None:
        b = self.mapping(q, raw, FE_SOLID_KEYS, ("mesh", "reduction"))
        if b is None:
            return None
        element = self.choice(q + ("element",), b.get("element", ABSENT), ["linear", "quadratic"],
                              default="quadratic")
        stiff = self.boolean(q + ("geometric_stiffening",), b.get("geometric_stiffening", ABSENT), default=None)
        if "geometric_stiffening" in b and stiff is None:
            return None
        mesh = self.solid_mesh(q + ("mesh",), b["mesh"]) if "mesh" in b else None
        if mesh is None or element is None:
            return None
        from ..errors import ModelError
        from ..numerics import meshes as fe
        need, avail = fe.build_bytes(mesh.elements, mesh.vertices, element), fe.available_bytes()
        if need > 0.8 * avail:
            self.err(q + ("mesh",), f"expected a mesh this machine can build: {mesh.elements} {element} tetrahedra "
                     f"need about {need / 2**30:.3g} GB and {avail / 2**30:.3g} GB is available; use fewer cells "
                     "(or linear elements)")
            return None
        try:
            skm = fe.build_mesh(mesh)
            problem = fe.mesh_problem(skm)
        except ModelError as exc:
            self.err(q + ("mesh",), str(exc))
            return None
        if problem:
            self.err(q + ("mesh",), problem)
            return None
        nodes = fe.node_positions(skm, element)
        surf_idx = fe.surface_nodes(skm, element)
        surf = nodes[:, surf_idx]
        supports = self.solid_regions(q + ("supports",), b.get("supports", ABSENT), surf, "surface", True)
        red = self.solid_reduction(q + ("reduction",), b.get("reduction", ABSENT), surf) if "reduction" in b else None
        if supports is None or red is None:
            return None
        held = [surf_idx[fe.within(surf, s.at, s.radius)] for s in supports]
        for k, itf in enumerate(red["interfaces"]):
            tied = fe.within(surf, itf.at, itf.radius)
            if fe.tie_rank(surf[:, tied], itf.at) < 6:
                self.err(q + ("reduction", "interfaces", k, "radius"), f"expected a radius that ties at least three "
                         f"surface nodes not in one line to the point (to carry its rotation), got {len(tied)} "
                         f"node{'s' if len(tied) != 1 else ''} within {itf.radius:g} m")
                return None
            for j, h in enumerate(held):
                if np.intersect1d(h, surf_idx[tied]).size:
                    self.err(q + ("reduction", "interfaces", k), f"ties nodes that supports[{j}] holds; expected an "
                             "interface apart from the supports")
                    return None
        if stiff and not supports:
            self.err(q + ("geometric_stiffening",), "expected supports that hold the body (the stress of its reference "
                     "acceleration needs a held body), got none; add supports or set geometric_stiffening: false")
            return None
        spec = FESolid(mesh, element, supports=supports, geometric_stiffening=stiff, **red)
        if not spec.names():
            self.err(q + ("reduction", "modes"), "expected at least one coordinate (modes > 0 or an interface), got none")
            return None
        return spec

    def solid_mesh(self, p, raw) -> SolidMesh | None:
        m = self.mapping(p, raw, ("box", "cylinder", "file"))
        if m is None:
            return None
        if not self.exactly_one(p, m, ("box", "cylinder", "file")):
            return None
        if "file" in m:
            return self.mesh_file(p + ("file",), m["file"])
        if "box" in m:
            q = p + ("box",)
            b = self.mapping(q, m["box"], ("size", "cells"), ("size", "cells"))
            if b is None:
                return None
            size = self.vector(q + ("size",), b.get("size", ABSENT), Kind.LENGTH)
            cells = self.counts(q + ("cells",), b.get("cells", ABSENT), 3)
            if size is None or cells is None:
                return None
            if not (size > 0).all():
                self.err(q + ("size",), f"expected three positive lengths, got {show_value(b['size'])}")
                return None
            L, w, h = (float(x) for x in size)
            return SolidMesh("box", (L, w, h), cells, bounds=((0.0, -w / 2, -h / 2), (L, w / 2, h / 2)),
                             elements=6 * int(np.prod(cells)), vertices=int(np.prod(np.array(cells) + 1)))
        q = p + ("cylinder",)
        keys = ("length", "diameter", "cells_along", "cells_across")
        c = self.mapping(q, m["cylinder"], keys, keys[:2])
        if c is None:
            return None
        L = self.qty(q + ("length",), c.get("length", ABSENT), Kind.LENGTH, check="positive")
        d = self.qty(q + ("diameter",), c.get("diameter", ABSENT), Kind.LENGTH, check="positive")
        na = self.integer(q + ("cells_along",), c.get("cells_along", ABSENT), minimum=1, default=20)
        nc = self.integer(q + ("cells_across",), c.get("cells_across", ABSENT), minimum=1, default=4)
        if None in (L, d, na, nc):
            return None
        return SolidMesh("cylinder", (L, d), (na, nc), bounds=((0.0, -d / 2, -d / 2), (L, d / 2, d / 2)),
                         elements=6 * na * nc * nc, vertices=(na + 1) * (nc + 1) ** 2)

    def counts(self, p, value, n):
        if not (isinstance(value, list) and len(value) == n and all(isinstance(v, int) and not isinstance(v, bool)
                                                                   and 1 <= v <= MAX_COUNT for v in value)):
            self.err(p, f"expected a list of {n} positive integers (at most {MAX_COUNT}), got {show_value(value)}")
            return None
        return tuple(int(v) for v in value)

    def mesh_file(self, p, value) -> SolidMesh | None:
        import hashlib
        import os
        if not isinstance(value, str) or not value:
            self.err(p, f"expected the path of a mesh file, got {show_value(value)}")
            return None
        mark, _ = self.ctx.mark_of(tuple(p))
        base = os.path.dirname(os.path.abspath(mark.file)) if mark is not None and mark.override is None else os.getcwd()
        path = os.path.normpath(os.path.join(base, os.path.expanduser(value)))
        from ..files.inputs import MESH_LIMIT, InputFileError, read_bytes
        try:
            digest = hashlib.sha256(read_bytes(path, "a mesh file", MESH_LIMIT)).hexdigest()
        except InputFileError as exc:
            self.err(p, f"expected a readable mesh file, got {show_value(value)} ({exc}: {show_text(path)})")
            return None
        self.ctx.inputs[path] = digest
        from ..errors import ModelError
        from ..numerics.meshes import build_mesh
        spec = SolidMesh("file", file=path, digest=digest)
        try:
            mesh = build_mesh(spec)
        except ModelError as exc:
            self.err(p, str(exc))
            return None
        lo, hi = mesh.p.min(axis=1), mesh.p.max(axis=1)
        return SolidMesh("file", file=path, digest=digest, bounds=(tuple(map(float, lo)), tuple(map(float, hi))),
                         elements=int(mesh.t.shape[1]), vertices=int(mesh.p.shape[1]))

    def solid_regions(self, p, value, nodes, what, directions):
        value = self.listed(p, value, "{at, radius" + (", directions" if directions else "") + "} mappings")
        if not value:
            return None if value is None else ()
        from ..numerics.meshes import nearest_distance, within
        out = []
        for i, item in enumerate(value):
            keys = ("at", "radius", "directions") if directions else ("at", "radius")
            m = self.mapping(p + (i,), item, keys, ("at", "radius"))
            if m is None:
                return None
            at = self.vector(p + (i, "at"), m.get("at", ABSENT), Kind.LENGTH)
            r = self.qty(p + (i, "radius"), m.get("radius", ABSENT), Kind.LENGTH, check="positive")
            dirs = list(SOLID_DIRECTIONS)
            if directions:
                dirs = m.get("directions", dirs)
                if not (isinstance(dirs, list) and dirs and all(isinstance(d, str) and d in SOLID_DIRECTIONS
                                                                for d in dirs) and len(set(dirs)) == len(dirs)):
                    self.err(p + (i, "directions"), f"expected a list of distinct directions from "
                             f"[{', '.join(SOLID_DIRECTIONS)}], got {show_value(dirs)}")
                    return None
            if at is None or r is None:
                return None
            if not len(within(nodes, at, r)):
                self.err(p + (i, "radius"), f"expected a radius that catches a node of the mesh, got "
                         f"{show_value(m['radius'])} (the nearest {what} node is {nearest_distance(nodes, at):.4g} m "
                         "from the point)")
                return None
            out.append(SolidRegion(tuple(float(x) for x in at), r, tuple(d for d in SOLID_DIRECTIONS if d in dirs)))
        return tuple(out)

    def solid_reduction(self, p, raw, surface):
        m = self.mapping(p, raw, ("method", "modes", "interfaces"), ("method",))
        if m is None:
            return None
        method = self.choice(p + ("method",), m.get("method", ABSENT), [r.value for r in Reduction])
        modes = self.integer(p + ("modes",), m.get("modes", ABSENT), default=8)
        if method is None or modes is None:
            return None
        if method == "craig_bampton" and not m.get("interfaces"):
            self.err(p + ("interfaces",), "expected a list of {at, radius} interface points (Craig-Bampton), got "
                     + (show_value(m["interfaces"]) if "interfaces" in m else "none"))
            return None
        itf = self.solid_regions(p + ("interfaces",), m.get("interfaces", ABSENT), surface, "surface", False)
        if itf is None:
            return None
        return {"method": Reduction(method), "modes": modes, "interfaces": itf}

    def segments(self, p, value):
        if not (isinstance(value, list) and value):
            self.err(p, f"expected a list of {{length, section, elements}} mappings along x, got {show_value(value)}")
            return None
        out = []
        for i, item in enumerate(value):
            m = self.mapping(p + (i,), item, ("length", "section", "elements"), ("length", "section"))
            if m is None:
                return None
            length = self.qty(p + (i, "length"), m.get("length", ABSENT), Kind.LENGTH, check="positive")
            sec = self.section(p + (i, "section"), m["section"]) if "section" in m else None
            n = self.integer(p + (i, "elements"), m.get("elements", ABSENT), minimum=1, default=1)
            if length is None or sec is None or n is None:
                return None
            if any(sec.offset):
                self.err(p + (i, "section", "offset"), "expected a section centred on the shaft axis (beam_fe), "
                         f"got an offset {show_value(list(sec.offset))}")
                return None
            out.append(BeamSegment(length, sec, n))
        return tuple(out)

    def disks(self, p, value, L):
        value = self.listed(p, value, "{at, mass, polar_inertia, diametral_inertia} mappings")
        if not value:
            return None if value is None else ()
        out = []
        for i, item in enumerate(value):
            keys = ("at", "mass", "polar_inertia", "diametral_inertia", "offset")
            m = self.mapping(p + (i,), item, keys, keys[:4])
            if m is None:
                return None
            at = self.qty(p + (i, "at"), m.get("at", ABSENT), Kind.LENGTH)
            mass = self.qty(p + (i, "mass"), m.get("mass", ABSENT), Kind.MASS, check="positive")
            ip = self.qty(p + (i, "polar_inertia"), m.get("polar_inertia", ABSENT), Kind.INERTIA, check="positive")
            idm = self.qty(p + (i, "diametral_inertia"), m.get("diametral_inertia", ABSENT), Kind.INERTIA,
                           check="positive")
            off = self.vector(p + (i, "offset"), m.get("offset", ABSENT), Kind.LENGTH, n=2, default=np.zeros(2))
            if None in (at, mass, ip, idm) or off is None:
                return None
            if not -1e-9 * L <= at <= L * (1 + 1e-9):
                self.err(p + (i, "at"), f"expected a position on the shaft (0 to {L:g} m), got {show_value(m['at'])}")
                return None
            if idm < 0.5 * ip * (1 - 1e-9):
                self.err(p + (i, "diametral_inertia"), "expected at least half the polar inertia "
                         f"({0.5 * ip:g} kg m^2: a thin disk), got {show_value(m['diametral_inertia'])}")
                return None
            out.append(RigidDisk(min(max(at, 0.0), L), mass, ip, idm, (float(off[0]), float(off[1]))))
        return tuple(out)

    def node(self, p, value, nodes, what):
        """A node position (m) at path p, or None (reported) if it is not one."""
        x = self.qty(p, value, Kind.LENGTH)
        if x is None:
            return None
        k = int(np.argmin(np.abs(nodes - x)))
        if abs(nodes[k] - x) > 1e-9 * nodes[-1]:
            j = int(np.clip(np.searchsorted(nodes, x), 1, len(nodes) - 1))
            near = f"{nodes[j - 1]:g} and {nodes[j]:g} m" if nodes[0] < x < nodes[-1] else f"0 to {nodes[-1]:g} m"
            self.err(p, f"expected {what} at a node of the elements (nearest: {near}), got {show_value(value)}")
            return None
        return float(nodes[k])

    def node_supports(self, p, value, nodes):
        value = self.listed(p, value, "{at, directions} mappings")
        if not value:
            return None if value is None else ()
        out = []
        for i, item in enumerate(value):
            m = self.mapping(p + (i,), item, ("at", "directions"), ("at",))
            if m is None:
                return None
            at = self.node(p + (i, "at"), m.get("at", ABSENT), nodes, "a support") if "at" in m else None
            dirs = m.get("directions", list(FE_DIRECTIONS))
            if not (isinstance(dirs, list) and dirs and all(isinstance(d, str) and d in FE_DIRECTIONS for d in dirs)
                    and len(set(dirs)) == len(dirs)):
                self.err(p + (i, "directions"), f"expected a list of distinct directions from "
                         f"[{', '.join(FE_DIRECTIONS)}], got {show_value(dirs)}")
                return None
            if at is None:
                return None
            out.append(NodeSupport(at, tuple(d for d in FE_DIRECTIONS if d in dirs)))
        return tuple(out)

    def reduction(self, p, raw, nodes):
        m = self.mapping(p, raw, ("method", "modes", "axial", "torsion", "interfaces"), ("method", "modes"))
        if m is None:
            return None
        method = self.choice(p + ("method",), m.get("method", ABSENT), [r.value for r in Reduction])
        counts = {k: self.integer(p + (k,), m.get(k, ABSENT), default=0) for k in ("modes", "axial", "torsion")}
        if method is None or None in counts.values():
            return None
        interfaces = ()
        if method == "craig_bampton":
            v = m.get("interfaces", ABSENT)
            if not (isinstance(v, list) and v):
                self.err(p + ("interfaces",), f"expected a list of node positions along x (Craig-Bampton), got "
                                              f"{show_value(v) if v is not ABSENT else 'none'}")
                return None
            xs = [self.node(p + ("interfaces", i), x, nodes, "an interface") for i, x in enumerate(v)]
            if None in xs:
                return None
            if len(set(xs)) != len(xs):
                self.err(p + ("interfaces",), f"expected distinct nodes, got {show_value(v)}")
                return None
            interfaces = tuple(sorted(xs))
        elif "interfaces" in m:
            self.err(p + ("interfaces",), "only for method: craig_bampton", key=True)
            return None
        return {"method": Reduction(method), "interfaces": interfaces, **counts}

    def damping(self, p, raw) -> Damping | None:
        m = self.mapping(p, raw, ("external", "internal"))
        if m is None:
            return None
        ratios = {}
        for k in ("external", "internal"):
            if k not in m:
                ratios[k] = 0.0
                continue
            r = self.mapping(p + (k,), m[k], ("ratio",), ("ratio",))
            if r is None:
                return None
            x = self.qty(p + (k, "ratio"), r.get("ratio", ABSENT), Kind.DIMENSIONLESS, check="nonnegative")
            if x is None:
                return None
            ratios[k] = x
        return Damping(ratios["external"], ratios["internal"])

    def point_masses(self, p, value):
        value = self.listed(p, value, "{mass, position} mappings")
        if not value:
            return None if value is None else ()
        out = []
        for i, item in enumerate(value):
            m = self.mapping(p + (i,), item, ("mass", "position"), ("mass", "position"))
            if m is None:
                return None
            mass = self.qty(p + (i, "mass"), m.get("mass", ABSENT), Kind.MASS, check="positive")
            pos = self.vector(p + (i, "position"), m.get("position", ABSENT), Kind.LENGTH)
            if mass is None or pos is None:
                return None
            out.append(PointMass(mass, pos))
        return tuple(out)

    def bending_directions(self, p, value, bending):
        if value is ABSENT:
            return ("y", "z")
        ok = (isinstance(value, list) and all(isinstance(v, str) and v in ("y", "z")
                                              for v in value)
              and len(set(value)) == len(value))
        if not ok:
            self.err(p, f"expected a list of distinct directions from [y, z], "
                        f"got {show_value(value)}")
            return None
        if not value and bending and bending > 0:
            self.err(p, f"expected at least one of y, z (bending is {bending}), got '[]'")
            return None
        return tuple(d for d in ("y", "z") if d in value)

    def rigid_inertia(self, p, m) -> RigidInertia | None:
        mass = self.qty(p + ("mass",), m.get("mass", ABSENT), Kind.MASS, check="positive")
        com = self.vector(p + ("com",), m.get("com", ABSENT), Kind.LENGTH, default=np.zeros(3))
        inertia = self.inertia_tensor(p + ("inertia",), m["inertia"]) if "inertia" in m else None
        if mass is None or com is None or inertia is None:
            return None
        return RigidInertia(mass, com, inertia)

    def inertia_tensor(self, p, value):
        if not (isinstance(value, list) and len(value) == 3):
            self.err(p, f"expected a 3x3 inertia matrix or 3 principal moments (kg m^2, "
                        f"e.g. [0.01, 0.02, 0.02]), got {show_value(value)}")
            return None
        inertia = self.matrix3(p, value, Kind.INERTIA)
        if inertia is None:
            return None
        scale = float(np.max(np.abs(inertia))) or 1.0
        tol = 1e-9 * scale
        if np.max(np.abs(inertia - inertia.T)) > tol:
            self.err(p, f"expected a symmetric inertia matrix, got {show_value(value)}")
            return None
        principal = np.linalg.eigvalsh(inertia)
        if principal[0] < -tol:
            self.err(p, f"expected a positive semidefinite inertia matrix, got principal "
                        f"moments {np.array2string(principal, precision=6)}")
            return None
        if principal[2] > principal[0] + principal[1] + tol:
            self.err(p, f"expected principal moments satisfying the triangle inequality "
                        f"(I3 <= I1 + I2), got {np.array2string(principal, precision=6)}")
            return None
        return inertia
