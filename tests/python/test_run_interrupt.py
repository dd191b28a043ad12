"""granshear.Run: stop() writes a checkpoint, Run.resume continues, and the files are those of an
uninterrupted run (the run driver's promise, through the module)."""
import granshear

SETS = ["system.n_particles=500", "system.channel_width=50", "run.t_end=3", "run.threads=1",
        "output.snapshot_times=[0,1.5,3]", "output.snapshot_format=[\"csv\",\"vtu\"]",
        "output.snapshot_interval=1", "fields.times=[1,3]", "fields.window=0.4"]


def test_interrupted_and_resumed_run_writes_the_same_bytes(paper_toml, tmp_path):
    cfg = granshear.Config.load(str(paper_toml), sets=SETS)
    whole = tmp_path / "whole"
    granshear.Run(cfg, str(whole)).run()
    part = tmp_path / "part"
    seen = []
    r = granshear.Run(cfg, str(part))
    out = r.run(stop=lambda: r.simulation.time >= 1.2, progress=lambda t, te: seen.append(t))
    assert out == "interrupted" and (part / "checkpoint.bin").exists() and seen
    del r
    r2 = granshear.Run.resume(str(part))
    assert r2.run() == "finished"
    assert not (part / "checkpoint.bin").exists()
    files = sorted(p.relative_to(whole) for p in whole.rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(part) for p in part.rglob("*") if p.is_file())
    for rel in files:
        if rel.name != "summary.json":
            assert (whole / rel).read_bytes() == (part / rel).read_bytes(), rel


def test_ctrl_c_writes_a_checkpoint_and_raises_keyboard_interrupt(paper_toml, tmp_path):
    import os
    import signal

    import pytest
    cfg = granshear.Config.load(str(paper_toml), sets=SETS)
    r = granshear.Run(cfg, str(tmp_path))
    sent = []

    def progress(t, t_end):
        if t >= 1.0 and not sent:
            sent.append(t)
            os.kill(os.getpid(), signal.SIGINT)  # as Ctrl-C does

    with pytest.raises(KeyboardInterrupt):
        r.run(progress=progress)
    assert (tmp_path / "checkpoint.bin").exists() and not r.finished
    t_stop = r.simulation.time
    assert sent[0] <= t_stop < 3.0
    assert granshear.Run.resume(str(tmp_path)).run() == "finished"
