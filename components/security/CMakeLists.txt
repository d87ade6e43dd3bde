# security: DDS Security credentials for the deployment (identity and permissions CAs, host
# identities, the signed governance and permissions documents from one access table) and the
# check a component runs before it joins the domain. Pure: OpenSSL's libcrypto, no Fast DDS;
# the runtime hands the files to Fast DDS's builtin plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC).
# GLOBAL: the runtime and tools link mav_security from their own folders.
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto GLOBAL)

mav_add_library(mav_security
  SOURCES src/access_table.cpp src/check.cpp src/documents.cpp src/init.cpp
          src/layout.cpp src/openssl_util.cpp src/options.cpp src/text_file.cpp
  DEPS mav_config mav_files OpenSSL::Crypto)

if(MAV_BUILD_TESTS)
  mav_add_test(security_unit_test SOURCES tests/access_table_test.cpp tests/init_check_test.cpp
               DEPS mav_security LABELS unit TIMEOUT 60)
endif()
