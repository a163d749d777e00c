"""The gray-box coefficients that the simulated vehicle's own equations of motion imply
(docs/vehicle.md, docs/graybox.md): for the terms whose force maps one to one onto a gray-box
term, the velocity change over one step per unit of the term is dt M^-1 times that force's
coefficient. The comparison shows whether the identification found the physics, not only a fit.

Terms that do not map one to one are left out: the linear damping (it fades with speed), the
Coriolis and cross-flow products (the strip sum and the hull lift mix several), and everything
of the angle of attack.
"""

import numpy as np

from auvid.physics.vehicle import STATE_NAMES, VehicleModel

DOFS = STATE_NAMES[6:]  # u v w p q r


def implied_coefficients(model: VehicleModel, dt: float) -> list[dict]:
    """One row per term and degree of freedom the term's force acts in through M^-1 (the rows
    where it is at least 1 % of the largest), with `implied` in gray-box units: m/s or rad/s per
    step per unit of the term (SI, n in rev/s)."""
    c = model.c
    rho, d = c.rho_kgm3, c.prop_diameter_m
    fin_r = 0.5 * rho * c.fin_area_m2 * c.cl_delta_rudder  # lift per u^2 delta
    fin_s = 0.5 * rho * c.fin_area_m2 * c.cl_delta_stern
    k0, k1, k2 = c.k_t
    propeller = (1 - c.thrust_deduction) * rho
    wake = 1 - c.wake_fraction
    drag = 0.5 * rho * c.cd_axial * c.frontal_area_m2
    forces = {  # term -> generalised force (X, Y, Z, K, M, N) per unit of the term
        "n|n|": [propeller * d**4 * k0, 0, 0, 0, 0, 0],
        "n*u": [propeller * d**3 * k1 * wake, 0, 0, 0, 0, 0],
        "u|u|": [propeller * d**2 * k2 * wake**2 - drag, 0, 0, 0, 0, 0],
        "u^2*delta_r": [0, -fin_r, 0, 0, 0, -c.x_fin_m * fin_r],
        "u^2*delta_s": [0, 0, -fin_s, 0, c.x_fin_m * fin_s, 0],
        "u^2*delta_r^2": [-fin_r, 0, 0, 0, 0, 0],
        "u^2*delta_s^2": [-fin_s, 0, 0, 0, 0, 0],
        "sin(theta)": [0, 0, 0, 0, -model.righting_nm, 0],
        "cos(theta)sin(phi)": [0, 0, 0, -model.righting_nm, 0, 0],
    }
    rows = []
    for term, force in forces.items():
        change = dt * model.mass_inv @ np.asarray(force, dtype=float)
        largest = np.abs(change).max()
        rows += [
            {"term": term, "dof": dof, "implied": float(value)}
            for dof, value in zip(DOFS, change, strict=True)
            if abs(value) >= 0.01 * largest
        ]
    return rows
