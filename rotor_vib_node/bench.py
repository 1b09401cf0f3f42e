"""``rotor-vib bench``: speed of the stepping variants measured in one process, on one scenario.

Variants, all on the same rotor, speed and step:

* ``naive``: the full-order Newmark-NR a researcher would write in numpy: the Jacobian assembled
  and solved densely (``numpy.linalg.solve``) at every Newton iteration. The baseline.
* ``full``: the full-order model with the compiled kernel (factorisations reused, Woodbury update).
* ``reduced``: the Craig-Bampton model with the compiled kernel: the real-time engine.

Reported per variant: steps per second, real-time factor at the step (simulated s per wall s),
ratio to the baseline, peak resident memory of the process so far. Also: the per-frame cost
distribution of the reduced engine in 1 ms frames during a speed ramp (median, p99, max against the
1 ms deadline), how the cost grows with mesh refinement and ball count, batched stepping of many
rotors with 1 and 2 threads, the faults' and the sensors' rows, what each ingredient of the
health-monitoring configuration costs a step (:func:`ingredient_rows`), and issue 19's targets
against this run's figures (:data:`TARGETS`). ``scripts/bench_against.py`` runs this benchmark
and an earlier commit's in one run, for ratios against that code.
"""

from __future__ import annotations

import os
import resource
import time

import numpy as np

from .model.assembly import assemble
from .model.definition import load_rotor, RotorDefinition
from .solver.engine import Engine
from .solver.engines import make_stepper
from .solver.newmark import Inputs, NewmarkSolver
from .solver.system import RotorSystem
from .units import RAD_S_PER_RPM as RPM


