"""Small geometric helpers over numpy arrays shared by the pipeline steps.

A *loop* is a closed polygon given as ``(n, 2)`` points without the first point
repeated at the end.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

__all__ = [
    "Topology",
    "axis_run",
    "boundary_loops",
    "bounds",
    "chords",
    "crossings",
    "curve_moments",
    "doubled_areas",
    "edge_topology",
    "group_equal",
    "group_rows",
    "hash_rows",
    "in_intervals",
    "merge_vertices",
    "perimeter",
    "perimeter_preserving_scale",
    "plane_section",
    "point_polyline_distance",
    "polyline_length",
    "ribbon_stations",
    "rows_to_mesh",
    "sample_surface",
    "signed_area",
    "sorted_runs",
    "upper_half",
    "widths",
]

Array = npt.NDArray[np.float64]


def perimeter(loop: Array) -> float:
    """Perimeter of a closed loop ``(n, 2)`` or ``(n, 3)``."""
    return float(np.linalg.norm(np.roll(loop, -1, axis=0) - loop, axis=1).sum())


def polyline_length(points: Array) -> float:
    """Length of an open polyline ``(n, d)``."""
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())


def axis_run(loop: Array, axis: int) -> float:
    """How far a closed loop ``(n, 2)`` travels along one axis, every way counted: twice
    its extent there for a shape of one width per station."""
    return float(np.abs(np.diff(loop[:, axis], append=loop[:1, axis])).sum())


def signed_area(loop: Array) -> float:
    """Signed area of a loop ``(n, 2)``: positive when counter-clockwise."""
    x, y = loop[:, 0], loop[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def curve_moments(ring: Array) -> tuple[Array, Array, Array]:
    """The centroid and the principal second moments of a closed polyline ``(n, d)`` as a
    curve of uniform density along its length, so that they do not depend on how its
    vertices are spaced: ``(centre, values, axes)``, the values descending and ``axes[i]``
    the direction of ``values[i]``.

    >>> import numpy as np
    >>> square = np.array([[0, 0], [2, 0], [2, 1], [0, 1]], dtype=float)
    >>> denser = np.array([[0, 0], [0.5, 0], [1, 0], [2, 0], [2, 1], [0, 1]], dtype=float)
    >>> [np.allclose(a, b) for a, b in zip(curve_moments(square), curve_moments(denser))]
    [True, True, True]
    """
    start = np.asarray(ring, dtype=float)
    step = np.roll(start, -1, axis=0) - start
    length = np.linalg.norm(step, axis=1)
    centre = (length[:, None] * (start + 0.5 * step)).sum(axis=0) / length.sum()
    u = start - centre
    # The exact second moment of each segment, u + t v for t in [0, 1], weighted by its length.
    moment = (np.einsum("n,ni,nj->ij", length, u, u) + 0.5 * (np.einsum("n,ni,nj->ij", length, u, step)
              + np.einsum("n,ni,nj->ij", length, step, u)) + np.einsum("n,ni,nj->ij", length, step, step) / 3.0)
    values, vectors = np.linalg.eigh(moment / length.sum())
    order = np.argsort(values)[::-1]
    axes = vectors[:, order].T
    # Each axis signed so that its largest component is positive: the same for the same curve.
    axes *= np.where(axes[np.arange(len(axes)), np.abs(axes).argmax(axis=1)] < 0, -1.0, 1.0)[:, None]
    return centre, values[order], axes


def crossings(loop: Array, x: float) -> tuple[Array, npt.NDArray[np.intp], Array]:
    """Where a loop crosses the vertical line ``X = x``.

    Returns
    -------
    y : (c,) float
        Ordinates of the crossings, ascending.
    segment : (c,) int
        Index ``i`` of the crossed segment ``loop[i] -> loop[i + 1]``.
    t : (c,) float
        Position on that segment, in ``[0, 1)``.
    """
    a = loop
    b = np.roll(loop, -1, axis=0)
    # Half-open rule: a vertex exactly on the line is counted once.
    hit = ((a[:, 0] <= x) & (x < b[:, 0])) | ((b[:, 0] <= x) & (x < a[:, 0]))
    segment = np.flatnonzero(hit)
    t = (x - a[segment, 0]) / (b[segment, 0] - a[segment, 0])
    y = a[segment, 1] + t * (b[segment, 1] - a[segment, 1])
    order = np.argsort(y)
    return y[order], segment[order], t[order]


def chords(loop: Array, xs: npt.ArrayLike) -> tuple[Array, Array]:
    """Lowest and highest crossings ``(y_low, y_high)`` of a loop at each station ``xs``.

    Both are ``nan`` where the vertical line misses the loop. An edge crosses the stations
    from the x of one of its ends, included, to the other's, not (a vertex on the line counts
    once), found by :func:`in_intervals`, not by measuring every edge at every station.
    """
    x = np.atleast_1d(np.asarray(xs, dtype=float))
    a, b = loop, np.roll(loop, -1, axis=0)
    edge, station = in_intervals(x, np.minimum(a[:, 0], b[:, 0]), np.maximum(a[:, 0], b[:, 0]))
    a, b, at = a[edge], b[edge], x[station]
    y = a[:, 1] + (at - a[:, 0]) / (b[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    high, low = np.full(len(x), -np.inf), np.full(len(x), np.inf)
    np.maximum.at(high, station, y)
    np.minimum.at(low, station, y)
    found = np.bincount(station, minlength=len(x)) >= 2
    return np.where(found, low, np.nan), np.where(found, high, np.nan)


def in_intervals(values: Array, low: Array, high: Array) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """Every pair ``(interval, value)`` with ``low[interval] <= values[value] < high[interval]``,
    by interval: the values are sorted once, so that each interval's are one run of them,
    found by bisection, not by testing every value against every interval.

    >>> in_intervals(np.array([3.0, 1.0, 2.0]), np.array([0.0, 2.0]), np.array([2.5, 3.0]))
    (array([0, 0, 1]), array([1, 2, 2]))
    """
    order = np.argsort(values, kind="stable")
    ranked = values[order]
    first = np.searchsorted(ranked, low, side="left")
    count = np.searchsorted(ranked, high, side="left") - first
    interval = np.repeat(np.arange(len(low)), count)
    return interval, order[np.repeat(first - np.cumsum(count) + count, count) + np.arange(count.sum())]


def widths(loop: Array, xs: npt.ArrayLike) -> Array:
    """Extent in y of a loop, ``y_high - y_low``, at each station of ``xs`` (0 outside)."""
    low, high = chords(loop, xs)
    return np.nan_to_num(high - low, nan=0.0)


def perimeter_preserving_scale(loop: Array, fixed_scale: float, fixed_axis: int) -> float:
    """Scale of the other axis that keeps a loop's perimeter under an affine stretch.

    The loop is scaled by ``fixed_scale`` along ``fixed_axis`` (0 for x, 1 for y)
    and by the returned factor ``s`` along the other axis, with ``s`` chosen so that
    the perimeter is unchanged. The perimeter is a convex function of ``s`` that grows for
    ``s > 0`` (a sum of ``hypot(a, s b)``), so Newton's method from above the root comes
    down onto it without passing it: 5 to 7 steps where bisection to the same 1e-14 took
    about 50. ``nan`` is returned when no positive ``s`` keeps the perimeter: the fixed
    stretch alone already makes the loop longer.
    """
    edges = np.roll(loop, -1, axis=0) - loop
    fixed = fixed_scale * edges[:, fixed_axis]
    free = edges[:, 1 - fixed_axis]
    target = float(np.hypot(edges[:, 0], edges[:, 1]).sum())

    def lengths(s: float) -> Array:  # the edges' lengths at ``s``
        return np.hypot(fixed, s * free)

    if lengths(0.0).sum() >= target:
        return float("nan")
    s = 1.0
    while lengths(s).sum() < target:
        s *= 2.0
    for _ in range(100):  # 5 to 7 steps
        at = lengths(s)
        slope = s * float((free * free / np.maximum(at, 1e-300)).sum())  # d perimeter / d s
        step = (float(at.sum()) - target) / slope if slope > 0.0 else 0.0
        if not step > 1e-15 * s:  # at the root, or the step lost in rounding
            break
        s -= step
    return s


def point_polyline_distance(points: Array, polyline: Array) -> Array:
    """Distance from each of ``points (n, d)`` to an open polyline ``(m, d)``."""
    a = polyline[:-1][None, :, :]
    d = np.diff(polyline, axis=0)[None, :, :]
    p = points[:, None, :]
    t = np.clip(((p - a) * d).sum(-1) / np.maximum((d * d).sum(-1), 1e-300), 0.0, 1.0)
    nearest = a + t[..., None] * d
    return np.linalg.norm(p - nearest, axis=-1).min(axis=1)


def bounds(points: Array) -> tuple[Array, Array]:
    """The least and the greatest coordinate of ``points (n, d)`` along each axis: a
    reduction a column at a time (numpy's along the first axis of an ``(n, 3)`` array,
    ``points.min(axis=0)``, takes about 20 times as long: 14 ms against 0.6 ms at 5 x 10^5
    points, measured here)."""
    columns = range(points.shape[1])
    return (np.array([points[:, k].min() for k in columns]), np.array([points[:, k].max() for k in columns]))


def doubled_areas(triangles: Array) -> Array:
    """Twice the area of each triangle ``(n, 3, 3)`` (the norm of its edges' cross product)."""
    u = triangles[:, 1] - triangles[:, 0]
    v = triangles[:, 2] - triangles[:, 0]
    return np.sqrt(
        (u[:, 1] * v[:, 2] - u[:, 2] * v[:, 1]) ** 2
        + (u[:, 2] * v[:, 0] - u[:, 0] * v[:, 2]) ** 2
        + (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]) ** 2
    )


