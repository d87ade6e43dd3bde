# ThreadSanitizer build only: a shared library that swaps OpenCV's TBB parallel_for_ pool for a
# std::thread one TSan can see (tests/sanitizers/tsan_parallel_backend.cpp says why), linked into
# every target defined after this file is included. Nothing references it by symbol (its
# load-time constructor is what matters), hence --no-as-needed around it.
add_library(mav_tsan_parallel_backend SHARED ${CMAKE_SOURCE_DIR}/tests/sanitizers/tsan_parallel_backend.cpp)
target_link_libraries(mav_tsan_parallel_backend PRIVATE opencv_core Threads::Threads)
target_include_directories(mav_tsan_parallel_backend SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
link_libraries("-Wl,--push-state,--no-as-needed" mav_tsan_parallel_backend "-Wl,--pop-state")
