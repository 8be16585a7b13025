"""Managed (lifecycle) nodes: the suite's nodes that load a riser configuration.

``ManagedNode`` is an ``rclpy.lifecycle.LifecycleNode`` (ros2/demos ``lifecycle_py``, jazzy)
whose subclass writes three things:

* ``configure()``: read the parameters (riser, settings) and build the core stage, create the
  publishers, subscriptions, services and timers through :meth:`publisher`,
  :meth:`subscription`, :meth:`service` and :meth:`timer` (so that cleanup can remove them);
  an exception (a map of another riser, ``MapMismatchError``; a bad parameter) refuses the
  configuration: the transition FAILS, the node stays *unconfigured*, the reason is logged
  and published on /diagnostics (ERROR);
* ``health()``: the diagnostic task ``TASK`` while configured (monitor/health.py);
* optionally ``activated()`` / ``deactivated()`` / ``release()`` (close a store).

States, as the lifecycle services (``<node>/change_state``, ``<node>/get_state``) drive them:
unconfigured -> configure -> *inactive* (built, subscriptions ignore messages, timers stopped)
-> activate -> *active* (processing and publishing) -> deactivate -> inactive (paused) ->
cleanup -> unconfigured (everything built is gone; a new riser may be set) -> configure ...

Structural parameters (``riser.*``, maps, model sizes) are refused while the node is configured
("read-only while configured") and accepted while it is unconfigured: the next configure reads
them.  Tunable ones (``tunables()``) change the running stage through ``_common.tuning``.

``autostart`` (parameter, default true; or the constructor argument) configures and activates
at once, raising the refusal: the plain executables and ``monitor`` behave as before the nodes
were managed.  ``-p autostart:=false`` leaves the node unconfigured for a lifecycle manager.
"""
from __future__ import annotations

from rcl_interfaces.msg import SetParametersResult
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn

from ..monitor import health
from . import _common as c
from ._diagnostics import declare_updater, tune_period

SUCCESS, FAILURE = TransitionCallbackReturn.SUCCESS, TransitionCallbackReturn.FAILURE