def sample_surface(triangles: Array, count: int, seed: int) -> Array:
    """``count`` points spread uniformly by area over triangles ``(n, 3, 3)``, repeatably."""
    rng = np.random.default_rng(seed)
    cumulative = np.cumsum(doubled_areas(triangles))
    face = np.minimum(np.searchsorted(cumulative, rng.random(count) * cumulative[-1]), len(triangles) - 1)
    u, v = rng.random((2, count))
    flip = u + v > 1.0
    u[flip], v[flip] = 1.0 - u[flip], 1.0 - v[flip]
    t = triangles[face]
    return t[:, 0] + u[:, None] * (t[:, 1] - t[:, 0]) + v[:, None] * (t[:, 2] - t[:, 0])


def sorted_runs(keys: npt.NDArray[np.integer]) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """Sort integer keys into runs of equal keys: ``(order, starts)``.

    ``keys[order]`` is sorted and its runs of equal keys begin at ``starts``. Small keys
    are sorted with their index packed in (a plain sort is several times faster than an
    argsort; numpy's ``unique`` with ``return_inverse`` is slower still).
    """
    count = len(keys)
    index_bits = max(int(count - 1).bit_length(), 1)
    if keys.size and int(keys.min()) >= 0 and int(keys.max()).bit_length() + index_bits <= 63:
        packed = np.left_shift(keys, index_bits, dtype=np.int64)
        packed |= np.arange(count, dtype=np.int64)
        packed.sort()
        order = (packed & ((1 << index_bits) - 1)).astype(np.intp)
        ordered = packed >> index_bits
    else:
        order = np.argsort(keys)
        ordered = keys[order]
    start = np.ones(count, dtype=bool)
    np.not_equal(ordered[1:], ordered[:-1], out=start[1:])
    return order, np.flatnonzero(start)


