"""Result files from Python: a run closed before its end keeps a checkpoint, and
Simulation.restart continues it to the same bits as the run that went through; Ctrl-C during
run() (which releases the GIL) stops it cleanly, the file readable and continuable."""
import _thread
import threading

import h5py
import pytest

import granular_rods as gr
from conftest import case_path, datasets, same_bits

BEAD = case_path("03_bouncing_particle")  # psy alone: a bead bouncing on a floor


def test_a_run_closed_midway_and_restarted_equals_the_run_that_went_through(tmp_path):
    case = gr.Case.load(BEAD, set={"/time/end": 0.2})
    through, broken = tmp_path / "through.h5", tmp_path / "broken.h5"
    gr.Simulation(case, output=str(through), threads=1).run()
    with gr.Simulation(case, output=str(broken), threads=1) as sim:
        sim.run(until=0.15)  # past the first impact
    assert sim.status == "interrupted" and sim.time == pytest.approx(0.15, abs=sim.dt)
    with h5py.File(broken, "r") as f:
        assert f.attrs["status"] in (b"interrupted", "interrupted") and "checkpoint" in f
    again = gr.Simulation.restart(str(broken), threads=1)
    assert again.steps == sim.steps and again.time == sim.time
    again.run()
    assert again.status == "completed"
    same_bits(datasets(through, checkpoints=False), datasets(broken, checkpoints=False))


def test_ctrl_c_during_run_stops_it_cleanly_with_the_file_readable(tmp_path):
    out = tmp_path / "interrupted.h5"
    sim = gr.Simulation(gr.Case.load(case_path("paper/6.1_elastic"), set={"/time/end": 0.05}), output=str(out), threads=1)
    stepping = threading.Event()
    sim.on_step(lambda s: stepping.set(), every=50)

    def press_ctrl_c():  # runs only while run() has released the GIL
        stepping.wait()
        _thread.interrupt_main()
    threading.Thread(target=press_ctrl_c).start()
    with pytest.raises(KeyboardInterrupt):
        sim.run()
    assert sim.status == "interrupted" and 50 <= sim.steps < 50000
    with h5py.File(out, "r") as f:
        assert f.attrs["status"] in (b"interrupted", "interrupted")
        slot = f["checkpoint"].attrs["current"]
        checkpoint = f["checkpoint"][slot.decode() if isinstance(slot, bytes) else slot]
        assert checkpoint.attrs["steps"] == sim.steps and f["time"].shape[0] >= 1
    rest = gr.Simulation.restart(str(out), set={"/time/end": sim.time + 1e-4})
    rest.run()
    assert rest.status == "completed" and rest.time == pytest.approx(sim.time + 1e-4)
