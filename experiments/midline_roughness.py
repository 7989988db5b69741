#!/usr/bin/env python3
"""How much rougher F's heads are along the centre line than elsewhere (issue 18), from OBJ files alone.

For every vertex of the head between the chin and the crown (template -6 < y < 10.5 cm) its bend (its unit normal,
angle-weighted, minus the mean of its neighbours' normals) on a generated head is compared with the template's; the
median length of that difference over the two centre columns (template x = 0, front and back) is divided by the median over the other
columns. 1 means the centre line is as smooth as the rest; the data's own subjects give about 1. Also the crown's:
the same difference at the built-in head's crown vertex (its last), divided by the median over the other columns (a
spike there gives far more than 1). With --parts PARTS.txt (a scan set's template/parts.txt, one part name a vertex)
also the parts' seams: the same median over the vertices with a neighbour in another part, divided by the median
over the others (a part-based decoder that does not blend its parts gives more than 1 there).
Usage: experiments/midline_roughness.py [--parts PARTS.txt] TEMPLATE.obj HEAD.obj [HEAD.obj ...]
(stdlib only; prints one JSON line)
"""
import json
import math
import statistics
import sys


def load_obj(path):
    positions, faces = [], []
    with open(path) as f:
        for line in f:
            if line.startswith('v '):
                positions.append(tuple(float(t) for t in line.split()[1:4]))
            elif line.startswith('f '):
                faces.append(tuple(int(t.split('/')[0]) - 1 for t in line.split()[1:4]))
    return positions, faces


def unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v] if n > 0 else v


def main(argv):
    parts = None
    if len(argv) > 2 and argv[1] == '--parts':
        with open(argv[2]) as f:
            parts = [line.strip() for line in f]
        argv = argv[:1] + argv[3:]
    if len(argv) < 3:
        sys.exit(__doc__)
    template, faces = load_obj(argv[1])
    if parts is not None and len(parts) != len(template):
        sys.exit(f'--parts: {len(parts)} names, the template {argv[1]} has {len(template)} vertices')
    neighbours = [set() for _ in template]
    for a, b, c in faces:
        neighbours[a] |= {b, c}
        neighbours[b] |= {a, c}
        neighbours[c] |= {a, b}

    def normals(pos):
        # Angle-weighted vertex normals (as the renderer shades): the same for any split of a quad, to first order.
        vn = [[0.0, 0.0, 0.0] for _ in pos]
        for f in faces:
            p = [pos[i] for i in f]
            e1 = [p[1][k] - p[0][k] for k in range(3)]
            e2 = [p[2][k] - p[0][k] for k in range(3)]
            n = unit([e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]])
            for c in range(3):
                a = unit([p[(c + 1) % 3][k] - p[c][k] for k in range(3)])
                b = unit([p[(c + 2) % 3][k] - p[c][k] for k in range(3)])
                angle = math.acos(max(-1.0, min(1.0, sum(a[k] * b[k] for k in range(3)))))
                for k in range(3):
                    vn[f[c]][k] += angle * n[k]
        return [unit(v) for v in vn]

    def bend(vn, i):
        # A vertex's normal against its neighbours' mean: how sharply the surface bends there.
        nb = neighbours[i]
        return [vn[i][k] - sum(vn[j][k] for j in nb) / len(nb) for k in range(3)]

    nt = normals(template)
    region = [i for i, p in enumerate(template) if -6 < p[1] < 10.5]
    crown = len(template) - 1  # the built-in head's crown vertex
    seam = [parts is not None and any(parts[j] != parts[i] for j in neighbours[i]) for i in range(len(template))]
    ratios, crown_ratios, centre_all, other_all, seam_all, inner_all = [], [], [], [], [], []
    for head in argv[2:]:
        pos, _ = load_obj(head)
        if len(pos) != len(template):
            sys.exit(f'{head}: {len(pos)} vertices, the template {argv[1]} has {len(template)}')
        centre, other = [], []
        ng = normals(pos)
        for i in region:
            lt, lg = bend(nt, i), bend(ng, i)
            d = math.sqrt(sum((lg[k] - lt[k]) ** 2 for k in range(3)))
            (centre if abs(template[i][0]) < 1e-4 else other).append(d)
            (seam_all if seam[i] else inner_all).append(d)
        ratios.append(statistics.median(centre) / statistics.median(other))
        lt, lg = bend(nt, crown), bend(ng, crown)
        crown_ratios.append(math.sqrt(sum((lg[k] - lt[k]) ** 2 for k in range(3))) / statistics.median(other))
        centre_all += centre
        other_all += other
    out = {'heads': len(argv) - 2, 'centre_vertices': len(centre_all) // (len(argv) - 2),
           'median_ratio': statistics.median(ratios), 'ratios': [round(r, 3) for r in ratios],
           'centre_median': statistics.median(centre_all), 'other_median': statistics.median(other_all),
           'crown_ratio': statistics.median(crown_ratios), 'crown_neighbours': len(neighbours[crown])}
    if parts is not None:
        out.update({'seam_vertices': len(seam_all) // (len(argv) - 2), 'seam_median': statistics.median(seam_all),
                    'inner_median': statistics.median(inner_all),
                    'seam_ratio': statistics.median(seam_all) / statistics.median(inner_all)})
    print(json.dumps(out))


if __name__ == '__main__':
    main(sys.argv)
