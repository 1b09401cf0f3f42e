"""JSBSim's body and world axes to REP-103, feet to metres, N2 to spool speed (pure functions).

JSBSim states the aircraft in the aerospace convention: body axes forward-right-down (FRD), world
axes north-east-down (NED), Euler angles phi (roll), theta (pitch), psi (heading) applied z-y-x
(yaw, then pitch, then roll), feet. REP-103 uses forward-left-up (FLU) body axes (``base_link``)
and east-north-up (ENU) world axes, metres.

Body vectors. FLU is FRD rotated by pi about x: ``x_flu = x_frd``, ``y_flu = -y_frd``, ``z_flu =
-z_frd``. The same map applies to every body vector (angular velocity, velocity, specific force):
``(p, q, r)_flu = (p, -q, -r)`` and ``(u, v, w)_flu = (u, -v, -w)``. In words: a roll to the right
(right wing down) is positive in both; a pull-up (nose up, JSBSim ``q > 0``) is a *negative* rate
about the REP-103 y axis (left wing), and a yaw to the right (JSBSim ``r > 0``) is negative about z
(up).

Attitude. The body-to-world rotation in REP-103 is ``R_enu_flu = T * R_ned_frd(phi, theta, psi) *
F`` with ``F = diag(1, -1, -1)`` (FLU to FRD) and ``T`` the NED-to-ENU permutation (x_enu = y_ned,
y_enu = x_ned, z_enu = -z_ned). Working it through gives again z-y-x Euler angles with ``roll =
phi``, ``pitch = -theta`` and ``yaw = pi/2 - psi`` (heading north, psi = 0, is yaw = pi/2 from
east, counter-clockwise). :func:`quaternion_enu_flu` returns that rotation as a quaternion (x, y,
z, w), and ``tests/test_flight_frames.py`` checks it against the matrix product above.

Load factor. JSBSim's ``accelerations/Nx, Ny, Nz`` are the specific force at the centre of gravity
in g, with x and y along FRD and z negated (level flight: Nz = +1). In FLU that is (Nx, -Ny, Nz):
the level-flight value is +1 on z, the usual "1 g". (The engine sits near the centre of gravity;
the pilot-station values ``n-pilot-*`` add the rotational accelerations at the nose.)
"""

from __future__ import annotations

import math

import numpy as np

FT_TO_M = 0.3048
KTS_TO_M_S = 1852.0 / 3600.0
_FRD_TO_FLU = np.array([1.0, -1.0, -1.0])


def body_vector_flu(frd) -> np.ndarray:
    """Return a body-axis vector from JSBSim's FRD axes in REP-103's FLU axes.

    Any unit: forward-right-down to forward-left-up.
    """
    return np.asarray(frd, dtype=float) * _FRD_TO_FLU


def velocity_flu_m_s(u_fps: float, v_fps: float, w_fps: float) -> np.ndarray:
    """Convert JSBSim's body velocity (u, v, w) in ft/s, FRD, to REP-103 body velocity in m/s."""
    return body_vector_flu((u_fps, v_fps, w_fps)) * FT_TO_M


def euler_rep103(phi_rad: float, theta_rad: float, psi_rad: float) -> tuple[float, float, float]:
    """(roll, pitch, yaw) of the ENU->FLU attitude from JSBSim's NED->FRD (phi, theta, psi).

    Yaw wrapped to (-pi, pi].
    """
    yaw = math.pi / 2.0 - psi_rad
    yaw = math.atan2(math.sin(yaw), math.cos(yaw))
    return phi_rad, -theta_rad, yaw


def rotation_zyx(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Body-to-world rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll) (z-y-x Euler angles)."""
    cr, sr, cp, sp, cy, sy = (
        math.cos(roll),
        math.sin(roll),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(yaw),
        math.sin(yaw),
    )
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def quaternion_zyx(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """Quaternion (x, y, z, w) of :func:`rotation_zyx`."""
    hr, hp, hy = roll / 2.0, pitch / 2.0, yaw / 2.0
    cr, sr, cp, sp, cy, sy = (
        math.cos(hr),
        math.sin(hr),
        math.cos(hp),
        math.sin(hp),
        math.cos(hy),
        math.sin(hy),
    )
    return (
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    )


def quaternion_enu_flu(
    phi_rad: float, theta_rad: float, psi_rad: float
) -> tuple[float, float, float, float]:
    """REP-103 attitude quaternion (x, y, z, w) of base_link in an ENU world frame.

    From JSBSim's Euler angles (module docstring: roll = phi, pitch = -theta, yaw = pi/2 - psi).
    """
    return quaternion_zyx(*euler_rep103(phi_rad, theta_rad, psi_rad))


def spool_speed_rpm(n2_percent: float, rated_speed_rpm: float) -> float:
    """Spool speed of our rotor from the engine's N2 (percent of its maximum rated speed).

    JSBSim's turbine model states N2 in percent (idle ``idlen2``, e.g. 53 % for the F-16's F100, up
    to ``maxn2`` = 100 %); the gas-generator rotor of the paper runs at ``rated_speed_rpm`` at 100
    %, so the speed is ``N2 / 100 * rated_speed_rpm``.
    """
    return max(0.0, n2_percent) / 100.0 * rated_speed_rpm
