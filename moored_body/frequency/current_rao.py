"""Regular-wave RAOs in a steady current: the strip cross-flow drag linearised about the current (issue 11, part 4).

Each strip feels the 2-D cross-flow drag ``f = -rho C_D R |v| v`` (App. B's sectional law) of its velocity
relative to the water, ``v = V + u``: ``V`` the current's cross-flow at the strip (body at rest; a current
``U (cos psi, sin psi)`` flowing towards ``psi`` gives ``V = (U sin psi, 0)`` relative to the body with the sign
of ``-water``), ``u = (u_y, u_z)`` the section's oscillatory velocity (``u_y = xi2' + x xi6'``,
``u_z = -x xi5'``, heave restrained).  The drag is replaced, per strip and per direction, by

* a mean force ``<f(V + u)> - f(V)`` (the increment over the current's own static drag, which Table 4
  already holds, as in the time-domain model), summed into the mean sway and heave forces and pitch and
  yaw moments: the mean offset (``C q = F``, surge, sway and pitch; yaw has no restoring: its mean moment is
  reported), the mean tension change (the mean vertical force, Eq. 10);
* a damping coefficient ``c_j = <f_j u_j> / <u_j^2>`` over one period (harmonic balance: the first
  harmonic in phase with ``u_j``; for ``V = 0`` it is App. B's ``8/(3 pi) |u_0j|``, for ``|u| << |V|`` it is
  ``2 |V|`` in line with the current and ``|V|`` across it).

The damping depends on the response, so the RAO is the fixed point at every frequency (relaxed
iteration, converged to ``TOL`` on the amplitudes, reported in ``converged``).  The phase average uses
``N_PHASE`` equally spaced phases.  With no current the result is :func:`moored_body.frequency.rao.rao`'s
exactly (it is called).  Table 4 and 5's lift terms are not in this model (the strip drag alone).

Derivation: docs/theory.md#waves-and-current.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from ..model.errors import ParameterError, check_range
from ..model.hydrodynamics import coefficients, excitation_from_coefficients
from ..model.units import RHO_SEA
from .rao import _impedances, _surge_pitch, _sway_yaw, _tension, rao

log = logging.getLogger(__name__)

N_PHASE = 256
TOL = 1e-9
MAX_ITER = 400


@dataclass(frozen=True)
class CurrentRAO:
    """RAOs and mean loads of one case in regular waves of amplitude ``amplitude`` on a current.

    Arrays have shape ``(n_omega,)``.

    Attributes
    ----------
    omega : rad/s
    surge, sway : complex, m/m;  pitch, yaw : complex, rad/m;  tension : complex, N/m
        First harmonics per unit wave amplitude.
    mean_force : (n_omega, 5), N and N m
        Mean drag increment on surge, sway, heave, pitch, yaw.
    mean_offset : (n_omega, 3), m, m, rad
        Mean surge, sway and pitch from the linear restoring (Eqs. 5-8).
    mean_tension : (n_omega,), N
        Mean change of the cable tension (the mean vertical force, Eq. 10).
    converged : bool (n_omega,)
    """

    omega: np.ndarray
    surge: np.ndarray
    sway: np.ndarray
    pitch: np.ndarray
    yaw: np.ndarray
    tension: np.ndarray
    mean_force: np.ndarray
    mean_offset: np.ndarray
    mean_tension: np.ndarray
    converged: np.ndarray
    amplitude: float
    current_speed: float
    current_direction: float


def harmonic_coefficients(vy, vz, uy, uz):
    """Harmonic-balance linearisation of ``-|v| v`` about ``v = (vy, vz)`` for ``u = Re(u0 e^{-i phi})``.

    Parameters
    ----------
    vy, vz : arrays, m/s
        Current cross-flow (broadcast).
    uy, uz : complex arrays, m/s
        Oscillation amplitudes.

    Returns
    -------
    cy, cz : m/s
        ``<f_j u_j> / <u_j^2>`` with ``f = -|v + u| (v + u)`` (so the force is ``-c_j u_j`` plus the mean);
        0 where ``u_j`` is 0.
    my, mz : m^2/s^2
        Mean increment ``<f> - f(v)``.
    """
    phi = 2 * np.pi * (np.arange(N_PHASE) + 0.5) / N_PHASE
    e = np.exp(-1j * phi)
    ty = np.real(np.asarray(uy)[..., None] * e)
    tz = np.real(np.asarray(uz)[..., None] * e)
    wy = np.asarray(vy)[..., None] + ty
    wz = np.asarray(vz)[..., None] + tz
    mag = np.hypot(wy, wz)
    fy, fz = -mag * wy, -mag * wz
    with np.errstate(divide="ignore", invalid="ignore"):
        cy = np.where(np.abs(uy) > 0, -np.mean(fy * ty, -1) / np.mean(ty * ty, -1), 0.0)
        cz = np.where(np.abs(uz) > 0, -np.mean(fz * tz, -1) / np.mean(tz * tz, -1), 0.0)
    vy, vz = np.asarray(vy), np.asarray(vz)
    m0 = np.hypot(vy, vz)
    return np.nan_to_num(cy), np.nan_to_num(cz), np.mean(fy, -1) + m0 * vy, np.mean(fz, -1) + m0 * vz


def gaussian_coefficients(vy, vz, sy, sz, n: int = 40):
    """Gaussian (statistical) linearisation of ``-|v| v`` about ``v = (vy, vz)`` for independent zero-mean
    Gaussian ``u_y, u_z`` of standard deviations ``sy, sz`` (m/s): ``c_j = E[d(|v| v_j)/d v_j]``
    (Gauss-Hermite, ``n`` x ``n`` points).  In line with the current this is Borgman's
    ``2 E|V + u| = 2 [sigma sqrt(2/pi) exp(-V^2/(2 sigma^2)) + V erf(V/(sigma sqrt 2))]``; across it tends to
    ``|V|`` for ``sigma << |V|``."""
    t, w = np.polynomial.hermite_e.hermegauss(n)
    w = w / w.sum()
    a = np.asarray(vy)[..., None, None] + np.asarray(sy)[..., None, None] * t[:, None]
    b = np.asarray(vz)[..., None, None] + np.asarray(sz)[..., None, None] * t[None, :]
    mag = np.hypot(a, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        dyy = np.where(mag > 0, mag + a * a / mag, 0.0)
        dzz = np.where(mag > 0, mag + b * b / mag, 0.0)
    ww = w[:, None] * w[None, :]
    return (dyy * ww).sum((-2, -1)), (dzz * ww).sum((-2, -1))


def rao_in_current(case, omega, *, amplitude: float, current_speed: float, current_direction: float = 0.0,
                   tol: float = TOL, max_iter: int = MAX_ITER) -> CurrentRAO:
    """RAOs of ``case`` in regular waves of ``amplitude`` (m) on a current (m/s, towards ``current_direction``
    rad from the body's x axis), the strip drag linearised about the current (module docstring).

    Raises
    ------
    ParameterError
        for a negative or non-finite speed or amplitude, or a bad frequency grid.
    """
    check_range("current_speed", current_speed, 0.0, 50.0, "m/s")
    check_range("amplitude", amplitude, 0.0, None, "m", lo_open=True)
    check_range("current_direction", current_direction, -2 * math.pi, 2 * math.pi, "rad")
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    if omega.ndim != 1 or np.any(~(omega > 0)) or np.any(~np.isfinite(omega)):
        raise ParameterError("omega", omega.tolist(), "finite values in (0, inf)", "rad/s")
    coef = coefficients(case)
    nw = omega.size
    w = omega[None, :]
    f = excitation_from_coefficients([case], coef, w)[0]  # (n_omega, 5)
    if current_speed == 0.0:  # exactly today's model
        r = rao(case, omega=omega, cda=case.body.drag_coefficient * amplitude)
        zero = np.zeros(nw)
        return CurrentRAO(omega=omega, surge=r.surge[0], sway=r.sway[0], pitch=r.pitch[0], yaw=r.yaw[0],
                          tension=r.tension[0], mean_force=np.zeros((nw, 5)), mean_offset=np.zeros((nw, 3)),
                          mean_tension=zero, converged=r.converged[0], amplitude=float(amplitude),
                          current_speed=0.0, current_direction=float(current_direction))
    x, wq, r = case.body.body_x()
    cn = RHO_SEA * case.body.drag_coefficient * r * wq  # rho C_D R dx per strip, N s^2/m^2
    cy_cur = current_speed * math.sin(current_direction)
    vy = -(0.0 if abs(cy_cur) < 1e-14 * current_speed else cy_cur)  # body relative to the water
    z = _impedances(coef, w)
    xuu = case.body.surge_drag
    amp = float(amplitude)
    # start from the zero-current RAO
    r0 = rao(case, omega=omega, cda=case.body.drag_coefficient * amp)
    x1, x2, x5, x6 = r0.surge[0], r0.sway[0], r0.pitch[0], r0.yaw[0]
    conv = np.zeros(nw, bool)
    for _ in range(max_iter):
        # section velocity amplitudes (m/s) for this wave amplitude: u = -i omega xi A
        uy = (-1j * omega * amp)[:, None] * (x2[:, None] + x[None, :] * x6[:, None])
        uz = (-1j * omega * amp)[:, None] * (-x[None, :] * x5[:, None])
        cy, cz, my, mz = harmonic_coefficients(vy, 0.0, uy, uz)
        ky, kz = cn * cy, cn * cz  # (n_omega, n_strip)
        b22 = ky.sum(1)[None, :]
        b26 = (ky * x).sum(1)[None, :]
        b66 = (ky * x * x).sum(1)[None, :]
        b55 = (kz * x * x).sum(1)[None, :]
        b11 = (8 / (3 * math.pi)) * xuu * omega * amp * np.abs(x1)  # (B3-a), axial current not in X_uu here
        n1, n5 = _surge_pitch(coef, w, f[None, :, 0], f[None, :, 3], b11[None, :], b55, z)
        n2, n6 = _sway_yaw(coef, w, f[None, :, 1], f[None, :, 4], b22, b26, b26, b66, z)
        new = [v[0] for v in (n1, n2, n5, n6)]
        err = np.zeros(nw)
        for old, nv in zip((x1, x2, x5, x6), new):
            scale = np.maximum(np.abs(nv), 1e-300)
            err = np.maximum(err, np.abs(nv - old) / scale)
        relax = 0.5
        x1, x2, x5, x6 = ((1 - relax) * o + relax * nv for o, nv in zip((x1, x2, x5, x6), new))
        conv = err <= tol
        if conv.all():
            x1, x2, x5, x6 = new
            break
    if not conv.all():
        log.warning("current-linearised RAO: %d of %d frequencies not converged", (~conv).sum(), nw)
    b35 = -(kz * x).sum(1)[None, :]
    t3 = _tension(coef, w, f[None, :, 2], x5[None, :], b35)[0]
    # mean generalised drag increment: F2 = sum cn my, F3 = sum cn mz, M5 = -sum x cn mz, M6 = sum x cn my
    mean = np.zeros((nw, 5))
    mean[:, 1] = (cn * my).sum(1)
    mean[:, 2] = (cn * mz).sum(1)
    mean[:, 3] = -(cn * x * mz).sum(1)
    mean[:, 4] = (cn * x * my).sum(1)
    c = coef.restoring_matrix()[0]
    offset = np.zeros((nw, 3))
    sp = np.ix_([0, 3], [0, 3])
    offset[:, [0, 2]] = np.linalg.solve(c[sp], mean[:, [0, 3]].T).T  # surge, pitch (Eqs. 5-6 statics)
    offset[:, 1] = mean[:, 1] / c[1, 1] if c[1, 1] > 0 else np.inf * np.sign(mean[:, 1])
    return CurrentRAO(omega=omega, surge=x1, sway=x2, pitch=x5, yaw=x6, tension=t3, mean_force=mean,
                      mean_offset=offset, mean_tension=mean[:, 2], converged=conv, amplitude=amp,
                      current_speed=float(current_speed), current_direction=float(current_direction))





@dataclass(frozen=True)
class CurrentSeaway:
    """Significant amplitudes (Eq. 12) of one case in irregular seas on a current (Gaussian linearisation
    per strip).  Arrays indexed by ``hs``.

    Attributes
    ----------
    hs : m
    significant : dict mode -> array, m (surge, sway), rad (pitch, yaw), N (tension): ``2 sqrt(m0)``
    mean_force : (n_hs, 5), N and N m: the mean drag increment
    converged : bool (n_hs,)
    """

    hs: np.ndarray
    significant: dict
    mean_force: np.ndarray
    converged: np.ndarray


def gaussian_mean_increment(vy, vz, sy, sz, n: int = 40):
    """``E[-|v| v] + |V| V`` for ``v = V + u``, ``u`` independent Gaussian of standard deviations ``sy, sz``
    (m/s; Gauss-Hermite): the mean drag increment per unit ``rho C_D R``, (m/s)^2."""
    t, w = np.polynomial.hermite_e.hermegauss(n)
    w = w / w.sum()
    a = np.asarray(vy)[..., None, None] + np.asarray(sy)[..., None, None] * t[:, None]
    b = np.asarray(vz)[..., None, None] + np.asarray(sz)[..., None, None] * t[None, :]
    mag = np.hypot(a, b)
    ww = w[:, None] * w[None, :]
    m0 = np.hypot(vy, vz)
    return (-mag * a * ww).sum((-2, -1)) + m0 * np.asarray(vy), (-mag * b * ww).sum((-2, -1)) + m0 * np.asarray(vz)


def significant_in_current(case, hs, *, current_speed: float, current_direction: float = 0.0, spectrum=None,
                           omega=None, tol: float = 1e-8, max_iter: int = 300) -> CurrentSeaway:
    """Significant amplitudes in irregular seas on a current: the strip drag linearised by the Gaussian
    expectation about the current on every strip (``gaussian_coefficients``), the strip velocity standard
    deviations iterated to a fixed point per sea state.  With no current: ``seaway.significant`` with
    ``damping="stochastic"`` (its modal linearisation), exactly."""
    from ..model.spectra import PiersonMoskowitz
    from .seaway import default_omega, significant

    check_range("current_speed", current_speed, 0.0, 50.0, "m/s")
    hs = np.atleast_1d(np.asarray(hs, dtype=float))
    omega = default_omega() if omega is None else np.asarray(omega, dtype=float)
    spectrum = PiersonMoskowitz() if spectrum is None else spectrum
    modes = ("surge", "sway", "pitch", "yaw", "tension")
    if current_speed == 0.0:
        sw = significant(case, hs, damping="stochastic", omega=omega, spectrum=spectrum)
        return CurrentSeaway(hs=hs, significant={m: sw.significant[m][0, 0] for m in modes},
                             mean_force=np.zeros((hs.size, 5)), converged=sw.converged[0, 0])
    coef = coefficients(case)
    w = omega[None, :]
    f = excitation_from_coefficients([case], coef, w)[0]
    x, wq, r = case.body.body_x()
    cn = RHO_SEA * case.body.drag_coefficient * r * wq
    cy_cur = current_speed * math.sin(current_direction)
    vy = -(0.0 if abs(cy_cur) < 1e-14 * current_speed else cy_cur)
    z = _impedances(coef, w)
    sig = {m: np.zeros(hs.size) for m in modes}
    mean = np.zeros((hs.size, 5))
    conv = np.zeros(hs.size, bool)
    for j, h in enumerate(hs):
        spec = spectrum.density(omega, h)
        sy = np.full(x.size, 0.05)
        sz = np.full(x.size, 0.05)
        for _ in range(max_iter):
            gy, gz = gaussian_coefficients(vy, 0.0, sy, sz)
            ky, kz = cn * gy, cn * gz
            b22, b26, b66 = ky.sum(), (ky * x).sum(), (ky * x * x).sum()
            b55 = (kz * x * x).sum()
            x1, x5 = _surge_pitch(coef, w, f[None, :, 0], f[None, :, 3], 0.0, b55, z)
            x2, x6 = _sway_yaw(coef, w, f[None, :, 1], f[None, :, 4], b22, b26, b26, b66, z)
            uy = omega[None, :] * (x2[0][None, :] + x[:, None] * x6[0][None, :])  # |u_y| per unit amplitude
            uz = omega[None, :] * (x[:, None] * x5[0][None, :])
            ny = np.sqrt(np.trapezoid(np.abs(uy) ** 2 * spec, omega, axis=1))
            nz = np.sqrt(np.trapezoid(np.abs(uz) ** 2 * spec, omega, axis=1))
            err = 0.0
            for new, old in ((ny, sy), (nz, sz)):
                live = new > 1e-12  # a direction this sea does not excite (head seas: u_y) has sigma 0
                if live.any():
                    err = max(err, float(np.max(np.abs(new[live] - old[live]) / new[live])))
            sy = np.where(ny > 1e-12, 0.5 * (sy + ny), 0.0)
            sz = np.where(nz > 1e-12, 0.5 * (sz + nz), 0.0)
            if err <= tol:
                conv[j] = True
                break
        t3 = _tension(coef, w, f[None, :, 2], x5, -(kz * x).sum())[0]
        for m, v in zip(modes, (x1[0], x2[0], x5[0], x6[0], t3)):
            sig[m][j] = 2.0 * np.sqrt(np.trapezoid(np.abs(v) ** 2 * spec, omega))  # Eq. (12)
        my, mz = gaussian_mean_increment(vy, 0.0, sy, sz)
        mean[j] = [0.0, (cn * my).sum(), (cn * mz).sum(), -(cn * x * mz).sum(), (cn * x * my).sum()]
    if not conv.all():
        log.warning("current-linearised seaway: %d of %d sea states not converged", (~conv).sum(), conv.size)
    return CurrentSeaway(hs=hs, significant=sig, mean_force=mean, converged=conv)


__all__ = ["CurrentRAO", "CurrentSeaway", "rao_in_current", "significant_in_current", "harmonic_coefficients",
           "gaussian_coefficients", "gaussian_mean_increment", "N_PHASE"]
