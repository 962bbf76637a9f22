"""Statistical analysis of the calibration designs (Minitab / Design-Expert / SPSS conventions).

Modules (import them directly; this package imports nothing heavy on its own)
-------
ols           statsmodels OLS on an explicit design matrix, plus partial SS, PRESS, pure error, VIF
equations     coded -> actual-unit polynomial expansion, equation text
screening     :func:`screening.screening_anova` -> :class:`screening.ScreeningResult`
quadratic     :func:`quadratic.fit_quadratic` -> :class:`quadratic.QuadraticResult`
specimens     the specimen in a Box–Behnken of DEM runs: :func:`specimens.specimen_effect` (blocked analysis)
optimize      :func:`optimize.optimize_to_target` -> :class:`optimize.OptimizationResult`
verification  relative error (Eq. 1), SPSS one-sample / independent-samples t-tests, :func:`verification.verify`
feature_verification  each calibrated curve feature at the calibrated point: :func:`feature_verification.verify_features`
datafile      reading a user's DOE CSV with one-line errors
paper         :func:`paper.load_paper_tables` for ``config/paper``
replay        :func:`replay.replay`: the paper's statistics recomputed and audited
              (written with its page by :func:`plugcal.report.replay.replay_paper`)
commands      CLI registration
"""
