"""Small rotor descriptions (as parsed YAML) for the validation tests."""

from __future__ import annotations

STEEL_FRISWELL = {'E_Pa': 211e9, 'G_Pa': 81.2e9, 'rho_kg_m3': 7810.0}


def uniform_shaft(
    length_mm: float,
    diameter_mm: float,
    n_elements: int,
    material=None,
    inner_mm: float = 0.0,
    **extra,
) -> dict:
    """Return a uniform shaft of n equal elements with stations n0 .. nN at the element ends."""
    step = length_mm / n_elements
    data = {
        'name': 'test_shaft',
        'materials': {'m': material or STEEL_FRISWELL},
        'layers': [
            {
                'name': 'shaft',
                'material': 'm',
                'sections': [
                    {
                        'length_mm': step,
                        'inner_diameter_mm': inner_mm,
                        'outer_diameter_mm': diameter_mm,
                    }
                    for _ in range(n_elements)
                ],
            }
        ],
        'stations': {f'n{i}': i * step for i in range(n_elements + 1)},
    }
    data.update(extra)
    return data


def rigid_supports(*stations: str, k: float = 1e13) -> list[dict]:
    """Pinned ends: very stiff translational linear bearings (rotation free)."""
    return [{'name': f'pin_{s}', 'at': s, 'kxx_N_m': k, 'kyy_N_m': k} for s in stations]


def friswell_5_9_1() -> dict:
    """Friswell, Penny, Garvey & Lees, Dynamics of Rotating Machines (2010), Example 5.9.1.

    1.5 m, 50 mm steel shaft in 6 elements; disks 70 mm thick, 280 mm and 350 mm across, at 0.5 m
    and 1 m; isotropic bearings of 1 MN/m at both ends; no damping.
    """
    data = uniform_shaft(1500.0, 50.0, 6)
    data['disks'] = [
        {
            'name': 'd1',
            'at': 'n2',
            'geometry': {
                'inner_diameter_mm': 50.0,
                'outer_diameter_mm': 280.0,
                'width_mm': 70.0,
                'material': 'm',
            },
        },
        {
            'name': 'd2',
            'at': 'n4',
            'geometry': {
                'inner_diameter_mm': 50.0,
                'outer_diameter_mm': 350.0,
                'width_mm': 70.0,
                'material': 'm',
            },
        },
    ]
    data['linear_bearings'] = [
        {'name': 'b0', 'at': 'n0', 'kxx_N_m': 1e6, 'kyy_N_m': 1e6},
        {'name': 'b6', 'at': 'n6', 'kxx_N_m': 1e6, 'kyy_N_m': 1e6},
    ]
    return data


def small_nonlinear(unbalance_kg_m: float = 2e-5) -> dict:
    """Return a 0.3 m, 20 mm shaft (3 elements) with a 1.5 kg disk at the middle.

    On two ball bearings in squeeze-film dampers: 20 DOF, every nonlinear force of the paper's
    rotor.
    """
    data = uniform_shaft(
        300.0, 20.0, 4, material={'E_Pa': 2.06e11, 'nu': 0.3, 'rho_kg_m3': 7850.0}
    )
    support = {
        'ring_mass_kg': 0.1,
        'centering_stiffness_N_m': 5e6,
        'damping_N_s_m': 30.0,
        'ball_bearing': {
            'n_balls': 9,
            'radial_clearance_mm': 0.01,
            'inner_race_diameter_mm': 20.0,
            'outer_race_diameter_mm': 32.0,
            'linearised_stiffness_N_m': 5e7,
        },
        'squeeze_film_damper': {
            'radial_clearance_mm': 0.1,
            'diameter_mm': 40.0,
            'length_mm': 10.0,
            'viscosity_Pa_s': 0.015,
        },
    }
    data['supports'] = [
        {'name': 'left', 'at': 'n0', **support},
        {'name': 'right', 'at': 'n4', **support},
    ]
    data['disks'] = [
        {'name': 'disk', 'at': 'n2', 'mass_kg': 1.5, 'Jp_kg_m2': 2e-3, 'Jd_kg_m2': 1e-3}
    ]
    data['unbalance'] = [{'at': 'n2', 'magnitude_kg_m': unbalance_kg_m}]
    data['damping'] = {'rayleigh': {'modes': [1, 2], 'ratios': [0.01, 0.01]}}
    return data
