"""Analysis of recorded tests: the model fit from a fixed-test bag, frequency sweeps and the
report (figures, change table, HTML page) of a set of bags.

| module | one concept |
|---|---|
| ``errors`` | ``AnalysisError``: a bag or an option that cannot be analysed |
| ``bagdata`` | the steady cycles and model predictions of one bag |
| ``averaging`` | phase averages of cycles and predictions on their common grid |
| ``robots`` | the robot configuration of a model (V_ref, R, normalisation) |
| ``fitting`` | ``fit_bag``: the model fitted to a fixed test's phase-averaged thrust |
| ``runs`` | the bags of a report grouped by model, setup and frequency |
| ``change_table`` | (C̄_Tv − C̄_T0)/C̄_T0 measured and modelled, Markdown and CSV |
| ``figures`` | the report's figures (matplotlib, Agg: no display needed) |
| ``html`` | the self-contained HTML page |
| ``report`` | ``build_report``: everything above from a set of bags |
| ``sweep`` | plans and runs of a frequency sweep, the skip rule, the summary |
"""
