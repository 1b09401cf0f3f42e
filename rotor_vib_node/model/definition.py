"""Rotor description: YAML in, validated plain data (SI units) out.

The YAML schema (lengths in mm at this edge; everything else SI, units in the key names) can
describe any axisymmetric rotor. See ``config/gas_generator.yaml`` for a commented example and
doc/model.md ("Rotor YAML schema") for the full schema. Errors name the file and the field::

    config/x.yaml: layers[0].sections[3].outer_diameter_mm: expected a number > 0, got -1

Positions (``at:``) are a named station (``stations: {name: z_mm}``), a 0-based node index, or
``{z_mm: value}``. The node grid is the union of all section boundaries and stations.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
import math
from pathlib import Path
from typing import Any, Union

from .supports import parse_elements, SupportElement
from .supports.ball_bearing import BallBearing
from .supports.squeeze_film_damper import SqueezeFilmDamper
from ..errors import ConfigError
from ..units import MM
from ..validation import Fields, parse_yaml, read_text

STEEL = {'E_Pa': 2.06e11, 'nu': 0.3, 'rho_kg_m3': 7850.0}


@dataclass(frozen=True)
class Material:
    """An isotropic elastic material, SI."""

    name: str
    E_Pa: float
    nu: float
    rho_kg_m3: float
    G_Pa: float  # shear modulus; E / (2 (1 + nu)) unless given


@dataclass(frozen=True)
class ShaftSection:
    """One uniform hollow section of a layer, between axial stations z_start_m and z_end_m."""

    layer: str
    z_start_m: float
    z_end_m: float
    inner_diameter_m: float
    outer_diameter_m: float
    material: Material


# where something sits: a station name, a node index, or an axial position in m
Position = Union[str, int, float]


@dataclass(frozen=True)
class Location:
    """A resolved-on-assembly position: exactly one of station, node, z_m is set."""

    station: str | None = None
    node: int | None = None
    z_m: float | None = None
    field: str = ''


@dataclass(frozen=True)
class Disk:
    """A rigid disk at a node: mass, diametral and polar moments of inertia."""

    name: str
    at: Location
    mass_kg: float
    Jd_kg_m2: float
    Jp_kg_m2: float


@dataclass(frozen=True)
class Casing:
    """The casing (pedestal) at a support: a mass on its mount to ground, in x and y.

    The centering spring, the support's linear damping and the elements that act "to ground" (the
    squeeze-film damper) then act between the damper ring and this mass. ``None`` on a support:
    the paper's rigid casing, the limit of an infinitely stiff mount.
    """

    mass_kg: float
    stiffness_N_m: tuple[float, float]  # (kx, ky), casing to ground (its mount)
    damping_N_s_m: tuple[float, float]  # (cx, cy), casing to ground


@dataclass(frozen=True)
class CasingLink:
    """The casing between two supports' casings: a lateral spring and damper (x and y)."""

    supports: tuple[int, int]  # indices into RotorDefinition.supports
    stiffness_N_m: tuple[float, float]
    damping_N_s_m: tuple[float, float]


@dataclass(frozen=True)
class Support:
    """Elastic support with a damper ring (eqs. 10-11), or a bearing in a housing.

    Journal -- bearing -- ring -- spring/SFD -- ground (or the support's casing, if it has one).

    A **housed** support (``housing:`` in the YAML; a motor's end bell, a pedestal bearing) has no
    damper ring: the bearing's outer race sits in the housing, so the mass the bearing acts on is
    the housing's own and the spring to ground is the housing's mount. It is the same two DOFs
    per support (the "ring" slot holds the housing), with the housing's mass, mount stiffness and
    damping (which the transient model keeps: no squeeze-film damper can take it over, a housed
    support refuses one). An accelerometer on a housed support sits on the housing.

    The ring's mass, centering spring and linear damping are linear; the nonlinear elements between
    journal, ring and ground (the ball bearing, a squeeze-film damper, ...) are ``elements``, one
    per kind of :mod:`rotor_vib_node.model.supports`.
    """

    name: str
    at: Location
    ring_mass_kg: float
    centering_stiffness_N_m: tuple[float, float]  # (kx, ky), ring to ground
    damping_N_s_m: tuple[float, float]  # (cx, cy), ring to ground, linear analyses
    elements: tuple[SupportElement, ...]
    casing: Casing | None = None
    housed: bool = False  # the ring slot is the bearing's housing (see above)
    # a housing's mount: the angle of its stiffness's principal axes from x (its two modes along
    # them, not along the sensors' axes)
    mount_angle_rad: float = 0.0

    def element(self, key: str):
        """Parameters of this support's element of kind ``key`` (e.g. "ball_bearing"), or None."""
        return next((e.params for e in self.elements if e.key == key), None)

    def with_element(self, key: str, **changes) -> 'Support':
        """Return a copy with the parameters of element ``key`` changed.

        ``dataclasses.replace`` semantics.
        """
        return replace(
            self,
            elements=tuple(
                SupportElement(e.kind, replace(e.params, **changes)) if e.key == key else e
                for e in self.elements
            ),
        )

    @property
    def ball_bearing(self) -> BallBearing:
        """Return the support's ball bearing."""
        return self.element('ball_bearing')

    @property
    def squeeze_film_damper(self) -> SqueezeFilmDamper | None:
        """Return the support's squeeze-film damper, or None."""
        return self.element('squeeze_film_damper')


