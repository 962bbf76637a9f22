"""Verification feature by feature: the calibrated point's runs against each curve target (issue 23).

With ``targets.features`` beyond the peak, the calibration matched several features of the
force–displacement curve at once; its verification then asks of each listed feature what
the peak's verification asks of the force: the replicates' mean against the feature's
target (the SPSS one-sample t-test, the TOST at ``verify.equivalence_margin`` of the
target) and, where measured curves give the target, against the measured replicates
themselves (the Welch test: the two spreads need not be equal).
"""

from __future__ import annotations

from typing import Mapping, Sequence

from .verification import equivalence_test, independent_ttest, one_sample_ttest


def verify_features(simulated: Mapping[str, Sequence[float]], goals: Mapping[str, dict],
                    measured: Mapping[str, Sequence[float]] | None = None, margin: float = 0.05,
                    alpha: float = 0.05) -> dict[str, dict]:
    """Each feature's replicates at the calibrated point against its target.

    Parameters
    ----------
    simulated : mapping
        ``{feature: values}``: the feature of each verification run [SI].
    goals : mapping
        ``{feature: {"target": value [SI], "source": text, ...}}`` (``pipeline.target_goals``).
    measured : mapping, optional
        ``{feature: values}`` of the measured replicates [SI] (``targets.measured_curves``).
    margin : float
        TOST margin relative to each target [-].
    alpha : float
        Level of the tests; the t-tests' CI is ``1 - alpha``.

    Returns
    -------
    dict
        ``{feature: {"target", "source", "n", "mean", "sd", "relative_error_percent",
        "one_sample", "equivalence", "welch"}}``, the tests as their ``to_dict()``; ``welch``
        (the Welch row of the independent-samples test, simulated minus measured) is None
        without measured replicates of that feature.
    """
    out = {}
    for feature, goal in goals.items():
        values = [float(v) for v in simulated[feature]]
        target = float(goal["target"])
        # the one-sample test carries the replicates' n, mean, SD and Eq. (1) error
        one = one_sample_ttest(values, target, confidence=1.0 - alpha).to_dict()
        meas = None if measured is None else measured.get(feature)
        welch = None
        if meas is not None and len(meas) >= 2:
            welch = independent_ttest(values, meas, confidence=1.0 - alpha).to_dict()["equal_variances_not_assumed"]
        out[feature] = {
            "target": target, "source": goal.get("source"), "n": one["n"], "mean": one["mean"], "sd": one["std"],
            "relative_error_percent": one["relative_error_percent"], "one_sample": one,
            "equivalence": equivalence_test(values, target, margin, alpha).to_dict(),
            "welch": welch,
        }
    return out


__all__ = ["verify_features"]
