"""Bayesian calibration of model parameters from measurements (emcee).

priors -> forward model (a fidelity tier) -> Gaussian likelihood -> emcee's
ensemble sampler -> convergence diagnostics -> summary, posterior predictions.
Pure computation: files are read by ``dse.config.calibration`` and written by
``dse.io.calibration_out``.  See ``docs/calibration.md``.

The steps, one module each: :mod:`.problem` checks the file and builds the
problem (:mod:`.priors`, :mod:`.forward`, :mod:`.likelihood`); :mod:`.start` places
the walkers; :mod:`.sampler` runs emcee, with :mod:`.executor` to spread the
evaluations over processes or Dask; :mod:`.diagnostics` decides convergence;
:mod:`.summary` and :mod:`.predict` summarise the posterior; :mod:`.run` chains them
(:func:`calibrate`); :mod:`.report` and :mod:`.plots` turn an outcome into text,
JSON documents and PNG bytes.
"""

from .run import CalibrationOutcome, calibrate

__all__ = ["CalibrationOutcome", "calibrate"]