def group_equal(keys: npt.NDArray[np.integer]) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """Group equal integer keys: ``(first, group)``.

    ``first[g]`` is the index of one key of group ``g`` (groups in ascending key
    order) and ``group[i]`` the group of key ``i``.
    """
    order, starts = sorted_runs(keys)
    labels = np.zeros(len(keys), dtype=np.intp)
    labels[starts[1:]] = 1
    group = np.empty(len(keys), dtype=np.intp)
    group[order] = np.cumsum(labels)
    return order[starts], group


def group_rows(rows: npt.NDArray[np.unsignedinteger]) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """Group the equal rows of an unsigned integer array ``(n, 3)``: ``(first, group)`` as
    :func:`group_equal` gives them (the groups in no particular order).

    The rows are hashed into one key each, short enough to be sorted with its index
    packed in (:func:`sorted_runs`); the rows of a group whose key two different rows
    share (checked) are grouped again exactly, by sorting those rows themselves.
    """
    index_bits = max(int(len(rows) - 1).bit_length(), 1)
    first, group = group_equal(hash_rows(rows) >> np.uint64(min(index_bits + 1, 63)))
    # Each row against its group's first, over all their entries at once: a reduction along
    # the rows' three columns took three times as long (0.14 against 0.04 s at 3 x 10^6 rows).
    grouped = np.take(rows, first[group], axis=0)
    if np.array_equal(grouped, rows):
        return first, group
    wrong = (grouped != rows).any(axis=1)
    collided = np.zeros(len(first), dtype=bool)
    collided[group[wrong]] = True
    again = np.flatnonzero(collided[group])  # the rows of every group a collision touched
    order = np.lexsort(rows[again].T[::-1])
    start = np.ones(len(order), dtype=bool)
    start[1:] = (rows[again[order[1:]]] != rows[again[order[:-1]]]).any(axis=1)
    kept = np.cumsum(~collided) - 1
    group = kept[group]
    group[again[order]] = int(np.count_nonzero(~collided)) + np.cumsum(start) - 1
    return np.concatenate([first[~collided], again[order[start]]]), group


