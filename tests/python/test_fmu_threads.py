"""Several instances at once, each in its own thread, give exactly the results of one
instance alone (no shared mutable state in the library)."""

import threading

import pytest

from fmu_host import initialize, open_fmu

OUT = ["marker[2].position[1]", "marker[2].position[2]", "marker[2].position[3]", "marker[1].angular_velocity[1]"]


def run(md, unzipped, vr, moment, name, steps=20):
    fmu, cb = open_fmu(md, unzipped, "CS", name)
    initialize(fmu, cb, {"R_dot0[1]": moment}, vr)
    fmu.setReal([vr["marker[2].moment[1]"], vr["marker[2].force[3]"]], [moment, 5.0 * moment])
    rows = []
    for k in range(steps):
        fmu.doStep(k * 0.005, 0.005)
        rows.append(fmu.getReal([vr[n] for n in OUT]))
    fmu.terminate()
    fmu.freeInstance()
    return rows


@pytest.mark.parametrize("n_threads", [2, 3])
def test_threads_match_single_runs(md, unzipped, vr, n_threads):
    moments = [0.01 * (i + 1) for i in range(n_threads)]
    alone = [run(md, unzipped, vr, m, f"alone{i}") for i, m in enumerate(moments)]
    results = [None] * n_threads

    def work(i):
        results[i] = run(md, unzipped, vr, moments[i], f"thread{i}")

    threads = [threading.Thread(target=work, args=(i,)) for i in range(n_threads)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i in range(n_threads):
        assert results[i] == alone[i]  # bit-identical
    assert alone[0] != alone[1]  # the runs differ, so equality is not trivial