def peak_rss_mb() -> float:
    """Return the process's peak resident memory in MB."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def naive_steps(model, speed_rad_s: float, h: float, n_steps: int) -> float:
    """Wall time of ``n_steps`` naive dense Newmark-NR steps (module docstring)."""
    system = RotorSystem(model)
    solver = NewmarkSolver(system)
    st = solver.initial_state(Inputs(speed_rad_s))
    s = solver.settings
    M = system.M
    D = system.C + speed_rad_s * system.G
    K = system.K
    nl = system.nl_dofs
    c_a, c_v = 1.0 / (s.beta * h * h), s.gamma / (s.beta * h)
    q, v, a = st.q.copy(), st.v.copy(), st.a.copy()
    psi, cages = 0.0, np.zeros(len(system.angle_ratios()))
    ratios = system.angle_ratios()
    t0 = time.perf_counter()
    for _ in range(n_steps):
        psi_new = psi + speed_rad_s * h
        cages_new = cages + ratios * speed_rad_s * h
        F = system.external_force(
            speed_rad_s, 0.0, psi_new, st_maneuver := Inputs(speed_rad_s).maneuver
        )
        q_pred = q + h * v + h * h * (0.5 - s.beta) * a
        v_pred = v + h * (1 - s.gamma) * a
        x = q + h * v + 0.5 * h * h * a
        for _it in range(s.max_iterations):
            aa = (x - q_pred) * c_a
            vv = v_pred + s.gamma * h * aa
            f, T = system.nonlinear(x, vv, cages_new, c_v, psi_new, speed_rad_s * h)
            R = M @ aa + D @ vv + K @ x + f - F
            J = c_a * M + c_v * D + K
            J[np.ix_(nl, nl)] += T
            dq = np.linalg.solve(J, -R)
            x = x + dq
            if np.max(np.abs(dq)) <= s.qtol * max(np.max(np.abs(x)), s.q_ref_m):
                break
        a = (x - q_pred) * c_a
        v = v_pred + s.gamma * h * a
        q = x
        psi, cages = psi_new, cages_new
    del st_maneuver
    return time.perf_counter() - t0


def engine_steps(
    engine: Engine, speed_rad_s: float, n_steps: int, frame: int = 100, blocks: int = 3
) -> float:
    """Return the wall time of ``n_steps`` engine steps at a steady speed, in frames.

    Timed in ``blocks`` blocks (this machine's speed drifts from minute to minute): the median
    block's wall time, scaled to ``n_steps``.
    """
    st = engine.initial_state(Inputs(speed_rad_s))
    engine.advance(st, frame, lambda t: Inputs(speed_rad_s))  # warm-up: compile, caches
    per_block = max(1, -(-n_steps // (frame * blocks)))  # frames per block
    walls = []
    for _ in range(blocks):
        t0 = time.perf_counter()
        for _ in range(per_block):
            engine.advance(st, frame, lambda t: Inputs(speed_rad_s))
        walls.append(time.perf_counter() - t0)
    return float(np.median(walls)) * n_steps / (per_block * frame)


BENCH_FAULTS = [
    {
        'type': 'outer_race_spall',
        'location': 'left',
        'width_mm': 1.0,
        'depth_mm': 0.02,
        'slip_percent': 1.0,
    },
    {'type': 'inner_race_spall', 'location': 'left', 'width_mm': 1.0, 'depth_mm': 0.02},
    {'type': 'ball_spall', 'location': 'right', 'width_mm': 0.8, 'depth_mm': 0.02},
    {'type': 'unbalance_change', 'location': 'disk1', 'magnitude_kg_m': 3e-5},
    {'type': 'oil_loss', 'location': 'right', 'severity': 0.5},
    {'type': 'damper_wear', 'location': 'left'},
    {'type': 'spring_crack', 'location': 'right'},
    {
        'type': 'rub',
        'location': 'disk1',
        'radial_clearance_mm': 0.06,
        'contact_stiffness_N_m': 2e7,
        'friction': 0.1,
    },
    {'type': 'crack', 'location': 'disk2', 'depth_ratio': 0.3},
]


def faulted_steps(model, h: float, speed_rad_s: float, n_steps: int, faults: list, blocks=5):
    """Return the wall times of ``n_steps`` reduced-engine steps with ``faults`` active.

    As a simulation runs them: the faults' frame (1 ms) applied before each frame's steps; after
    0.1 s from rest. Timed in ``blocks`` blocks: returns the median and the best block's wall time
    for ``n_steps`` (this machine's speed varies from minute to minute by up to 1.7x, so one
    figure is not enough), and the Newton iterations per step.
    """
    from .model.faults import fault_cracks, fault_elements, parse_faults

    e = Engine(
        model,
        h,
        reduced=True,
        output_index=np.arange(8),
        fault_elements=fault_elements(faults, 'bench', model),
        fault_cracks=fault_cracks(faults, 'bench', model),
    )
    fs = parse_faults(faults, 'bench', e.system)
    frame = max(1, int(round(1e-3 / h)))
    st = e.initial_state(Inputs(speed_rad_s))

    def step() -> None:
        e.apply_faults(fs.frame(st.t + 0.5 * frame * h, e.system, speed_rad_s))
        e.advance(st, frame, lambda t: Inputs(speed_rad_s))

    for _ in range(100):
        step()  # 0.1 s: compile, caches, and the start from rest (contacts settle)
    iterations = e.iterations
    per_block = max(1, -(-n_steps // (frame * blocks)))  # frames per block
    walls = []
    for _ in range(blocks):
        t0 = time.perf_counter()
        for _ in range(per_block):
            step()
        walls.append((time.perf_counter() - t0) * n_steps / (per_block * frame))
    done = blocks * per_block * frame
    return float(np.median(walls)), min(walls), (e.iterations - iterations) / done


def fault_rows(model, h: float, speed_rad_s: float, n_steps: int) -> list[dict]:
    """Return the real-time factor with every fault type at once, and with each alone.

    The first row is the same loop without faults (1 ms frames, as the simulation steps: the
    fair baseline for the fault rows). ``rtf``: of the median block, ``rtf_best``: of the best.
    """
    rows = []
    cases = [('none (1 ms frames)', []), ('all at once', BENCH_FAULTS)]
    for name, faults in cases + [(f['type'], [f]) for f in BENCH_FAULTS]:
        wall, best, its = faulted_steps(model, h, speed_rad_s, n_steps, faults)
        rows.append(
            {
                'faults': name,
                'us_per_step': wall / n_steps * 1e6,
                'rtf': n_steps * h / wall,
                'rtf_best': n_steps * h / best,
                'iterations_per_step': its,
            }
        )
    return rows


SENSOR_SCENARIO = 'scenarios/sensors/casing_25k6.yaml'  # the full sensor set (config/)


def sensor_simulation(
    defn: RotorDefinition,
    speed_rad_s: float,
    rate_hz: float | None,
    faults: list,
    casing_model: str = 'flexible',
    step_s: float = 2e-5,
    engine: str = 'reduced',
):
    """Return a simulation of the packaged full sensor set on the flexible casings.

    :data:`SENSOR_SCENARIO`'s channels at ``rate_hz``, ``faults`` active, a steady speed, the
    other streams at 5120 Hz, the internal step the sensor rate needs (at most ``step_s``).
    ``rate_hz=None``: no sensors (the step is then ``step_s``, rounded to divide the streams'
    period); ``casing_model``: the rotor's (``rigid``: the paper's); ``engine``: by name
    (``solver.engines``).
    """
    from dataclasses import replace

    from .model.faults import fault_cracks, fault_elements, parse_faults
    from .packaged import config_path
    from .sensors import parse_sensors
    from .solver.simulation import Simulation
    from .validation import load_yaml

    model = assemble(replace(defn, casing_model=casing_model))
    sensors = None
    if rate_hz is not None:
        channels = load_yaml(config_path(*SENSOR_SCENARIO.split('/')))
        channels = channels['sensors']['channels']
        sensors = parse_sensors({'rate_hz': rate_hz, 'channels': channels}, 'bench', model)
    sim = Simulation(
        model,
        lambda t: Inputs(speed_rad_s),
        5120.0,
        step_s,
        sensors=sensors,
        engine=engine,
        fault_elements=fault_elements(faults, 'bench', model),
        fault_cracks=fault_cracks(faults, 'bench', model),
    )
    sim.faults = parse_faults(faults, 'bench', sim.system)
    return sim


def timed_simulation(sim, seconds: float = 0.05, blocks: int = 5) -> dict:
    """Time ``blocks`` blocks of ``seconds`` of ``sim`` after 0.1 s from rest; return the figures.

    1 ms frames, as a simulation runs; the first 0.1 s (compile, caches, the contacts settle) is
    not timed. Several blocks, since this machine's speed varies by up to 1.7x from minute to
    minute: ``rtf`` and ``us_per_step`` of the median block, ``rtf_best`` of the best; with the
    simulation's ``internal_step_s`` and ``dof``.
    """
    n = int(round(seconds / sim.h))
    sim.run_steps(int(round(0.1 / sim.h)))
    sim.take_sensor_batches()
    walls = []
    for _ in range(blocks):
        t0 = time.perf_counter()
        sim.run_steps(n)
        walls.append(time.perf_counter() - t0)
        sim.take_sensor_batches()
    median = float(np.median(walls))
    return {
        'internal_step_s': sim.h,
        'dof': sim.engine.n,
        'rtf': seconds / median,
        'rtf_best': seconds / min(walls),
        'us_per_step': median * sim.h / seconds * 1e6,
    }


SENSOR_CASES = ((25600.0, []), (51200.0, []), (25600.0, BENCH_FAULTS), (51200.0, BENCH_FAULTS),
                (51200.0, BENCH_FAULTS[:1]))
SENSOR_ENGINES = ('reduced', 'modal')  # Newmark, and the exponential engine (auto with sensors)


def sensor_rows(defn: RotorDefinition, speed_rad_s: float, seconds: float = 0.05) -> list[dict]:
    """Return the real-time factor of a whole simulation with the casings and the sensors.

    :func:`sensor_simulation` at 25.6 and 51.2 kHz, healthy, with every fault of
    :data:`BENCH_FAULTS` (the health-monitoring configuration) and with its first alone, by each
    engine of :data:`SENSOR_ENGINES` at its own step with these sensors (the modal engine's at
    most ``MODAL_SENSOR_STEP_S``: one step a sample, 19.5 us); 1 ms frames; timed in five blocks of
    ``seconds`` after 0.1 s from rest (:func:`timed_simulation`; median, best).
    """
    rows = []
    for engine in SENSOR_ENGINES:
        for rate, faults in SENSOR_CASES:
            sim = sensor_simulation(defn, speed_rad_s, rate, faults, engine=engine)
            rows.append(
                {
                    'engine': engine,
                    'sensor_rate_hz': rate,
                    'faults': _fault_label(faults),
                    'channels': len(sim.sensors.channels),
                    **timed_simulation(sim, seconds),
                }
            )
    return rows


def _fault_label(faults: list) -> str:
    """Return 'none', 'every type' or the one fault's type."""
    if not faults:
        return 'none'
    return faults[0]['type'] if len(faults) == 1 else 'every type'


