"""`drake-lfd emulate-robot` runs the emulator for the asked duration (in-process memq LCM)."""

import re

from drake_lfd.cli import main


def test_emulate_robot_runs_for_its_duration(tmp_path, capsys):
    config = tmp_path / "memq.yaml"
    config.write_text('lcm_url: "memq://"\n')
    assert main(["emulate-robot", "--config", str(config), "--duration", "0.05"]) == 0
    out = capsys.readouterr().out
    assert "commands on PANDA_COMMAND" in out
    assert float(re.search(r"stopped at t = ([0-9.]+) s", out).group(1)) == 0.05


def test_emulate_robot_reports_a_bad_config_in_one_line(tmp_path, capsys):
    config = tmp_path / "bad.yaml"
    config.write_text('lcm_url: "udp://10.0.0.1"\n')
    assert main(["emulate-robot", "--config", str(config), "--duration", "0.01"]) != 0
    assert "lcm_url" in capsys.readouterr().err


def test_the_emulator_stops_on_sigint_even_when_started_with_it_ignored(tmp_path):
    # A child of a background job inherits SIGINT ignored, and Python then installs no
    # KeyboardInterrupt: the emulator handles SIGINT itself (its result is written at the stop).
    import signal
    import subprocess
    import sys
    import time

    config = tmp_path / "memq.yaml"
    config.write_text('lcm_url: "memq://"\n')
    out = tmp_path / "emulator.txt"
    with open(out, "w") as stream:
        emulator = subprocess.Popen(
            [sys.executable, "-m", "drake_lfd.cli", "emulate-robot", "--config", str(config), "--lockstep",
             "--result", str(tmp_path / "result.json")], stdout=stream, stderr=subprocess.STDOUT,
            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    try:
        while "emulating the Panda" not in out.read_text():
            assert emulator.poll() is None, out.read_text()
            time.sleep(0.1)
        emulator.send_signal(signal.SIGINT)
        assert emulator.wait(timeout=120) == 0, out.read_text()   # a hang guard, not a speed bound
    finally:
        emulator.kill()
    assert "stopped at t =" in out.read_text() and (tmp_path / "result.json").exists()
