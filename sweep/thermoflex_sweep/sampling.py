"""Space-filling designs on the unit cube: Latin hypercube and Sobol, both reproducible
from a seed."""

from __future__ import annotations

import random

# Primitive polynomials and initial direction numbers of Joe & Kuo (2008, new-joe-kuo-6.21201)
# for dimensions 2 to 10: (degree s, coefficients a, m_1..m_s). Dimension 1 is van der Corput.
_JOE_KUO = [
    (1, 0, [1]),
    (2, 1, [1, 3]),
    (3, 1, [1, 3, 1]),
    (3, 2, [1, 1, 1]),
    (4, 1, [1, 1, 3, 3]),
    (4, 4, [1, 3, 5, 13]),
    (5, 2, [1, 1, 5, 5, 17]),
    (5, 4, [1, 1, 5, 5, 5]),
    (5, 7, [1, 1, 7, 11, 19]),
]
_BITS = 32
MAX_SOBOL_DIMENSIONS = len(_JOE_KUO) + 1


def latin_hypercube(n: int, dims: int, seed: int) -> list[list[float]]:
    """n points in [0, 1)^dims, one in each of the n strata of every coordinate, placed at
    random within its stratum."""
    rng = random.Random(seed)
    columns = []
    for _ in range(dims):
        strata = list(range(n))
        rng.shuffle(strata)
        columns.append([(k + rng.random()) / n for k in strata])
    return [list(p) for p in zip(*columns)]


def _directions(dim: int) -> list[int]:
    """The direction numbers v_1..v_BITS of coordinate `dim` (0-based), as 32-bit integers."""
    if dim == 0:
        return [1 << (_BITS - 1 - k) for k in range(_BITS)]
    s, a, m = _JOE_KUO[dim - 1]
    m = list(m)
    for k in range(s, _BITS):
        x = m[k - s] ^ (m[k - s] << s)
        for j in range(1, s):
            if (a >> (s - 1 - j)) & 1:
                x ^= m[k - j] << j
        m.append(x)
    return [m[k] << (_BITS - 1 - k) for k in range(_BITS)]


def sobol(n: int, dims: int, seed: int) -> list[list[float]]:
    """The first n points of the Sobol sequence in [0, 1)^dims (Gray-code order), digitally
    shifted by a random integer per coordinate from `seed` (which keeps every coordinate's
    stratification: the first 2^k values of each fall one in each interval of width 2^-k)."""
    if dims > MAX_SOBOL_DIMENSIONS:
        raise ValueError(f"Sobol designs here have at most {MAX_SOBOL_DIMENSIONS} parameters, not {dims}")
    rng = random.Random(seed)
    shifts = [rng.getrandbits(_BITS) for _ in range(dims)]
    v = [_directions(d) for d in range(dims)]
    x = [0] * dims
    out = []
    for i in range(n):
        out.append([((x[d] ^ shifts[d]) + 0.5) / 2.0**_BITS for d in range(dims)])
        c = (~i & (i + 1)).bit_length() - 1  # the lowest zero bit of i
        for d in range(dims):
            x[d] ^= v[d][c]
    return out