HM_RATE_HZ = 51200.0  # the health-monitoring configuration's sensor rate (issue 19)


def ingredient_rows(
    defn: RotorDefinition, speed_rad_s: float, rate_hz: float = HM_RATE_HZ, seconds: float = 0.05
) -> list[dict]:
    """Return what each ingredient of the health-monitoring configuration costs a step.

    The configuration: flexible casings, the full sensor set at ``rate_hz``, every fault type of
    :data:`BENCH_FAULTS`, at the step the sensors need (``steps_per_sample`` steps a sample: 9.77
    us at 51.2 kHz). Built up one ingredient a row, each row on the one named in ``base``: the
    healthy reduced engine on the paper's rigid casings at the real-time engine's 20 us step, the
    same at the configuration's step, the flexible casings, the sensors, every fault; then each
    fault type alone on the casings and sensors. A whole simulation in 1 ms frames
    (:func:`timed_simulation`, median of five blocks); ``us_per_step`` and its increment over the
    base row; ``rtf`` at the row's own step.
    """
    probe = sensor_simulation(defn, speed_rad_s, rate_hz, [])  # the step and the channels
    h = probe.h
    rigid, flexible = {'rate_hz': None, 'casing_model': 'rigid'}, {'rate_hz': None, 'step_s': h}
    sensed = {'rate_hz': rate_hz}
    cases = [
        ('healthy, rigid casings, real-time step', None, rigid),
        (f'the same at the {h * 1e6:.2f} us step', 0, {**rigid, 'step_s': h}),
        ('+ flexible casings', 1, flexible),
        (f'+ {len(probe.sensors.channels)} sensor channels at {rate_hz / 1e3:g} kHz', 2, sensed),
        ('+ every fault type', 3, {**sensed, 'faults': BENCH_FAULTS}),
    ]
    cases += [(f'+ {f["type"]} alone', 3, {**sensed, 'faults': [f]}) for f in BENCH_FAULTS]
    rows: list[dict] = []
    for name, base, kw in cases:
        # the sensors' row is the probe's configuration: time the probe, not a second build
        if kw is sensed:
            sim = probe
        else:
            sim = sensor_simulation(defn, speed_rad_s, **{'faults': [], **kw})
        r = {'ingredient': name, 'base': base, **timed_simulation(sim, seconds)}
        r['increment_us'] = None if base is None else r['us_per_step'] - rows[base]['us_per_step']
        rows.append(r)
    return rows


