import time

import numpy as np
import pytest
from drake import lcmt_panda_command, lcmt_panda_status


@pytest.fixture
def position_command():
    """make(q, utime=None): an lcmt_panda_command in position mode to joint positions q, stamped
    with the wall clock unless `utime` is given."""
    def make(q, utime=None):
        message = lcmt_panda_command()
        message.utime = int(time.time() * 1e6) if utime is None else utime
        message.control_mode_expected = lcmt_panda_status.CONTROL_MODE_POSITION
        message.num_joint_position, message.joint_position = 7, list(np.asarray(q, dtype=float))
        return message
    return make