@dataclass(frozen=True)
class LinearBearing:
    """Linear bearing between a shaft node and ground."""

    name: str
    at: Location
    kxx_N_m: float
    kyy_N_m: float
    kxy_N_m: float
    kyx_N_m: float
    cxx_N_s_m: float
    cyy_N_s_m: float


@dataclass(frozen=True)
class StaticLoad:
    """A constant lateral force (N, rotor frame x and y) at a shaft station.

    A belt's pull, a dynamometer's or a coupling's radial load, a preload: what a machine carries
    besides its own weight (which ``gravity_m_s2`` gives).
    """

    at: Location
    force_N: tuple[float, float]


@dataclass(frozen=True)
class Unbalance:
    """An unbalance ``m e`` (kg m) at a node, at a phase relative to the shaft angle."""

    at: Location
    magnitude_kg_m: float
    phase_rad: float


@dataclass(frozen=True)
class RayleighDamping:
    """C = alpha M + beta K with modal damping ratios at two modes (eqs. 13-14)."""

    modes: tuple[
        int, int
    ]  # 1-based indices of the modes (undamped, non-rotating, linearised supports)
    ratios: tuple[float, float]


@dataclass(frozen=True)
class RotorDefinition:
    """A validated rotor description (SI): everything :func:`~.assembly.assemble` needs."""

    name: str
    source: str
    sections: list[ShaftSection]
    stations: dict[str, float]
    disks: list[Disk]
    supports: list[Support]
    linear_bearings: list[LinearBearing]
    unbalance: list[Unbalance]
    rayleigh: RayleighDamping | None
    response: list[Location] = field(default_factory=list)
    shear: bool = True
    rotary_inertia: bool = True
    max_element_length_m: float | None = None  # subdivide longer elements (mesh refinement)
    grid_merge_tolerance_m: float = 0.0  # merge section ends closer than this into one node
    text: str = ''  # the YAML text it was read from ("" if built from data)
    casing_links: list[CasingLink] = field(default_factory=list)
    # 'flexible': the supports' casings as declared; 'rigid': the paper's rigid casing (declared
    # casings are checked but left out of the model)
    casing_model: str = 'rigid'
    static_loads: list[StaticLoad] = field(default_factory=list)
    # gravity as a property of a ground-fixed machine (rotor frame x, y; m/s^2), or None: the
    # aero rotor's weight comes with its maneuver (``maneuver: {gravity: true}``) instead
    gravity_m_s2: tuple[float, float] | None = None

    @property
    def flexible_casings(self) -> bool:
        """Return whether the model has the declared casings (``casing_model: flexible``)."""
        return self.casing_model == 'flexible' and any(s.casing for s in self.supports)


def _material(value: Any, materials: dict[str, Material], source: str, path: str) -> Material:
    if isinstance(value, str):
        if value not in materials:
            raise ConfigError(
                source,
                path,
                f'unknown material {value!r} (defined: {", ".join(sorted(materials))})',
            )
        return materials[value]
    return _read_material(Fields(value, source, path), '(inline)')


def _read_material(f: Fields, name: str) -> Material:
    E = f.number('E_Pa', positive=True)
    rho = f.number('rho_kg_m3', positive=True)
    if f.has('G_Pa'):
        G = f.number('G_Pa', positive=True)
        nu = f.number('nu', E / (2.0 * G) - 1.0, minimum=-0.99, maximum=0.5)
    else:
        nu = f.number('nu', minimum=-0.99, maximum=0.5)
        G = E / (2.0 * (1.0 + nu))
    f.done()
    return Material(name, E, nu, rho, G)


