"""granular_rods.Simulation: the same result file as the giraffe executable to the bit, step()
by step() equal to run(), the state as read-only numpy views, the user's external force against
its closed form, and the callbacks between steps."""
import numpy as np
import pytest

import granular_rods as gr
from conftest import case_path, datasets, giraffe, same_bits

PAPER_6_1 = case_path("paper/6.1_elastic")
# Through the grain's first contact with the rod (t = 0.000625 s), two checkpoints on the way.
SHORT_6_1 = {"/time/end": 0.0008, "/output/checkpoint_interval": 0.0003}


def short_6_1(**more):
    return gr.Case.load(PAPER_6_1, set={**SHORT_6_1, **more})


def test_a_run_from_python_writes_the_executables_result_file_to_the_bit(tmp_path):
    mine, theirs = tmp_path / "python.h5", tmp_path / "giraffe.h5"
    sim = gr.Simulation(short_6_1(), output=str(mine), threads=1)
    sim.run()
    assert sim.status == "completed" and sim.steps == 800
    ran = giraffe(PAPER_6_1, *[a for k, v in SHORT_6_1.items() for a in ("--set", f"{k}={v}")], "-o", theirs)
    assert ran.returncode == 0, ran.stderr
    ours, exe = datasets(mine), datasets(theirs)
    assert "particles/position" in ours and "rods/position" in ours and "checkpoint/a/sim/coupling/time" in ours
    same_bits(ours, exe)


def test_step_by_step_equals_run():
    whole, stepped = gr.Simulation(short_6_1()), gr.Simulation(short_6_1())
    whole.run()
    while stepped.status == "running":
        stepped.step()
    assert stepped.steps == whole.steps == 800
    for a, b in ((whole.grains, stepped.grains), (whole.rods, stepped.rods)):
        for field in ("position", "velocity"):
            assert getattr(a, field).tobytes() == getattr(b, field).tobytes()
    assert whole.rods.rotation.tobytes() == stepped.rods.rotation.tobytes()
    assert whole.energy == stepped.energy
    with pytest.raises(RuntimeError, match="has ended"):
        stepped.step()


def test_the_state_is_read_only_views_updated_by_each_step():
    sim = gr.Simulation(short_6_1())
    x, r = sim.grains.position, sim.rods.position
    for view in (x, sim.grains.velocity, sim.grains.radius, r, sim.rods.rotation):
        assert not view.flags.owndata and not view.flags.writeable
    with pytest.raises(ValueError):
        x[0, 0] = 1.0
    before = x.copy()
    sim.step(5)
    # the same array, rewritten in place: moved by 5 steps at 60 m/s along -y (the drag aside)
    assert np.shares_memory(x, sim.grains.position)
    assert x[0, 1] == pytest.approx(before[0, 1] - 5 * sim.dt * 60.0, rel=1e-7)
    assert np.shares_memory(r, sim.rods.position)
    assert sim.rods.names == ["post"] and list(sim.rods.offsets) == [0, 21] and len(sim.rods) == 21
    assert sim.grains.radius[0] == 0.01 and len(sim.grains) == 1


def free_grain(end=0.01):
    """One glass grain (r = 1 mm) flying free: no gravity, no drag, no walls."""
    return gr.Case.from_dict({
        "time": {"end": end, "dt": 1e-5},
        "materials": {"glass": {"E": 63e9, "nu": 0.23, "density": 2500}},
        "particles": {"material": "glass",
                      "list": [{"position": [0, 0, 0], "velocity": [1.0, 0, 0], "radius": 0.001}]}})


def test_a_constant_external_force_gives_the_closed_form_trajectory():
    sim = gr.Simulation(free_grain())
    m, F = sim.grains.mass[0], np.array([2e-5, 0.0, -1e-5])  # [kg], [N]
    total0 = sim.energy["total"]
    sim.grains.external_force[0] = F
    assert not sim.grains.external_force.flags.owndata and sim.grains.external_force.flags.writeable
    sim.run()
    t = sim.time
    assert t == pytest.approx(0.01, rel=1e-12)
    # x = x0 + v0 t + F t^2 / (2 m), v = v0 + F t / m: velocity-Verlet is exact for a constant force
    np.testing.assert_allclose(sim.grains.position[0], [t, 0, 0] + 0.5 * F / m * t * t, rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(sim.grains.velocity[0], [1.0, 0, 0] + F / m * t, rtol=1e-12, atol=1e-18)
    work = F @ sim.grains.position[0]
    assert sim.energy["grain_applied_work"] == pytest.approx(work, rel=1e-10)
    assert abs(sim.energy["total"] - total0) < 1e-9 * work  # booked as external work


def test_callbacks_run_between_steps_set_the_force_and_may_stop_the_run():
    sim = gr.Simulation(free_grain())
    m, F = sim.grains.mass[0], 2e-5  # push along +y for the first 300 steps, then let go
    seen = []

    def let_go(s):
        seen.append(s.steps)
        s.grains.external_force[0] = [0.0, 0.0, 0.0]
        return s.steps != 600  # False: stop run()

    sim.grains.external_force[0, 1] = F
    sim.on_step(let_go, every=300)
    sim.run()
    assert seen == [300, 600] and sim.steps == 600 and sim.status == "running"
    assert sim.grains.external_force[0, 1] == 0.0
    t_push = 300 * sim.dt
    assert sim.grains.velocity[0, 1] == pytest.approx(F / m * t_push, rel=1e-12)
    assert sim.grains.position[0, 1] == pytest.approx(0.5 * F / m * t_push**2 + F / m * t_push * (sim.time - t_push),
                                                      rel=1e-10)
    sim.run()
    assert sim.status == "completed" and sim.steps == 1000 and seen == [300, 600, 900]


def test_energy_and_stability_report_the_ledger_and_the_step_limits():
    sim = gr.Simulation(short_6_1())
    sim.step(10)
    e = sim.energy
    assert e["total"] == pytest.approx(e["kinetic"] + e["strain"] + e["contact"] + e["dissipated"] - e["external_work"])
    assert e["grain_kinetic"] == pytest.approx(0.5 * sim.grains.mass[0] * sim.grains.velocity[0] @ sim.grains.velocity[0])
    assert sim.stability and any("energy guard" in line for line in sim.stability)
    assert sim.dt == 1e-6 and sim.time == pytest.approx(1e-5) and sim.end == 0.0008
