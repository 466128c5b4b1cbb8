"""Every damaged copy of a ROS1, sqlite3 and MCAP recording is refused with a named error or read
as exactly the original: 100 seeded copies here, 1,000 in benchmarks/corrupt_copies.py."""

import pytest

from corruption import STORAGES, damaged_copy_verdicts, small_recording
from drake_lfd.errors import DemoFormatError
from drake_lfd.io.rosbag.demo_bags import load_demonstration

COPIES = {"ros1": 34, "sqlite3": 33, "mcap": 33}


@pytest.mark.parametrize("storage", STORAGES)
def test_every_damaged_copy_is_refused_or_exact(tmp_path, storage):
    verdicts = damaged_copy_verdicts(tmp_path, storage, COPIES[storage], seed=7)
    defects = [(what, v) for what, v in verdicts if v.startswith("DEFECT")]
    assert not defects, defects
    assert len(verdicts) == COPIES[storage] and sum(v == "refused" for _, v in verdicts) > 0


def test_a_sqlite3_file_cut_short_is_refused_without_a_digest(tmp_path):
    """Another rig's .db3 has no sidecar; cut by one byte it still opens and reads a garbage value
    off the lost page. Its header's page count says it is short."""
    file, _ = small_recording(tmp_path, "sqlite3")
    cut = tmp_path / "cut.db3"
    cut.write_bytes(file.read_bytes()[:-1])
    with pytest.raises(DemoFormatError, match=r"cut\.db3: sqlite3 storage cut\.db3: \d+ bytes, but its header says "
                                              r"\d+ pages of \d+ bytes \(\d+\): truncated or damaged"):
        load_demonstration(cut)
