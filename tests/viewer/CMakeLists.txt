# The viewer's browser test: a short simulated press, its page, and Debian's chromium (headless, WebGL through
# SwiftShader) driven by puppeteer-core from viewer/node_modules. Exits 77 (skipped) without chromium.
if(PALPATE_VIEWER_BUILT)
  find_program(PALPATE_CHROMIUM NAMES chromium chromium-browser)
  add_test(NAME viewer_browser_test
           COMMAND ${PALPATE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.cjs
                   --palpate $<TARGET_FILE:palpate>
                   --chromium "${PALPATE_CHROMIUM}"
                   --scenario ${CMAKE_CURRENT_SOURCE_DIR}/short_press.yaml
                   --out ${CMAKE_CURRENT_BINARY_DIR}/out)
  set_tests_properties(viewer_browser_test PROPERTIES
    ENVIRONMENT "NODE_PATH=${PROJECT_SOURCE_DIR}/viewer/node_modules"
    SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS browser)
endif()