class ManagedNode(LifecycleNode):
    """A lifecycle node built by ``configure()``; see the module docstring."""

    TASK = ""                 # its /diagnostics task (monitor/health.py)
    CONFIG_NODE = ""          # its MonitorConfig fields (``node=``), "" = none

    @c.destroyed_on_failure
    def __init__(self, node_name: str, *, autostart: bool | None = None, **kwargs):
        super().__init__(node_name, **kwargs)
        self.configured = False
        self.active = False
        self.finalized = ""                 # why the node was shut down (lifecycle finalized)
        self.refusal = ""                        # why the last configure failed
        self._refusal_exc: Exception | None = None
        self._entities: list = []
        param_autostart = c.declare(self, "autostart", True,
                                    "configure and activate at start-up (false: stay unconfigured "
                                    "for a lifecycle manager)", read_only=True)
        self.diagnostics = declare_updater(self)
        self.diagnostics.add(self.TASK, self._health)
        # declared from here on (by configure): structural parameters are settable while
        # unconfigured, refused while configured (_common._declare, _guard_structural)
        self.structural_until_cleanup = True
        self.structural: set = set()
        c.tuning(self, {**tune_period(self.diagnostics), **self._guarded(self.tunables())},
                 guard=self._guard_structural)
        if param_autostart if autostart is None else autostart:
            self.start()
        else:
            self.declare_structural()

    def declare_structural(self) -> None:
        """Declare the structural parameters (``riser.*``, this node's MonitorConfig fields) now,
        so that a node left unconfigured for a lifecycle manager takes them before its first
        configure (they were declared by configure, so ``param set`` failed until a
        configure / cleanup round trip).  A value refused here is the refusal the first
        configure reports."""
        try:
            c.declare_riser(self)
            if self.CONFIG_NODE:
                c.declare_monitor_config(self, self.CONFIG_NODE)
        except Exception as exc:
            self.refusal, self._refusal_exc = str(exc), exc
            if self.context.ok():     # (a Ctrl-C during start-up is a stop, not a refusal)
                self.get_logger().error(f"configuration refused: {exc}")

    # ---- what a subclass writes ---------------------------------------------------------
    def configure(self) -> None:
        raise NotImplementedError

    def health(self) -> health.Health:
        raise NotImplementedError

    def tunables(self) -> dict:
        """``_common.tuning`` handlers of the parameters settable while configured."""
        return {}

    def activated(self) -> None:
        pass

    def deactivated(self) -> None:
        pass

    def release(self) -> None:
        """Free what configure() built beyond publishers/subscriptions/timers."""

    # ---- entities that cleanup removes ----------------------------------------------------
    def publisher(self, msg_type, topic: str, qos):
        pub = self.create_publisher(msg_type, topic, qos)
        self._entities.append((self.destroy_publisher, pub))
        return pub

    def subscription(self, msg_type, topic: str, callback, qos):
        """A subscription whose callback runs only while the node is active."""
        def gated(msg):
            if self.active:
                callback(msg)
        sub = self.create_subscription(msg_type, topic, gated, qos)
        self._entities.append((self.destroy_subscription, sub))
        return sub

    def service(self, srv_type, name: str, callback):
        """A service of the configured node (removed by cleanup)."""
        srv = self.create_service(srv_type, name, callback)
        self._entities.append((self.destroy_service, srv))
        return srv

    def timer(self, period_s: float, callback):
        """A timer that runs only while the node is active."""
        t = self.create_timer(period_s, callback)
        if not self.active:
            t.cancel()
        self._entities.append((self.destroy_timer, t))
        return t

    # ---- transitions ----------------------------------------------------------------------
    def start(self) -> None:
        """configure + activate (autostart); the configuration's refusal is raised."""
        if self.trigger_configure() != SUCCESS:
            raise self._refusal_exc or RuntimeError(f"{self.get_name()}: configure failed")
        self.trigger_activate()

    def on_configure(self, state) -> TransitionCallbackReturn:
        try:
            self.configure()
        except Exception as exc:
            self.refusal, self._refusal_exc = str(exc), exc
            if self.context.ok():     # (a Ctrl-C during start-up is a stop, not a refusal)
                self.get_logger().error(f"configuration refused: {exc}")
            self._release_all()
            self.diagnostics.update()
            return FAILURE
        self.configured, self.refusal, self._refusal_exc = True, "", None
        return SUCCESS

    def on_activate(self, state) -> TransitionCallbackReturn:
        self.active = True
        for destroy, entity in self._entities:
            if destroy == self.destroy_timer:
                entity.reset()
        self.activated()
        self.diagnostics.update()
        return SUCCESS

    def on_deactivate(self, state) -> TransitionCallbackReturn:
        self._pause()
        self.deactivated()
        self.diagnostics.update()
        return SUCCESS

    def on_cleanup(self, state) -> TransitionCallbackReturn:
        self._release_all()
        self.diagnostics.update()
        return SUCCESS

    def on_shutdown(self, state) -> TransitionCallbackReturn:
        self._finish("finalized (shut down)")
        return SUCCESS

    def on_error(self, state) -> TransitionCallbackReturn:
        self._finish("finalized (error)")
        return SUCCESS

    def _finish(self, why: str) -> None:
        """Shutdown or error from any state: an active node says its last word first (the
        alarm's last STALE, so the latched verdict is never a stale OK), as deactivate does."""
        was_active = self.active
        self._pause()
        if was_active:
            try:
                self.deactivated()
            except Exception as exc:           # the transition must still finish
                self.get_logger().warning(f"{why}: last message not sent ({exc})")
        self._release_all()
        self.finalized = why
        self.diagnostics.update()

    def destroy_node(self):
        self.active = False
        self._release_all()
        self.diagnostics.destroy()
        done = super().destroy_node()
        c.destroy_lifecycle_state_machine(self)    # rclpy leaves it to the garbage collector
        return done

    # ---- internals ------------------------------------------------------------------------
    def _pause(self) -> None:
        self.active = False
        for destroy, entity in self._entities:
            if destroy == self.destroy_timer:
                entity.cancel()

    def _release_all(self) -> None:
        was = self.configured
        self.configured = False
        try:
            if was:
                self.release()
        finally:
            for destroy, entity in reversed(self._entities):
                destroy(entity)
            self._entities.clear()

    def _health(self) -> health.Health:
        if self.refusal:
            return health.Health(level=health.ERROR, message=f"configuration refused: "
                                 f"{self.refusal}")
        if self.finalized:
            return health.Health(level=health.STALE, message=self.finalized)
        if not self.configured:
            return health.Health(level=health.STALE, message="unconfigured")
        if not self.active:
            return health.Health(level=health.STALE, message="inactive (paused)")
        return self.health()

    def _guarded(self, handlers: dict) -> dict:
        """Tunable handlers apply to the running stage only while configured; unconfigured,
        the value is kept for the next configure (which checks it)."""
        def wrap(prepare):
            def guarded(changes):
                return prepare(changes) if self.configured else (lambda: None)
            return guarded
        return {key: wrap(h) for key, h in handlers.items()}

    def _guard_structural(self, params) -> SetParametersResult | None:
        if not self.configured:
            return None
        fixed = sorted(p.name for p in params if p.name in self.structural)
        if fixed:
            return SetParametersResult(successful=False, reason=(
                f"{', '.join(fixed)}: read-only while {self.get_name()} is configured "
                "(structural: deactivate, cleanup, set, configure)"))
        return None
