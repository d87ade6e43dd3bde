# files: the one way the project writes a finished file (issue 9, "nothing lost"): to a temporary
# name in the same folder, then renamed over the final name, so a reader, a crash or a SIGTERM
# never meets half a model, map, report or key. Pure C++ and POSIX (no DDS, no OpenCV).
mav_add_library(mav_files SOURCES src/atomic_file.cpp)

if(MAV_BUILD_TESTS)
  mav_add_test(files_test SOURCES tests/atomic_file_test.cpp DEPS mav_files LABELS unit TIMEOUT 60)
endif()
