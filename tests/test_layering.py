"""The package's layering.

No import cycle and no lower layer importing a higher one (:data:`LAYERS`; relative and
function-level imports counted), only ``ros/`` imports rclpy, the physics imports no ROS at all,
and the CDR that code outside ``ros/`` writes is what rclpy reads.
"""

import ast
import subprocess
import sys

from conftest import REPO
import numpy as np
import pytest

PACKAGE = REPO / 'rotor_vib_node'


def _imports(path):
    """Top-level module names a file imports, also inside functions."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names.update(a.name.split('.')[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split('.')[0])
    return names


# The layers, lowest first: a module may import its own layer's and lower ones', never a higher
# one's (a unit: a subpackage or a top-level module of rotor_vib_node; '' is its __init__).
LAYERS = (
    ('', 'errors', 'units', 'jit', 'progress', 'packaged', 'batches', 'sampling', 'validation',
     'status'),
    ('model',),
    ('sensors',),
    ('solver',),
    ('formats', 'flight', 'params'),
    ('scenario', 'live_inputs'),
    ('analysis',),
    ('offline', 'node_setup'),
    ('sweep', 'rigs', 'bench', 'accuracy'),
    ('dataset',),
    ('ros',),
    ('demo', 'cli'),
)


def module_graph():
    """Return {module: modules of the package it imports}, relative and function-level too."""
    names = {}
    for p in PACKAGE.rglob('*.py'):
        parts = list(p.relative_to(PACKAGE.parent).with_suffix('').parts)
        names['.'.join(parts[:-1] if parts[-1] == '__init__' else parts)] = p
    graph = {}
    for mod, p in names.items():
        package = mod.split('.') if p.name == '__init__.py' else mod.split('.')[:-1]
        deps = set()
        for node in ast.walk(ast.parse(p.read_text(), str(p))):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package[:len(package) - (node.level - 1)]
                    target = '.'.join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ''
                for a in node.names:
                    full = f'{target}.{a.name}'
                    deps.add(full if full in names else target)
            elif isinstance(node, ast.Import):
                deps.update(a.name for a in node.names)
        graph[mod] = {d for d in deps if d in names and d != mod}
    return graph


def _unit(module: str) -> str:
    parts = module.split('.')
    return parts[1] if len(parts) > 1 else ''


def cycles(graph):
    """Return the strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_import_graph_has_no_cycle():
    """Counting relative and function-level imports: a cycle broken by a late import is one."""
    graph = module_graph()
    assert 'rotor_vib_node.solver.engines' in graph['rotor_vib_node.solver.simulation']  # relative
    assert cycles(graph) == []
    assert cycles({'a': {'b'}, 'b': {'a'}, 'c': {'a'}}) == [['a', 'b']]  # the check itself


def test_no_layer_imports_a_higher_one():
    layer = {unit: k for k, units in enumerate(LAYERS) for unit in units}
    graph = module_graph()
    units = {_unit(m) for m in graph}
    assert units <= set(layer), f'units not in LAYERS: {sorted(units - set(layer))}'
    upward = sorted(f'{m} -> {d}' for m, deps in graph.items() for d in deps
                    if layer[_unit(d)] > layer[_unit(m)])
    assert upward == []


def _modules(outside=()):
    return [
        p for p in sorted(PACKAGE.rglob('*.py')) if p.relative_to(PACKAGE).parts[0] not in outside
    ]


def test_every_subpackage_is_a_regular_package():
    """setup.py's find_packages skips a folder without __init__.py; editable installs do not."""
    folders = {p.parent for p in PACKAGE.rglob('*.py') if '__pycache__' not in p.parts}
    bare = [str(f.relative_to(REPO)) for f in folders if not (f / '__init__.py').is_file()]
    assert sorted(bare) == []


def test_only_ros_imports_rclpy():
    offenders = [
        str(p.relative_to(REPO)) for p in _modules(outside=('ros',)) if 'rclpy' in _imports(p)
    ]
    assert offenders == []
    assert any(
        'rclpy' in _imports(p) for p in (PACKAGE / 'ros').glob('*.py')
    )  # the scan sees imports


def test_the_physics_imports_no_ros():
    ros = {
        'rclpy',
        'rosbags',
        'mcap',
        'rotor_vib_msgs',
        'geometry_msgs',
        'std_msgs',
        'builtin_interfaces',
        'ament_index_python',
        'sensor_msgs',
        'diagnostic_msgs',
    }
    physics = [p for p in _modules() if p.relative_to(PACKAGE).parts[0] in ('model', 'solver')]
    assert physics
    offenders = {
        str(p.relative_to(REPO)): sorted(_imports(p) & ros) for p in physics if _imports(p) & ros
    }
    assert offenders == {}


def test_simulating_to_a_bag_loads_no_rclpy(tmp_path):
    """Executed, not only scanned: the offline CLI path imports no rclpy module."""
    code = (
        'import sys\nfrom rotor_vib_node import cli, offline\n'
        'from rotor_vib_node.formats import bag, cdr, conversions, repair\n'
        'from rotor_vib_node.analysis import bagread, report\n'
        'from rotor_vib_node import bench\n'
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'rclpy'))\n"
    )
    out = subprocess.run(
        [sys.executable, '-c', code], capture_output=True, text=True, timeout=120, cwd=tmp_path
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == '[]'


@pytest.mark.parametrize('fill', [False, True])
def test_cdr_without_rclpy_is_what_rclpy_reads(fill):
    """Every type the bags hold, serialised by formats.cdr.

    Deserialised by rclpy (Fast CDR) and by rosbags into the same values; empty and filled
    sequences.
    """
    from rclpy.serialization import deserialize_message, serialize_message
    from rotor_vib_node.formats import cdr
    from rotor_vib_node.formats.bag import TOPICS, typestore
    from rotor_vib_node.ros.recorder import message_class

    store = typestore()
    rng = np.random.default_rng(3)
    for topic, typename in TOPICS.items():
        cls = message_class(typename)
        msg = cls()
        if fill:
            _fill(msg, rng)
        data = cdr.serialize(msg)
        assert deserialize_message(data, cls) == msg, topic
        a = store.deserialize_cdr(data, typename)
        b = (
            store.deserialize_cdr(serialize_message(msg), typename) if fill else a
        )  # rosbags: see below
        assert repr(a) == repr(b), topic
    # rclpy pads an empty float64 sequence to 8 bytes, which rosbags then refuses; ours does not
    # pad, and rclpy reads ours (above), so bags written without rclpy are read by both


def _fill(msg, rng):
    for name, kind in msg.get_fields_and_field_types().items():
        value = getattr(msg, name)
        if hasattr(value, 'get_fields_and_field_types'):
            _fill(value, rng)
        elif kind == 'string':
            setattr(msg, name, 'frame' + str(rng.integers(100)))
        elif kind in ('double', 'float'):
            setattr(msg, name, float(rng.normal()))
        elif kind.startswith(('uint', 'int')):
            setattr(msg, name, int(rng.integers(0, 100)))
        elif kind == 'boolean':
            setattr(msg, name, True)
        elif kind == 'sequence<double>':
            setattr(msg, name, rng.normal(size=4).tolist())
        elif kind == 'sequence<uint32>':
            setattr(msg, name, [1, 2, 3, 4])
        elif kind == 'sequence<string>':
            setattr(msg, name, ['left', 'right'])
