#!/usr/bin/env python3
"""Regenerate the import test assets in tests/data/ (python3 stdlib + assimp).

    python3 tests/data/make_test_data.py

Text formats are written directly by this script; the binary STL, binary PLY
and 3DS files are converted from them with the assimp command-line tool
(`assimp export`).  Output is deterministic.  The expected geometry of every
file is documented in tests/data/README.md.
"""
import base64
import hashlib
import json
import math
import os
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

# ----------------------------------------------------------------- the box --
# Axis-aligned box 100 x 200 x 300 mm, one corner at the origin.
SIZE = (100.0, 200.0, 300.0)
BOX_V = [(0, 0, 0), (100, 0, 0), (100, 200, 0), (0, 200, 0),
         (0, 0, 300), (100, 0, 300), (100, 200, 300), (0, 200, 300)]
# six quads, counter-clockwise seen from outside (outward normals)
BOX_QUADS = [
    (0, 3, 2, 1),   # bottom  z = 0    normal -Z
    (4, 5, 6, 7),   # top     z = 300  normal +Z
    (0, 1, 5, 4),   # front   y = 0    normal -Y
    (2, 3, 7, 6),   # back    y = 200  normal +Y
    (0, 4, 7, 3),   # left    x = 0    normal -X
    (1, 2, 6, 5),   # right   x = 100  normal +X
]
BOX_TRIS = [t for (a, b, c, d) in BOX_QUADS for t in ((a, b, c), (a, c, d))]

# unit cube (1 m, corner at the origin) for hierarchy.gltf
CUBE_V = [tuple(c / s for c, s in zip(v, SIZE)) for v in BOX_V]


def fmt(x):
    """Shortest clean text for a coordinate (100.0 -> '100')."""
    if isinstance(x, float) and (math.isnan(x) or math.isinf(x)):
        return repr(x)
    return ('%.9g' % x)


def normal(tri, verts):
    a, b, c = (verts[i] for i in tri)
    u = [b[k] - a[k] for k in range(3)]
    w = [c[k] - a[k] for k in range(3)]
    n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
    ln = math.sqrt(sum(x * x for x in n))
    return [x / ln + 0.0 for x in n]


def write(name, text, mode='w'):
    path = os.path.join(HERE, name)
    if mode == 'w':
        with open(path, 'w', newline='\n') as f:
            f.write(text)
    else:
        with open(path, 'wb') as f:
            f.write(text)