def _location(value: Any, source: str, path: str) -> Location:
    if isinstance(value, bool):
        raise ConfigError(
            source, path, f'expected a station name, node index or {{z_mm: ...}}, got {value!r}'
        )
    if isinstance(value, str):
        return Location(station=value, field=path)
    if isinstance(value, int):
        if value < 0:
            raise ConfigError(source, path, f'node index must be >= 0, got {value}')
        return Location(node=value, field=path)
    if isinstance(value, dict):
        f = Fields(value, source, path)
        z = f.number('z_mm') * MM
        f.done()
        return Location(z_m=z, field=path)
    raise ConfigError(
        source, path, f'expected a station name, node index or {{z_mm: ...}}, got {value!r}'
    )


def _pair(f: Fields, key: str, **bounds) -> tuple[float, float]:
    """Return a value for x and y: one number (isotropic) or [x, y]."""
    value = f.raw(key)
    if isinstance(value, (list, tuple)):
        a, b = f.numbers(key, length=2, **bounds)
        return (a, b)
    v = f.number(key, **bounds)
    return (v, v)


def parse_rotor(data: Any, source: str = '<rotor>') -> RotorDefinition:
    """Validate a rotor description (already parsed YAML) and return it in SI units."""
    top = Fields(data, source)
    name = top.text('name')
    materials = _read_materials(top)
    stations = _read_stations(top)
    sections = _read_sections(top, materials)
    disks = [_read_disk(d, materials) for d in top.subs('disks', [])]
    supports = [_support(s) for s in top.subs('supports', [])]
    links = _casing_links(top, supports)
    casing_model = top.text('casing_model', 'rigid', choices=('rigid', 'flexible'))
    bearings = [_read_linear_bearing(b) for b in top.subs('linear_bearings', [])]
    unbalance = [_read_unbalance(u) for u in top.subs('unbalance', [])]
    rayleigh = _read_rayleigh(top)
    static_loads = []
    for ld in top.subs('static_loads', []):
        static_loads.append(StaticLoad(_location(ld.raw('at'), source, ld.field('at')),
                                       tuple(ld.numbers('force_N', length=2))))
        ld.done()
    gravity = tuple(top.numbers('gravity_m_s2', length=2)) if top.has('gravity_m_s2') else None
    response = [_location(v, source, p) for p, v in top.items('response', [])]
    shear, rotary, max_len, merge = _read_element_options(top)
    for key in ('materials', 'stations', 'damping'):
        top.raw(key, None)
    top.done()
    _check_names(source, disks, supports, bearings)
    return RotorDefinition(
        name, source, sections, stations, disks, supports, bearings, unbalance, rayleigh,
        response, shear, rotary, max_len, merge,
        casing_links=links, casing_model=casing_model, static_loads=static_loads,
        gravity_m_s2=gravity,
    )


def _read_materials(top: Fields) -> dict[str, Material]:
    """Return the rotor's materials by name: steel, and those of ``materials:``."""
    materials = {
        'steel': Material(
            'steel',
            STEEL['E_Pa'],
            STEEL['nu'],
            STEEL['rho_kg_m3'],
            STEEL['E_Pa'] / (2 * (1 + STEEL['nu'])),
        )
    }
    if top.has('materials'):
        mats = top.sub('materials')
        for key in list(mats.data):
            materials[str(key)] = _read_material(mats.sub(str(key)), str(key))
        mats.done()
    return materials


def _read_stations(top: Fields) -> dict[str, float]:
    """Return the named axial stations (m) of ``stations:``."""
    stations: dict[str, float] = {}
    if top.has('stations'):
        st = top.sub('stations')
        for key in list(st.data):
            stations[str(key)] = st.number(str(key)) * MM
        st.done()
    return stations


def _read_sections(top: Fields, materials: dict[str, Material]) -> list[ShaftSection]:
    """Return the shaft sections of every layer, each layer's sections end to end."""
    source = top.source
    sections: list[ShaftSection] = []
    layer_names = set()
    for layer in top.subs('layers', allow_empty=False):
        lname = layer.text('name')
        if lname in layer_names:
            raise ConfigError(source, layer.field('name'), f'duplicate layer name {lname!r}')
        layer_names.add(lname)
        default_material = layer.raw('material', 'steel')
        z = layer.number('start_z_mm', 0.0) * MM
        for sec in layer.subs('sections', allow_empty=False):
            length = sec.number('length_mm', positive=True) * MM
            di = sec.number('inner_diameter_mm', 0.0, nonnegative=True) * MM
            do = sec.number('outer_diameter_mm', positive=True) * MM
            if di >= do:
                raise ConfigError(
                    source,
                    sec.field('inner_diameter_mm'),
                    f'must be smaller than outer_diameter_mm ({do / MM:g}), got {di / MM:g}',
                )
            mat = _material(
                sec.raw('material', default_material), materials, source, sec.field('material')
            )
            sec.done()
            sections.append(ShaftSection(lname, z, z + length, di, do, mat))
            z += length
        layer.done()
    return sections


