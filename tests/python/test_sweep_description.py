"""The sweep description and its designs: every design's cases, the stratification of the
Latin hypercube and of the Sobol points, stable case hashes, and errors naming the key."""

import pathlib

import pytest

from thermoflex_sweep import SweepError, load
from thermoflex_sweep.sampling import latin_hypercube, sobol

SCENE = pathlib.Path(__file__).resolve().parents[2] / "scenes" / "four_bar_rigid.toml"


def sweep(tmp_path, body):
    p = tmp_path / "s.toml"
    p.write_text(f'scene = "{SCENE}"\n' + body)
    return load(p)


def test_product_zip_and_ranges(tmp_path):
    s = sweep(tmp_path, """
[[parameters]]
key = "drivers[0].speed"
range = { from = 5.0, to = 15.0, count = 3 }
[[parameters]]
key = "solver.step"
log_range = { from = 1e-4, to = 1e-2, count = 3 }
""")
    cases = s.cases()
    assert len(cases) == 9
    assert [c.values["drivers[0].speed"] for c in cases[:3]] == [5.0, 5.0, 5.0]
    assert sorted({c.values["solver.step"] for c in cases}) == pytest.approx([1e-4, 1e-3, 1e-2])
    assert len({c.hash for c in cases}) == 9
    assert [c.hash for c in s.cases()] == [c.hash for c in cases], "hashes are stable"
    z = sweep(tmp_path, """
combine = "zip"
[[parameters]]
key = "drivers[0].speed"
values = [1.0, 2.0]
[[parameters]]
key = "solver.rho_inf"
values = [0.5, 0.6]
""")
    assert [c.values for c in z.cases()] == [{"drivers[0].speed": 1.0, "solver.rho_inf": 0.5},
                                            {"drivers[0].speed": 2.0, "solver.rho_inf": 0.6}]


@pytest.mark.parametrize("design", [latin_hypercube, sobol])
def test_each_coordinate_is_stratified(design):
    n = 64
    points = design(n, 5, seed=3)
    assert len(points) == n
    for d in range(5):
        cells = sorted(int(p[d] * n) for p in points)
        assert cells == list(range(n)), f"coordinate {d}: one point per stratum of width 1/{n}"
    assert design(n, 5, seed=3) == points and design(n, 5, seed=4) != points


def test_sobol_pairs_fill_the_elementary_boxes():
    # The first 2^k unshifted-equivalent points of a 2-D Sobol projection (dims 0 and 1) put
    # one point in each 2^-a × 2^-(k-a) box: a (0, k, 2)-net.
    n = 256
    pts = sobol(n, 2, seed=0)
    for a in range(9):
        boxes = {(int(p[0] * 2**a), int(p[1] * 2 ** (8 - a))) for p in pts}
        assert len(boxes) == n, a


def test_drawn_designs_scale_into_their_bounds(tmp_path):
    s = sweep(tmp_path, """
combine = "latin_hypercube"
samples = 10
seed = 7
[[parameters]]
key = "drivers[0].speed"
bounds = [2.0, 4.0]
[[parameters]]
key = "solver.step"
bounds = [1e-4, 1e-2]
log = true
""")
    cases = s.cases()
    assert len(cases) == 10
    assert all(2.0 <= c.values["drivers[0].speed"] <= 4.0 for c in cases)
    assert all(1e-4 <= c.values["solver.step"] <= 1e-2 for c in cases)


@pytest.mark.parametrize("body,key", [
    ('combine = "grid"\n[[parameters]]\nkey = "a"\nvalues = [1]\n', "`combine`"),
    ("[[parameters]]\nkey = \"a\"\n", "`parameters[0]`"),
    ('combine = "sobol"\n[[parameters]]\nkey = "a"\nbounds = [0, 1]\n', "`samples`"),
    ('combine = "zip"\n[[parameters]]\nkey = "a"\nvalues = [1, 2]\n[[parameters]]\nkey = "b"\nvalues = [1]\n',
     "`parameters`"),
    ('[[parameters]]\nkey = "a"\nrange = { from = 0, to = 1 }\n', "`parameters[0].range`"),
    ('[[parameters]]\nkey = "a"\nvalues = [1]\n[outputs]\nstatistics = ["median"]\n', "`outputs.statistics`"),
    ('colour = 1\n[[parameters]]\nkey = "a"\nvalues = [1]\n', "`colour`"),
])
def test_errors_name_the_key(tmp_path, body, key):
    with pytest.raises(SweepError) as e:
        sweep(tmp_path, body)
    assert key in str(e.value) and "s.toml" in str(e.value)
