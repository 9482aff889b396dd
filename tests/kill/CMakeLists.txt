# simplicia_save_loop: saves a big project in a loop; tests/cli/test_kill.sh kills it with SIGKILL mid-save.
add_executable(simplicia_save_loop save_loop.cpp)
target_link_libraries(simplicia_save_loop PRIVATE simplicia_core simplicia_warnings)