def _read_disk(d: Fields, materials: dict[str, Material]) -> Disk:
    """Return one rigid disk: its mass and inertias given, or from its ``geometry``."""
    source = d.source
    dname = d.text('name')
    at = _location(d.raw('at'), source, d.field('at'))
    if d.has('geometry'):
        from .elements import disk_from_geometry

        g = d.sub('geometry')
        di = g.number('inner_diameter_mm', 0.0, nonnegative=True) * MM
        do = g.number('outer_diameter_mm', positive=True) * MM
        w = g.number('width_mm', positive=True) * MM
        if di >= do:
            raise ConfigError(
                source, g.field('inner_diameter_mm'), 'must be smaller than outer_diameter_mm'
            )
        mat = _material(g.raw('material', 'steel'), materials, source, g.field('material'))
        g.done()
        m, jd, jp = disk_from_geometry(di, do, w, mat.rho_kg_m3)
    else:
        m = d.number('mass_kg', positive=True)
        jp = d.number('Jp_kg_m2', nonnegative=True)
        jd = d.number('Jd_kg_m2', nonnegative=True)
    d.done()
    return Disk(dname, at, m, jd, jp)


def _read_linear_bearing(b: Fields) -> LinearBearing:
    """Return one linear bearing (stiffness N/m and damping N s/m)."""
    bearing = LinearBearing(
        name=b.text('name'),
        at=_location(b.raw('at'), b.source, b.field('at')),
        kxx_N_m=b.number('kxx_N_m', nonnegative=True),
        kyy_N_m=b.number('kyy_N_m', nonnegative=True),
        kxy_N_m=b.number('kxy_N_m', 0.0),
        kyx_N_m=b.number('kyx_N_m', 0.0),
        cxx_N_s_m=b.number('cxx_N_s_m', 0.0, nonnegative=True),
        cyy_N_s_m=b.number('cyy_N_s_m', 0.0, nonnegative=True),
    )
    b.done()
    return bearing


def _read_unbalance(u: Fields) -> Unbalance:
    """Return one unbalance (kg m, phase in rad)."""
    unbalance = Unbalance(
        at=_location(u.raw('at'), u.source, u.field('at')),
        magnitude_kg_m=u.number('magnitude_kg_m', nonnegative=True),
        phase_rad=math.radians(u.number('phase_deg', 0.0)),
    )
    u.done()
    return unbalance


def _read_rayleigh(top: Fields) -> RayleighDamping | None:
    """Return the Rayleigh damping of ``damping: rayleigh:`` (two modes, two ratios), or None."""
    if not top.has('damping'):
        return None
    rayleigh = None
    dmp = top.sub('damping')
    if dmp.has('rayleigh'):
        r = dmp.sub('rayleigh')
        modes = r.numbers('modes', length=2, integer=True, minimum=1)
        ratios = r.numbers('ratios', length=2, nonnegative=True, maximum=1.0)
        if modes[0] == modes[1]:
            raise ConfigError(top.source, r.field('modes'), 'the two modes must differ')
        r.done()
        rayleigh = RayleighDamping((int(modes[0]), int(modes[1])), (ratios[0], ratios[1]))
    dmp.raw('rayleigh', None)
    dmp.done()
    return rayleigh


def _read_element_options(top: Fields) -> tuple[bool, bool, float | None, float]:
    """Return ``element_options``: shear, rotary inertia, max element length (m), merge (m)."""
    shear = rotary = True
    max_len = None
    merge = 0.0
    if top.has('element_options'):
        options = top.sub('element_options', {})
        shear = options.boolean('shear', True)
        rotary = options.boolean('rotary_inertia', True)
        if options.has('max_element_length_mm'):
            max_len = options.number('max_element_length_mm', positive=True) * MM
        options.raw('max_element_length_mm', None)
        merge = options.number('grid_merge_tolerance_mm', 0.0, nonnegative=True, maximum=10.0) * MM
        options.done()
    top.raw('element_options', None)
    return shear, rotary, max_len, merge