def profile_rows(defn: RotorDefinition, speed_rad_s: float, h: float) -> list[dict]:
    """Return the kernel's per-phase cost (``kernel_profile``) in the bench's configurations.

    The healthy reduced engine on the paper's rigid casings at ``h``, the flexible casings with
    the full sensor set at 25.6 kHz, and the health-monitoring configuration (every fault,
    51.2 kHz); then the modal engine on the casings with the sensors at 51.2 kHz, healthy and with
    every fault (its own phases).
    """
    from dataclasses import replace

    from .solver.kernel_profile import profile_simulation
    from .solver.simulation import Simulation

    def healthy():
        sim = Simulation(
            assemble(replace(defn, casing_model='rigid')), lambda t: Inputs(speed_rad_s), 5000.0, h
        )
        sim.run_steps(int(round(0.05 / sim.h)))
        return sim

    def sensors(rate, faults, engine='reduced'):
        def make():
            sim = sensor_simulation(defn, speed_rad_s, rate, faults, engine=engine)
            sim.run_steps(int(round(0.05 / sim.h)))  # and profile_simulation warms up as much
            return sim

        return make

    cases = [
        ('healthy, rigid casings', healthy),
        ('casings, sensors 25.6k', sensors(25600.0, [])),
        ('every fault, 51.2k', sensors(51200.0, BENCH_FAULTS)),
        ('modal: casings, sensors 51.2k', sensors(51200.0, [], 'modal')),
        ('modal: every fault, 51.2k', sensors(51200.0, BENCH_FAULTS, 'modal')),
    ]
    rows = []
    for name, make in cases:
        r = profile_simulation(make)
        r['case'] = name
        rows.append(r)
    return rows


