"""Per-frame observables of a dump frame, one definition for every reader: the granular
temperatures of a set of spheres and the pair contacts between species. Used by the dense-state
statistics (dense.py) and by the LAMMPS comparisons (benchmarks/lammps_scene/common.py loads this
file by its path, so it imports nothing from the package). Needs numpy and scipy."""
import numpy as np


def temperatures(vx, vy, vz):
    """(T_h, T_z) of a set of spheres in m^2/s^2, their mean velocity subtracted (the granular
    temperature per degree of freedom, Nakai & Yoshii's horizontal and vertical parts):

        T_h = (var vx + var vy) / 2,   T_z = var vz   (population variances, 1/N)."""
    return 0.5 * (np.var(vx) + np.var(vy)), np.var(vz)


def contact_pairs(x, y, z, radius, box):
    """Index pairs (i, j), i < j, of the spheres in contact, |r_ij| < R_i + R_j, with x and y
    periodic of sides box = (Lx, Ly) (minimum image) and z not periodic. An (n, 2) integer array."""
    return contacts(x, y, z, radius, box)[0]


def contacts(x, y, z, radius, box):
    """(pairs, distances) of the spheres in contact: the pairs of contact_pairs and their centre
    distances |r_ij| (minimum image in x and y)."""
    from scipy.spatial import cKDTree

    radius = np.asarray(radius, dtype=float)
    if len(radius) < 2:
        return np.empty((0, 2), dtype=np.intp), np.empty(0)
    sides = np.array(box[:2], dtype=float)
    pos = np.column_stack([np.mod(x, sides[0]), np.mod(y, sides[1]), np.asarray(z, dtype=float)])
    for a in (0, 1):
        pos[pos[:, a] >= sides[a], a] = 0.0
    reach = 2 * radius.max()
    pos[:, 2] -= pos[:, 2].min()
    depth = pos[:, 2].max() + 2 * reach  # z: a period longer than the slab plus a contact, so no image meets
    tree = cKDTree(pos, boxsize=[sides[0], sides[1], depth])
    pairs = tree.query_pairs(reach, output_type="ndarray")
    d = pos[pairs[:, 0]] - pos[pairs[:, 1]]
    d[:, :2] -= sides * np.round(d[:, :2] / sides)
    distance = np.sqrt((d * d).sum(axis=1))
    touching = distance < radius[pairs[:, 0]] + radius[pairs[:, 1]]
    return pairs[touching], distance[touching]
