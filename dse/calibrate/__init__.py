"""Bayesian calibration of model parameters from measurements (emcee).

priors -> forward model (a fidelity tier) -> Gaussian likelihood -> emcee's
ensemble sampler -> convergence diagnostics -> summary, posterior predictions.
Pure computation: files are read by ``dse.config.calibration`` and written by
``dse.io.calibration_out``.  See ``docs/calibration.md``.
"""

from .run import CalibrationOutcome, calibrate

__all__ = ["CalibrationOutcome", "calibrate"]
