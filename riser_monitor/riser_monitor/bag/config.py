"""The monitor's effective configuration in a bag: one MCAP Metadata record, ``riser_monitor_config``.

Live, the ``monitor`` publishes its effective configuration (riser parameters, tension model,
map names and fingerprints, chain settings: ``monitor.config.effective_configuration``) as JSON
on the latched topic ``riser/config`` (std_msgs/String, transient local); the recorder stores
the topic and writes the JSON into a Metadata record of every bag file.  ``replay --offline``
rebuilds the chain from it by default (``--param`` overrides riser fields), so a bag is judged
offline as it was judged live.  No ROS here.
"""
from __future__ import annotations

import json

CONFIG_TOPIC = "riser/config"
CONFIG_TYPE = "std_msgs/msg/String"
METADATA_NAME = "riser_monitor_config"
METADATA_KEY = "json"


def to_metadata(configuration: dict) -> dict[str, str]:
    """``{"json": <compact JSON>}`` for BagWriter.add_metadata."""
    return {METADATA_KEY: json.dumps(configuration, sort_keys=True, allow_nan=True)}


def from_metadata(records: list[dict[str, str]]) -> dict | None:
    """The newest configuration among a bag's ``riser_monitor_config`` records (None: none)."""
    for rec in reversed(records):
        if METADATA_KEY in rec:
            return json.loads(rec[METADATA_KEY])
    return None


def read_configuration(reader) -> dict | None:
    """The configuration recorded in ``reader``'s bag (a ``BagReader``), or None."""
    return from_metadata(reader.metadata_records(METADATA_NAME))
