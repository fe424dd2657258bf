"""The NXT brick as a running program sees it: motors and encoders (through the drivetrain),
timers, the debug stream, the display, sound, buttons, sensors, tasks, random numbers, the
flash files, the datalog, Bluetooth and the event monitors.

Every device reads the scheduler's virtual clock; before a motor or encoder is touched, the
drivetrain is brought to the current time, so the plant moves exactly as the program's timing
says. What a program can call or read is declared in nxtemu.lang.intrinsics, each entry naming
its behaviour here by a path (`"display.text_line"`, `"motors.power"`); nxtemu.vm.namespace
binds them under the names the compiler emits.
"""

from __future__ import annotations

import random as _random
from typing import Callable

from nxtemu.brick.bluetooth import Bluetooth
from nxtemu.brick.datalog import Datalog
from nxtemu.brick.digital_pins import DigitalPins
from nxtemu.brick.display import Display
from nxtemu.brick.drive_config import DriveConfig
from nxtemu.brick.drivetrain import Drivetrain
from nxtemu.brick.events import EventMonitors
from nxtemu.brick.files import FlashFiles
from nxtemu.brick.gamepad import NO_GAMEPAD, Gamepad, GamepadReader
from nxtemu.brick.i2c import I2CPorts
from nxtemu.brick.inputs import Buttons, Press
from nxtemu.brick.menu import Menu
from nxtemu.brick.motors import MotorPorts
from nxtemu.brick.rs485 import HighSpeedPort
from nxtemu.brick.sensors import Sensors
from nxtemu.brick.sound import Sound
from nxtemu.brick.strings import StringLibrary
from nxtemu.brick.system import FIRMWARE_DATE, FIRMWARE_VERSION, DebugStream, Settings, Timers, Warnings
from nxtemu.brick.tasks import TaskControl
from nxtemu.brick.tetrix import TetrixControllers
from nxtemu.brick.timeline import Timeline
from nxtemu.brick.trace import TraceRecorder
from nxtemu.brick.trace_samples import DeferredSamples
from nxtemu.lang.intrinsics import DEVICES, DeviceVar
from nxtemu.numeric.cstrings import fit_text
from nxtemu.robot.world import EMPTY_WORLD, World
from nxtemu.vm.run_types import DEFAULT_PRIORITY, PowerOff, StopProgram
from nxtemu.vm.scheduler import Scheduler

# clearAll's TClearCommandAction bits that the emulator acts on (actOnTimers, actOnEvents, actOnMotors,
# actOnDatalog)
CLEAR_TIMERS, CLEAR_EVENTS, CLEAR_MOTORS, CLEAR_DATALOG = 1, 16, 64, 128
CLEARED = CLEAR_TIMERS | CLEAR_EVENTS | CLEAR_MOTORS | CLEAR_DATALOG
IO_MODULE_NOT_FOUND = 144  # TFileIOResult's ioRsltModuleNotFound
# The settings the brick keeps, at their initial values.
INITIAL_SETTINGS = {d.name: d.initial for d in DEVICES.values()
                    if isinstance(d, DeviceVar) and d.initial is not None}


