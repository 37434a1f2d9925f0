"""Writes the small Gmsh 4.1 test meshes of tests/gmsh_import.rs (run from this folder):

    python3 -m venv venv && venv/bin/pip install gmsh && venv/bin/python make_meshes.py

box_bar_tet10.msh: 0.2 x 0.02 x 0.02 m box bar along x (x from 0 to 0.2, centred on the
x axis), unstructured 10-node tetrahedra of size 0.02 m. box_bar_hex20.msh: the same bar,
transfinite 10 x 1 x 1 hexahedra, second order incomplete (20-node). Physical surfaces end0
(x = 0), end1 (x = 0.2), lateral (the four sides); physical volume bar.
"""
import gmsh

L, W, H = 0.2, 0.02, 0.02


def bar(name, hexa):
    gmsh.model.add(name)
    v = gmsh.model.occ.addBox(0, -W / 2, -H / 2, L, W, H)
    gmsh.model.occ.synchronize()
    surfaces = [t for _, t in gmsh.model.getEntities(2)]
    end0, end1, lateral = [], [], []
    for s in surfaces:
        x, _, _ = gmsh.model.occ.getCenterOfMass(2, s)
        (end0 if abs(x) < 1e-9 else end1 if abs(x - L) < 1e-9 else lateral).append(s)
    gmsh.model.addPhysicalGroup(2, end0, name="end0")
    gmsh.model.addPhysicalGroup(2, end1, name="end1")
    gmsh.model.addPhysicalGroup(2, lateral, name="lateral")
    gmsh.model.addPhysicalGroup(3, [v], name="bar")
    if hexa:
        for _, c in gmsh.model.getEntities(1):
            xmin, _, _, xmax, _, _ = gmsh.model.getBoundingBox(1, c)
            gmsh.model.mesh.setTransfiniteCurve(c, 11 if xmax - xmin > 0.1 else 2)
        for s in surfaces:
            gmsh.model.mesh.setTransfiniteSurface(s)
            gmsh.model.mesh.setRecombine(2, s)
        gmsh.model.mesh.setTransfiniteVolume(v)
        gmsh.option.setNumber("Mesh.SecondOrderIncomplete", 1)
    else:
        gmsh.option.setNumber("Mesh.MeshSizeMin", 0.02)
        gmsh.option.setNumber("Mesh.MeshSizeMax", 0.02)
    gmsh.model.mesh.generate(3)
    gmsh.model.mesh.setOrder(2)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.Binary", 0)
    gmsh.write(name + ".msh")


gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
bar("box_bar_tet10", hexa=False)
bar("box_bar_hex20", hexa=True)
gmsh.finalize()
