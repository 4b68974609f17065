# The page of `gmi serve` (docs/serve.md): copied with three.js (from npm, installed by `npm ci`
# into the build tree, never fetched at run time) into <build>/page, the folder `gmi serve` serves
# by default. Browser tests (Playwright driving Debian's chromium headless) and the load test are
# registered with CTest in the Release tree only (they test the page and the server's behaviour
# under load; the sanitizer tree runs the server's own tests, tests/server).
# The sanitizer tree has no page (its tests are the server's own, which need none): no npm ci there.
if(GMI_SANITIZE)
  return()
endif()
find_program(GMI_NPM npm)
find_program(GMI_NODE node)
if(NOT GMI_NPM OR NOT GMI_NODE)
  message(WARNING "gmi: node/npm not found: the page of 'gmi serve' is not built (scripts/install-deps.sh installs them)")
  return()
endif()

set(_node ${CMAKE_CURRENT_BINARY_DIR}/node)  # npm ci here: package.json, lock, node_modules, tests
set(_page ${PROJECT_BINARY_DIR}/page)        # what gmi serve serves (nothing else in it)
set(_stamp ${_node}/node_modules/.package-lock.json)
add_custom_command(OUTPUT ${_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_node}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${_node}
  COMMAND ${GMI_NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${_node}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci (three.js, playwright-core, gltf-validator) for the page of gmi serve and the glTF tests")

set(_outputs)
foreach(f index.html app.js runtime.js walk.js character.js grid_worker.js style.css)
  add_custom_command(OUTPUT ${_page}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${_page}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND _outputs ${_page}/${f})
endforeach()
# three.js: the module build, the orbit controls, and the glTF loader with the two utilities it
# imports (the character, web/character.js), imported through the page's import map.
set(_three ${_node}/node_modules/three)
foreach(pair "build/three.module.js:vendor/three.module.js" "build/three.core.js:vendor/three.core.js"
             "examples/jsm/controls/OrbitControls.js:vendor/addons/controls/OrbitControls.js"
             "examples/jsm/loaders/GLTFLoader.js:vendor/addons/loaders/GLTFLoader.js"
             "examples/jsm/utils/BufferGeometryUtils.js:vendor/addons/utils/BufferGeometryUtils.js"
             "examples/jsm/utils/SkeletonUtils.js:vendor/addons/utils/SkeletonUtils.js"
             "LICENSE:vendor/three.LICENSE")
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 from)
  list(GET pair 1 to)
  add_custom_command(OUTPUT ${_page}/${to}
    COMMAND ${CMAKE_COMMAND} -E copy ${_three}/${from} ${_page}/${to}
    DEPENDS ${_stamp})
  list(APPEND _outputs ${_page}/${to})
endforeach()
# gmi's runtime in WebAssembly (web/wasm), built by `make wasm` into its own emscripten tree
# (build/wasm) before this one: copied beside the page, which imports it.
set(GMI_WASM_DIR "${PROJECT_SOURCE_DIR}/build/wasm/page" CACHE PATH
    "Where the WebAssembly runtime (gmi_runtime.mjs, .wasm) is built (make wasm)")
foreach(f gmi_runtime.mjs gmi_runtime.wasm)
  add_custom_command(OUTPUT ${_page}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${GMI_WASM_DIR}/${f} ${_page}/${f}
    DEPENDS ${GMI_WASM_DIR}/${f}
    COMMENT "The page's WebAssembly runtime (${f}, from make wasm)")
  list(APPEND _outputs ${_page}/${f})
endforeach()
foreach(f e2e.mjs load.mjs common.mjs gltf_check.mjs)
  add_custom_command(OUTPUT ${_node}/tests/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/tests/${f} ${_node}/tests/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/${f} ${_stamp})
  list(APPEND _outputs ${_node}/tests/${f})
endforeach()
add_custom_target(gmi_web ALL DEPENDS ${_outputs})
add_dependencies(gmi gmi_web)

if(NOT GMI_BUILD_TESTS)
  return()
endif()
find_program(GMI_CHROMIUM NAMES chromium chromium-browser)
if(NOT GMI_CHROMIUM)
  message(WARNING "gmi: chromium not found: the browser tests of gmi serve are not registered (scripts/install-deps.sh installs it)")
endif()

# The native runtime's motions for the browser test's random controls, which the page's must equal.
add_executable(gmi_page_reference tests/page_reference.cpp)
target_link_libraries(gmi_page_reference PRIVATE gmi::runtime)
# The native steering controller for the browser test's walk, which the page's walk mode must equal.
add_executable(gmi_steer_reference tests/steer_reference.cpp)
target_link_libraries(gmi_steer_reference PRIVATE gmi::runtime)

# A small model for the page (12 reaching clips; builds in about a second).
set(_d ${CMAKE_CURRENT_BINARY_DIR}/test_model)
gmi_cli_test(NAME web.model.generate LABELS web ARGS generate reach --samples 12 --seed 1 -q -o ${_d}/fam
             CLEAN ${_d} EXISTS ${_d}/fam/reach.toml PROPERTIES FIXTURES_SETUP web_family)
gmi_cli_test(NAME web.model.build LABELS web ARGS build ${_d}/fam/reach.toml -o ${_d}/reach.gmi -q
             EXISTS ${_d}/reach.gmi
             PROPERTIES FIXTURES_REQUIRED web_family FIXTURES_SETUP web_model)

# The page in a real browser: slider, pad drag, BVH download, screenshot (<build>/web-artifacts).
if(GMI_CHROMIUM)
  add_test(NAME web.e2e
    COMMAND ${GMI_NODE} ${_node}/tests/e2e.mjs --gmi $<TARGET_FILE:gmi> --model ${_d}/reach.gmi
            --page ${_page} --chromium ${GMI_CHROMIUM} --out ${PROJECT_BINARY_DIR}/web-artifacts
            --reference $<TARGET_FILE:gmi_page_reference> --controls 20
            --steer-reference $<TARGET_FILE:gmi_steer_reference>
            --latency-moves 5
            --walk-data ${PROJECT_SOURCE_DIR}/../shared/data/mocap/bandai-namco-research-motiondataset
            --gltf-fixtures ${PROJECT_SOURCE_DIR}/tests/data/gltf)
  # The Release tree's longest test (about 20 s of its 30 at -j 2): COST starts it first on a fresh
  # tree, which has no timings of its own yet (ctest then runs in declaration order, and this
  # entry, near the end, ran last and alone: 31.6 s of tests against 28.0 with the timings).
  set_tests_properties(web.e2e PROPERTIES LABELS web FIXTURES_REQUIRED web_model TIMEOUT 240 COST 1000)
endif()
# Many concurrent synthesize requests for a few seconds: zero errors, p50/p99 printed.
add_test(NAME web.load
  COMMAND ${GMI_NODE} ${_node}/tests/load.mjs --gmi $<TARGET_FILE:gmi> --model ${_d}/reach.gmi
          --seconds 3 --clients 16 --threads 16)
set_tests_properties(web.load PROPERTIES LABELS web FIXTURES_REQUIRED web_model TIMEOUT 60)

# gmi serve's refusals that need a model: a page folder without index.html, an address it cannot
# listen on.
gmi_cli_test(NAME web.serve.no_page LABELS web RC 1 STDERR_ONE_LINE
             ARGS serve ${_d}/reach.gmi --static ${_d}/fam STDERR_RE "--static^^index.html"
             PROPERTIES FIXTURES_REQUIRED web_model)
gmi_cli_test(NAME web.serve.bad_host LABELS web RC 1
             ARGS serve ${_d}/reach.gmi --api-only --host 256.1.1.1 --port 0
             STDERR_RE "warning: listening on 256.1.1.1^^cannot listen"
             PROPERTIES FIXTURES_REQUIRED web_model)
