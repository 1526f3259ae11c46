# Checks of the sources themselves (bash, awk and python3, nothing to build), label lint.
# One random draw per statement (check_random_draws.sh says why): over test/, firmware/, hal/, sim_host/ and
# codegen/, and the checker's self-test on its fixtures (it fails on a bad statement, passes a good one).
add_test(NAME test_lint_random_draws COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_random_draws.sh)
set_tests_properties(test_lint_random_draws PROPERTIES LABELS lint TIMEOUT 120)
add_test(NAME test_lint_random_draws_selftest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_random_draws_selftest.sh)
set_tests_properties(test_lint_random_draws_selftest PROPERTIES LABELS lint TIMEOUT 120)
# Every relative link and image in the project's Markdown (README.md, CHANGELOG.md, docs/, the folder READMEs)
# resolves to a file inside the repository, every #anchor to a heading (python3; check_markdown_links.py says
# how), and the checker's self-test on a temporary tree with deliberately broken links.
add_test(NAME test_lint_markdown_links COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_markdown_links.py)
set_tests_properties(test_lint_markdown_links PROPERTIES LABELS lint TIMEOUT 60)
add_test(NAME test_lint_markdown_links_selftest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_markdown_links_selftest.sh)
set_tests_properties(test_lint_markdown_links_selftest PROPERTIES LABELS lint TIMEOUT 60)
