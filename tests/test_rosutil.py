"""The test harness itself: concurrent test runs get different DDS domains, spin_until keeps its word."""
from __future__ import annotations

import os
import subprocess
import sys
import time

import rosutil

HOLDER = r"""
import sys
sys.path.insert(0, sys.argv[1])
import rosutil
print(rosutil.claim_private_domain_id(start_hint=int(sys.argv[2])), flush=True)
sys.stdin.read()   # hold the claim until the parent closes our stdin
"""


def test_concurrent_test_runs_never_share_a_ros_domain(ros_domain_id):
    here = os.path.dirname(os.path.abspath(rosutil.__file__))
    holders = []
    try:
        ids = [ros_domain_id]
        for _ in range(2):
            # Same start hint as this process: without the lock they would all pick the same id.
            p = subprocess.Popen([sys.executable, "-c", HOLDER, here, str(ros_domain_id - 1)],
                                 stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
            holders.append(p)
            ids.append(int(p.stdout.readline()))
        assert len(set(ids)) == 3, ids
        assert all(i in rosutil.DOMAIN_ID_RANGE for i in ids)
        assert os.environ["ROS_DOMAIN_ID"] == str(ros_domain_id)
        assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    finally:
        for p in holders:
            p.stdin.close()
            p.wait(timeout=10)


def test_spin_until_checks_first_and_gives_up_only_after_the_timeout(ros):
    ros.create_node("idle")
    calls = []
    assert ros.spin_until(lambda: calls.append(1) or True, timeout_s=5.0) is True
    assert calls == [1]  # true at once: no spinning, no waiting
    t0 = time.monotonic()
    assert ros.spin_until(lambda: False, timeout_s=0.3) is False
    assert time.monotonic() - t0 >= 0.3


def test_spin_until_wakes_on_the_callback_that_makes_it_true(ros):
    from std_msgs.msg import String

    node = ros.create_node("echo")
    got = ros.collect(node, String, "test/wake")
    pub = node.create_publisher(String, "test/wake", 10)
    assert ros.wait_for_subscribers(pub, 1, timeout_s=10.0)
    pub.publish(String(data="riser"))
    assert ros.spin_until(lambda: got, timeout_s=10.0)
    assert got[0].data == "riser"
