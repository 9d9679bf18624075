# reports/: the HTML report of a trial database and the match replay viewer
# (docs/REPORTS.md). Depends on db/, and on tuner/ for its parser of the stored run configs
# (so a field the tuner renames cannot silently empty a report column). The pages inline
# Vega, Vega-Lite and vega-embed from node_modules at the versions pinned in
# package-lock.json, and our own web/ code; all of it is compiled into the library
# (assets.cpp), so `teamtune report` needs no files at run time. Only added with
# TEAMTUNE_REPORTS=ON (the top CMakeLists.txt): configuring it needs npm.
set(lock_file ${PROJECT_SOURCE_DIR}/package-lock.json)
set(node_modules ${PROJECT_SOURCE_DIR}/node_modules)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${lock_file} ${PROJECT_SOURCE_DIR}/package.json)

# the pinned version of an npm package, and whether node_modules holds exactly it
file(READ ${lock_file} lock_json)
function(teamtune_npm_version package out_pinned out_installed)
  string(JSON pinned GET "${lock_json}" packages "node_modules/${package}" version)
  set(installed "")
  if(EXISTS ${node_modules}/${package}/package.json)
    file(READ ${node_modules}/${package}/package.json package_json)
    string(JSON installed ERROR_VARIABLE ignored GET "${package_json}" version)
  endif()
  set(${out_pinned} ${pinned} PARENT_SCOPE)
  set(${out_installed} "${installed}" PARENT_SCOPE)
endfunction()

# whether node_modules holds exactly the pinned versions
function(teamtune_npm_stale out)
  set(stale FALSE)
  foreach(package vega vega-lite vega-embed playwright-core)
    teamtune_npm_version(${package} pinned installed)
    if(NOT installed STREQUAL pinned)
      set(stale TRUE)
    endif()
  endforeach()
  set(${out} ${stale} PARENT_SCOPE)
endfunction()

# configuring fetches them (dev.sh installs node and npm first); a lock keeps two build
# directories that configure at the same time from running npm ci together
teamtune_npm_stale(npm_stale)
if(npm_stale)
  find_program(TEAMTUNE_NPM npm)
  if(NOT TEAMTUNE_NPM)
    message(FATAL_ERROR "reports/ needs the npm packages pinned in package-lock.json and npm is not installed: "
                        "run ./dev.sh build (it installs nodejs and npm; configuring then runs npm ci)")
  endif()
  set(npm_lock ${PROJECT_SOURCE_DIR}/build/npm-ci.lock)
  file(LOCK ${npm_lock} GUARD FILE TIMEOUT 600)
  teamtune_npm_stale(npm_stale)
  if(npm_stale)
    message(STATUS "reports: npm ci (node_modules differs from package-lock.json)")
    execute_process(COMMAND ${TEAMTUNE_NPM} ci --no-audit --no-fund --loglevel=error
                    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} RESULT_VARIABLE npm_result)
    if(NOT npm_result EQUAL 0)
      message(FATAL_ERROR "reports/: npm ci failed (${npm_result}); the npm registry must be reachable once")
    endif()
  endif()
  file(LOCK ${npm_lock} RELEASE)
endif()
teamtune_npm_version(vega vega_version installed)
teamtune_npm_version(vega-lite vega_lite_version installed)
teamtune_npm_version(vega-embed vega_embed_version installed)

set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(embedded
  VEGA_JS ${node_modules}/vega/build/vega.min.js
  VEGA_LITE_JS ${node_modules}/vega-lite/build/vega-lite.min.js
  VEGA_EMBED_JS ${node_modules}/vega-embed/build/vega-embed.min.js
  REPORT_JS ${web}/report.js
  REPORT_CSS ${web}/report.css
  REPLAY_JS ${web}/replay.js
  REPLAY_CSS ${web}/replay.css)
set(embedded_definitions
  TEAMTUNE_VEGA_VERSION="${vega_version}"
  TEAMTUNE_VEGA_LITE_VERSION="${vega_lite_version}"
  TEAMTUNE_VEGA_EMBED_VERSION="${vega_embed_version}")
set(embedded_files "")
while(embedded)
  list(POP_FRONT embedded name file)
  list(APPEND embedded_definitions TEAMTUNE_${name}="${file}")
  list(APPEND embedded_files ${file})
endwhile()

add_library(teamtune_reports
  assets.cpp
  html.cpp
  importance.cpp
  replay.cpp
  report.cpp
  report_data.cpp)
target_include_directories(teamtune_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_reports
  PUBLIC teamtune_db nlohmann_json::nlohmann_json
  PRIVATE teamtune_analysis teamtune_tuner teamtune_options)
set_source_files_properties(assets.cpp PROPERTIES
  COMPILE_DEFINITIONS "${embedded_definitions}"
  OBJECT_DEPENDS "${embedded_files}")
