# base: what every other folder may build on, and which includes none of them: crash-safe file
# writing, input errors naming file and line, the image-folder listing, JSON through nlohmann-json,
# ranges and the YAML reader that checks against them, and outside folder names.
add_library(rgbt_base
  atomic_file.cpp
  folder_name.cpp
  image_folder.cpp
  image_header.cpp
  json.cpp
  range.cpp
  utc_time.cpp
  yaml_reader.cpp
)
target_include_directories(rgbt_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_base PUBLIC nlohmann_json::nlohmann_json yaml-cpp)
rgbt_target_defaults(rgbt_base)
