"""python-control's SISO continuous-time test cases, run through fotf.

Each test names the python-control test it ports (control/tests/<file>::<test>);
the expected values are python-control's tabulated ones and each test keeps its
source's tolerance. The tests are written here, not copied.
"""