def hash_rows(rows: npt.NDArray[np.unsignedinteger]) -> npt.NDArray[np.uint64]:
    """Mix the three unsigned integer columns of ``rows (n, 3)`` into one 64-bit key per row;
    every bit of a row reaches the key's high bits (products by odd constants)."""
    key = np.multiply(rows[:, 0], np.uint64(0x9E3779B97F4A7C15), dtype=np.uint64)
    key += np.multiply(rows[:, 1], np.uint64(0xC2B2AE3D27D4EB4F), dtype=np.uint64)
    key += np.multiply(rows[:, 2], np.uint64(0x165667B19E3779F9), dtype=np.uint64)
    return key


def merge_vertices(
    vertices: Array, faces: npt.NDArray[np.intp], tolerance: float
) -> tuple[Array, npt.NDArray[np.intp]]:
    """Merge the vertices that share a point of a grid of spacing ``tolerance`` times the
    mesh's size; drop unused vertices.

    Equal grid points are found by :func:`group_rows`. Returns the merged vertices and
    the faces re-indexed into them.
    """
    used = np.zeros(len(vertices), dtype=bool)
    used[faces.ravel()] = True
    index = np.flatnonzero(used)
    points = vertices if len(index) == len(vertices) else vertices[index]
    low, high = bounds(points)
    spacing = tolerance * (float((high - low).max()) or 1.0)
    scaled = points - low
    scaled /= spacing
    grid = np.rint(scaled, out=scaled).astype(np.uint64)
    first, group = group_rows(grid)
    remap = np.full(len(vertices), -1, dtype=np.intp)
    remap[index] = group
    return points[first], np.take(remap, faces)


