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
