"""Small rotor descriptions (as parsed YAML) for the validation tests."""
from __future__ import annotations

STEEL_FRISWELL = {"E_Pa": 211e9, "G_Pa": 81.2e9, "rho_kg_m3": 7810.0}


def uniform_shaft(length_mm: float, diameter_mm: float, n_elements: int, material=None, inner_mm: float = 0.0,
                  **extra) -> dict:
    """A uniform shaft of n equal elements with stations n0 .. nN at the element ends."""
    step = length_mm / n_elements
    data = {
        "name": "test_shaft",
        "materials": {"m": material or STEEL_FRISWELL},
        "layers": [{"name": "shaft", "material": "m", "sections": [
            {"length_mm": step, "inner_diameter_mm": inner_mm, "outer_diameter_mm": diameter_mm}
            for _ in range(n_elements)]}],
        "stations": {f"n{i}": i * step for i in range(n_elements + 1)},
    }
    data.update(extra)
    return data


def rigid_supports(*stations: str, k: float = 1e13) -> list[dict]:
    """Pinned ends: very stiff translational linear bearings (rotation free)."""
    return [{"name": f"pin_{s}", "at": s, "kxx_N_m": k, "kyy_N_m": k} for s in stations]


def friswell_5_9_1() -> dict:
    """Friswell, Penny, Garvey & Lees, Dynamics of Rotating Machines (2010), Example 5.9.1.

    1.5 m, 50 mm steel shaft in 6 elements; disks 70 mm thick, 280 mm and 350 mm across, at 0.5 m
    and 1 m; isotropic bearings of 1 MN/m at both ends; no damping.
    """
    data = uniform_shaft(1500.0, 50.0, 6)
    data["disks"] = [
        {"name": "d1", "at": "n2", "geometry": {"inner_diameter_mm": 50.0, "outer_diameter_mm": 280.0,
                                                "width_mm": 70.0, "material": "m"}},
        {"name": "d2", "at": "n4", "geometry": {"inner_diameter_mm": 50.0, "outer_diameter_mm": 350.0,
                                                "width_mm": 70.0, "material": "m"}},
    ]
    data["linear_bearings"] = [{"name": "b0", "at": "n0", "kxx_N_m": 1e6, "kyy_N_m": 1e6},
                               {"name": "b6", "at": "n6", "kxx_N_m": 1e6, "kyy_N_m": 1e6}]
    return data
