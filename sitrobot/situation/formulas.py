"""The single definition of every formula of the analysis, written with arithmetic operators only.

Each function here works unchanged on Python/numpy scalars, on numpy arrays of any (batch) shape, and
compiled by numba inside the batched kernel (sitrobot.situation.kernel): the single-matrix path, the
vectorised numpy path and the compiled path all run THESE lines. Divisions by zero are meant to give
NaN (the caller sets numpy's errstate / numba's error_model="numpy"); NaN means "undefined (0/0)".
"""

from __future__ import annotations

# Outcomes of this magnitude or more are refused (OutcomeMatrix and the batched paths): the analysis
# squares differences of cells and Sum(sit), which overflow float64 from ~1e154 on (inf and NaN would
# then pose as "undefined" values). Every location value is scale-invariant: rescaling loses nothing.
LARGEST_OUTCOME = 1e100


def components_2x2(a, b, c, d, e, f, g, h):
    """Signed components of a 2x2 situation, robot cells [[a, b], [c, d]], human [[e, f], [g, h]].

    Robot (row chooser): BC = ((a+b)-(c+d))/2, PC = ((a+c)-(b+d))/2, JC = ((a+d)-(b+c))/2; for the
    human (column chooser) BC and PC swap roles. Also Sum(sit), the sum of all eight cells.
    Returns (bc_r, pc_r, jc_r, bc_h, pc_h, jc_h, total) in the outcomes' unit.
    """
    bc_r = ((a + b) - (c + d)) * 0.5
    pc_r = ((a + c) - (b + d)) * 0.5
    jc_r = ((a + d) - (b + c)) * 0.5
    bc_h = ((e + g) - (f + h)) * 0.5
    pc_h = ((e + f) - (g + h)) * 0.5
    jc_h = ((e + h) - (f + g)) * 0.5
    total = ((a + b) + (c + d)) + ((e + f) + (g + h))
    return bc_r, pc_r, jc_r, bc_h, pc_h, jc_h, total


def moments_2x2(bc_r, pc_r, jc_r, bc_h, pc_h, jc_h, total):
    """Second moments from signed 2x2 components: the six squares, the three cross products, total."""
    return (bc_r * bc_r, pc_r * pc_r, jc_r * jc_r, bc_h * bc_h, pc_h * pc_h, jc_h * jc_h,
            bc_r * pc_h, bc_h * pc_r, jc_r * jc_h, total)


def location(bc_r2, pc_r2, jc_r2, bc_h2, pc_h2, jc_h2, bc_r_pc_h, bc_h_pc_r, jc_r_jc_h, total):
    """Table 1 from the second moments: (alpha_R, alpha_H, beta, gamma, gamma_star, delta).

    alpha_R = (PC_R^2 + JC_R^2) / S_R (eq. 1), beta = 2 (BC_R PC_H + BC_H PC_R + JC_R JC_H) / S (eq. 2),
    gamma = 4 (sigma - nu) / Sum(sit)^2 (eq. 3 as printed), gamma_star = (sigma - nu) / (2 S),
    delta = ((BC_R^2 + PC_H^2 + JC_R^2) - (BC_H^2 + PC_R^2 + JC_H^2)) / S (eq. 4), where
    sigma = (JC_R + JC_H)^2 + (JC_R - JC_H)^2 and nu = (BC_R + PC_H)^2 + (BC_H + PC_R)^2
    + (BC_R - PC_H)^2 + (BC_H - PC_R)^2; expanding the squares (the cross terms cancel) gives
    sigma = 2 (JC_R^2 + JC_H^2) and nu = 2 (BC_R^2 + PC_H^2 + BC_H^2 + PC_R^2), which is what is summed.
    """
    n_r = pc_r2 + jc_r2
    s_r = n_r + bc_r2
    alpha_r = n_r / s_r
    n_h = pc_h2 + jc_h2
    s_h = n_h + bc_h2
    alpha_h = n_h / s_h
    s = s_r + s_h
    beta = 2.0 * ((bc_r_pc_h + bc_h_pc_r) + jc_r_jc_h) / s
    sigma = 2.0 * (jc_r2 + jc_h2)
    nu = 2.0 * ((bc_r2 + pc_h2) + (bc_h2 + pc_r2))
    # + (1/total) * 0: adds 0, or NaN when Sum(sit) = 0 (inf * 0), so x/0 is undefined, never +-inf
    gamma = 4.0 * (sigma - nu) / (total * total) + (1.0 / total) * 0.0
    gamma_star = (sigma - nu) / (2.0 * s)
    delta = ((bc_r2 + pc_h2 + jc_r2) - (bc_h2 + pc_r2 + jc_h2)) / s
    return alpha_r, alpha_h, beta, gamma, gamma_star, delta


def area_code(alpha_r, beta, alpha_threshold, beta_threshold):
    """0 = l_l (alpha_R < threshold or undefined), 1 = l_hh (beta > threshold), 2 = l_hl (otherwise).

    Comparisons with NaN are False, so an undefined alpha_R gives l_l and an undefined beta l_hl.
    """
    return (alpha_r >= alpha_threshold) * (2 - (beta > beta_threshold))