def _check_names(source: str, disks, supports, bearings) -> None:
    """Refuse a rotor without supports, or two disks/supports/bearings of one name."""
    if not supports and not bearings:
        raise ConfigError(
            source, 'supports', 'the rotor needs at least one support or linear bearing'
        )
    names = [x.name for x in disks] + [x.name for x in supports] + [x.name for x in bearings]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ConfigError(source, 'disks/supports/linear_bearings', f'duplicate name {dup[0]!r}')


def _support(s: Fields) -> Support:
    """Return one ``supports:`` entry: a damper ring, or a housing (:class:`Support`)."""
    name = s.text('name')
    at = _location(s.raw('at'), s.source, s.field('at'))
    elements = parse_elements(s)
    casing = _casing(s.sub('casing')) if s.has('casing') else None
    s.raw('casing', None)
    if s.has('housing'):
        for key in ('ring_mass_kg', 'centering_stiffness_N_m', 'damping_N_s_m'):
            if s.has(key):
                raise ConfigError(s.source, s.field(key), 'a housed support has no damper ring: '
                                  "give the housing's mass, stiffness and damping in housing:")
        if any(e.key == 'squeeze_film_damper' for e in elements):
            raise ConfigError(s.source, s.field('squeeze_film_damper'), 'a squeeze-film damper '
                              'needs a damper ring; a housed bearing has none (drop housing:)')
        h = s.sub('housing')
        damping = (_pair(h, 'damping_N_s_m', nonnegative=True) if h.has('damping_N_s_m')
                   else (0.0, 0.0))
        angle = math.radians(h.number('principal_axis_deg', 0.0, minimum=-90.0, maximum=90.0))
        if angle and damping[0] != damping[1]:
            raise ConfigError(s.source, h.field('damping_N_s_m'), 'with principal_axis_deg the '
                              'damping is one number (isotropic)')
        support = Support(
            name=name, at=at,
            ring_mass_kg=h.number('mass_kg', positive=True),
            centering_stiffness_N_m=_pair(h, 'stiffness_N_m', positive=True),
            damping_N_s_m=damping,
            elements=elements, casing=casing, housed=True, mount_angle_rad=angle,
        )
        h.raw('damping_N_s_m', None)
        h.done()
    else:
        support = Support(
            name=name, at=at,
            ring_mass_kg=s.number('ring_mass_kg', positive=True),
            centering_stiffness_N_m=_pair(s, 'centering_stiffness_N_m', positive=True),
            damping_N_s_m=_pair(s, 'damping_N_s_m', nonnegative=True)
            if s.has('damping_N_s_m') else (0.0, 0.0),
            elements=elements, casing=casing,
        )
        s.raw('damping_N_s_m', None)
    s.done()
    return support


def _casing(f: Fields) -> Casing:
    """Return a support's casing (``casing:`` mapping of the support)."""
    casing = Casing(
        mass_kg=f.number('mass_kg', positive=True),
        stiffness_N_m=_pair(f, 'stiffness_N_m', positive=True),
        damping_N_s_m=_pair(f, 'damping_N_s_m', nonnegative=True)
        if f.has('damping_N_s_m')
        else (0.0, 0.0),
    )
    f.raw('damping_N_s_m', None)
    f.done()
    return casing


def _casing_links(top: Fields, supports: list[Support]) -> list[CasingLink]:
    """Return the ``casing_links`` entries: between two supports that have a casing each."""
    links = []
    names = [s.name for s in supports]
    for f in top.subs('casing_links', []):
        between = f.raw('between')
        if not (isinstance(between, list) and len(between) == 2):
            raise ConfigError(f.source, f.field('between'), 'expected two support names')
        idx = []
        for k, name in enumerate(between):
            where = f'{f.field("between")}[{k}]'
            if name not in names:
                raise ConfigError(
                    f.source, where, f'unknown support {name!r} (defined: {", ".join(names)})'
                )
            if supports[names.index(name)].casing is None:
                raise ConfigError(f.source, where, f'support {name!r} has no casing')
            idx.append(names.index(name))
        if idx[0] == idx[1]:
            raise ConfigError(f.source, f.field('between'), 'a link needs two different supports')
        links.append(
            CasingLink(
                (idx[0], idx[1]),
                _pair(f, 'stiffness_N_m', positive=True),
                _pair(f, 'damping_N_s_m', nonnegative=True)
                if f.has('damping_N_s_m')
                else (0.0, 0.0),
            )
        )
        f.raw('damping_N_s_m', None)
        f.done()
    return links


def load_rotor(path: str | Path) -> RotorDefinition:
    """Read (once) and validate a rotor YAML file; the definition keeps the text (``text``)."""
    text = read_text(str(path))
    return replace(parse_rotor(parse_yaml(text, str(path)), str(path)), text=text)
