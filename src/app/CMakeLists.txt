add_executable(simplicia main.cpp cmd_info.cpp cmd_render.cpp)
target_link_libraries(simplicia PRIVATE simplicia_core simplicia_warnings CLI11::CLI11)
target_include_directories(simplicia PRIVATE ${PROJECT_SOURCE_DIR}/src)
