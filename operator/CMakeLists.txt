# operator: the rooms people work in through a browser. http/ is the layer both share (listening,
# the token, bounded input, the compiled-in pages); console/ the operator's console over the
# running rig; annotation/ the annotation workbench over recorded sessions.

# A room's pages, compiled in as bytes: the binary serves them and nothing else.
function(rgbt_embed_page function)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${function}.cpp
    COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${function}.cpp
            "-DFILES=${ARGN}" -DFUNCTION=${function}
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_pages.cmake
    DEPENDS ${ARGN} ${PROJECT_SOURCE_DIR}/cmake/embed_pages.cmake
    COMMENT "Embedding the pages of ${function}"
    VERBATIM)
endfunction()
set(here ${CMAKE_CURRENT_SOURCE_DIR})
# operator.js, the token and the calls, is both pages' own.
rgbt_embed_page(console_assets ${here}/console/assets/index.html ${here}/console/assets/console.js
  ${here}/console/assets/console.css ${here}/http/assets/operator.js)
rgbt_embed_page(workbench_assets ${here}/annotation/assets/index.html
  ${here}/annotation/assets/workbench.js ${here}/annotation/assets/workbench.css
  ${here}/http/assets/operator.js)

add_library(rgbt_operator STATIC
  annotation/attribute_suggestions.cpp
  annotation/dataset_export.cpp
  annotation/keyframe_fill.cpp
  annotation/sequence_annotation.cpp
  annotation/workbench.cpp
  console/console.cpp
  console/console_status.cpp
  console/view_encoder.cpp
  console/view_frames.cpp
  http/band_pictures.cpp
  http/listen_settings.cpp
  http/front_door.cpp
  http/operator_server.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/console_assets.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/workbench_assets.cpp
)
target_include_directories(rgbt_operator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_operator PUBLIC rgbt_rig rgbt_eval rgbt_tracker rgbt_rt rgbt_base
  PRIVATE PkgConfig::HTTPLIB Eigen3::Eigen opencv_imgcodecs opencv_imgproc)
rgbt_target_defaults(rgbt_operator)
