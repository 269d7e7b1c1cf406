#!/usr/bin/env python3
"""Writes Cairn's default robot models (run once; the outputs are committed).

Frame of every model: metres, x forward, y left, z up, origin on the ground under the
robot's centre of rotation - the pose (x, y, theta) of a robot places this origin.
  wheeled_indoor.obj  - a small two-wheeled indoor robot with a caster and a laser on top (TOM3D-like)
  tracked_outdoor.ply - a tracked outdoor robot with a sensor head (MERLIN-like)
"""
import math
import os


class Mesh:
    def __init__(self):
        self.v = []
        self.f = []

    def quad(self, a, b, c, d):
        i = len(self.v)
        self.v += [a, b, c, d]
        self.f += [(i, i + 1, i + 2), (i, i + 2, i + 3)]

    def box(self, cx, cy, cz, sx, sy, sz):
        x0, x1 = cx - sx / 2, cx + sx / 2
        y0, y1 = cy - sy / 2, cy + sy / 2
        z0, z1 = cz - sz / 2, cz + sz / 2
        self.quad((x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1))  # top
        self.quad((x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0))  # bottom
        self.quad((x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1))  # front
        self.quad((x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0))  # back
        self.quad((x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0))  # left
        self.quad((x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1))  # right

    def cylinder(self, c, r, h, axis, n=16):
        """Closed cylinder centred at c, along axis 'y' (wheels) or 'z' (sensors)."""
        def p(angle, t):
            u, w = r * math.cos(angle), r * math.sin(angle)
            if axis == 'y':
                return (c[0] + u, c[1] + t, c[2] + w)
            return (c[0] + u, c[1] + w, c[2] + t)
        lo, hi = -h / 2, h / 2
        for k in range(n):
            a0, a1 = 2 * math.pi * k / n, 2 * math.pi * (k + 1) / n
            if axis == 'y':  # the side, then the caps at -y and +y
                self.quad(p(a0, lo), p(a0, hi), p(a1, hi), p(a1, lo))
                self.tri(p(a0, hi), c_(c, axis, hi), p(a1, hi))
                self.tri(p(a1, lo), c_(c, axis, lo), p(a0, lo))
            else:
                self.quad(p(a0, lo), p(a1, lo), p(a1, hi), p(a0, hi))
                self.tri(p(a0, hi), p(a1, hi), c_(c, axis, hi))
                self.tri(p(a1, lo), p(a0, lo), c_(c, axis, lo))

    def tri(self, a, b, c):
        i = len(self.v)
        self.v += [a, b, c]
        self.f.append((i, i + 1, i + 2))


def c_(c, axis, t):
    return (c[0], c[1] + t, c[2]) if axis == 'y' else (c[0], c[1], c[2] + t)


def wheeled():
    m = Mesh()
    m.box(0.0, 0.0, 0.17, 0.44, 0.34, 0.20)            # body
    m.box(-0.04, 0.0, 0.30, 0.30, 0.26, 0.06)          # top deck
    for side in (+1, -1):                             # drive wheels
        m.cylinder((0.0, side * 0.20, 0.09), 0.09, 0.05, 'y')
    m.cylinder((-0.18, 0.0, 0.035), 0.035, 0.04, 'y', 10)  # caster
    m.cylinder((0.14, 0.0, 0.37), 0.045, 0.08, 'z')    # laser scanner
    m.box(-0.12, 0.0, 0.45, 0.03, 0.03, 0.24)          # antenna mast
    return m


def tracked():
    m = Mesh()
    m.box(0.0, 0.0, 0.26, 0.78, 0.46, 0.22)            # hull
    for side in (+1, -1):                             # tracks with sprockets
        m.box(0.0, side * 0.30, 0.11, 0.80, 0.14, 0.22)
        for x in (-0.40, 0.40):
            m.cylinder((x, side * 0.30, 0.11), 0.11, 0.14, 'y')
    m.box(0.10, 0.0, 0.44, 0.06, 0.06, 0.14)           # mast
    m.box(0.10, 0.0, 0.54, 0.16, 0.24, 0.08)           # sensor head
    m.cylinder((0.30, 0.0, 0.41), 0.05, 0.08, 'z')     # front laser
    return m


def write_obj(path, m, comment):
    with open(path, 'w') as out:
        out.write('# %s\n' % comment)
        for v in m.v:
            out.write('v %.4f %.4f %.4f\n' % v)
        for f in m.f:
            out.write('f %d %d %d\n' % (f[0] + 1, f[1] + 1, f[2] + 1))


def write_ply(path, m, comment):
    with open(path, 'w') as out:
        out.write('ply\nformat ascii 1.0\ncomment %s\n' % comment)
        out.write('element vertex %d\nproperty float x\nproperty float y\nproperty float z\n' % len(m.v))
        out.write('element face %d\nproperty list uchar int vertex_indices\nend_header\n' % len(m.f))
        for v in m.v:
            out.write('%.4f %.4f %.4f\n' % v)
        for f in m.f:
            out.write('3 %d %d %d\n' % f)


if __name__ == '__main__':
    here = os.path.dirname(os.path.abspath(__file__))
    write_obj(os.path.join(here, 'wheeled_indoor.obj'), wheeled(),
              'Cairn default wheeled indoor robot; metres, x forward, z up, origin on the ground')
    write_ply(os.path.join(here, 'tracked_outdoor.ply'), tracked(),
              'Cairn default tracked outdoor robot; metres, x forward, z up, origin on the ground')
