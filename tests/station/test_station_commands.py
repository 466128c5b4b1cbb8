"""`drake-lfd station`, `drake-lfd diagram` and scenario loading, as a user runs them."""

import shutil

import pytest

from drake_lfd.cli import main
from drake_lfd.errors import ScenarioError
from drake_lfd.station.scenario import OBJECTS, default_scenario_path, load_scenario


def test_every_default_scenario_loads():
    for name in OBJECTS:
        assert load_scenario(default_scenario_path(name)).object == name


@pytest.mark.parametrize("text, field", [
    ("object: anvil\n", "anvil"),
    ("stack_position: [0.5, 0.0]\n", "stack_position"),
    ("time_step: 0.5\n", "time_step"),
    ("no_such_field: 1\n", "no_such_field"),
])
def test_a_bad_scenario_is_one_clear_error(tmp_path, text, field):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ScenarioError, match=field) as error:
        load_scenario(path)
    assert str(path) in str(error.value)


def test_station_command_prints_a_summary(capsys):
    assert main(["station", "--seconds", "0.2"]) == 0
    out = capsys.readouterr().out
    assert "real-time factor" in out and "ft_sensor.wrench" in out and "book" in out


def test_station_command_with_a_missing_scenario_fails_in_one_line(capsys):
    assert main(["station", "--scenario", "/no/such.yaml"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "/no/such.yaml" in err[0]


def test_diagram_command_writes_the_graph(tmp_path):
    assert main(["diagram", "--out", str(tmp_path)]) == 0
    dot = (tmp_path / "sim_station.dot").read_text()
    assert "panda.position" in dot and "ft_sensor.wrench" in dot
    if shutil.which("dot"):
        assert (tmp_path / "sim_station.svg").read_text().lstrip().startswith("<?xml")
