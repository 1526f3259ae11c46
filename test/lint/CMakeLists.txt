# Checks of the sources themselves (bash and awk, nothing to build), label lint.
# One random draw per statement (check_random_draws.sh says why): over test/, firmware/, hal/, sim_host/ and
# codegen/, and the checker's self-test on its fixtures (it fails on a bad statement, passes a good one).
add_test(NAME test_lint_random_draws COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_random_draws.sh)
set_tests_properties(test_lint_random_draws PROPERTIES LABELS lint TIMEOUT 120)
add_test(NAME test_lint_random_draws_selftest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_random_draws_selftest.sh)
set_tests_properties(test_lint_random_draws_selftest PROPERTIES LABELS lint TIMEOUT 120)
