# Tests of the Python analysis tools (Tools/janssen_fit.py, janssen_figures.py, janssen_sweep.py):
# model values computed by hand, fits of synthetic data, bad input, figures, and the sweep tool's
# skipping and dependency logic with a fake driver. They need Debian's python3-numpy, -scipy,
# -matplotlib and -pytest (Tools/install-dependencies.sh) and take a few seconds. Python writes no
# bytecode and pytest no cache into the source tree.
add_test(NAME analysis-tests
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider --rootdir ${CMAKE_CURRENT_SOURCE_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(analysis-tests PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg" TIMEOUT 300)
