"""Faults of the input that only the ROS graph shows: a wrong message type, two sensors, two suites.

The alarm node asks the graph (``get_publishers_info_by_topic``) who publishes the heave topic
and this suite's outputs, and hands plain ``(node, type)`` pairs to these functions; nothing
here imports ROS.  docs/faults.md lists what each finding does to the verdict:

* ``input_faults`` -> the alarm is STALE with this reason (no trustworthy heave):
  - the heave topic is offered ONLY with another message type than ``input_type`` (DDS never
    matches it: the estimator receives nothing and would only say "waiting");
  - more than one node publishes heave of the expected type (two sensors, or two synthetic
    sources): their samples would be mixed into one estimate.
* ``input_notes`` -> appended to every alarm reason and raises /diagnostics to at least WARN,
  the verdict itself unchanged: a publisher of another type beside the sensor of the expected
  type.  DDS does not deliver its messages to this suite, so the sensor's heave is still all
  the estimator receives; making the alarm STALE would blind the monitor to a working sensor
  (it did until 2026-12-24).
* ``suite_notes`` -> appended to every alarm reason and raises /diagnostics to ERROR: another
  node publishes this suite's outputs (a second monitor in the same namespace duplicates the
  alarms and /diagnostics).
"""
from __future__ import annotations

#: ROS type names of the heave inputs, by ``input_type``
HEAVE_TYPES = {"pointstamped": "geometry_msgs/msg/PointStamped",
               "float64": "std_msgs/msg/Float64"}


def _split(publishers, expected_type):
    """(node names of the expected-type endpoints, sorted; the other (node, type) pairs; their
    types and their nodes in words)."""
    pubs = list(publishers)
    right = sorted(n for n, ty in pubs if ty == expected_type)      # endpoints, not names
    wrong = sorted({(n, ty) for n, ty in pubs if ty != expected_type})
    return (right, wrong, ", ".join(sorted({ty for _, ty in wrong})),
            ", ".join(n for n, _ in wrong))


def input_faults(topic: str, publishers, expected_type: str) -> tuple:
    """Findings on the heave topic that leave no trustworthy heave (the alarm is STALE);
    ``publishers``: ``[(node name, type name), ...]``."""
    out = []
    right, wrong, types, nodes = _split(publishers, expected_type)
    if wrong and not right:
        out.append(f"{topic} is offered as {types} by {nodes}; this suite expects "
                   f"{expected_type} (parameter input_type): no heave received")
    if len(right) > 1:
        why = ("samples of two sensors would be mixed; keep one" if len(set(right)) == len(right)
               else "one node name twice: two sensors under one name, whose samples would be "
                    "mixed (keep one), or a restarted sensor whose old endpoint has not expired "
                    "yet (DDS lease, ~20 s)")
        out.append(f"{len(right)} publishers of heave on {topic} ({', '.join(right)}): {why}")
    return tuple(out)


def input_notes(topic: str, publishers, expected_type: str) -> tuple:
    """Findings on the heave topic that leave the verdict standing: publishers of another
    type beside one of the expected type (never delivered to this suite by DDS)."""
    right, wrong, types, nodes = _split(publishers, expected_type)
    if not (wrong and right):
        return ()
    return (f"{topic} is also offered as {types} by {nodes}: not {expected_type}, so never "
            f"received here; heave from {', '.join(sorted(set(right)))}; stop the other "
            f"publisher",)


def suite_notes(outputs: dict) -> tuple:
    """Findings on this suite's outputs; ``outputs``: ``{topic: [publisher node names]}`` of
    topics this suite publishes exactly once (one endpoint more is another suite; two suites
    in one namespace carry the same node names, so endpoints are counted, not names)."""
    dup = {t: nodes for t, nodes in outputs.items() if len(nodes) > 1}
    if not dup:
        return ()
    what = "; ".join(f"{len(n)} publishers of {t} ({', '.join(sorted(n))})"
                     for t, n in sorted(dup.items()))
    return (f"ANOTHER MONITOR in this namespace: {what}: alarms and /diagnostics are "
            "duplicated; run one suite per namespace",)
