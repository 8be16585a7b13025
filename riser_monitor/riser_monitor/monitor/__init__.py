"""The monitoring chain as plain Python (no ROS): heave screening and estimation, sea state,
stability assessment, the real-time simulator stage and the alarm policy, driven alike by the ROS
nodes, the offline bag analysis, the tests and the benchmarks (``chain.MonitorPipeline``).

Never imports rclpy or message packages (a test checks this)."""