class Brick:
    """The devices on the drivetrain it is given (whose wall guard, if any, the touch sensors
    also feel), in `world`."""

    def __init__(self, drivetrain: Drivetrain, seed: int = 0, world: World = EMPTY_WORLD,
                 buttons: tuple[Press, ...] = (), touch: tuple[Press, ...] = (),
                 gamepad: Gamepad = NO_GAMEPAD):
        self.drivetrain = drivetrain
        self.walls = drivetrain.walls  # None without walls
        self.motors = MotorPorts(drivetrain, self.synced_now, self.sample)
        self.motors.sync = self.sync
        self.sensors = Sensors(drivetrain, self.synced_now, world, touch, self.walls, now=self.now_ns)
        self.warnings = Warnings()
        self.display = Display(self.now_ns, self.warnings.once)
        self.sound = Sound(self.now_ns, self.warnings.once)
        self.buttons = Buttons(buttons, self.now_ns)
        self.menu = Menu(self.display, self.buttons, self.warnings.once)  # ROBOTC 4.x's LCD menu
        self.timers = Timers(self.now_ns)
        self.debug = DebugStream()
        self.settings = Settings(INITIAL_SETTINGS, self.warnings.once)
        self.files = FlashFiles(self.warnings.once)  # empty; api.run_program may load a directory
        self.datalog = Datalog(self.timers.system_ms, self.files, self.warnings.once)
        self.motors.warn = self.sensors.warn = self.warnings.once
        self.digital_pins = DigitalPins(self.warnings.once)
        self.i2c = I2CPorts(self.sensors, self.warnings.once, self.now_ns)
        self.rs485 = HighSpeedPort(self.sensors.set_type, self.warnings.once)
        self.bluetooth = Bluetooth(self.now_ns, self.settings, self.warnings.once)  # api joins radios
        self._scheduler: Scheduler | None = None  # set once the program is loaded
        self.tasks = TaskControl(self.the_scheduler)
        self.events = EventMonitors(self.sensors, self.timers, self.bluetooth, self.sync, self.now_ns,
                                    self.the_scheduler, self.warnings.once, self._poll_first)
        self.strings = StringLibrary()
        self.rng = _random.Random(seed)
        self._recorder: TraceRecorder | None = None
        self._timeline: Timeline | None = None
        self._implied: DeferredSamples | None = None  # the recorder's log, when samples are implied
        # FTC: the HiTechnic controllers (configured from the program's pragmas) and the field
        self.tetrix = TetrixControllers(drivetrain, self.now_ns, self.synced_now, self.warnings.once)
        self.motors.tetrix = self.tetrix
        self.gamepad = GamepadReader(gamepad, self.now_ns)
        # ROBOTC 4.x's drive-train and joystick configuration, and the PC joystick (3.x, 4.x)
        self.drive_config = DriveConfig(self.gamepad, self.warnings.once)

    # time ---------------------------------------------------------------------------------------
    @property
    def scheduler(self) -> Scheduler | None:
        return self._scheduler

    @scheduler.setter
    def scheduler(self, scheduler: Scheduler | None) -> None:
        """The program's scheduler; the timers, the sensors' held readings and the LCD's line
        events, read or made in busy loops, ask it the time directly."""
        self._scheduler = scheduler
        clock = self.now_ns if scheduler is None else scheduler.now_ns
        self.timers.clock = self.sensors.now = self.display.clock = clock
        if scheduler is not None:
            self.motors.clock = scheduler.ns  # the inline clock (MotorPorts.clock)

    def now_ns(self) -> int:
        scheduler = self._scheduler
        assert scheduler is not None
        return scheduler.now_ns()

    @property
    def recorder(self) -> TraceRecorder | None:
        return self._recorder

    @recorder.setter
    def recorder(self, recorder: TraceRecorder | None) -> None:
        """The trace's recorder, before the run: it takes snapshots when the drivetrain's
        state has a closed form at every instant (Drivetrain.closed_form)."""
        self._recorder = recorder
        self.motors.tracing = recorder is not None  # without a recorder, sample does nothing
        self.motors.recorder = recorder  # whose samples the motors' inline clock sees due
        d = self.drivetrain
        if recorder is not None and d.closed_form:
            recorder.defer(d, d.robot.wheel_radius, d.robot.axle_length, d.motors[0].quantised,
                           self.motors.saturated)
        self._bind_samples()

    @property
    def timeline(self) -> Timeline | None:
        """With a recorder, for a replay: the LCD, sensors and debug stream at every sample."""
        return self._timeline

    @timeline.setter
    def timeline(self, timeline: Timeline | None) -> None:
        self._timeline = timeline
        self._bind_samples()

    def _bind_samples(self) -> None:
        """Where the samples go. With snapshots and nothing read at each sample, a motor
        command's row goes straight to the log, the periodic samples are implied by the
        period and the recorder's next instant is where the log's block is due to be cut
        (nxtemu.brick.trace_samples); otherwise each sample is taken by `sample`."""
        recorder = self._recorder
        deferred = recorder.deferred if recorder is not None else None
        self._implied = None
        if deferred is not None:
            deferred.implicit = not deferred.watch and self._timeline is None
            if deferred.implicit:
                self._implied = deferred
            recorder.next_ns = deferred.due_ns if deferred.implicit else 0
        self.motors.log_rows(self._implied)

    def sync(self, t_ns: int) -> None:
        """Bring the drivetrain to time t (never backwards), taking the trace's samples on the
        way: each one, or, when they are implied, the blocks of them due by t."""
        recorder = self._recorder
        if recorder is not None and recorder.next_ns <= t_ns:
            implied = self._implied
            if implied is not None:  # the firmware's changes up to t logged first
                self._advance(t_ns)
                implied.cut_due(t_ns)
                recorder.next_ns = implied.due_ns
                return
            self._take_samples(recorder, t_ns)
        t = t_ns / 1e9  # _advance, written out (this runs at every event), and advance_to with
        d = self.drivetrain  # it when the firmware has no instant before t: the same clock
        if t > d.time:
            if d.firmware.next_event <= t:
                d.advance_to(t)
            else:
                d.time = t

    def _take_samples(self, recorder: TraceRecorder, t_ns: int) -> None:
        """The samples due up to t_ns, the drivetrain brought to each (through the firmware's
        instants before it)."""
        while recorder.next_ns <= t_ns:
            self._advance(recorder.next_ns)
            self.sample(recorder.next_ns)
            recorder.next_ns += recorder.period_ns

    def _advance(self, t_ns: int) -> None:
        t = t_ns / 1e9
        if t > self.drivetrain.time:
            self.drivetrain.advance_to(t)

    def sample(self, t_ns: int) -> None:
        """The trace's sample at t_ns, the drivetrain's time: a snapshot of it, or (without a
        closed form) the state read there, which brings the motors and the plant to it."""
        recorder = self._recorder
        if recorder is None:
            return
        d, deferred = self.drivetrain, recorder.deferred
        if deferred is not None:
            deferred.sample(t_ns)
        else:
            motors = [(d.applied_power(p), d.wheel_speed(p), d.encoder(p), self.motors.saturated[p])
                      for p in range(3)]
            recorder.record(t_ns, d.pose, motors)
        if self._timeline is not None:
            self._timeline.record(t_ns, self.now_ns(), self.display, self.sensors, self.debug)

    def synced_now(self) -> int:
        """The time now, the drivetrain brought to it: what every motor command and encoder
        read starts with."""
        now = self._scheduler.now_ns()
        recorder = self._recorder
        if recorder is not None:
            motors = self.motors
            if len(motors.row_times) >= motors.row_room:  # as in MotorPorts.bring_to
                motors.rows_full()
            if recorder.next_ns <= now:
                self.sync(now)  # samples are due
                return now
        t = now / 1e9  # sync's tail, written out: no sample is due
        d = self.drivetrain
        if t > d.time:
            if d.firmware.next_event <= t:
                d.advance_to(t)
            else:
                d.time = t
        return now

    def _poll_first(self) -> None:
        """Once an event's source is watched: a motor command, an encoder or a sensor read makes
        the polls due before it brings the drivetrain to now, so that each poll sees the robot
        at its own instant, not at the running task's (docs/events.md)."""
        events, synced_now, motors = self.events, self.synced_now, self.motors
        bring_to = motors.bring_to

        def polled_now() -> int:
            events.present()
            return synced_now()

        def polled_bring_to(ops: int, now0: int) -> None:  # the motors' path by the inline clock
            events.catch_up(now0 + ops * motors.clock["_opns"])
            bring_to(ops, now0)

        motors.synced_now = self.tetrix.synced_now = self.sensors.clock = polled_now
        motors.bring_to = polled_bring_to  # type: ignore[method-assign]

    def the_scheduler(self) -> Scheduler:
        assert self.scheduler is not None
        return self.scheduler

    # waits and tasks ----------------------------------------------------------------------------
    def wait_ms(self, ms: int) -> float:
        """What the task yields: the time to sleep, in ms (a negative wait is no wait)."""
        return ms if ms > 0 else 0

    def wait_10ms(self, ticks: int) -> float:
        return max(ticks, 0) * 10

    def start_task(self, index: int, priority: int = DEFAULT_PRIORITY) -> None:
        self.scheduler.start(index, priority)

    def stop_task(self, index: int) -> None:
        self.scheduler.stop(index)

    def stop_all_tasks(self) -> None:
        raise StopProgram

    def priority(self) -> int:
        return self.scheduler.priority()

    def set_priority(self, priority: int) -> None:
        self.scheduler.set_priority(priority)

    def hog_cpu(self) -> None:
        self.scheduler.hog(True)

    def release_cpu(self) -> None:
        self.scheduler.hog(False)

    def abort_timeslice(self) -> None:
        return None

    @property
    def debug_lines(self) -> list[str]:
        return self.debug.lines

    # numbers, battery, power, the exit button -------------------------------------------------
    def random(self, n: int) -> int:
        """0 .. n-1 (0 for n <= 0), from a seeded generator so every run is the same."""
        return self.rng.randrange(n) if n > 0 else 0

    def rand(self) -> int:
        """rand(): the header's `random[0x7FFF]`."""
        return self.random(0x7FFF)

    def rand_long(self) -> int:
        """randlong(): a random non-negative long."""
        return self.rng.randrange(1 << 31)

    def srand(self, seed: int) -> None:
        self.rng.seed(seed)

    def battery_mv(self) -> int:
        """nImmediateBatteryLevel and nAvgBatteryLevel: the robot's battery, steady."""
        return int(round(self.drivetrain.robot.motor.battery_v * 1000))

    def power_off(self) -> None:
        """powerOff(): the brick switches off; the run ends with the status "powered_off"."""
        raise PowerOff

    def alive(self) -> None:
        """alive(): restarts the brick's sleep timer, which never runs out while a program runs
        here (nPowerDownDelayMinutes is only kept)."""

    def firmware_version(self) -> int:
        return FIRMWARE_VERSION

    def firmware_date(self, container, key) -> None:
        """getFirmwareDate / getFirmwareBuildDate: the firmware's build date, as text."""
        container[key] = fit_text(container[key], FIRMWARE_DATE, "getFirmwareDate")

    def clear_items(self, flags: int) -> None:
        """clearAll(flags), TClearCommandAction's bits: actOnTimers clears T1-T4, actOnEvents
        undefines the events, actOnMotors stops motorA-motorC, actOnDatalog empties the datalog;
        the other items are said once in the warnings (docs/robotc-facts.md)."""
        if flags & CLEAR_TIMERS:
            for timer in range(4):
                self.timers.clear(timer)
        if flags & CLEAR_EVENTS:
            self.events.clear_all()
        if flags & CLEAR_MOTORS:
            for port in range(3):
                self.motors.set_power(port, 0)
        if flags & CLEAR_DATALOG:
            self.datalog.clear()
        if flags & ~CLEARED:
            self.warnings.once("clearAll: only timers, events, motors and the datalog are cleared by "
                               "the emulator (sensors, variables, task stacks, breakpoints and the "
                               "flash program are not)")

    def breakpoint(self, number: int, memory: int, offset: int) -> None:
        """setBreakpoint: ROBOTC's debugger would stop there; none is attached to the emulator."""
        self.warnings.once("setBreakpoint: no debugger is attached to the emulator; the program runs on")

    def io_map(self, what: str, module: str, result, rkey, *buffer_offset_count) -> None:
        """nxtReadIOMap / nxtWriteIOMap: the firmware modules' memory maps are not emulated; the
        result is ioRsltModuleNotFound and the buffer is left as it was."""
        self.warnings.once(f"{what}: the firmware's IO maps are not emulated (it gives "
                           "ioRsltModuleNotFound and moves no bytes)")
        result[rkey] = IO_MODULE_NOT_FOUND

    def encoder_and_time(self, motor: int, encoder, ekey, stamp, skey) -> None:
        """4.x getEncoderAndTimeStamp(motor, &encoder, &time): nMotorEncoder[motor] and nSysTime,
        read at one instant."""
        encoder[ekey] = self.motors.encoder(motor)
        stamp[skey] = self.timers.system_ms()

    def set_button_task(self, value: int) -> None:
        """nNxtButtonTask: -1 leaves the buttons to the firmware, any other value gives them to
        the program; a task's number would also start that task at every press."""
        if value >= 0:
            self.warnings.once("nNxtButtonTask names a task: it is not started at button presses")
        self.settings.write("nNxtButtonTask", value)

    @property
    def exit_clock(self) -> Callable[[], int | None] | None:
        """What the scheduler asks for the exit button's click (`exit_ns`), or None when no
        presses are scripted: the program can never be ended by it, so no event need ask."""
        return self.exit_ns if self.buttons.presses else None

    def exit_ns(self) -> int | None:
        """When the exit button ends the program: at the press that makes nNxtExitClicks
        clicks in a row (None: it does not). The scheduler asks at every event, and only with
        scripted presses (`exit_clock`)."""
        return self.buttons.exit_click_ns(self.settings.read("nNxtExitClicks"))
