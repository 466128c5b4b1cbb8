"""ROS1 chunk compression in write_demo_bag: lossless round trip, smaller files, clear errors."""

import numpy as np
import pytest

from drake_lfd.errors import ConfigError
from drake_lfd.io.rosbag.demo_bags import load_demonstration, write_demo_bag
from drake_lfd.preprocess.synthetic import synthetic_demonstration


@pytest.fixture(scope="module")
def demo():
    return synthetic_demonstration(durations=(0.6, 0.8, 0.6))


@pytest.mark.parametrize("compression", ["lz4", "bz2"])
def test_compressed_bag_reads_back_identically_and_is_smaller(demo, tmp_path, compression):
    plain = write_demo_bag(tmp_path / "plain.bag", demo)
    packed = write_demo_bag(tmp_path / f"{compression}.bag", demo, compression=compression)
    a, b = load_demonstration(plain), load_demonstration(packed)
    for field in ("pose_t", "p_BF", "quat_BF", "wrench_t", "F_S"):
        assert np.array_equal(getattr(a, field), getattr(b, field)), field
    assert b.sidecar == a.sidecar
    assert packed.stat().st_size < 0.8 * plain.stat().st_size
    # The chunk record headers say so (ROS1 format 2.0 header field "compression=<name>").
    assert f"compression={compression}".encode() in packed.read_bytes()
    assert b"compression=none" in plain.read_bytes()


@pytest.mark.parametrize("storage, compression, target", [
    ("sqlite3", "lz4", "demo"), ("ros1", "zstd", "demo.bag")])
def test_unavailable_compression_is_a_config_error(demo, tmp_path, storage, compression, target):
    with pytest.raises(ConfigError, match=f"compression '{compression}' is not available for {storage}"):
        write_demo_bag(tmp_path / target, demo, storage=storage, compression=compression)
    assert not list(tmp_path.iterdir())
