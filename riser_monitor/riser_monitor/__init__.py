"""Riser monitor: physics core (``riser_monitor.physics``, no ROS) and ROS 2 nodes."""
