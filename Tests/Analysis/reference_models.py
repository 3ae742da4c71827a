"""An independent, scalar, plain-arithmetic implementation of the paper's equations, written
straight from the printed formulas, against which the tools' vectorised implementation is checked
and with which the synthetic data of the tests are made (so that a mistake in the tool cannot
cancel out between making and fitting the data)."""
import math


def classical(w, d0, w0, h0, weight, mu_w, kappa):
    """Eqs. 2, 10, 12, 13."""
    rho_eta_g = weight / (w0 * d0 * h0)                      # Eq. 13
    lam = w * d0 / (2.0 * (w + d0) * kappa * mu_w)           # Eq. 2
    h = h0 * w0 / w                                          # Eq. 10
    return d0 * w * rho_eta_g * lam * (1.0 - math.exp(-h / lam))  # Eq. 12


def kappa_tilde(w, d0, w0, h0, lam):
    """Eq. 17 as printed."""
    h = h0 * w0 / w
    return w * d0 / (2.0 * (w + d0)) * (1.0 / (lam * (1.0 - math.exp(-h / lam))) - w / (w0 * h0))


def dynamic(w, d0, w0, h0, weight, mu_w, kappa, reading):
    """Eq. 12 with the decay length of the dynamic model: Eq. 17 evaluated with the static lambda
    (Eq. 2), then Eq. 2 with kappa~ (literal) or kappa~ / mu_w (consistent) in place of kappa."""
    rho_eta_g = weight / (w0 * d0 * h0)
    h = h0 * w0 / w
    lam_static = w * d0 / (2.0 * (w + d0) * kappa * mu_w)
    kt = kappa_tilde(w, d0, w0, h0, lam_static)
    janssen_coefficient = kt if reading == "literal" else kt / mu_w
    lam = w * d0 / (2.0 * (w + d0) * janssen_coefficient * mu_w)
    return d0 * w * rho_eta_g * lam * (1.0 - math.exp(-h / lam))


def force(model, w, d0, w0, h0, weight, mu_w, kappa):
    if model == "classical":
        return classical(w, d0, w0, h0, weight, mu_w, kappa)
    return dynamic(w, d0, w0, h0, weight, mu_w, kappa, model.split("-")[1])
