# Pat's 3D run replay page and the JavaScript checks of the logs (node): npm packages pinned by package-lock.json
# (installed with `npm ci` into tools/replay/node_modules, git-ignored), the page bundled by esbuild into
# <build>/replay/ (index.html + replay.js: three.js and @mcap/core inside, works offline), served by `pat-sim view`.
if(NOT RMPWBC_BUILD_TESTS)
  return()  # the robot's package build: no page, no node
endif()
find_program(RMPWBC_NODE node)
find_program(RMPWBC_NPM npm)
set(_src ${CMAKE_CURRENT_SOURCE_DIR})
set(RMPWBC_REPLAY_PAGE_DIR ${PROJECT_BINARY_DIR}/replay CACHE INTERNAL "the bundled replay page")
if(NOT RMPWBC_NODE OR NOT RMPWBC_NPM)
  message(WARNING "node/npm not found (scripts/install-deps.sh installs them): no replay page; the log and page "
                  "tests will fail")
  return()
endif()
add_custom_command(OUTPUT ${_src}/node_modules/.package-lock.json
                   COMMAND ${RMPWBC_NPM} ci --no-audit --no-fund --loglevel=error
                   WORKING_DIRECTORY ${_src} DEPENDS ${_src}/package.json ${_src}/package-lock.json
                   COMMENT "npm ci in tools/replay (pinned by package-lock.json)")
file(GLOB _page_sources CONFIGURE_DEPENDS ${_src}/src/*)
add_custom_command(OUTPUT ${RMPWBC_REPLAY_PAGE_DIR}/replay.js ${RMPWBC_REPLAY_PAGE_DIR}/index.html
                   COMMAND ${_src}/node_modules/.bin/esbuild src/replay.js --bundle --format=esm --minify
                           --log-level=warning --outfile=${RMPWBC_REPLAY_PAGE_DIR}/replay.js
                   COMMAND ${CMAKE_COMMAND} -E copy ${_src}/src/index.html ${RMPWBC_REPLAY_PAGE_DIR}/index.html
                   WORKING_DIRECTORY ${_src}
                   DEPENDS ${_src}/node_modules/.package-lock.json ${_page_sources}
                   COMMENT "bundling the replay page into ${RMPWBC_REPLAY_PAGE_DIR}")
add_custom_target(replay_page ALL DEPENDS ${RMPWBC_REPLAY_PAGE_DIR}/replay.js ${RMPWBC_REPLAY_PAGE_DIR}/index.html)