class Topology(NamedTuple):
    """Edges of a triangle mesh.

    Attributes
    ----------
    edges : (e, 2) int
        The distinct undirected edges, lower index first.
    counts : (e,) int
        How many faces hold each edge.
    consistent : bool
        Whether the faces' winding agrees: every edge held by two faces is run
        once each way.
    """

    edges: npt.NDArray[np.intp]
    counts: npt.NDArray[np.intp]
    consistent: bool


def edge_topology(faces: npt.NDArray[np.intp]) -> Topology:
    """The edges of a triangle mesh, how many faces hold each, and the winding's agreement."""
    start = faces.T.ravel().astype(np.int64)  # corner 0 of every face, then 1, then 2
    end = faces[:, [1, 2, 0]].T.ravel().astype(np.int64)
    low, high = np.minimum(start, end), np.maximum(start, end)
    bits = int(high.max()).bit_length()  # the higher index's bits (shifts and masks: no division)
    # Each directed edge's key: the undirected edge, then whether it runs from low to high.
    key = low << bits
    key |= high
    key <<= 1
    key |= start < end
    ordered = np.sort(key)  # by edge, then by direction: no index needed
    edge = ordered >> 1
    first = np.ones(len(edge), dtype=bool)
    np.not_equal(edge[1:], edge[:-1], out=first[1:])
    starts = np.flatnonzero(first)
    counts = np.diff(starts, append=len(edge))
    # An edge of two faces is run once each way when its two keys, sorted, end in 0 and 1.
    shared = starts[counts == 2]
    consistent = not (ordered[shared] & 1).any() and bool((ordered[shared + 1] & 1).all())
    edge = edge[starts]
    edges = np.empty((len(edge), 2), dtype=np.intp)
    np.right_shift(edge, bits, out=edges[:, 0])
    np.bitwise_and(edge, (1 << bits) - 1, out=edges[:, 1])
    return Topology(edges=edges, counts=counts.astype(np.intp), consistent=consistent)


def boundary_loops(
    faces: npt.NDArray[np.intp], topology: Topology | None = None
) -> list[npt.NDArray[np.intp]]:
    """The boundary loops of a triangle mesh, each an ordered array of vertex indices.

    A boundary edge belongs to one face only. Loops are walked along the boundary
    edges whatever the faces' winding; a vertex where the boundary pinches (more than
    two boundary edges) ends a walk, so such a boundary comes back in pieces.
    """
    if topology is None:
        topology = edge_topology(faces)
    boundary = topology.edges[topology.counts == 1]
    if len(boundary) == 0:
        return []
    neighbours: dict[int, list[int]] = {}
    for a, b in boundary.tolist():
        neighbours.setdefault(a, []).append(b)
        neighbours.setdefault(b, []).append(a)
    loops = []
    unvisited = set(neighbours)
    while unvisited:
        start = min(unvisited)
        loop = [start]
        unvisited.discard(start)
        node = start
        while True:
            following = [n for n in neighbours[node] if n in unvisited]
            if len(neighbours[node]) != 2 or not following:
                break
            node = following[0]
            loop.append(node)
            unvisited.discard(node)
        loops.append(np.asarray(loop, dtype=np.intp))
    return loops


def plane_section(vertices: Array, faces: npt.NDArray[np.intp], axis: int) -> Array:
    """The section of a triangle mesh by the plane ``coordinate[axis] = 0``, as segments ``(s, 2, 3)``.

    A vertex on the plane counts as on its positive side, so every face that crosses
    gives exactly one segment, and neighbouring faces share their end points exactly.
    """
    side = vertices[:, axis] >= 0.0
    corner = side[faces]
    crossing = corner.any(axis=1) & ~corner.all(axis=1)
    faces, corner = faces[crossing], corner[crossing]
    ends = []
    for i, j in ((0, 1), (1, 2), (2, 0)):
        cut = corner[:, i] != corner[:, j]
        low = np.minimum(faces[:, i], faces[:, j])
        high = np.maximum(faces[:, i], faces[:, j])
        p, q = vertices[low], vertices[high]
        t = p[:, axis] / (p[:, axis] - q[:, axis] + (~cut))
        ends.append((cut, p + t[:, None] * (q - p)))
    points = np.stack([point for _, point in ends], axis=1)
    cut = np.stack([c for c, _ in ends], axis=1)
    # Each crossing face has exactly two cut edges: take them in order.
    order = np.argsort(~cut, axis=1, kind="stable")[:, :2]
    return np.take_along_axis(points, order[:, :, None], axis=1)