def frame_costs(
    model, h: float, frame_s: float = 1e-3, ramp_s: float = 0.2, ramps: int = 3
) -> dict:
    """Measure the per-frame wall cost of the reduced engine in a 45000 -> 3000 rpm ramp.

    ``ramps`` ramps, one after the other from 45000 rpm (a state at rest each): a ramp has 200
    frames, so its p99 is its second-worst frame, and this machine's speed drifts from minute to
    minute; ``p99_ms`` is the median of the ramps' p99s (each in ``p99_per_ramp_ms``), ``max_ms``
    and ``late_frames`` over every frame of every ramp.
    """
    e = Engine(model, h, reduced=True, output_index=np.arange(8), max_speed_rad_s=46000 * RPM)
    rate = (3000 - 45000) * RPM / ramp_s

    def inputs(t):
        return Inputs(max(3000 * RPM, 45000 * RPM + rate * t), rate)

    n = max(1, int(round(frame_s / h)))
    per_ramp = []
    # as a real-time loop should: collect once, then keep the cyclic garbage collector out of the
    # frames (a collection of this process's heap, grown by the other variants, takes several ms)
    import gc

    for _ in range(ramps):
        st = e.initial_state(inputs(0.0))
        e.advance(st, n, inputs)
        costs = []
        gc.collect()
        gc.disable()
        try:
            while st.t < ramp_s:
                t0 = time.perf_counter()
                e.advance(st, n, inputs)
                costs.append(time.perf_counter() - t0)
        finally:
            gc.enable()
        per_ramp.append(np.array(costs) * 1e3)
    c = np.concatenate(per_ramp)
    return {
        'frame_ms': frame_s * 1e3,
        'frames': len(c),
        'ramps': ramps,
        'median_ms': float(np.median(c)),
        'p99_ms': float(np.median([np.percentile(r, 99) for r in per_ramp])),
        'p99_per_ramp_ms': [float(np.percentile(r, 99)) for r in per_ramp],
        'max_ms': float(c.max()),
        'late_frames': int(np.sum(c > frame_s * 1e3)),
        'factorisations_prepared': len(e._factors),
    }


def scaling(defn: RotorDefinition, speed: float, h: float, n_steps: int) -> list[dict]:
    """Measure the cost per step against mesh size and ball count, full and reduced."""
    from dataclasses import replace

    rows = []
    base = assemble(defn)
    for label, d in (
        ('paper mesh', defn),
        ('mesh 2x', _refine_nodes(defn, base, 2)),
        ('mesh 4x', _refine_nodes(defn, base, 4)),
        (
            '2x balls',
            replace(
                defn,
                supports=[
                    s.with_element('ball_bearing', n_balls=2 * s.ball_bearing.n_balls)
                    for s in defn.supports
                ],
            ),
        ),
    ):
        m = assemble(d)
        row = {'case': label, 'nodes': m.n_nodes, 'dof': m.n_dof}
        for red in (False, True):
            e = Engine(m, h, reduced=red, output_index=np.arange(8))
            wall = engine_steps(e, speed, n_steps)
            row['reduced_us_per_step' if red else 'full_us_per_step'] = wall / n_steps * 1e6
            if red:
                row['reduced_dof'] = e.n
        rows.append(row)
    return rows


def _refine_nodes(defn, base, factor):
    """Return the definition with about ``factor`` times the nodes.

    Every element split in ``factor``.
    """
    from dataclasses import replace

    # split each element into `factor` by adding stations at the element interior points
    z = base.z_nodes_m
    extra = {}
    for a, b in zip(z[:-1], z[1:]):
        for k in range(1, factor):
            extra[f'_refine_{len(extra)}'] = a + (b - a) * k / factor
    return replace(defn, stations={**defn.stations, **extra})


def batched(model, h: float, n_rotors: int, n_steps: int, threads: int, blocks: int = 3,
            engine: str = 'reduced') -> dict:
    """Rotor-steps per second stepping ``n_rotors`` rotors at spread speeds together.

    ``engine``: ``reduced`` (the Newmark kernel's batch) or ``modal``
    (:class:`~rotor_vib_node.solver.modal.ModalBatch`). Timed in ``blocks`` blocks of ``n_steps``
    steps after a warm-up: ``rotor_steps_per_s`` of the median block, ``rotor_steps_per_s_best``
    of the best (this machine's speed drifts).
    """
    from .solver.engine import Batch

    batch = Batch(
        make_stepper(engine, model, h, output_index=np.arange(8)),
        np.linspace(10000, 45000, n_rotors) * RPM,
    )
    batch.advance(10, threads)  # compile / warm up
    rates = []
    for _ in range(blocks):
        t0 = time.perf_counter()
        batch.advance(n_steps, threads)
        rates.append(n_rotors * n_steps / (time.perf_counter() - t0))
    return {
        'engine': engine,
        'threads': threads,
        'rotors': n_rotors,
        'rotor_steps_per_s': float(np.median(rates)),
        'rotor_steps_per_s_best': max(rates),
    }


