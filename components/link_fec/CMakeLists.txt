# link_fec: forward error correction for large messages (JPEG frames) over the lossy radio link.
# A systematic Reed-Solomon erasure code over GF(2^8) (Cauchy generator): a frame becomes k data
# + m parity shards, one per datagram, and any k of them give it back. Pure library, no DDS.
mav_add_library(mav_link_fec
  SOURCES
    src/gf256.cpp
    src/erasure_code.cpp
    src/frame_fec.cpp
    src/frame_assembler.cpp
  DEPS mav_config)

if(MAV_BUILD_TESTS)
  mav_add_test(link_fec_test
               SOURCES tests/gf256_test.cpp tests/erasure_code_test.cpp tests/frame_fec_test.cpp
               DEPS mav_link_fec LABELS unit TIMEOUT 60)
endif()
