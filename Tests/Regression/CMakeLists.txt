# Regression tests against stored reference data are added here with the drivers they check.