def ribbon_stations(cuts: Array) -> Array:
    """x of the discrete ribbons of parallel cuts ``(c, 2, 2)``: midway between neighbouring cuts."""
    x = np.unique(np.round(cuts[:, 0, 0], 9))
    return 0.5 * (x[1:] + x[:-1])


def upper_half(loop: Array) -> Array:
    """The part of a counter-clockwise loop at ``y >= 0``, from where it crosses the x axis
    on the left to where it crosses it on the right (the loop taken as symmetric about
    ``y = 0``). A crossing inside an edge, such as the middle of a straight end edge, is
    put in as a point.

    >>> upper_half(np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])).tolist()
    [[-1.0, 0.0], [-1.0, 1.0], [1.0, 1.0], [1.0, 0.0]]
    """
    y = loop[:, 1]
    following = np.roll(np.arange(len(loop)), -1)
    up = np.flatnonzero((y < 0) & (y[following] >= 0))  # CCW: rising through the axis on the right
    down = np.flatnonzero((y >= 0) & (y[following] < 0))  # and falling through it on the left

    def crossing(i: int) -> Array:
        a, b = loop[i], loop[following[i]]
        return a + (0.0 - a[1]) / (b[1] - a[1]) * (b - a)

    rise = max(up, key=lambda i: crossing(i)[0])
    fall = min(down, key=lambda i: crossing(i)[0])
    count = (fall - rise) % len(loop)  # the vertices from just after the rise to the fall
    between = loop[(rise + 1 + np.arange(count)) % len(loop)]
    half = np.vstack([[crossing(rise)], between, [crossing(fall)]])[::-1]
    keep = np.ones(len(half), dtype=bool)
    keep[1:] = np.any(np.diff(half, axis=0) != 0.0, axis=1)  # a crossing at a vertex
    return half[keep]


def rows_to_mesh(
    rows: Array, start: Array | None, end: Array | None
) -> tuple[Array, npt.NDArray[np.intp]]:
    """Join rows of points ``(q, s, 3)`` into a triangle mesh, optionally closed by apexes.

    Row ``i`` is joined to row ``i + 1`` by two triangles per quad; the first row is
    joined to the point ``start`` and the last to ``end`` by fans (None: left open).
    Faces run the same way round throughout.
    """
    q, s, _ = rows.shape
    grid = np.arange(q * s).reshape(q, s)
    a, b = grid[:-1, :-1].ravel(), grid[:-1, 1:].ravel()
    c, d = grid[1:, :-1].ravel(), grid[1:, 1:].ravel()
    faces = [np.column_stack([a, c, b]), np.column_stack([b, c, d])]
    vertices = [rows.reshape(-1, 3)]
    if start is not None:
        apex = q * s + len(vertices) - 1
        faces.append(np.column_stack([np.full(s - 1, apex), grid[0, :-1], grid[0, 1:]]))
        vertices.append(np.asarray(start, dtype=float)[None])
    if end is not None:
        apex = q * s + len(vertices) - 1
        faces.append(np.column_stack([np.full(s - 1, apex), grid[-1, 1:], grid[-1, :-1]]))
        vertices.append(np.asarray(end, dtype=float)[None])
    return np.concatenate(vertices), np.concatenate(faces).astype(np.intp)