def recorder_throughput(n_messages: int = 400) -> dict:
    """Measure messages and MB per second the bag writer sustains for the node's output.

    The node's largest messages (a 20 ms BearingDisplacement batch at 25 kHz, 2 bearings), against
    the node's output of one such message and one DiskOrbit (6 disks) every 20 ms.
    """
    import tempfile

    from .batches import BearingBatch, DiskBatch
    from .formats import conversions as conv
    from .formats.bag import BagWriter
    from .formats.cdr import serialize

    rng = np.random.default_rng(0)
    n = 500
    b = BearingBatch(
        0.0,
        4e-5,
        0,
        ['left', 'right'],
        rng.uniform(2000, 2100, n),
        rng.uniform(0, 6.28, n),
        rng.normal(0, 1e-4, (n, 2, 2)),
        rng.normal(0, 1e-4, (n, 2, 2)),
    )
    d = DiskBatch(
        0.0, 4e-5, 0, [f'd{i}' for i in range(6)], list(range(6)), rng.normal(0, 1e-4, (n, 6, 2))
    )
    raw_b = serialize(conv.bearing_msg(b, 'rotor'))
    raw_d = serialize(conv.disk_msg(d, 'rotor'))
    topics = {
        '/rotor/bearing_displacement': 'rotor_vib_msgs/msg/BearingDisplacement',
        '/rotor/disk_orbit': 'rotor_vib_msgs/msg/DiskOrbit',
    }
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        with BagWriter(os.path.join(tmp, 'bag'), topics) as bag:
            for k in range(n_messages // 2):
                bag.write_raw('/rotor/bearing_displacement', raw_b, k * 20_000_000)
                bag.write_raw('/rotor/disk_orbit', raw_d, k * 20_000_000)
        wall = time.perf_counter() - t0
    mb = (len(raw_b) + len(raw_d)) * (n_messages // 2) / 2**20
    node_mb_s = (
        (len(raw_b) + len(raw_d)) * 50 / 2**20
    )  # the node: both messages every 20 ms at 25 kHz
    return {
        'messages_per_s': n_messages / wall,
        'mb_per_s': mb / wall,
        'node_output_mb_per_s': node_mb_s,
        'headroom': (mb / wall) / node_mb_s,
    }


def run_bench(
    rotor_path: str,
    speed_rpm: float = 45000.0,
    h: float = 2e-5,
    n_steps: int = 20000,
    naive_steps_n: int = 300,
    quick: bool = False,
    profile: bool = False,
) -> dict:
    """Run every benchmark of ``rotor-vib bench``; returns the figures as a dict.

    ``profile``: also the kernel's cost per phase (:func:`profile_rows`).
    """
    defn = load_rotor(rotor_path)
    model = assemble(defn)
    speed = speed_rpm * RPM
    if quick:
        n_steps, naive_steps_n = 2000, 50
    variants = []
    wall = naive_steps(model, speed, h, naive_steps_n)
    variants.append(
        {'name': 'naive', 'steps_per_s': naive_steps_n / wall, 'peak_rss_mb': peak_rss_mb()}
    )
    for name in ('full', 'reduced', 'modal'):
        e = make_stepper(name, model, h, output_index=np.arange(8))
        wall = engine_steps(e, speed, n_steps)
        variants.append(
            {'name': name, 'steps_per_s': n_steps / wall, 'peak_rss_mb': peak_rss_mb(), 'dof': e.n}
        )
    variants[0]['dof'] = model.n_dof
    base = variants[0]['steps_per_s']
    for v in variants:
        v['rtf'] = v['steps_per_s'] * h
        v['ratio_to_baseline'] = v['steps_per_s'] / base
    out = {'dt_s': h, 'speed_rpm': speed_rpm, 'variants': variants}
    out['faults'] = fault_rows(model, h, speed, max(2000, n_steps // 4))
    out['sensors'] = sensor_rows(defn, speed)
    out['ingredients'] = ingredient_rows(defn, speed, seconds=0.02 if quick else 0.05)
    out['frames'] = frame_costs(model, h)
    out['recorder'] = recorder_throughput()
    out['scaling'] = scaling(defn, speed, h, n_steps // 4)
    try:
        out['batched'] = [batched(model, h, 16, max(200, n_steps // 10), t, engine=name)
                          for name in ('reduced', 'modal') for t in (1, 2)]
    except ImportError:
        out['batched'] = 'numba not available'
    if profile:
        out['profile'] = profile_rows(defn, speed, h)
    return out


def table(result: dict) -> str:
    """Return the benchmark figures as the text table ``rotor-vib bench`` prints."""
    lines = [
        f'dt = {result["dt_s"] * 1e6:g} us, {result["speed_rpm"]:.0f} rpm, paper rotor',
        f'{"variant":<10}{"DOF":>6}{"steps/s":>12}{"RTF":>9}{"x baseline":>12}{"peak RSS MB":>13}',
    ]
    for v in result['variants']:
        lines.append(
            f'{v["name"]:<10}{v["dof"]:>6}{v["steps_per_s"]:>12.0f}{v["rtf"]:>9.3f}'
            f'{v["ratio_to_baseline"]:>12.1f}{v["peak_rss_mb"]:>13.0f}'
        )
    rows = result.get('faults') or []
    if len(rows) > 2:
        base, every, singles = rows[0], rows[1], rows[2:]
        worst = min(singles, key=lambda r: r['rtf'])

        def both(r):
            return f'{r["rtf"]:.2f} ({r["rtf_best"]:.2f})'

        lines.append(
            f'reduced+faults (1 ms frames; median block, best in brackets): none {both(base)} x '
            f'real time, every type at once {both(every)} x, {every["us_per_step"]:.2f} us a '
            f'step, worst single ({worst["faults"]}) {both(worst)} x; '
            + ', '.join(
                f'{r["faults"]} {r["rtf"]:.2f} ({r["iterations_per_step"]:.1f} it)'
                for r in singles
            )
        )
    for r in result.get('sensors') or []:
        lines.append(
            f'{r.get("engine", "reduced")}+casings+sensors ({r["channels"]} channels at '
            f'{r["sensor_rate_hz"]:.0f} Hz, '
            f'step {r["internal_step_s"] * 1e6:.2f} us, {r["dof"]} DOF, faults: {r["faults"]}): '
            f'{r["rtf"]:.2f} ({r["rtf_best"]:.2f}) x real time, {r["us_per_step"]:.2f} us a step'
        )
    if result.get('ingredients'):
        lines.append(ingredient_table(result['ingredients']))
    f = result['frames']
    each = ', '.join(f'{x:.3f}' for x in f.get('p99_per_ramp_ms', []))
    lines.append(
        f'frames of {f["frame_ms"]:g} ms during a 45000->3000 rpm ramp ({f.get("ramps", 1)} '
        f'ramps): median {f["median_ms"]:.3f} ms, p99 {f["p99_ms"]:.3f} ms (median of the '
        f'ramps\' {each}), max {f["max_ms"]:.3f} ms, late {f["late_frames"]}/{f["frames"]}'
    )
    lines.append(
        'scaling (us/step): '
        + '; '.join(
            f'{r["case"]} ({r["dof"]} DOF): full {r["full_us_per_step"]:.1f}, reduced '
            f'{r["reduced_us_per_step"]:.1f} ({r["reduced_dof"]} DOF)'
            for r in result['scaling']
        )
    )
    r = result.get('recorder')
    if r:
        lines.append(
            f'recorder (bag writer): {r["messages_per_s"]:.0f} messages/s, {r["mb_per_s"]:.1f} '
            'MB/s, '
            f"{r['headroom']:.0f}x the node's output ({r['node_output_mb_per_s']:.2f} MB/s)"
        )
    if result.get('profile'):
        lines.append(profile_table(result['profile']))
    if isinstance(result['batched'], list):
        for name in dict.fromkeys(b.get('engine', 'reduced') for b in result['batched']):
            lines.append(
                f'batched, 16 {name} rotors (median of 3 blocks, best in brackets): '
                + ', '.join(
                    f'{b["threads"]} thread(s) {b["rotor_steps_per_s"]:.0f} '
                    f'({b["rotor_steps_per_s_best"]:.0f}) rotor-steps/s'
                    for b in result['batched'] if b.get('engine', 'reduced') == name
                )
            )
    lines.append(targets_table(result))
    return '\n'.join(lines)


def ingredient_table(rows: list[dict]) -> str:
    """Return :func:`ingredient_rows` as a text table."""
    width = max(len(r['ingredient']) for r in rows) + 2
    lines = [
        'health-monitoring configuration, ingredient by ingredient (whole simulation, 1 ms '
        'frames, median of 5 blocks; + us: over the row named)',
        f'{"ingredient":<{width}}{"step us":>9}{"DOF":>5}{"us/step":>9}{"+ us":>7}{"over":>6}'
        f'{"RTF":>7}',
    ]
    for i, r in enumerate(rows):
        inc = '' if r['base'] is None else f'{r["increment_us"]:+.2f}'
        base = '' if r['base'] is None else str(r['base'] + 1)
        lines.append(
            f'{r["ingredient"]:<{width}}{r["internal_step_s"] * 1e6:>9.2f}{r["dof"]:>5}'
            f'{r["us_per_step"]:>9.2f}{inc:>7}{base:>6}{r["rtf"]:>7.2f}'
        )
    lines[2:] = [f'{i + 1:>2} {line}' for i, line in enumerate(lines[2:])]
    lines[1] = '   ' + lines[1]
    return '\n'.join(lines)


TARGETS = (  # issues 19 and 31: (what, key, target, at least?)
    ('healthy reduced engine, 20 us step: RTF', 'reduced_rtf', 5.0, True),
    ('p99 frame cost in the 45000->3000 rpm ramp, ms (1 ms deadline)', 'p99_ms', 0.4, False),
    ('late frames in that ramp', 'late_frames', 0, False),
    ('health-monitoring configuration (51.2 kHz, casings, sensors, every fault), Newmark: RTF',
     'hm_rtf', 2.0, True),
    ('issue 31: the same, real-time engine (auto: modal, 9.77 us): RTF', 'hm_rtf_auto', 2.5,
     True),
    ('issue 31: the same with one fault (outer_race_spall), real-time engine: RTF',
     'hm_one_fault_rtf', 3.5, True),
    ('issue 31: healthy engine at its real-time step (20 us; best of reduced, modal): RTF',
     'healthy_rtf', 10.0, True),
)


def target_figures(result: dict) -> dict:
    """Return the figures :data:`TARGETS` name, from a :func:`run_bench` result."""
    out = {}
    for v in result['variants']:
        if v['name'] == 'reduced':
            out['reduced_rtf'] = v['rtf']
        if v['name'] in ('reduced', 'modal'):
            out['healthy_rtf'] = max(out.get('healthy_rtf', 0.0), v['rtf'])
    out['p99_ms'] = result['frames']['p99_ms']
    out['late_frames'] = result['frames']['late_frames']
    for r in result.get('sensors') or []:
        if r['sensor_rate_hz'] != HM_RATE_HZ or r['faults'] == 'none':
            continue
        engine = r.get('engine', 'reduced')
        if r['faults'] == 'every type':
            out['hm_rtf' if engine == 'reduced' else 'hm_rtf_auto'] = r['rtf']
        elif engine == 'modal':
            out['hm_one_fault_rtf'] = r['rtf']
    return out


def targets_table(result: dict) -> str:
    """Return the issue's targets against this run's figures, each met or not."""
    figures = target_figures(result)
    lines = ['targets (issues 19 and 31), this run:']
    for what, key, target, at_least in TARGETS:
        if key not in figures:
            continue
        x = figures[key]
        met = x >= target if at_least else x <= target
        lines.append(
            f'  {what}: {x:.3g} ({">=" if at_least else "<="} {target:g}: '
            f'{"met" if met else "NOT met"})'
        )
    lines.append(
        '  batched rotor-steps/s per core against the code before this round: '
        'scripts/bench_against.py (both in one run)'
    )
    return '\n'.join(lines)


def profile_table(rows: list[dict]) -> str:
    """Return the per-phase profile (:func:`profile_rows`) as text tables, us a step.

    One table a kernel (their phases differ).
    """
    kinds = list(dict.fromkeys(r.get('kernel', 'newmark') for r in rows))
    return '\n'.join(_profile_table([r for r in rows if r.get('kernel', 'newmark') == k], k)
                     for k in kinds)


def _profile_table(rows: list[dict], kind: str) -> str:
    """Return the profile of one kernel's rows as a text table."""
    names = list(rows[0]['phases_us'])
    width = max(len(n) for n in names) + 2
    head = ''.join(f'{r["case"][:26]:>28}' for r in rows)
    lines = [f'{kind} kernel profile, us a step (instrumented run; phases from the cycle '
             'counter)',
             f'{"phase":<{width}}{head}']
    for name in names:
        lines.append(f'{name:<{width}}' + ''.join(f'{r["phases_us"][name]:>28.2f}' for r in rows))
    lines.append(f'{"total (instrumented)":<{width}}'
                 + ''.join(f'{r["us_per_step_instrumented"]:>28.2f}' for r in rows))
    lines.append(f'{"total (plain kernel)":<{width}}'
                 + ''.join(f'{r["us_per_step_plain"]:>28.2f}' for r in rows))
    lines.append(f'{"internal step, us":<{width}}'
                 + ''.join(f'{r["internal_step_s"] * 1e6:>28.2f}' for r in rows))
    return '\n'.join(lines)
