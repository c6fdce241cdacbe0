# Tests: each program prints one line per check and exits 1 on failure.
test_env = ['OMPI_ALLOW_RUN_AS_ROOT=1', 'OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1', 'OMPI_MCA_rmaps_base_oversubscribe=1']

test_element = executable('test_element', 'test_element.c', dependencies : stenofsi_dep)
test('element', test_element, suite : 'unit', env : test_env)
