"""bench/peer.py, the comparison with SPlisHSPlasH: its arithmetic and its refusal without the peer.

The peer itself (../shared/peer) is not needed: these tests feed the script's pure parts
hand-made records and a missing peer folder."""
import importlib.util
import os

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
spec = importlib.util.spec_from_file_location("peer_script", os.path.join(ROOT, "bench", "peer.py"))
peer = importlib.util.module_from_spec(spec)
spec.loader.exec_module(peer)


def record(ns, wall, sim_time, n):
    return {"ns_per_particle_step": ns, "wall_s": wall, "sim_time": sim_time, "fluid_particles": n}


def test_ratios_are_peer_over_itsph_per_fluid_particle():
    """Catches a ratio written upside down (itsph / peer), a per-simulated-second ratio
    that ignores the different particle counts or end times, and one method's numbers used
    for the other."""
    peers = {"wcsph": record(1000.0, 60.0, 0.5, 32000), "dfsph": record(2500.0, 15.0, 0.5, 32000)}
    itsph = {"global": record(250.0, 10.0, 0.25, 16000)}
    r = peer.ratios(peers, itsph)["global"]
    assert r["wcsph"]["per_particle_step"] == pytest.approx(4.0, rel=1e-12)
    assert r["dfsph"]["per_particle_step"] == pytest.approx(10.0, rel=1e-12)
    # wall per simulated second per particle: peer 60/0.5/32000, itsph 10/0.25/16000
    assert r["wcsph"]["per_simulated_second"] == pytest.approx((60 / 0.5 / 32000) / (10 / 0.25 / 16000), rel=1e-12)
    assert r["dfsph"]["per_simulated_second"] == pytest.approx((15 / 0.5 / 32000) / (10 / 0.25 / 16000), rel=1e-12)


def test_peer_record_reads_the_harness_fields():
    """Catches the peer's whole-process wall or its step count with the warm-up step taken
    for its timed loop (run_peer.py's sim_loop_wall_s, n_steps_timed, sim_time_timed)."""
    row = {"method": "WCSPH", "config": "wcsph_M", "n_fluid": 32400, "n_boundary": 9000, "particle_radius": 0.0134,
           "n_steps_timed": 1500, "n_steps_total": 1501, "sim_time_timed": 0.4997, "sim_loop_wall_s": 47.0,
           "process_wall_s": 60.0, "dt_avg": 3.3e-4, "ns_per_particle_step": 967.0}
    r = peer.peer_record(row)
    assert (r["steps"], r["wall_s"], r["sim_time"], r["fluid_particles"]) == (1500, 47.0, 0.4997, 32400)


def test_without_the_peer_it_names_what_is_missing_and_stops(tmp_path, capsys):
    """Catches a script that runs on (or writes results) without the peer, and a message
    that does not say which file is missing."""
    out = tmp_path / "results"
    rc = peer.main(["--peer-dir", str(tmp_path / "no-peer"), "--peer-python", str(tmp_path / "no-venv" / "python"),
                    "--bench", "/bin/true", "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2
    assert str(tmp_path / "no-peer" / "run_peer.py") in err
    assert str(tmp_path / "no-venv" / "python") in err
    assert "itsph-bench" not in err  # it was given and exists
    assert not out.exists()


@pytest.mark.parametrize("args, field", [(["--size", "50K"], "--size"), (["--schemes", "fast"], "--schemes"),
                                         (["--skins", "9"], "--skins"), (["--t-end", "0"], "--t-end"),
                                         (["--variant", "summation"], "--variant"), (["--variant", ":viscosity=0"], "--variant")])
def test_bad_options_name_the_option(args, field, capsys):
    """Catches a bad option that reaches the runs instead of being refused by name."""
    assert peer.main(args) == 2
    assert field in capsys.readouterr().err
