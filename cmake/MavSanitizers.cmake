# Sanitizer builds (issue 9): -DMAV_SANITIZE=address builds everything with AddressSanitizer +
# UndefinedBehaviorSanitizer (+ LeakSanitizer at exit), -DMAV_SANITIZE=thread with
# ThreadSanitizer. The two cannot be combined (TSan and ASan own the same shadow memory), so a
# machine runs them as two build folders (deploy/test_sanitized.sh address|thread).
#
# Sets MAV_SANITIZER_TEST_ENV: the *SAN_OPTIONS that mav_add_test gives every CTest test, so
# `ctest` alone runs them right; the component processes an integration test spawns inherit it.

set(MAV_SANITIZE "" CACHE STRING "Sanitizer build: empty (none), 'address' (ASan+UBSan) or 'thread' (TSan)")
set_property(CACHE MAV_SANITIZE PROPERTY STRINGS "" address thread)
set(MAV_SANITIZER_TEST_ENV "")
# Sanitized code runs 2-15x slower: test TIMEOUTs are scaled by this factor (mav_add_test).
set(MAV_SANITIZER_TIMEOUT_FACTOR 1)

if(MAV_SANITIZE STREQUAL "")
  return()
endif()

set(_mav_supp_dir ${CMAKE_SOURCE_DIR}/tests/sanitizers)
if(MAV_SANITIZE STREQUAL "address")
  # -fno-sanitize-recover: undefined behaviour aborts the process, so the test fails (by default
  # UBSan prints and goes on, and a test that passes would hide it).
  set(_mav_san_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  # abort_on_error: a report ends the process by SIGABRT, which a test that checks a child's exit
  # code sees as a crash, not as a clean exit. detect_leaks: leaks are bugs too (LSan runs at
  # exit, so a component stopped by SIGTERM is checked when its signal handler returns from main).
  # detect_stack_use_after_return stays off: it doubles the stack cost of every frame.
  # new_delete_type_mismatch=0: Debian's Fast DDS 2.9 (not built with ASan) deletes its RTPS
  # writers through a base pointer with a different sized delete (RTPSWriter::~RTPSWriter, seen
  # on every DataWriter deletion): a report inside the library on every participant teardown,
  # not in this project's code. Everything else ASan checks stays on.
  set(MAV_SANITIZER_TEST_ENV
      "ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:new_delete_type_mismatch=0"
      "UBSAN_OPTIONS=halt_on_error=1:abort_on_error=1:print_stacktrace=1:suppressions=${_mav_supp_dir}/ubsan.supp"
      "LSAN_OPTIONS=print_suppressions=0:suppressions=${_mav_supp_dir}/lsan.supp"
      # cv::VideoCapture::open(file) tries every backend, gphoto2's too, whose USB camera probe
      # (gp_camera_autodetect -> libgphoto2_port's usb1 iolib -> libusb_get_device_list) leaks
      # ~22 kB; the iolib is dlclose'd before exit, so LSan cannot name its frames and lsan.supp
      # cannot match them. gphoto2 (still cameras over USB) is no backend we use: turn it off.
      "OPENCV_VIDEOIO_PRIORITY_GPHOTO2=0"
      "MAV_SANITIZED=address")
  set(MAV_SANITIZER_TIMEOUT_FACTOR 3)
elseif(MAV_SANITIZE STREQUAL "thread")
  set(_mav_san_flags -fsanitize=thread)
  # halt_on_error: the first race fails the test (TSan's default is to report and go on, exit 66
  # at the end); second_deadlock_stack: both stacks of a lock-order inversion.
  set(MAV_SANITIZER_TEST_ENV
      "TSAN_OPTIONS=halt_on_error=1:abort_on_error=1:second_deadlock_stack=1:history_size=4:print_suppressions=0:suppressions=${_mav_supp_dir}/tsan.supp"
      "MAV_SANITIZED=thread")
  set(MAV_SANITIZER_TIMEOUT_FACTOR 5)
else()
  message(FATAL_ERROR "MAV_SANITIZE='${MAV_SANITIZE}' is not a sanitizer this project builds with; "
                      "allowed values: '' (none), 'address' (ASan + UBSan) or 'thread' (TSan)")
endif()

# -O1 -g: readable stacks (few inlined frames) and a faster build than -O3, as the sanitizers'
# manuals advise; a Debug build keeps its -O0.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  list(APPEND _mav_san_flags -O1)
endif()
list(APPEND _mav_san_flags -g -fno-omit-frame-pointer)
add_compile_options(${_mav_san_flags})
add_link_options(${_mav_san_flags})
message(STATUS "mav: sanitized build (${MAV_SANITIZE}): ${_mav_san_flags}")

# Benchmarks measure speed, which a sanitized build does not have: leave them out (saves build
# time). A normal variable, so the cache keeps the user's choice for a later unsanitized configure.
set(MAV_BUILD_BENCHMARKS OFF)
