# base: what every other folder may build on, and which includes none of them: crash-safe file
# writing, input errors naming file and line, the image-folder listing, JSON through nlohmann-json.
add_library(rgbt_base
  atomic_file.cpp
  image_folder.cpp
  image_header.cpp
  json.cpp
  utc_time.cpp
)
target_include_directories(rgbt_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_base PUBLIC nlohmann_json::nlohmann_json)
rgbt_target_defaults(rgbt_base)
