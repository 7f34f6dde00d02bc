# Every third-party dependency of AAM-VDT is a Debian 12 package; deploy/install-deps.sh installs them.
# A missing one stops the configure step with the name of the package that provides it.

function(vdt_require found_var what debian_package)
  if(NOT ${found_var})
    message(FATAL_ERROR
      "AAM-VDT needs ${what}, which was not found.\n"
      "Install the Debian package: sudo apt-get install ${debian_package}\n"
      "(or run deploy/install-deps.sh, which installs everything that is missing).")
  endif()
endfunction()

if(VDT_WITH_BUS)
  find_package(fastcdr QUIET)
  vdt_require(fastcdr_FOUND "Fast CDR" libfastcdr-dev)
  find_package(fastrtps QUIET)
  vdt_require(fastrtps_FOUND "Fast DDS (fastrtps)" libfastrtps-dev)
  find_program(FASTDDSGEN_EXECUTABLE fastddsgen)
  vdt_require(FASTDDSGEN_EXECUTABLE "the IDL code generator fastddsgen" fastddsgen)
endif()

find_package(Eigen3 3.3 QUIET NO_MODULE)
vdt_require(Eigen3_FOUND "Eigen 3" libeigen3-dev)
find_package(SUNDIALS QUIET)
vdt_require(SUNDIALS_FOUND "SUNDIALS (CVODE)" libsundials-dev)

find_package(PkgConfig QUIET)
vdt_require(PKG_CONFIG_FOUND "pkg-config" pkg-config)
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
vdt_require(IPOPT_FOUND "Ipopt" coinor-libipopt-dev)
pkg_check_modules(ZSTD QUIET IMPORTED_TARGET libzstd)
vdt_require(ZSTD_FOUND "zstd" libzstd-dev)
pkg_check_modules(LZ4 QUIET IMPORTED_TARGET liblz4)
vdt_require(LZ4_FOUND "lz4" liblz4-dev)
# SQLite only for `vdt export --sqlite` (services/vdt) and its test: a domain-libraries build does not need it.
if(VDT_WITH_BUS)
  pkg_check_modules(SQLITE3 QUIET IMPORTED_TARGET sqlite3)
  vdt_require(SQLITE3_FOUND "SQLite 3" libsqlite3-dev)
endif()

find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
vdt_require(OpenCV_FOUND "OpenCV" libopencv-dev)
find_package(yaml-cpp QUIET)
vdt_require(yaml-cpp_FOUND "yaml-cpp" libyaml-cpp-dev)
find_package(CLI11 QUIET)
vdt_require(CLI11_FOUND "CLI11" libcli11-dev)
find_package(spdlog QUIET)
vdt_require(spdlog_FOUND "spdlog" libspdlog-dev)
find_package(nlohmann_json 3 QUIET)
vdt_require(nlohmann_json_FOUND "nlohmann JSON" nlohmann-json3-dev)
find_package(Threads REQUIRED)

if(VDT_BUILD_TESTS)
  find_package(GTest QUIET)
  vdt_require(GTest_FOUND "GoogleTest" "libgtest-dev libgmock-dev")
endif()
if(VDT_BUILD_BENCH)
  find_package(benchmark QUIET)
  vdt_require(benchmark_FOUND "Google Benchmark" libbenchmark-dev)
endif()

# The VR view and the operator console (services/vr-renderer, services/console, libs/render): headless
# OpenGL ES 3 through EGL, JPEG frames through TurboJPEG, HTTP and WebSocket through Boost.Beast (headers only).
pkg_check_modules(EGL QUIET IMPORTED_TARGET egl)
vdt_require(EGL_FOUND "EGL" libegl-dev)
pkg_check_modules(GLESV2 QUIET IMPORTED_TARGET glesv2)
vdt_require(GLESV2_FOUND "OpenGL ES 3 (GLESv2)" libgles-dev)
pkg_check_modules(TURBOJPEG QUIET IMPORTED_TARGET libturbojpeg)
vdt_require(TURBOJPEG_FOUND "TurboJPEG" libturbojpeg0-dev)
find_package(Boost 1.74 QUIET)
vdt_require(Boost_FOUND "Boost (Beast, Asio)" libboost-dev)