def assimp_export(src, dst, fmt_id, *flags):
    out = os.path.join(HERE, dst)
    if os.path.exists(out):
        os.remove(out)
    res = subprocess.run(['assimp', 'export', os.path.join(HERE, src), out,
                          '-f' + fmt_id] + list(flags),
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    if res.returncode != 0 or not os.path.getsize(out):
        sys.stderr.write(res.stdout.decode(errors='replace'))
        raise SystemExit('assimp export %s -> %s failed' % (src, dst))


# ------------------------------------------------------------- box formats --
def box_ascii_stl():
    lines = ['solid box']
    for t in BOX_TRIS:
        lines.append('  facet normal %s' % ' '.join(fmt(c) for c in normal(t, BOX_V)))
        lines.append('    outer loop')
        for i in t:
            lines.append('      vertex %s' % ' '.join(fmt(float(c)) for c in BOX_V[i]))
        lines.append('    endloop')
        lines.append('  endfacet')
    lines.append('endsolid box')
    write('box_ascii.stl', '\n'.join(lines) + '\n')


def box_obj():
    out = ['# Artisan import test: box 100 x 200 x 300 mm, corner at the origin.',
           '# 8 vertices, 6 quad faces (-> 12 triangles), outward winding.',
           'o box']
    out += ['v %s' % ' '.join(fmt(float(c)) for c in v) for v in BOX_V]
    out += ['f %s' % ' '.join(str(i + 1) for i in q) for q in BOX_QUADS]
    write('box.obj', '\n'.join(out) + '\n')


def ply_header(nv, nf, comment, extra=()):
    h = ['ply', 'format ascii 1.0', 'comment ' + comment]
    h += list(extra)
    h += ['element vertex %d' % nv, 'property float x', 'property float y',
          'property float z']
    if nf is not None:
        h += ['element face %d' % nf, 'property list uchar int vertex_indices']
    h.append('end_header')
    return h


def box_ply():
    out = ply_header(8, 12, 'Artisan import test: box 100 x 200 x 300 mm (12 triangles)')
    out += [' '.join(fmt(float(c)) for c in v) for v in BOX_V]
    out += ['3 %d %d %d' % t for t in BOX_TRIS]
    write('box.ply', '\n'.join(out) + '\n')


def box_off():
    out = ['OFF', '8 6 0']
    out += [' '.join(fmt(float(c)) for c in v) for v in BOX_V]
    out += ['4 %d %d %d %d' % q for q in BOX_QUADS]
    write('box.off', '\n'.join(out) + '\n')


def gltf_doc(verts, tris, nodes, scene_nodes, comment):
    pos = b''.join(struct.pack('<3f', *v) for v in verts)
    idx = b''.join(struct.pack('<3H', *t) for t in tris)
    buf = pos + idx
    lo = [min(struct.unpack('<f', struct.pack('<f', v[k]))[0] for v in verts) for k in range(3)]
    hi = [max(struct.unpack('<f', struct.pack('<f', v[k]))[0] for v in verts) for k in range(3)]
    doc = {
        'asset': {'version': '2.0', 'generator': 'Artisan tests/data/make_test_data.py',
                  'extras': {'comment': comment}},
        'scene': 0,
        'scenes': [{'nodes': scene_nodes}],
        'nodes': nodes,
        'meshes': [{'name': 'box', 'primitives': [
            {'attributes': {'POSITION': 0}, 'indices': 1, 'mode': 4}]}],
        'accessors': [
            {'bufferView': 0, 'componentType': 5126, 'count': len(verts),
             'type': 'VEC3', 'min': lo, 'max': hi},
            {'bufferView': 1, 'componentType': 5123, 'count': 3 * len(tris),
             'type': 'SCALAR'}],
        'bufferViews': [
            {'buffer': 0, 'byteOffset': 0, 'byteLength': len(pos), 'target': 34962},
            {'buffer': 0, 'byteOffset': len(pos), 'byteLength': len(idx), 'target': 34963}],
        'buffers': [{'byteLength': len(buf),
                     'uri': 'data:application/octet-stream;base64,' +
                            base64.b64encode(buf).decode('ascii')}],
    }
    return json.dumps(doc, indent=2) + '\n'


def box_gltf():
    verts = [tuple(c / 1000.0 for c in v) for v in BOX_V]   # metres
    write('box.gltf', gltf_doc(
        verts, BOX_TRIS, [{'name': 'box', 'mesh': 0}], [0],
        'box 0.1 x 0.2 x 0.3 m (100 x 200 x 300 mm), corner at the origin'))


def hierarchy_gltf():
    nodes = [
        {'name': 'root', 'translation': [0.0, 0.0, 1.0], 'children': [1, 2]},
        {'name': 'childA', 'mesh': 0, 'translation': [2.0, 0.0, 0.0]},
        {'name': 'childB', 'mesh': 0, 'translation': [0.0, 3.0, 0.0],
         'scale': [0.5, 0.5, 0.5]},
    ]
    text = gltf_doc(CUBE_V, BOX_TRIS, nodes, [0],
                    'unit cube (1 m, corner at origin) instanced by two child '
                    'nodes of a translated root; flattened bbox [0,3]x[0,3.5]x[1,2] m')
    doc = json.loads(text)
    doc['meshes'][0]['name'] = 'unit_cube'
    write('hierarchy.gltf', json.dumps(doc, indent=2) + '\n')


def collada(verts, unit_name, meter, up_axis, comment, fname):
    floats = ' '.join(fmt(float(c)) for v in verts for c in v)
    p = ' '.join(str(i) for t in BOX_TRIS for i in t)
    text = '''<?xml version="1.0" encoding="utf-8"?>
<!-- {comment} -->
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <contributor>
      <authoring_tool>Artisan tests/data/make_test_data.py</authoring_tool>
    </contributor>
    <created>2000-01-01T00:00:00</created>
    <modified>2000-01-01T00:00:00</modified>
    <unit name="{unit_name}" meter="{meter}"/>
    <up_axis>{up_axis}</up_axis>
  </asset>
  <library_geometries>
    <geometry id="box-mesh" name="box">
      <mesh>
        <source id="box-positions">
          <float_array id="box-positions-array" count="{nfloat}">{floats}</float_array>
          <technique_common>
            <accessor source="#box-positions-array" count="{nv}" stride="3">
              <param name="X" type="float"/>
              <param name="Y" type="float"/>
              <param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="box-vertices">
          <input semantic="POSITION" source="#box-positions"/>
        </vertices>
        <triangles count="{nt}">
          <input semantic="VERTEX" source="#box-vertices" offset="0"/>
          <p>{p}</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene" name="Scene">
      <node id="box" name="box" type="NODE">
        <instance_geometry url="#box-mesh"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene>
    <instance_visual_scene url="#Scene"/>
  </scene>
</COLLADA>
'''.format(comment=comment, unit_name=unit_name, meter=meter, up_axis=up_axis,
           nfloat=3 * len(verts), floats=floats, nv=len(verts), nt=len(BOX_TRIS), p=p)
    write(fname, text)


def box_dae():
    collada(BOX_V, 'millimeter', '0.001', 'Y_UP',
            'box 100 x 200 x 300 mm, coordinates in millimetres', 'box_mm.dae')
    collada([tuple(c / 25.4 for c in v) for v in BOX_V], 'inch', '0.0254', 'Y_UP',
            'box 100 x 200 x 300 mm, coordinates in inches', 'box_in.dae')
    collada(BOX_V, 'millimeter', '0.001', 'Z_UP',
            'box 100 x 200 x 300 mm, coordinates in millimetres, Z_UP', 'box_zup_mm.dae')


# ------------------------------------------------------------ cleaning test --
def dirty_obj():
    # vertices 1..8: the box corners; 9: duplicate of vertex 2 (100,0,0);
    # 10: midpoint of the edge 1-2 (50,0,0), used only by the zero-area face
    verts = BOX_V + [(100, 0, 0), (50, 0, 0)]
    faces = [list(t) for t in BOX_TRIS]           # 12 box triangles (0-based)
    # the two triangles of the right face (x = 100) use the duplicate vertex
    # 9 instead of vertex 2 -> seam that only welding removes
    for f in faces[10:12]:
        for k in range(3):
            if f[k] == 1:
                f[k] = 8
    lines = [
        '# Artisan cleaning test: box 100 x 200 x 300 mm with defects.',
        '# 10 v lines, 15 f lines (all triangles). Defects:',
        '#  - vertex 9 duplicates the coordinates of vertex 2 (100 0 0) and is',
        '#    used by the two right-face (x = 100) triangles instead of vertex 2',
        '#  - face 13 repeats face 1 exactly (same indices, same order)',
        '#  - face 14 is degenerate: vertex index 1 repeated (1 1 2)',
        '#  - face 15 has zero area: three distinct collinear vertices 1 10 2',
        '#    (vertex 10 = (50 0 0) lies on the edge between vertices 1 and 2)',
        'o dirty_box',
    ]
    lines += ['v %s' % ' '.join(fmt(float(c)) for c in v) for v in verts]
    lines += ['f %d %d %d' % tuple(i + 1 for i in f) for f in faces]
    lines.append('f %d %d %d' % tuple(i + 1 for i in faces[0]))   # duplicate face
    lines.append('f 1 1 2')                                        # degenerate
    lines.append('f 1 10 2')                                       # zero area
    write('dirty.obj', '\n'.join(lines) + '\n')


# --------------------------------------------------------------- bad inputs --
def bad_inputs():
    write('empty.stl', b'', 'wb')

    # binary STL header claiming 12 triangles, but only 3 present
    header = b'Artisan truncated binary STL: header says 12 triangles, 3 present'
    header = header.ljust(80, b' ')
    body = b''
    for t in BOX_TRIS[:3]:
        body += struct.pack('<3f', *normal(t, BOX_V))
        for i in t:
            body += struct.pack('<3f', *BOX_V[i])
        body += struct.pack('<H', 0)
    write('truncated_binary.stl', header + struct.pack('<I', 12) + body, 'wb')

    # box with one NaN coordinate
    lines = ['# Artisan import test: box 100 x 200 x 300 mm, but vertex 7 has a NaN y.',
             'o nan_box']
    for k, v in enumerate(BOX_V):
        c = [fmt(float(x)) for x in v]
        if k == 6:
            c[1] = 'nan'
        lines.append('v ' + ' '.join(c))
    lines += ['f %s' % ' '.join(str(i + 1) for i in q) for q in BOX_QUADS]
    write('nan.obj', '\n'.join(lines) + '\n')

    # ASCII PLY box with one infinite coordinate
    out = ply_header(8, 12, 'Artisan import test: box, vertex 6 (0-based) has z = inf')
    for k, v in enumerate(BOX_V):
        c = [fmt(float(x)) for x in v]
        if k == 6:
            c[2] = 'inf'
        out.append(' '.join(c))
    out += ['3 %d %d %d' % t for t in BOX_TRIS]
    write('inf.ply', '\n'.join(out) + '\n')

    # OBJ with vertices and a polyline only
    lines = ['# Artisan import test: 4 vertices and one polyline, no faces.',
             'o polyline']
    lines += ['v %s' % ' '.join(fmt(float(c)) for c in v) for v in BOX_V[:4]]
    lines.append('l 1 2 3 4 1')
    write('no_triangles.obj', '\n'.join(lines) + '\n')

    # PLY point cloud (vertex element only, no face element)
    out = ply_header(8, None, 'Artisan import test: the 8 box corners as points, no faces')
    out += [' '.join(fmt(float(c)) for c in v) for v in BOX_V]
    write('points_only.ply', '\n'.join(out) + '\n')

    # 512 deterministic random-looking bytes
    data = b''
    k = 0
    while len(data) < 512:
        data += hashlib.sha256(b'artisan-unknown-format-%d' % k).digest()
        k += 1
    write('unknown_format.xyzw', data[:512], 'wb')

    # text that is not STL (neither ASCII "solid ..." nor a valid binary size)
    write('garbage.stl',
          'This is not an STL file.\n'
          'It is plain text that happens to have the .stl extension, used to\n'
          'check that the importer rejects it with a clear error instead of\n'
          'reading the first 84 bytes as a binary STL header and count.\n')


def main():
    box_ascii_stl()
    box_obj()
    box_ply()
    box_off()
    box_gltf()
    box_dae()
    hierarchy_gltf()
    dirty_obj()
    bad_inputs()
    # binary formats through assimp
    assimp_export('box_ascii.stl', 'box_binary.stl', 'stlb')
    assimp_export('box.ply', 'box_binary.ply', 'plyb')
    assimp_export('box.off', 'box.3ds', '3ds', '-tri')


if __name__ == '__main__':
    main()
