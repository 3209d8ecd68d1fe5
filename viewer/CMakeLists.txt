# viewer/: the page of `palpate view` (docs/viewer.md). Its script (src/*.js, with three.js from npm) is bundled by
# esbuild into one file in the build tree, next to the page template and the style sheet; the palpate program reads
# them from there (PALPATE_VIEWER_DIR, compiled in; the environment variable of that name overrides it) and
# inlines them into each page. npm ci in viewer/ (./dev.sh does it) installs three, esbuild and puppeteer-core at
# the versions of package-lock.json; without them the viewer is not built and `palpate view` says so.
set(PALPATE_VIEWER_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "the viewer's assets")
set(_esbuild ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.bin/esbuild)
find_program(PALPATE_NODE node)
if(PALPATE_NODE AND EXISTS ${_esbuild} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/three/package.json)
  file(GLOB _viewer_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer.bundle.js
    COMMAND ${_esbuild} ${CMAKE_CURRENT_SOURCE_DIR}/src/main.js --bundle --format=iife --minify --target=es2020
            --legal-comments=none --log-level=warning --outfile=${CMAKE_CURRENT_BINARY_DIR}/viewer.bundle.js
    DEPENDS ${_viewer_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "viewer: bundling three.js and viewer/src with esbuild")
  configure_file(index.html ${CMAKE_CURRENT_BINARY_DIR}/index.html COPYONLY)
  configure_file(viewer.css ${CMAKE_CURRENT_BINARY_DIR}/viewer.css COPYONLY)
  add_custom_target(viewer ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/viewer.bundle.js)
  add_dependencies(palpate viewer)
  set(PALPATE_VIEWER_BUILT ON CACHE INTERNAL "")
else()
  message(STATUS "viewer: viewer/node_modules is missing (npm ci in viewer/, as ./dev.sh does): `palpate view` "
                 "and its browser test are not built")
  set(PALPATE_VIEWER_BUILT OFF CACHE INTERNAL "")
endif()
target_compile_definitions(palpate PRIVATE PALPATE_VIEWER_DIR="${PALPATE_VIEWER_DIR}")
